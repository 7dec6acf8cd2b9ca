//! `woven bench`: the paper's Table 1 on a CPU.
//!
//! Absolute times on a shared machine drift by tens of percent within minutes, so only ratios
//! taken inside one round mean anything. Each round renders the four modes of Table 1 and the
//! raster-only frame (shading switched off) in an order that rotates from round to round; each
//! mode's ratio to Gouraud is taken within its round; the report gives per mode the median over
//! rounds with a 95% bootstrap confidence interval of that median. Frame time is everything from
//! the vertex stage to the finished 8-bit framebuffer (PNG encoding excluded), in a thread pool
//! built once per thread count.

use crate::math::simd::Isa;
use crate::mesh::Mesh;
use crate::raster::{ClipVertex, Color, Encoding, Fragment, RasterConfig, Shader};
use crate::render::{self, RenderOptions};
use crate::scene::Scene;
use crate::shade::blinn_phong::{Gouraud, Phong};
use crate::shade::fabric::{self as fab, FabricShader};
use crate::shade::{Mode, Uniforms};
use crate::{Error, Result};
use glam::Vec3;
use serde::Serialize;

/// Table 1 of the paper: relative cost on a 2010 laptop GPU.
pub const TABLE1: [(Mode, f64); 4] = [
    (Mode::Gouraud, 1.0),
    (Mode::Phong, 1.415),
    (Mode::Aniso, 1.785),
    (Mode::Fabric, 1.846),
];

/// Shading switched off: the same pipeline with a fragment that writes a constant, so that the
/// difference to a mode is what its shading costs.
pub struct Unshaded {
    pub u: Uniforms,
}

/// The raster-only frame's one colour.
const GREY: Vec3 = Vec3::splat(0.5);

impl Shader for Unshaded {
    type Vertex = crate::mesh::Vertex;
    const VARYINGS: usize = 0;
    const ENCODING: Encoding = Encoding::Direct;
    /// Gouraud's forward blocks, less its interpolation.
    const COLOR: Color = Color::Constant(GREY);
    fn vertex(&self, v: &Self::Vertex) -> ClipVertex {
        self.u.clip(v)
    }
    #[inline]
    fn fragment(&self, _f: &Fragment<'_>) -> Vec3 {
        GREY
    }
    fn clear_color(&self) -> Vec3 {
        Vec3::ZERO
    }
    /// The modes' set, so that it sets up its triangles as they do.
    fn isa(&self) -> Isa {
        self.u.isa
    }
}

/// What one round renders: the four modes and the raster-only frame.
const JOBS: [&str; 5] = ["gouraud", "phong", "aniso", "fabric", "raster-only"];

/// Renders frames of one scene in one thread pool.
pub struct Runner<'a> {
    scene: &'a Scene,
    mesh: &'a Mesh,
    cfg: RasterConfig,
    pool: rayon::ThreadPool,
    pipeline: crate::raster::Pipeline,
    pub threads: usize,
    /// The shading lanes' instruction set.
    pub isa: Isa,
}

impl<'a> Runner<'a> {
    pub fn new(scene: &'a Scene, mesh: &'a Mesh, threads: usize, isa: Isa) -> Result<Runner<'a>> {
        let cfg = RasterConfig {
            width: scene.width,
            height: scene.height,
            tile: crate::raster::DEFAULT_TILE,
            cull: scene.cull,
        };
        cfg.validate().map_err(|m| Error::invalid("bench", m))?;
        if !mesh.has_uv {
            return Err(Error::input(
                &mesh.name,
                "has no texture coordinates, which the fabric modes need",
            ));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| Error::invalid("--threads", e))?;
        let threads = pool.current_num_threads();
        Ok(Runner {
            scene,
            mesh,
            cfg,
            pool,
            pipeline: crate::raster::Pipeline::default(),
            threads,
            isa,
        })
    }

    /// Renders job `j` of `JOBS` once: (seconds, pixels shaded, stage milliseconds).
    pub fn frame(&mut self, j: usize) -> (f64, u64, [f64; 3]) {
        let mut u = Uniforms::new(self.scene);
        u.isa = self.isa;
        let m = (&self.scene.material).into();
        let model = crate::fabric::model::Model::new(&self.scene.fabric);
        let opts = RenderOptions {
            threads: self.threads,
            tile: self.cfg.tile,
            ..RenderOptions::default()
        };
        let (mesh, cfg, p) = (self.mesh, &self.cfg, &mut self.pipeline);
        let r = self.pool.install(|| match j {
            0 => render::run_with(p, &Gouraud { u, m }, mesh, cfg, &opts),
            1 => render::run_with(p, &Phong { u, m }, mesh, cfg, &opts),
            2 => render::run_with(p, &FabricShader::<{ fab::ANISO }> { u, model }, mesh, cfg, &opts),
            3 => render::run_with(p, &FabricShader::<{ fab::FULL }> { u, model }, mesh, cfg, &opts),
            _ => render::run_with(p, &Unshaded { u }, mesh, cfg, &opts),
        });
        let t = self.pipeline.times;
        let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
        self.pipeline.recycle(r.image);
        (
            r.seconds,
            r.stats.pixels_shaded,
            [ms(t.vertex), ms(t.setup_bin), ms(t.tiles)],
        )
    }
}

/// Where a job's frame time goes, stage by stage: medians over the measured rounds, in ms.
#[derive(Clone, Debug, Serialize)]
pub struct Stages {
    pub mode: &'static str,
    pub vertex: f64,
    /// Clipping, setup and binning, fused per chunk and run in parallel.
    pub setup_bin: f64,
    /// Coverage, depth test, interpolation, shading and the 8-bit resolve, tile by tile.
    pub tiles: f64,
}

/// The stage breakdown as text.
pub fn format_stages(st: &[Stages], threads: usize) -> String {
    let mut s = format!(
        "where the time goes ({}), ms: vertex | clip+setup+bin | tiles\n",
        threads_label(threads)
    );
    for x in st {
        s += &format!(
            "  {:<12} {:6.2} | {:14.2} | {:6.2}\n",
            x.mode, x.vertex, x.setup_bin, x.tiles
        );
    }
    s
}

#[derive(Clone, Debug, Serialize)]
pub struct Round {
    /// The order the jobs ran in.
    pub order: Vec<&'static str>,
    /// Milliseconds per job, in `JOBS` order.
    pub ms: [f64; 5],
    /// Per job: vertex, clip+setup+bin and tile milliseconds.
    pub stage_ms: [[f64; 3]; 5],
}

#[derive(Clone, Debug, Serialize)]
pub struct ModeRow {
    pub mode: &'static str,
    pub median_ms: f64,
    /// Median over rounds of (this mode / Gouraud in the same round).
    pub ratio: f64,
    /// 95% bootstrap confidence interval of that median.
    pub ratio_ci95: [f64; 2],
    /// Table 1's figure (none for raster-only).
    pub paper: Option<f64>,
    pub pixels_shaded: u64,
    pub ns_per_shaded_pixel: f64,
    pub mpixels_per_s: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct ThreadTable {
    pub threads: usize,
    pub rows: Vec<ModeRow>,
    pub stages: Vec<Stages>,
    pub rounds: Vec<Round>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Machine {
    pub cpu: String,
    pub cores: usize,
    pub rustc: &'static str,
    pub profile: &'static str,
    pub git_commit: &'static str,
    pub os: &'static str,
    pub arch: &'static str,
}

impl Machine {
    pub fn here() -> Machine {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split(':').nth(1))
                    .map(|s| s.trim().to_string())
            })
            .unwrap_or_else(|| "unknown".into());
        Machine {
            cpu,
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            rustc: env!("WOVEN_RUSTC"),
            profile: if cfg!(debug_assertions) { "debug" } else { "release" },
            git_commit: env!("WOVEN_GIT_COMMIT"),
            os: std::env::consts::OS,
            arch: std::env::consts::ARCH,
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub machine: Machine,
    pub scene: String,
    pub mesh: String,
    pub width: u32,
    pub height: u32,
    pub triangles: usize,
    pub rounds: usize,
    pub warmup: usize,
    /// The shading lanes' instruction set (`--simd`).
    pub simd: &'static str,
    pub tables: Vec<ThreadTable>,
}

/// The median of a non-empty slice.
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

/// 95% percentile-bootstrap interval of the median (2000 resamples, a fixed-seed generator so
/// the same rounds give the same interval).
pub fn bootstrap_ci(v: &[f64]) -> [f64; 2] {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let mut medians: Vec<f64> = (0..2000)
        .map(|_| {
            let sample: Vec<f64> = (0..v.len()).map(|_| v[(next() % v.len() as u64) as usize]).collect();
            median(&sample)
        })
        .collect();
    medians.sort_by(f64::total_cmp);
    [medians[50], medians[1949]]
}

/// Runs `warmup` then `rounds` rounds at one thread count; `tick` after every frame.
pub fn table(r: &mut Runner<'_>, rounds: usize, warmup: usize, mut tick: impl FnMut()) -> ThreadTable {
    for k in 0..warmup {
        for j in 0..JOBS.len() {
            r.frame((j + k) % JOBS.len());
            tick();
        }
    }
    let mut all = Vec::with_capacity(rounds);
    let mut shaded = [0u64; 5];
    for k in 0..rounds {
        let mut ms = [0.0; 5];
        let mut stage_ms = [[0.0; 3]; 5];
        let mut order = Vec::with_capacity(JOBS.len());
        for step in 0..JOBS.len() {
            let j = (step + k) % JOBS.len();
            let (s, px, st) = r.frame(j);
            ms[j] = s * 1e3;
            stage_ms[j] = st;
            shaded[j] = px;
            order.push(JOBS[j]);
            tick();
        }
        all.push(Round { order, ms, stage_ms });
    }
    let pixels = (r.cfg.width * r.cfg.height) as f64;
    let rows = (0..JOBS.len())
        .map(|j| {
            let times: Vec<f64> = all.iter().map(|x| x.ms[j]).collect();
            let ratios: Vec<f64> = all.iter().map(|x| x.ms[j] / x.ms[0]).collect();
            let med = median(&times);
            ModeRow {
                mode: JOBS[j],
                median_ms: med,
                ratio: median(&ratios),
                ratio_ci95: bootstrap_ci(&ratios),
                paper: TABLE1.get(j).map(|t| t.1),
                pixels_shaded: shaded[j],
                ns_per_shaded_pixel: med * 1e6 / shaded[j].max(1) as f64,
                mpixels_per_s: pixels / (med * 1e-3) / 1e6,
            }
        })
        .collect();
    ThreadTable {
        threads: r.threads,
        rows,
        stages: (0..JOBS.len())
            .map(|j| {
                let stage = |k: usize| median(&all.iter().map(|x| x.stage_ms[j][k]).collect::<Vec<_>>());
                Stages {
                    mode: JOBS[j],
                    vertex: stage(0),
                    setup_bin: stage(1),
                    tiles: stage(2),
                }
            })
            .collect(),
        rounds: all,
    }
}

/// "1 thread", "2 threads".
fn threads_label(n: usize) -> String {
    format!("{n} thread{}", if n == 1 { "" } else { "s" })
}

/// The cells of one row, in the column order both tables use.
fn cells(r: &ModeRow) -> [String; 7] {
    [
        r.mode.to_string(),
        format!("{:.2}", r.median_ms),
        format!("{:.3}", r.ratio),
        format!("[{:.3}, {:.3}]", r.ratio_ci95[0], r.ratio_ci95[1]),
        r.paper.map_or("-".to_string(), |p| format!("{p:.3}")),
        format!("{:.1}", r.ns_per_shaded_pixel),
        format!("{:.1}", r.mpixels_per_s),
    ]
}

/// A plain-text table.
pub fn format_table(t: &ThreadTable, header: &str) -> String {
    let mut s = format!("{header}, {}\n", threads_label(t.threads));
    s += "mode          ms/frame   ratio   95% CI            paper   ns/shaded px   Mpixel/s\n";
    for r in &t.rows {
        let c = cells(r);
        s += &format!(
            "{:<12} {:>9}   {:>5}   {:<16}  {:>6}   {:>12}   {:>8}\n",
            c[0], c[1], c[2], c[3], c[4], c[5], c[6]
        );
    }
    s
}

/// The same table in Markdown.
pub fn markdown_table(t: &ThreadTable) -> String {
    let mut s = format!("**{}**\n\n", threads_label(t.threads));
    s += "| mode | ms/frame | ratio to Gouraud | 95% CI | paper (Table 1) | ns/shaded pixel | Mpixel/s |\n";
    s += "|---|---:|---:|---:|---:|---:|---:|\n";
    for r in &t.rows {
        s += &format!("| {} |\n", cells(r).join(" | "));
    }
    s
}

/// Speed-up from the first table's thread count to the last's, per job.
pub fn speedups(tables: &[ThreadTable]) -> Option<String> {
    let (a, b) = (tables.first()?, tables.last()?);
    if a.threads == b.threads {
        return None;
    }
    let parts: Vec<String> = a
        .rows
        .iter()
        .zip(&b.rows)
        .map(|(x, y)| format!("{} {:.2}×", x.mode, x.median_ms / y.median_ms))
        .collect();
    Some(format!(
        "speed-up {} → {} threads: {}",
        a.threads,
        b.threads,
        parts.join(", ")
    ))
}

/// The chart: woven's ratios (with their intervals) beside the paper's, one group per mode.
pub fn chart(t: &ThreadTable) -> Vec<u8> {
    let groups: Vec<crate::chart::BarGroup> = t.rows[..4]
        .iter()
        .map(|r| crate::chart::BarGroup {
            label: r.mode.to_uppercase(),
            bars: vec![
                crate::chart::Bar {
                    value: r.ratio,
                    ci: Some((r.ratio_ci95[0], r.ratio_ci95[1])),
                    rgb: [200, 60, 70],
                },
                crate::chart::Bar {
                    value: r.paper.unwrap_or(1.0),
                    ci: None,
                    rgb: [120, 130, 150],
                },
            ],
        })
        .collect();
    let title = format!(
        "COST RELATIVE TO GOURAUD, {} THREAD{}",
        t.threads,
        if t.threads == 1 { "" } else { "S" }
    );
    crate::chart::bars(
        &title,
        &groups,
        &[("WOVEN (95% CI)", [200, 60, 70]), ("PAPER TABLE 1", [120, 130, 150])],
        "RATIO",
    )
    .png()
}
