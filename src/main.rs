//! The `woven` command line.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use woven::golden::{self, Manifest, Outcome};
use woven::mesh::Mesh;
use woven::raster::{MAX_SIDE, TILE_RANGE};
use woven::render::{RenderOptions, render};
use woven::scene::Scene;
use woven::shade::Mode;
use woven::{Error, Result};

const EXAMPLES: &str = "\
Examples:
  woven render                                  the built-in scene (folded cloth) → woven.png
  woven render --mode normals -o normals.png    a debug view of the same scene
  woven render golden/scenes/sphere.toml --width 640 --height 480
  woven render --mesh my.obj --set camera.fov_y=30 --set lights.0.intensity=4
  woven render --print-scene > my-scene.toml    start a scene file from the defaults
  woven golden                                  check every golden image
  woven golden --bless sphere-phong             re-bless one golden after an intended change";

#[derive(Parser)]
#[command(name = "woven", version, about = "Kang's woven-fabric shading on a deterministic CPU rasterizer", after_help = EXAMPLES)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Render a scene (the built-in one without SCENE) to a PNG.
    #[command(after_help = EXAMPLES)]
    Render(RenderArgs),
    /// Render every golden image (or the NAMEs given) and compare it exactly with golden/.
    Golden(GoldenArgs),
}

#[derive(Args)]
struct RenderArgs {
    /// Scene file (TOML); the built-in default scene when omitted.
    scene: Option<PathBuf>,
    /// Mesh to draw instead of the scene's: an OBJ file or builtin:cloth|sphere|plane.
    #[arg(long)]
    mesh: Option<String>,
    /// Shading mode (Table 1's gouraud and phong, or a debug view).
    #[arg(long, value_enum)]
    mode: Option<Mode>,
    /// Image width in pixels (1..=16384).
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels (1..=16384).
    #[arg(long)]
    height: Option<u32>,
    /// Worker threads (0 = one per core). The image does not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Tile side in pixels (even, 8..=4096). The image does not depend on it.
    #[arg(long, default_value_t = 64)]
    tile: u32,
    /// Override any scene key: camera.fov_y=30, lights.0.intensity=2, material.albedo=[1,0,0].
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Output PNG (written to a temporary file, then renamed).
    #[arg(short, long, default_value = "woven.png")]
    output: PathBuf,
    /// Use the naive reference rasterizer (slow; the same bits).
    #[arg(long)]
    naive: bool,
    /// Print the effective scene as TOML and exit without rendering.
    #[arg(long)]
    print_scene: bool,
}

#[derive(Args)]
struct GoldenArgs {
    /// Write the current renders as the new goldens instead of comparing.
    #[arg(long)]
    bless: bool,
    /// Only these goldens (default: all in the manifest).
    names: Vec<String>,
    /// The golden folder.
    #[arg(long, default_value = "golden")]
    dir: PathBuf,
    /// Where difference images go.
    #[arg(long, default_value = "target/golden-diff")]
    diff_dir: PathBuf,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) if !e.use_stderr() => {
            // --help and --version
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("{}", one_line_clap(&e.render().to_string()));
            return ExitCode::from(2);
        }
    };
    let result = match cli.cmd {
        Cmd::Render(a) => cmd_render(a),
        Cmd::Golden(a) => cmd_golden(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("woven: error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// clap's messages span several lines (a hint, a usage block); keep the facts on one.
fn one_line_clap(msg: &str) -> String {
    let kept: Vec<&str> = msg
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    format!("woven: {}", kept.join(" "))
}

fn side(flag: &str, v: Option<u32>) -> Result<Option<u32>> {
    match v {
        Some(n) if n == 0 || n > MAX_SIDE => Err(Error::invalid(flag, format!("{n} is out of range (1..={MAX_SIDE})"))),
        other => Ok(other),
    }
}

fn cmd_render(a: RenderArgs) -> Result<ExitCode> {
    let mut scene = match &a.scene {
        Some(p) => Scene::load(p)?,
        None => Scene::default(),
    };
    for s in &a.set {
        scene.apply_set(s)?;
    }
    if let Some(m) = &a.mesh {
        // A --mesh path is relative to where woven runs, not to the scene file.
        scene.mesh = if m.starts_with("builtin:") {
            m.clone()
        } else {
            let cwd = std::env::current_dir().map_err(|e| Error::invalid("--mesh", e))?;
            cwd.join(m).display().to_string()
        };
    }
    if let Some(m) = a.mode {
        scene.mode = m;
    }
    if let Some(w) = side("--width", a.width)? {
        scene.width = w;
    }
    if let Some(h) = side("--height", a.height)? {
        scene.height = h;
    }
    if !TILE_RANGE.contains(&a.tile) || a.tile % 2 != 0 {
        let (lo, hi) = (TILE_RANGE.start(), TILE_RANGE.end());
        return Err(Error::invalid(
            "--tile",
            format!("{} is not an even number in {lo}..={hi}", a.tile),
        ));
    }
    scene.validate()?;
    if a.print_scene {
        print!("{}", scene.to_toml());
        return Ok(ExitCode::SUCCESS);
    }
    // Fail on an unwritable destination before spending time on the render.
    let dir = a
        .output
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    if !dir.is_dir() {
        return Err(Error::output(
            &a.output,
            format!("folder {} does not exist", dir.display()),
        ));
    }
    let mesh = Mesh::load(&scene.mesh, &scene.base_dir)?;
    let opts = RenderOptions {
        threads: a.threads,
        tile: a.tile,
        naive: a.naive,
    };
    let r = render(&scene, &mesh, &opts)?;
    woven::output::write_png(&a.output, &r.image)?;
    let s = r.stats;
    let threads = if a.threads == 0 {
        rayon::current_num_threads()
    } else {
        a.threads
    };
    println!(
        "woven: {} {}x{} in {:.1} ms ({} threads, tile {}{}): {} triangles in, {} drawn ({} clipped), {} pixels shaded -> {}",
        scene.mode,
        scene.width,
        scene.height,
        r.seconds * 1e3,
        threads,
        a.tile,
        if a.naive { ", naive" } else { "" },
        s.triangles_in,
        s.triangles_drawn,
        s.triangles_clipped,
        s.pixels_shaded,
        a.output.display()
    );
    if mesh.degenerate > 0 {
        eprintln!(
            "woven: warning: {}: skipped {} degenerate triangles",
            mesh.name, mesh.degenerate
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn cmd_golden(a: GoldenArgs) -> Result<ExitCode> {
    let manifest = Manifest::load(&a.dir)?;
    for n in &a.names {
        if !manifest.golden.iter().any(|e| &e.name == n) {
            return Err(Error::invalid(format!("golden `{n}`"), "is not in the manifest"));
        }
    }
    let opts = RenderOptions::default();
    let mut failed = 0;
    for e in manifest
        .golden
        .iter()
        .filter(|e| a.names.is_empty() || a.names.contains(&e.name))
    {
        match golden::check(e, &a.dir, &a.diff_dir, a.bless, &opts)? {
            Outcome::Match => println!("ok       {}", e.name),
            Outcome::Blessed => println!("blessed  {} -> {}", e.name, e.png(&a.dir).display()),
            Outcome::Missing => {
                failed += 1;
                println!(
                    "MISSING  {} (no {}; bless it with `woven golden --bless {}`)",
                    e.name,
                    e.png(&a.dir).display(),
                    e.name
                );
            }
            Outcome::SizeMismatch { expected, actual } => {
                failed += 1;
                println!(
                    "SIZE     {}: golden is {}x{}, render is {}x{}",
                    e.name, expected.0, expected.1, actual.0, actual.1
                );
            }
            Outcome::Differs { diff, diff_png } => {
                failed += 1;
                println!(
                    "DIFFERS  {}: {} pixels differ, by at most {} (expected | actual | diff: {})",
                    e.name,
                    diff.pixels,
                    diff.max,
                    diff_png.display()
                );
            }
        }
    }
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
