//! The `woven` command line.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use woven::fabric::FabricParams;
use woven::fabric::mdf::Lobe;
use woven::fabric::params::PRESETS;
use woven::golden::{self, Manifest, Outcome};
use woven::math::simd::Simd;
use woven::plot::MdfPlot;
use woven::raster::{MAX_SIDE, TILE_RANGE};
use woven::render::{RenderOptions, render};
use woven::scene::Scene;
use woven::shade::Mode;
use woven::{Error, Result};

const EXAMPLES: &str = "\
Examples:
  woven render                                  the built-in scene (the simulated drape) → woven.png
  woven render --mode normals -o normals.png    a debug view of the same scene
  woven render golden/scenes/sphere.toml --width 640 --height 480
  woven render --mesh my.obj --set camera.fov_y=30 --set lights.0.intensity=4
  woven render --mode fabric --preset fig11b     the paper's twill (Fig. 11b)
  woven render --mode yarn --set fabric.ends=20  which yarn is on top where
  woven render --print-scene > my-scene.toml    start a scene file from the defaults
  woven figures -o figures                      the paper's figures with an index page
  woven mdf --ex 20 --ey 2 --deform 0.3,0.2     one MDF plot (Fig. 4)
  woven mesh drape --over table -o table.obj    a cloth simulated over a table edge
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
    /// Write the paper's figures (2, 4, 6, 7a–d, 10, 11a–b) as PNGs with an index page.
    Figures(FiguresArgs),
    /// Plot one microfacet distribution over the unit disk of (h.x, h.y) (Figs. 2a, 4).
    Mdf(MdfArgs),
    /// Generate a mesh as OBJ: swatch, sphere, cylinder, curtain, pillow, or drape (simulated).
    Mesh(MeshArgs),
    /// Reproduce the paper's Table 1: the cost of phong, aniso and fabric relative to gouraud.
    Bench(BenchArgs),
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Sweep {
    Resolution,
    Triangles,
    Threads,
}

#[derive(Args)]
struct BenchArgs {
    /// Scene file; the built-in bench scene (meshes/bench.toml) when omitted.
    scene: Option<PathBuf>,
    #[arg(long)]
    width: Option<u32>,
    #[arg(long)]
    height: Option<u32>,
    /// Measured rounds (each renders every mode once, in a rotating order); 1..=10000.
    #[arg(long, default_value_t = 30)]
    rounds: usize,
    /// Warm-up rounds, not measured.
    #[arg(long, default_value_t = 3)]
    warmup: usize,
    /// Thread counts, comma-separated; `all` is one per core.
    #[arg(long, default_value = "1,all")]
    threads: String,
    /// Write every round's times and the machine as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write a PNG chart of woven's ratios beside the paper's.
    #[arg(long)]
    chart: Option<PathBuf>,
    /// Write the tables as Markdown.
    #[arg(long)]
    markdown: Option<PathBuf>,
    /// Instead of Table 1: how the cost grows with the work.
    #[arg(long, value_enum)]
    sweep: Option<Sweep>,
    /// Instruction set of the SIMD paths: the shading lanes, the visibility pass, the sRGB
    /// encoder (`auto`: AVX2 where the CPU has it).
    #[arg(long, value_enum, default_value_t = Simd::Auto)]
    simd: Simd,
}

#[derive(Args)]
struct MeshArgs {
    /// What to generate.
    #[arg(value_enum)]
    kind: woven::mesh::procedural::Kind,
    /// Output OBJ (default: KIND.obj).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Resolution: grid cells per side (particles per side for the drape); 2..=1024.
    #[arg(long)]
    res: Option<u32>,
    /// What the drape falls onto.
    #[arg(long, value_enum, default_value = "sphere")]
    over: woven::mesh::drape::Support,
}

#[derive(Args)]
struct FiguresArgs {
    /// Output folder (created if missing).
    #[arg(short, long, default_value = "figures")]
    output: PathBuf,
    /// Size relative to the full 640 × 400 renders (0.1..=4).
    #[arg(long, default_value_t = 1.0)]
    scale: f32,
    /// Worker threads (0 = one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

#[derive(Args)]
struct MdfArgs {
    /// Eq. 1's exponent along x (the weft direction).
    #[arg(long)]
    ex: f32,
    /// Eq. 1's exponent along y.
    #[arg(long)]
    ey: f32,
    /// The deformation (Δx, Δy) of eq. 3, e.g. --deform 0.3,-0.2 (clamped to |d| ≤ 0.99).
    #[arg(long, value_name = "DX,DY", value_parser = parse_pair, allow_hyphen_values = true)]
    deform: Option<(f32, f32)>,
    /// Plot the warp lobe (exponents swapped, eq. 2).
    #[arg(long)]
    warp: bool,
    /// Side in pixels (32..=4096).
    #[arg(long, default_value_t = 512)]
    size: u32,
    /// Output PNG.
    #[arg(short, long, default_value = "mdf.png")]
    output: PathBuf,
}

fn parse_pair(s: &str) -> std::result::Result<(f32, f32), String> {
    let (a, b) = s.split_once(',').ok_or("expected two numbers DX,DY")?;
    let p = |t: &str| {
        t.trim()
            .parse::<f32>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or(format!("`{t}` is not a finite number"))
    };
    Ok((p(a)?, p(b)?))
}

#[derive(Args)]
struct RenderArgs {
    /// Scene file (TOML); the built-in default scene when omitted.
    scene: Option<PathBuf>,
    /// Mesh to draw instead of the scene's: an OBJ file or builtin:drape|curtain|swatch|sphere|cylinder|pillow|plane.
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
    #[arg(long, default_value_t = woven::raster::DEFAULT_TILE)]
    tile: u32,
    /// Fabric preset (fig7a..fig7d, fig11a, fig11b, silk-satin, cotton-twill, linen-plain, denim),
    /// applied before the --set overrides.
    #[arg(long)]
    preset: Option<String>,
    /// Override any scene key: camera.fov_y=30, lights.0.intensity=2, fabric.ex=20.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Output PNG (written to a temporary file, then renamed).
    #[arg(short, long, default_value = "woven.png")]
    output: PathBuf,
    /// Use the naive reference rasterizer (slow; the same bits).
    #[arg(long)]
    naive: bool,
    /// Instruction set of the SIMD paths (the shading lanes, the visibility pass, the sRGB
    /// encoder). The image does not depend on it.
    #[arg(long, value_enum, default_value_t = Simd::Auto)]
    simd: Simd,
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
        Cmd::Figures(a) => cmd_figures(a),
        Cmd::Mdf(a) => cmd_mdf(a),
        Cmd::Mesh(a) => cmd_mesh(a),
        Cmd::Bench(a) => cmd_bench(a),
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
    if let Some(name) = &a.preset {
        scene.fabric = FabricParams::preset(name).ok_or_else(|| {
            let known: Vec<&str> = PRESETS.iter().map(|p| p.0).collect();
            Error::invalid(
                format!("--preset {name}"),
                format!("unknown preset (known: {})", known.join(", ")),
            )
        })?;
    }
    for s in &a.set {
        scene.apply_set(s)?;
    }
    if let Some(m) = &a.mesh {
        // A --mesh path is relative to where woven runs, not to the scene file.
        scene.mesh = woven::scene::MeshSource::One(if m.starts_with("builtin:") {
            m.clone()
        } else {
            let cwd = std::env::current_dir().map_err(|e| Error::invalid("--mesh", e))?;
            cwd.join(m).display().to_string()
        });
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
    let mesh = scene.load_mesh()?;
    let opts = RenderOptions {
        threads: a.threads,
        tile: a.tile,
        naive: a.naive,
        simd: a.simd,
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
        "woven: {} {}x{} in {:.1} ms ({} threads, tile {}, simd {}{}): {} triangles in, {} drawn ({} clipped), {} pixels shaded -> {}",
        scene.mode,
        scene.width,
        scene.height,
        r.seconds * 1e3,
        threads,
        a.tile,
        a.simd.resolve().map_or("?", |i| i.name()),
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
    for w in &mesh.warnings {
        eprintln!("woven: warning: {w}");
    }
    Ok(ExitCode::SUCCESS)
}

fn cmd_golden(a: GoldenArgs) -> Result<ExitCode> {
    let manifest = Manifest::load(&a.dir)?;
    let figures = woven::figures::all(golden::FIGURE_SCALE);
    let figure_name = |f: &woven::figures::Figure| format!("figure-{}", f.name);
    for n in &a.names {
        if !manifest.golden.iter().any(|e| &e.name == n) && !figures.iter().any(|f| &figure_name(f) == n) {
            return Err(Error::invalid(
                format!("golden `{n}`"),
                "is not in the manifest nor a figure-NAME",
            ));
        }
    }
    let wanted = |name: &str| a.names.is_empty() || a.names.iter().any(|n| n == name);
    let opts = RenderOptions::default();
    let mut failed = 0;
    let mut report = |name: &str, png: &std::path::Path, outcome: Outcome| match outcome {
        Outcome::Match => println!("ok       {name}"),
        Outcome::Blessed => println!("blessed  {name} -> {}", png.display()),
        Outcome::Missing => {
            failed += 1;
            println!(
                "MISSING  {name} (no {}; bless it with `woven golden --bless {name}`)",
                png.display()
            );
        }
        Outcome::SizeMismatch { expected, actual } => {
            failed += 1;
            println!(
                "SIZE     {name}: golden is {}x{}, render is {}x{}",
                expected.0, expected.1, actual.0, actual.1
            );
        }
        Outcome::Differs { diff, diff_png } => {
            failed += 1;
            println!(
                "DIFFERS  {name}: {} pixels differ, by at most {} (expected | actual | diff: {})",
                diff.pixels,
                diff.max,
                diff_png.display()
            );
        }
    };
    for e in manifest.golden.iter().filter(|e| wanted(&e.name)) {
        let outcome = golden::check(e, &a.dir, &a.diff_dir, a.bless, &opts)?;
        report(&e.name, &e.png(&a.dir), outcome);
    }
    for f in figures.iter().filter(|f| wanted(&figure_name(f))) {
        let outcome = golden::check_figure(f, &a.dir, &a.diff_dir, a.bless, &opts)?;
        report(
            &figure_name(f),
            &a.dir.join("figures").join(format!("{}.png", f.name)),
            outcome,
        );
    }
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

fn cmd_figures(a: FiguresArgs) -> Result<ExitCode> {
    if !(0.1..=4.0).contains(&a.scale) {
        return Err(Error::invalid(
            "--scale",
            format!("{} is out of range (0.1..=4)", a.scale),
        ));
    }
    let opts = RenderOptions {
        threads: a.threads,
        ..RenderOptions::default()
    };
    let count = woven::figures::all(a.scale).len() as u64;
    let bar = indicatif::ProgressBar::new(count).with_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}").expect("a valid progress template"),
    );
    let n = woven::figures::write_all(&a.output, a.scale, &opts, |name| {
        bar.set_message(name.to_string());
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    println!("woven: wrote {n} figures and index.md to {}", a.output.display());
    Ok(ExitCode::SUCCESS)
}

fn cmd_mdf(a: MdfArgs) -> Result<ExitCode> {
    for (flag, e) in [("--ex", a.ex), ("--ey", a.ey)] {
        if !(e > 0.0 && e <= 1e6) {
            return Err(Error::invalid(flag, format!("{e} is out of range (0, 1e6]")));
        }
    }
    if !(32..=4096).contains(&a.size) {
        return Err(Error::invalid(
            "--size",
            format!("{} is out of range (32..=4096)", a.size),
        ));
    }
    let plot = MdfPlot {
        lobe: Lobe { ex: a.ex, ey: a.ey },
        warp: a.warp,
        deform: a.deform.unwrap_or((0.0, 0.0)),
        size: a.size,
    };
    woven::output::write_png(&a.output, &plot.render())?;
    println!("woven: MDF plot -> {}", a.output.display());
    Ok(ExitCode::SUCCESS)
}

fn cmd_mesh(a: MeshArgs) -> Result<ExitCode> {
    use woven::mesh::drape::Support;
    use woven::mesh::procedural::{Kind, generate};
    let res = a.res.unwrap_or(a.kind.default_res());
    if !(2..=1024).contains(&res) {
        return Err(Error::invalid("--res", format!("{res} is out of range (2..=1024)")));
    }
    let out = a
        .output
        .unwrap_or_else(|| PathBuf::from(format!("{}.obj", a.kind.name())));
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    if !dir.is_dir() {
        return Err(Error::output(&out, format!("folder {} does not exist", dir.display())));
    }
    let mut command = format!("woven mesh {} --res {res}", a.kind.name());
    if a.kind == Kind::Drape && a.over != Support::Sphere {
        command.push_str(" --over table");
    }
    let bar = indicatif::ProgressBar::new(0).with_style(
        indicatif::ProgressStyle::with_template("simulating {bar:30} {pos}/{len} steps")
            .expect("a valid progress template"),
    );
    let mesh = generate(a.kind, res, a.over, |done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    });
    bar.finish_and_clear();
    let text = woven::mesh::write::to_obj(&mesh, &format!("made by: {command}"), a.kind.writes_normals());
    woven::output::write_atomic(&out, |w| w.write_all(text.as_bytes()))?;
    println!(
        "woven: {} ({} vertices, {} triangles) -> {}",
        a.kind.name(),
        mesh.vertices.len(),
        mesh.triangles.len(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// The bench scene, built in so that `woven bench` runs from any folder.
const BENCH_SCENE: &str = include_str!("../meshes/bench.toml");

fn parse_threads(list: &str) -> Result<Vec<usize>> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut v = Vec::new();
    for part in list.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let n = if part == "all" {
            cores
        } else {
            part.parse::<usize>()
                .ok()
                .filter(|n| (1..=woven::render::MAX_THREADS).contains(n))
                .ok_or_else(|| {
                    Error::invalid(
                        format!("--threads {list}"),
                        format!("`{part}` is not a thread count (1..=256 or all)"),
                    )
                })?
        };
        if !v.contains(&n) {
            v.push(n);
        }
    }
    if v.is_empty() {
        return Err(Error::invalid(format!("--threads {list}"), "names no thread count"));
    }
    Ok(v)
}

fn progress_bar(total: u64, what: &str) -> indicatif::ProgressBar {
    indicatif::ProgressBar::new(total).with_style(
        indicatif::ProgressStyle::with_template(&format!("{what} {{bar:30}} {{pos}}/{{len}} frames {{msg}}"))
            .expect("a valid progress template"),
    )
}

fn cmd_bench(a: BenchArgs) -> Result<ExitCode> {
    use woven::bench::{self, Runner};
    if !(1..=10_000).contains(&a.rounds) {
        return Err(Error::invalid(
            "--rounds",
            format!("{} is out of range (1..=10000)", a.rounds),
        ));
    }
    if a.warmup > 1000 {
        return Err(Error::invalid(
            "--warmup",
            format!("{} is out of range (0..=1000)", a.warmup),
        ));
    }
    let threads = parse_threads(&a.threads)?;
    let isa = a.simd.resolve().map_err(|m| Error::invalid("--simd", m))?;
    let mut scene = match &a.scene {
        Some(p) => Scene::load(p)?,
        None => Scene::parse(BENCH_SCENE, std::path::Path::new("meshes/bench.toml"))?,
    };
    if let Some(w) = side("--width", a.width)? {
        scene.width = w;
    }
    if let Some(h) = side("--height", a.height)? {
        scene.height = h;
    }
    scene.validate()?;
    for p in [&a.json, &a.chart, &a.markdown].into_iter().flatten() {
        let dir = p
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(std::path::Path::new("."));
        if !dir.is_dir() {
            return Err(Error::output(p, format!("folder {} does not exist", dir.display())));
        }
    }
    let scene_name = a
        .scene
        .as_ref()
        .map_or("meshes/bench.toml (built in)".to_string(), |p| p.display().to_string());
    let mesh = scene.load_mesh()?;
    if let Some(kind) = a.sweep {
        return bench_sweep(kind, &scene, &mesh, &a, &threads, isa);
    }
    let frames = (threads.len() * (a.rounds + a.warmup) * 5) as u64;
    let bar = progress_bar(frames, "bench");
    let mut tables = Vec::new();
    for &t in &threads {
        let mut runner = Runner::new(&scene, &mesh, t, isa)?;
        bar.set_message(format!("{} threads", runner.threads));
        tables.push(bench::table(&mut runner, a.rounds, a.warmup, || bar.inc(1)));
    }
    bar.finish_and_clear();
    let header = format!(
        "woven bench: {scene_name}, {}x{}, {} triangles, {} rounds after {} warm-up, simd {}",
        scene.width,
        scene.height,
        mesh.triangles.len(),
        a.rounds,
        a.warmup,
        isa.name()
    );
    for t in &tables {
        println!("{}", bench::format_table(t, &header));
        println!("{}", bench::format_stages(&t.stages, t.threads));
    }
    let speedup = bench::speedups(&tables);
    if let Some(s) = &speedup {
        println!("{s}");
    }
    let report = bench::Report {
        machine: bench::Machine::here(),
        scene: scene_name,
        mesh: mesh.name.clone(),
        width: scene.width,
        height: scene.height,
        triangles: mesh.triangles.len(),
        rounds: a.rounds,
        warmup: a.warmup,
        simd: isa.name(),
        tables,
    };
    if let Some(p) = &a.json {
        let text = serde_json::to_string_pretty(&report).map_err(|e| Error::output(p, e))?;
        woven::output::write_atomic(p, |w| w.write_all(text.as_bytes()))?;
    }
    if let Some(p) = &a.chart {
        let t = report.tables.last().expect("at least one thread count");
        let png = bench::chart(t);
        woven::output::write_atomic(p, |w| w.write_all(&png))?;
    }
    if let Some(p) = &a.markdown {
        let mut md = format!(
            "{header}

"
        );
        for t in &report.tables {
            md += &bench::markdown_table(t);
            md += &format!("\n```\n{}```\n\n", bench::format_stages(&t.stages, t.threads));
        }
        if let Some(s) = &speedup {
            md += &format!("{s}\n");
        }
        woven::output::write_atomic(p, |w| w.write_all(md.as_bytes()))?;
    }
    Ok(ExitCode::SUCCESS)
}

fn bench_sweep(
    kind: Sweep,
    scene: &Scene,
    mesh: &woven::mesh::Mesh,
    a: &BenchArgs,
    threads: &[usize],
    isa: woven::math::simd::Isa,
) -> Result<ExitCode> {
    use woven::bench::{self, Runner};
    let all = *threads.last().expect("at least one thread count");
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    // (label, x value for the chart, scene, mesh, threads)
    let mut points: Vec<(String, f64, Scene, woven::mesh::Mesh, usize)> = Vec::new();
    match kind {
        Sweep::Resolution => {
            for (w, h) in [(320, 180), (640, 360), (1280, 720), (1920, 1080), (3840, 2160)] {
                let s = Scene {
                    width: w,
                    height: h,
                    ..scene.clone()
                };
                points.push((format!("{w}x{h}"), (w * h) as f64, s, mesh.clone(), all));
            }
        }
        Sweep::Triangles => {
            let mut meshes = Vec::new();
            for res in [32, 64] {
                let src = format!("builtin:drape@{res}");
                meshes.push(woven::mesh::Mesh::load(&src, std::path::Path::new("."))?);
            }
            let mut m = woven::mesh::Mesh::load("builtin:drape", std::path::Path::new("."))?;
            for _ in 0..4 {
                let next = m.subdivide();
                meshes.push(m);
                m = next;
            }
            for m in meshes {
                points.push((
                    format!("{} tris", m.triangles.len()),
                    m.triangles.len() as f64,
                    scene.clone(),
                    m,
                    all,
                ));
            }
        }
        Sweep::Threads => {
            for t in 1..=cores {
                points.push((format!("{t} threads"), t as f64, scene.clone(), mesh.clone(), t));
            }
        }
    }
    let frames = (points.len() * (a.rounds + a.warmup) * 5) as u64;
    let bar = progress_bar(frames, "sweep");
    let mut rows = Vec::new();
    for (label, x, s, m, t) in &points {
        bar.set_message(label.clone());
        let mut runner = Runner::new(s, m, *t, isa)?;
        rows.push((
            label.clone(),
            *x,
            bench::table(&mut runner, a.rounds, a.warmup, || bar.inc(1)),
        ));
    }
    bar.finish_and_clear();
    let what = match kind {
        Sweep::Resolution => "resolution",
        Sweep::Triangles => "triangles",
        Sweep::Threads => "threads",
    };
    let mut text = format!(
        "woven bench --sweep {what}: median ms/frame ({} rounds after {} warm-up)\n",
        a.rounds, a.warmup
    );
    text += &format!(
        "{:<16} {:>10} {:>10} {:>10} {:>10} {:>12} {:>14}\n",
        what, "gouraud", "phong", "aniso", "fabric", "raster-only", "fabric ns/px"
    );
    for (label, _, t) in &rows {
        let ms: Vec<String> = t.rows.iter().map(|r| format!("{:>10.2}", r.median_ms)).collect();
        text += &format!(
            "{label:<16} {} {:>2} {:>14.1}\n",
            ms[..4].join(" "),
            ms[4],
            t.rows[3].ns_per_shaded_pixel
        );
    }
    print!("{text}");
    if let Some(p) = &a.markdown {
        woven::output::write_atomic(p, |w| w.write_all(format!("```\n{text}```\n").as_bytes()))?;
    }
    if let Some(p) = &a.json {
        #[derive(serde::Serialize)]
        struct Point<'a> {
            label: &'a str,
            x: f64,
            table: &'a bench::ThreadTable,
        }
        let pts: Vec<Point> = rows
            .iter()
            .map(|(l, x, t)| Point {
                label: l,
                x: *x,
                table: t,
            })
            .collect();
        let text = serde_json::to_string_pretty(
            &serde_json::json!({ "machine": bench::Machine::here(), "sweep": what, "points": pts }),
        )
        .map_err(|e| Error::output(p, e))?;
        woven::output::write_atomic(p, |w| w.write_all(text.as_bytes()))?;
    }
    if let Some(p) = &a.chart {
        let colors = [
            [70, 110, 200],
            [60, 160, 90],
            [220, 150, 40],
            [200, 60, 70],
            [120, 120, 130],
        ];
        let series: Vec<woven::chart::Series> = (0..5)
            .map(|j| woven::chart::Series {
                name: rows[0].2.rows[j].mode.to_uppercase(),
                rgb: colors[j],
                points: rows.iter().map(|(_, x, t)| (*x, t.rows[j].median_ms)).collect(),
            })
            .collect();
        let x_label = match kind {
            Sweep::Resolution => "PIXELS PER FRAME",
            Sweep::Triangles => "TRIANGLES",
            Sweep::Threads => "THREADS",
        };
        let png = woven::chart::lines(
            &format!("FRAME TIME VS {}", what.to_uppercase()),
            x_label,
            "MS/FRAME",
            &series,
        )
        .png();
        woven::output::write_atomic(p, |w| w.write_all(&png))?;
    }
    Ok(ExitCode::SUCCESS)
}
