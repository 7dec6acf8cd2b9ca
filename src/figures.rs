//! The paper's figures, reproduced: each is a scene (or a row of scenes) rendered by woven, or
//! MDF plots, with the parameters that made it. `woven figures -o DIR` writes them all with an
//! index page; the golden test renders them small and compares them exactly.

use crate::fabric::mdf::Lobe;
use crate::fabric::params::{FabricParams, Weave};
use crate::plot::{MdfPlot, hstack};
use crate::render::{RenderOptions, render};
use crate::scene::{CameraDesc, Light, Scene};
use crate::shade::Mode;
use crate::{Error, Result};
use std::fmt::Write as _;
use std::path::Path;

/// How a figure is made.
#[derive(Clone, Debug)]
pub enum Build {
    /// Scenes rendered and set side by side.
    Renders(Vec<Scene>),
    /// MDF plots set side by side.
    Plots(Vec<MdfPlot>),
}

#[derive(Clone, Debug)]
pub struct Figure {
    /// File stem, e.g. `fig7a`.
    pub name: &'static str,
    /// What the paper's caption says it shows.
    pub caption: &'static str,
    /// The parameters, for the index page.
    pub params: String,
    pub build: Build,
}

/// A cloth close-up (the built-in folded cloth), lit so that the yarn highlights show.
fn swatch(fabric: FabricParams, mode: Mode, w: u32, h: u32, distance: f32) -> Scene {
    let dir = glam::Vec3::new(0.28, 0.1, 1.0).normalize();
    let target = glam::Vec3::new(0.1, 0.05, 0.0);
    let eye = target + dir * distance;
    Scene {
        mesh: "builtin:cloth".into(),
        mode,
        width: w,
        height: h,
        background: [0.015, 0.015, 0.02],
        ambient: [0.04, 0.04, 0.045],
        camera: CameraDesc {
            eye: eye.into(),
            target: target.into(),
            fov_y: 40.0,
            near: 0.02,
            far: 50.0,
            ..CameraDesc::default()
        },
        lights: vec![
            Light::Directional {
                direction: [-0.35, -0.45, -1.0],
                color: [1.0, 0.97, 0.92],
                intensity: 2.6,
            },
            Light::Point {
                position: [1.5, 1.2, 1.5],
                color: [0.75, 0.85, 1.0],
                intensity: 1.5,
            },
        ],
        fabric,
        ..Scene::default()
    }
}

fn describe(p: &FabricParams) -> String {
    let weave = match &p.weave {
        Weave::Plain => "plain".to_string(),
        Weave::Twill { over, under, step } => format!("twill {over}/{under} step {step}"),
        Weave::Satin { n, step } => format!("satin {n}/{step}"),
        Weave::Kang { n_w, n_pi, n_sigma } => {
            let w = n_w.map_or("∞".to_string(), |w| w.to_string());
            format!("kang(n_w = {w}, n_π = {n_pi}, n_σ = {n_sigma})")
        }
        Weave::Matrix { rows } => format!("matrix {rows:?}"),
    };
    format!(
        "weave {weave}, {} × {} yarns per unit, e_x = {}, e_y = {}, c_y = {}, c_f = {}, N_s = {}, s_f = {}, AO {}, noise {}",
        p.ends,
        p.picks,
        p.ex,
        p.ey,
        p.c_y,
        p.c_f,
        p.n_s,
        p.s_f,
        if p.ao { "on" } else { "off" },
        p.noise
    )
}

fn preset(name: &str) -> FabricParams {
    FabricParams::preset(name).expect("the figures use existing presets")
}

/// Every figure, at `scale` × the full size (1.0: 640 × 400 renders, 256-pixel plots).
pub fn all(scale: f32) -> Vec<Figure> {
    let px = |v: f32| ((v * scale).round() as u32).max(16) & !1;
    let (w, h) = (px(640.0), px(400.0));
    let plot = |lobe: Lobe, warp: bool, deform: (f32, f32)| MdfPlot {
        lobe,
        warp,
        deform,
        size: px(256.0),
    };
    let lobe = Lobe { ex: 20.0, ey: 2.0 };
    let single = FabricParams {
        weave: Weave::Matrix { rows: vec!["0".into()] },
        ends: 20.0,
        picks: 20.0,
        ..preset("fig11b")
    };
    let alternating = FabricParams {
        weave: Weave::Plain,
        ..single.clone()
    };
    let fig7 = |name: &'static str, caption: &'static str| {
        let p = preset(name);
        Figure {
            name,
            caption,
            params: format!("preset `{name}`: {}", describe(&p)),
            build: Build::Renders(vec![swatch(p, Mode::Fabric, w, h, 1.1)]),
        }
    };
    let distances = [0.7f32, 1.6, 3.6, 8.0];
    let fig10 = preset("fig7d");
    vec![
        Figure {
            name: "fig2a",
            caption: "Fig. 2a: the MDF over (h.x, h.y): D_weft and D_warp (eq. 2), the same lobe turned by 90°",
            params: "e_x = 20, e_y = 2; brightness sqrt(D / D_max)".into(),
            build: Build::Plots(vec![plot(lobe, false, (0.0, 0.0)), plot(lobe, true, (0.0, 0.0))]),
        },
        Figure {
            name: "fig2b",
            caption: "Fig. 2b: one anisotropy on a swatch (every point uses D_weft)",
            params: format!("mode aniso, {}", describe(&single)),
            build: Build::Renders(vec![swatch(single, Mode::Aniso, w, h, 1.1)]),
        },
        Figure {
            name: "fig2c",
            caption: "Fig. 2c: alternating anisotropy along the weave (eq. 2)",
            params: format!("mode aniso, {}", describe(&alternating)),
            build: Build::Renders(vec![swatch(alternating, Mode::Aniso, w, h, 1.1)]),
        },
        Figure {
            name: "fig4",
            caption: "Fig. 4: base MDFs and the MDFs deformed by (Δx, Δy) (eqs. 3–4): weft base, weft deformed, warp base, warp deformed",
            params: "e_x = 20, e_y = 2; weft d = (0.35, 0.25), warp d = (−0.3, 0.3); the cross marks d".into(),
            build: Build::Plots(vec![
                plot(lobe, false, (0.0, 0.0)),
                plot(lobe, false, (0.35, 0.25)),
                plot(lobe, true, (0.0, 0.0)),
                plot(lobe, true, (-0.3, 0.3)),
            ]),
        },
        Figure {
            name: "fig6",
            caption: "Fig. 6: (a) simple MDF deformation, (b) with the approximate ambient occlusion 1 − |d|",
            params: format!("presets `fig7b` | `fig7c`: {}", describe(&preset("fig7c"))),
            build: Build::Renders(vec![
                swatch(preset("fig7b"), Mode::Fabric, w / 2, h, 0.8),
                swatch(preset("fig7c"), Mode::Fabric, w / 2, h, 0.8),
            ]),
        },
        fig7(
            "fig7a",
            "Fig. 7a: MDF deformation without twisted structure: elongated highlights along each yarn",
        ),
        fig7(
            "fig7b",
            "Fig. 7b: with twisted fibres: slanted twist stripes, softer and brighter shading",
        ),
        fig7(
            "fig7c",
            "Fig. 7c: with approximate ambient occlusion: darkened yarn edges",
        ),
        fig7("fig7d", "Fig. 7d: realism enhanced with thread-wise noise"),
        Figure {
            name: "fig10",
            caption: "Fig. 10: one fabric from four distances, near to far, band-limited by the pixel footprint",
            params: format!("camera distances {distances:?}; preset `fig7d`: {}", describe(&fig10)),
            build: Build::Renders(
                distances
                    .iter()
                    .map(|&d| swatch(fig10.clone(), Mode::Fabric, w / 2, w / 2, d))
                    .collect(),
            ),
        },
        Figure {
            name: "fig11a",
            caption: "Fig. 11a: satin (n_w = ∞), e_x = 20, e_y = 2",
            params: format!("preset `fig11a`: {}", describe(&preset("fig11a"))),
            build: Build::Renders(vec![swatch(preset("fig11a"), Mode::Fabric, w, h, 1.1)]),
        },
        Figure {
            name: "fig11b",
            caption: "Fig. 11b: twill (n_w = 2, n_π = 1, n_σ = 1), e_x = 20, e_y = 2",
            params: format!("preset `fig11b`: {}", describe(&preset("fig11b"))),
            build: Build::Renders(vec![swatch(preset("fig11b"), Mode::Fabric, w, h, 1.1)]),
        },
    ]
}

impl Figure {
    /// Renders the figure.
    pub fn image(&self, opts: &RenderOptions) -> Result<image::RgbImage> {
        let panels = match &self.build {
            Build::Plots(p) => p.iter().map(MdfPlot::render).collect(),
            Build::Renders(scenes) => {
                let mut v = Vec::new();
                for s in scenes {
                    let mesh = s.load_mesh()?;
                    v.push(render(s, &mesh, opts)?.image);
                }
                v
            }
        };
        Ok(hstack(&panels, 4))
    }
}

/// Writes every figure to `dir` and an `index.md` with captions and parameters; `tick` is called
/// after each figure (the progress bar).
pub fn write_all(dir: &Path, scale: f32, opts: &RenderOptions, mut tick: impl FnMut(&str)) -> Result<usize> {
    std::fs::create_dir_all(dir).map_err(|e| Error::output(dir, e))?;
    let figs = all(scale);
    let mut index = String::from(
        "# woven: the paper's figures\n\nRendered by `woven figures`. Each caption paraphrases the paper's; the parameters are the ones used.\n\n",
    );
    for f in &figs {
        let img = f.image(opts)?;
        crate::output::write_png(&dir.join(format!("{}.png", f.name)), &img)?;
        let _ = write!(
            index,
            "## {}\n\n{}\n\n![{}]({}.png)\n\nParameters: {}\n\n",
            f.name, f.caption, f.name, f.name, f.params
        );
        tick(f.name);
    }
    let path = dir.join("index.md");
    crate::output::write_atomic(&path, |w| w.write_all(index.as_bytes()))?;
    Ok(figs.len())
}
