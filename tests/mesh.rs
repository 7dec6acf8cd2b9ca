//! Meshes: the generators reproduce their committed files exactly, the simulated drape keeps its
//! edge lengths, no generator flips a triangle in UV space, and the OBJ loader takes real-world
//! files and survives hostile ones.

use proptest::prelude::*;
use std::path::{Path, PathBuf};
use woven::mesh::drape::{self, Settings, Support};
use woven::mesh::procedural::{Kind, generate};
use woven::mesh::{Mesh, obj, write};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Re-runs the command in a committed OBJ's header (`# made by: woven mesh KIND --res N
/// [--over table]`) and returns the text it makes.
fn regenerate(committed: &str) -> String {
    let first = committed.lines().next().unwrap();
    let cmd = first
        .strip_prefix("# made by: woven mesh ")
        .expect("a header names its command");
    let words: Vec<&str> = cmd.split_whitespace().collect();
    let kind = <Kind as clap::ValueEnum>::from_str(words[0], false).unwrap();
    let res: u32 = words[2].parse().unwrap();
    let support = if words.contains(&"table") {
        Support::Table
    } else {
        Support::Sphere
    };
    let mesh = generate(kind, res, support, |_, _| {});
    write::to_obj(&mesh, &format!("made by: woven mesh {cmd}"), kind.writes_normals())
}

fn check_committed(dir: &Path) {
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "obj") {
            let committed = std::fs::read_to_string(&path).unwrap();
            assert!(
                regenerate(&committed) == committed,
                "{} is not what its command makes",
                path.display()
            );
            n += 1;
        }
    }
    assert!(n >= 7, "only {n} OBJ files in {}", dir.display());
}

#[test]
fn small_generators_reproduce_their_references() {
    check_committed(&root().join("tests/meshes"));
}

#[test]
fn every_mesh_in_meshes_is_what_its_command_makes() {
    check_committed(&root().join("meshes"));
}

#[test]
fn drape_edges_stay_near_their_rest_length() {
    for support in [Support::Sphere, Support::Table] {
        let c = drape::simulate(&Settings::new(48, support), |_, _| {});
        let (mut worst, mut sum) = (0.0f32, 0.0f32);
        for &(a, b, rest) in &c.edges {
            let len = (c.positions[a as usize] - c.positions[b as usize]).length();
            let strain = (len / rest - 1.0).abs();
            worst = worst.max(strain);
            sum += strain;
        }
        let mean = sum / c.edges.len() as f32;
        assert!(
            worst < 0.06 && mean < 0.02,
            "{support:?}: worst strain {worst}, mean {mean}"
        );
        // And it really draped: the cloth has fallen below where it started and lies on the solid.
        let lowest = c.positions.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
        assert!(lowest < -0.5, "{support:?}: lowest point {lowest}");
        assert!(c.positions.iter().all(|p| p.is_finite()));
    }
}

#[test]
fn no_generator_flips_a_triangle_in_uv_space() {
    for kind in [
        Kind::Swatch,
        Kind::Sphere,
        Kind::Cylinder,
        Kind::Curtain,
        Kind::Pillow,
        Kind::Drape,
    ] {
        let m = generate(kind, 12, Support::Sphere, |_, _| {});
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| m.vertices[i as usize].uv);
            let area = (b - a).perp_dot(c - a);
            assert!(area > 0.0, "{kind:?}: {t:?} has UV area {area}");
        }
    }
}

fn parse(text: &str) -> woven::Result<Mesh> {
    obj::parse(Path::new("test.obj"), text.as_bytes())
}

#[test]
fn quads_ngons_negative_indices_objects_and_groups() {
    let text = "\
mtllib nowhere.mtl
o first
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
f 1/1 2/2 3/3 4/4
o second
g part
v 2 0 0
v 3 0 0
v 3.5 0.5 0
v 3 1 0
v 2 1 0
f -5 -4 -3 -2 -1
";
    let m = parse(text).unwrap();
    // A quad (2 triangles) and a pentagon (3), in two objects.
    assert_eq!(m.triangles.len(), 5);
    assert!(
        !m.has_uv,
        "the second object has no UVs, so the mesh as a whole has none"
    );
    assert!(m.warnings.iter().any(|w| w.contains("nowhere.mtl")), "{:?}", m.warnings);
    // Area-weighted normals of a flat, counter-clockwise mesh face +z.
    assert!(m.vertices.iter().all(|v| (v.normal - glam::Vec3::Z).length() < 1e-6));
}

#[test]
fn mirrored_uvs_flip_the_bitangent() {
    let text = "\
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vt 1 0
vt 0 0
vt 0 1
vt 1 1
f 1/1 2/2 3/3
f 1/1 3/3 4/4
v 2 0 0
v 3 0 0
v 3 1 0
v 2 1 0
f 5/5 6/6 7/7
f 5/5 7/7 8/8
";
    let m = parse(text).unwrap();
    assert!(m.has_uv);
    let plain = m.vertices.iter().find(|v| v.position.x < 1.5).unwrap();
    let mirrored = m.vertices.iter().find(|v| v.position.x > 1.5).unwrap();
    assert_eq!(plain.tangent.w, 1.0);
    assert_eq!(mirrored.tangent.w, -1.0, "u runs the other way: the handedness flips");
    assert!(plain.tangent.x > 0.99 && mirrored.tangent.x < -0.99);
}

#[test]
fn degenerate_triangles_are_skipped_and_counted() {
    let m = parse("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 4\nf 1 2 4\n").unwrap();
    assert_eq!((m.triangles.len(), m.degenerate), (1, 2));
    assert!(
        parse("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n").is_err(),
        "only degenerate faces"
    );
}

#[test]
fn oversized_files_are_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.obj");
    let f = std::fs::File::create(&path).unwrap();
    f.set_len(obj::MAX_OBJ_BYTES + 1).unwrap();
    let e = obj::load(&path).unwrap_err().to_string();
    assert!(e.contains("huge.obj") && e.contains("256 MiB"), "{e}");
}

/// Renders a parsed mesh through the whole pipeline, small, in a lit mode and a UV mode.
fn render_small(m: &Mesh) {
    let mut scene = woven::scene::Scene {
        width: 48,
        height: 32,
        mode: woven::shade::Mode::Phong,
        ..Default::default()
    };
    let opts = woven::render::RenderOptions {
        threads: 1,
        ..Default::default()
    };
    let _ = woven::render::render(&scene, m, &opts).unwrap();
    scene.mode = woven::shade::Mode::Fabric;
    let r = woven::render::render(&scene, m, &opts);
    assert_eq!(r.is_ok(), m.has_uv);
}

const SEED_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\nf -4 -2 -1\n";

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Arbitrary text never panics the loader, and whatever loads renders.
    #[test]
    fn random_text_never_panics(text in "(v|vt|vn|f|o|g|s|#|mtllib|usemtl| |-|[0-9]|\\.|/|e|nan|inf|\n){0,200}") {
        if let Ok(m) = parse(&text) {
            render_small(&m);
        }
    }

    /// A valid file with bytes replaced, inserted or deleted never panics either.
    #[test]
    fn mutated_files_never_panic(edits in prop::collection::vec((0usize..200, 0u8..6, any::<u8>()), 1..12)) {
        let mut bytes = SEED_OBJ.as_bytes().to_vec();
        for (at, op, b) in edits {
            let at = at % (bytes.len() + 1);
            let pick = b"0123456789-./ \nvfte"[b as usize % 19];
            match op {
                0 | 1 if at < bytes.len() => bytes[at] = pick,
                2 => bytes.insert(at, pick),
                3 if at < bytes.len() => { bytes.remove(at); }
                4 => bytes.insert(at, b),
                _ => {}
            }
        }
        if let Ok(m) = obj::parse(Path::new("mutated.obj"), &bytes) {
            render_small(&m);
        }
    }
}
