//! The `woven` binary on good and hostile input: every error is one line on stderr that names
//! the input, the exit code is non-zero, nothing panics, and no file is left behind.

use std::path::Path;
use std::process::{Command, Output};

fn woven(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_woven"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the woven binary runs")
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Runs a failing command in a folder holding `files`; checks the error and that the folder
/// holds exactly the same files afterwards.
fn fails(files: &[(&str, &[u8])], args: &[&str], must_mention: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    for (name, body) in files {
        std::fs::write(dir.path().join(name), body).unwrap();
    }
    let before = listing(dir.path());
    let out = woven(dir.path(), args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: not one line:\n{err}");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    for m in must_mention {
        assert!(err.contains(m), "{args:?}: `{err}` does not mention `{m}`");
    }
    assert_eq!(listing(dir.path()), before, "{args:?} left files behind");
}

#[test]
fn resolution_out_of_range() {
    fails(&[], &["render", "--width", "0"], &["--width", "0", "16384"]);
    fails(&[], &["render", "--height", "16385"], &["--height", "16385"]);
    fails(&[], &["render", "--set", "width=0"], &["width", "0"]);
    fails(&[], &["render", "--width", "-4"], &["-4"]);
}

#[test]
fn unknown_mode_and_bad_tile() {
    fails(&[], &["render", "--mode", "plaid"], &["plaid", "phong"]);
    fails(&[], &["render", "--tile", "7"], &["--tile", "7", "even"]);
    fails(&[], &["render", "--set", "mode=plaid"], &["--set mode=plaid", "plaid"]);
}

#[test]
fn malformed_scene_files() {
    fails(
        &[("bad.toml", b"width = 64\nheight = \"tall\"\n")],
        &["render", "bad.toml"],
        &["bad.toml", "line 2, column 10"],
    );
    fails(
        &[("typo.toml", b"[camera]\nfovy = 30.0\n")],
        &["render", "typo.toml"],
        &["typo.toml", "line 2", "fovy"],
    );
    fails(
        &[("syntax.toml", b"width = = 3\n")],
        &["render", "syntax.toml"],
        &["syntax.toml", "line 1"],
    );
    fails(
        &[("range.toml", b"[camera]\nnear = -1.0\n")],
        &["render", "range.toml"],
        &["camera.near", "-1"],
    );
    fails(&[], &["render", "nowhere.toml"], &["nowhere.toml", "cannot read scene"]);
}

#[test]
fn bad_set_overrides() {
    fails(&[], &["render", "--set", "camera.fovy=30"], &["fovy", "fov_y"]);
    fails(&[], &["render", "--set", "camera.fov_y=500"], &["camera.fov_y", "500"]);
    fails(&[], &["render", "--set", "lights.9.intensity=1"], &["lights", "9"]);
    fails(
        &[],
        &["render", "--set", "material.shininess=-1"],
        &["material.shininess"],
    );
    fails(&[], &["render", "--set", "nokey"], &["KEY=VALUE"]);
}

#[test]
fn bad_meshes() {
    fails(
        &[],
        &["render", "--mesh", "missing.obj"],
        &["missing.obj", "no such file"],
    );
    fails(
        &[],
        &["render", "--mesh", "builtin:teapot"],
        &["builtin:teapot", "cloth"],
    );
    fails(
        &[("nan.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")],
        &["render", "--mesh", "nan.obj"],
        &["nan.obj", "line 2", "not finite"],
    );
    fails(
        &[("inf.obj", b"v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n")],
        &["render", "--mesh", "inf.obj"],
        &["inf.obj", "line 3"],
    );
    fails(
        &[("range.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")],
        &["render", "--mesh", "range.obj"],
        &["range.obj", "out of bounds"],
    );
    fails(
        &[("empty.obj", b"# nothing\nv 0 0 0\n")],
        &["render", "--mesh", "empty.obj"],
        &["empty.obj", "no faces"],
    );
    fails(
        &[("two.obj", b"v 0 0 0\nv 1 0 0\nf 1 2\n")],
        &["render", "--mesh", "two.obj"],
        &["two.obj", "line 3", "at least 3"],
    );
    fails(
        &[("bin.obj", b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR")],
        &["render", "--mesh", "bin.obj"],
        &["bin.obj", "not an OBJ"],
    );
    fails(
        &[("word.obj", b"v 0 zero 0\n")],
        &["render", "--mesh", "word.obj"],
        &["word.obj", "line 1", "zero"],
    );
    let no_uv: &[u8] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    fails(
        &[("flat.obj", no_uv)],
        &["render", "--mesh", "flat.obj", "--mode", "uv"],
        &["flat.obj", "texture coordinates", "uv"],
    );
}

#[test]
fn unwritable_outputs() {
    fails(
        &[],
        &["render", "--width", "32", "--height", "32", "-o", "no/such/dir/x.png"],
        &["cannot write", "no/such/dir/x.png"],
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    let out = woven(dir.path(), &["render", "--width", "32", "--height", "32", "-o", "sub"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("is a directory"));
    assert_eq!(listing(dir.path()), vec!["sub".to_string()]);
    assert!(listing(&dir.path().join("sub")).is_empty());
}

#[test]
fn renders_and_reports() {
    let dir = tempfile::tempdir().unwrap();
    let out = woven(
        dir.path(),
        &[
            "render",
            "--width",
            "96",
            "--height",
            "54",
            "-o",
            "out.png",
            "--threads",
            "2",
        ],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let msg = String::from_utf8_lossy(&out.stdout);
    for word in [
        "fabric",
        "96x54",
        "ms",
        "triangles in",
        "drawn",
        "pixels shaded",
        "out.png",
    ] {
        assert!(msg.contains(word), "`{msg}` lacks `{word}`");
    }
    assert_eq!(listing(dir.path()), vec!["out.png".to_string()]);
    let img = image::open(dir.path().join("out.png")).unwrap();
    assert_eq!((img.width(), img.height()), (96, 54));
}

#[test]
fn thread_count_and_tile_size_do_not_change_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let runs: [&[&str]; 3] = [&["--threads", "1"], &["--threads", "2"], &["--tile", "16"]];
    let mut files = Vec::new();
    for (i, extra) in runs.iter().enumerate() {
        let name = format!("r{i}.png");
        let mut args = vec!["render", "--width", "320", "--height", "180", "-o", &name];
        args.extend_from_slice(extra);
        assert!(woven(dir.path(), &args).status.success());
        files.push(std::fs::read(dir.path().join(&name)).unwrap());
    }
    assert!(files[0] == files[1] && files[1] == files[2]);
}

#[test]
fn printed_scene_is_a_valid_scene_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = woven(dir.path(), &["render", "--print-scene", "--set", "camera.fov_y=33"]);
    assert!(out.status.success());
    std::fs::write(dir.path().join("s.toml"), &out.stdout).unwrap();
    let again = woven(dir.path(), &["render", "s.toml", "--print-scene"]);
    assert_eq!(again.stdout, out.stdout);
    assert!(String::from_utf8_lossy(&out.stdout).contains("fov_y = 33.0"));
}

#[test]
fn help_shows_examples() {
    let out = woven(Path::new("."), &["render", "--help"]);
    assert!(out.status.success());
    let h = String::from_utf8_lossy(&out.stdout);
    assert!(h.contains("Examples:") && h.contains("--set") && h.contains("--mode"));
}

#[test]
fn fabric_inputs() {
    fails(&[], &["render", "--preset", "fig12"], &["fig12", "fig11b"]);
    fails(
        &[],
        &["render", "--mode", "fabric", "--set", "fabric.c_y=2"],
        &["fabric.c_y", "[0, 1]", "2"],
    );
    fails(&[], &["render", "--set", "fabric.ex=0"], &["fabric.ex"]);
    fails(&[], &["render", "--set", "fabric.weave.kind=tartan"], &["tartan"]);
    fails(
        &[],
        &["render", "--set", "fabric.weave={kind='satin', n=6, move=2}"],
        &["fabric.weave.move"],
    );
    fails(
        &[(
            "s.toml",
            b"[fabric]\nweave = { kind = \"matrix\", rows = [\"10\", \"1\"] }\n",
        )],
        &["render", "s.toml"],
        &["fabric.weave.rows"],
    );
    fails(&[], &["mdf", "--ex", "0", "--ey", "2"], &["--ex"]);
    fails(&[], &["mdf", "--ex", "20", "--ey", "2", "--deform", "0.3"], &["DX,DY"]);
    fails(&[], &["mdf", "--ex", "20", "--ey", "2", "--size", "8"], &["--size"]);
    fails(&[], &["figures", "--scale", "0"], &["--scale"]);
}

#[test]
fn presets_and_fabric_modes_render() {
    let dir = tempfile::tempdir().unwrap();
    for mode in ["aniso", "fabric", "yarn", "sigma", "deform", "ao"] {
        let out = woven(
            dir.path(),
            &[
                "render", "--mode", mode, "--preset", "fig11b", "--width", "64", "--height", "48", "-o", "f.png",
            ],
        );
        assert!(out.status.success(), "{mode}: {}", String::from_utf8_lossy(&out.stderr));
    }
    let out = woven(
        dir.path(),
        &[
            "mdf", "--ex", "20", "--ey", "2", "--deform", "-0.3,0.2", "--warp", "--size", "64", "-o", "m.png",
        ],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(image::open(dir.path().join("m.png")).unwrap().width(), 64);
}

#[test]
fn figures_write_every_figure_and_an_index() {
    let dir = tempfile::tempdir().unwrap();
    let out = woven(dir.path(), &["figures", "-o", "figs", "--scale", "0.1"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let index = std::fs::read_to_string(dir.path().join("figs/index.md")).unwrap();
    for name in [
        "fig2a", "fig2b", "fig2c", "fig4", "fig6", "fig7a", "fig7b", "fig7c", "fig7d", "fig10", "fig11a", "fig11b",
    ] {
        assert!(dir.path().join(format!("figs/{name}.png")).exists(), "{name}.png");
        assert!(index.contains(&format!("({name}.png)")), "index lacks {name}");
    }
    assert!(index.contains("e_x = 100") && index.contains("n_w = ∞"));
}

#[test]
fn mesh_command_writes_what_the_references_hold() {
    let dir = tempfile::tempdir().unwrap();
    let out = woven(dir.path(), &["mesh", "swatch", "--res", "4", "-o", "s.obj"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let want = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/meshes/swatch-4.obj")).unwrap();
    assert_eq!(std::fs::read(dir.path().join("s.obj")).unwrap(), want);
    let out = woven(
        dir.path(),
        &["mesh", "drape", "--res", "10", "--over", "table", "-o", "t.obj"],
    );
    assert!(out.status.success());
    let want = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/meshes/drape-table-10.obj")).unwrap();
    assert_eq!(std::fs::read(dir.path().join("t.obj")).unwrap(), want);
    fails(&[], &["mesh", "drape", "--res", "1"], &["--res", "1"]);
    fails(&[], &["mesh", "drape", "--res", "5000"], &["--res"]);
    fails(
        &[],
        &["mesh", "sphere", "-o", "no/dir/s.obj"],
        &["cannot write", "no/dir/s.obj"],
    );
    fails(&[], &["mesh", "teapot"], &["teapot"]);
}

#[test]
fn missing_material_library_is_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("m.obj"),
        "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let out = woven(
        dir.path(),
        &[
            "render", "--mesh", "m.obj", "--mode", "phong", "--width", "32", "--height", "32", "-o", "o.png",
        ],
    );
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("warning") && err.contains("gone.mtl"), "{err}");
}

#[test]
fn bench_inputs_and_outputs() {
    fails(&[], &["bench", "--rounds", "0"], &["--rounds", "0"]);
    fails(&[], &["bench", "--threads", ""], &["--threads", "no thread count"]);
    fails(&[], &["bench", "--threads", "1,x"], &["--threads", "`x`"]);
    fails(&[], &["bench", "--width", "0"], &["--width"]);
    fails(
        &[],
        &["bench", "--rounds", "1", "--json", "no/dir/b.json"],
        &["cannot write", "no/dir/b.json"],
    );
    let dir = tempfile::tempdir().unwrap();
    let out = woven(
        dir.path(),
        &[
            "bench",
            "--width",
            "64",
            "--height",
            "36",
            "--rounds",
            "3",
            "--warmup",
            "0",
            "--threads",
            "1,2",
        ]
        .iter()
        .chain(&["--json", "b.json", "--chart", "b.png", "--markdown", "b.md"])
        .copied()
        .collect::<Vec<_>>(),
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8_lossy(&out.stdout);
    for word in [
        "gouraud",
        "phong",
        "aniso",
        "fabric",
        "raster-only",
        "95% CI",
        "paper",
        "1.846",
        "speed-up 1 → 2",
    ] {
        assert!(table.contains(word), "table lacks {word}:\n{table}");
    }
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.path().join("b.json")).unwrap()).unwrap();
    for key in ["cpu", "cores", "rustc", "profile", "git_commit"] {
        assert!(json["machine"].get(key).is_some(), "machine.{key}");
    }
    assert_eq!(json["tables"].as_array().unwrap().len(), 2);
    let rounds = json["tables"][0]["rounds"].as_array().unwrap();
    assert_eq!(rounds.len(), 3);
    // The order rotates from round to round.
    assert_ne!(rounds[0]["order"], rounds[1]["order"]);
    assert_eq!(json["tables"][0]["rows"][0]["ratio"], 1.0);
    assert!(image::open(dir.path().join("b.png")).is_ok());
    assert!(
        std::fs::read_to_string(dir.path().join("b.md"))
            .unwrap()
            .contains("| fabric |")
    );
}
