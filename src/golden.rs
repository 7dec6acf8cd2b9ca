//! Golden images: small renders whose exact pixels are part of the repository.
//!
//! `golden/manifest.toml` lists each golden: a name, a scene file (relative to `golden/`),
//! and optionally a mode and size that override the scene's. `golden/NAME.png` holds its pixels.
//! A check renders each and compares decoded pixels exactly; on a mismatch it writes
//! `expected | actual | difference × 16` side by side to `target/golden-diff/NAME.png`.
//! Blessing (overwriting the PNGs) is explicit: `woven golden --bless` or `WOVEN_BLESS=1`.

use crate::render::{RenderOptions, render};
use crate::scene::Scene;
use crate::shade::Mode;
use crate::{Error, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub golden: Vec<Entry>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    pub name: String,
    /// Scene file, relative to the golden folder.
    pub scene: String,
    pub mode: Option<Mode>,
    pub width: Option<u32>,
    pub height: Option<u32>,
    /// What the golden is for, in a sentence.
    #[serde(default)]
    pub about: String,
}

impl Manifest {
    pub fn load(dir: &Path) -> Result<Manifest> {
        let path = dir.join("manifest.toml");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| Error::input(&path, format!("cannot read golden manifest: {e}")))?;
        let m: Manifest = toml::from_str(&text).map_err(|e| Error::input(&path, e.message()))?;
        for (i, e) in m.golden.iter().enumerate() {
            if e.name.is_empty()
                || !e
                    .name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
            {
                return Err(Error::input(
                    &path,
                    format!("golden {}: name `{}` must be letters, digits, - and _", i + 1, e.name),
                ));
            }
            if m.golden[..i].iter().any(|o| o.name == e.name) {
                return Err(Error::input(&path, format!("golden `{}` is listed twice", e.name)));
            }
        }
        Ok(m)
    }
}

impl Entry {
    /// The entry's scene with its overrides applied.
    pub fn scene(&self, dir: &Path) -> Result<Scene> {
        let mut s = Scene::load(&dir.join(&self.scene))?;
        if let Some(m) = self.mode {
            s.mode = m;
        }
        if let Some(w) = self.width {
            s.width = w;
        }
        if let Some(h) = self.height {
            s.height = h;
        }
        s.validate()?;
        Ok(s)
    }

    pub fn png(&self, dir: &Path) -> PathBuf {
        dir.join(format!("{}.png", self.name))
    }

    /// Renders the entry.
    pub fn render(&self, dir: &Path, opts: &RenderOptions) -> Result<image::RgbImage> {
        let scene = self.scene(dir)?;
        let mesh = scene.load_mesh()?;
        Ok(render(&scene, &mesh, opts)?.image)
    }
}

/// How two images differ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Diff {
    pub pixels: usize,
    /// Largest absolute difference of one channel.
    pub max: u8,
}

/// Pixel-exact comparison. `None` when the sizes differ.
pub fn compare(a: &image::RgbImage, b: &image::RgbImage) -> Option<Diff> {
    if a.dimensions() != b.dimensions() {
        return None;
    }
    let mut d = Diff { pixels: 0, max: 0 };
    for (p, q) in a.pixels().zip(b.pixels()) {
        if p != q {
            d.pixels += 1;
            for c in 0..3 {
                d.max = d.max.max(p.0[c].abs_diff(q.0[c]));
            }
        }
    }
    Some(d)
}

/// `expected | actual | |difference| × 16`, side by side (the difference panel is black where
/// the images agree). Sizes may differ; each panel keeps its own.
pub fn diff_image(expected: &image::RgbImage, actual: &image::RgbImage) -> image::RgbImage {
    let (w, h) = (
        expected.width().max(actual.width()),
        expected.height().max(actual.height()),
    );
    let mut out = image::RgbImage::new(3 * w, h);
    for (x, y, p) in expected.enumerate_pixels() {
        out.put_pixel(x, y, *p);
    }
    for (x, y, p) in actual.enumerate_pixels() {
        out.put_pixel(w + x, y, *p);
        if let Some(q) = expected.get_pixel_checked(x, y) {
            let d = [0, 1, 2].map(|c| p.0[c].abs_diff(q.0[c]).saturating_mul(16));
            out.put_pixel(2 * w + x, y, image::Rgb(d));
        }
    }
    out
}

/// The outcome of checking one golden.
pub enum Outcome {
    Match,
    Blessed,
    Missing,
    SizeMismatch { expected: (u32, u32), actual: (u32, u32) },
    Differs { diff: Diff, diff_png: PathBuf },
}

/// Checks (or blesses) one golden; mismatches write their difference image under `diff_dir`.
pub fn check(entry: &Entry, dir: &Path, diff_dir: &Path, bless: bool, opts: &RenderOptions) -> Result<Outcome> {
    let actual = entry.render(dir, opts)?;
    check_image(&entry.name, &actual, &entry.png(dir), diff_dir, bless)
}

/// The scale at which the paper's figures are kept as goldens (`golden/figures/NAME.png`).
pub const FIGURE_SCALE: f32 = 0.3;

/// Checks (or blesses) the golden of one of the paper's figures.
pub fn check_figure(
    fig: &crate::figures::Figure,
    dir: &Path,
    diff_dir: &Path,
    bless: bool,
    opts: &RenderOptions,
) -> Result<Outcome> {
    let actual = fig.image(opts)?;
    let png = dir.join("figures").join(format!("{}.png", fig.name));
    check_image(&format!("figure-{}", fig.name), &actual, &png, diff_dir, bless)
}

/// Compares `actual` with the PNG at `png` exactly, or overwrites it when blessing.
pub fn check_image(name: &str, actual: &image::RgbImage, png: &Path, diff_dir: &Path, bless: bool) -> Result<Outcome> {
    if bless {
        if let Some(parent) = png.parent() {
            std::fs::create_dir_all(parent).map_err(|e| Error::output(parent, e))?;
        }
        crate::output::write_png(png, actual)?;
        return Ok(Outcome::Blessed);
    }
    let expected = match image::open(png) {
        Ok(img) => img.to_rgb8(),
        Err(_) if !png.exists() => return Ok(Outcome::Missing),
        Err(e) => return Err(Error::input(png, format!("cannot decode golden: {e}"))),
    };
    let diff = match compare(&expected, actual) {
        Some(d) if d.pixels == 0 => return Ok(Outcome::Match),
        Some(d) => d,
        None => {
            return Ok(Outcome::SizeMismatch {
                expected: expected.dimensions(),
                actual: actual.dimensions(),
            });
        }
    };
    std::fs::create_dir_all(diff_dir).map_err(|e| Error::output(diff_dir, e))?;
    let diff_png = diff_dir.join(format!("{name}.png"));
    crate::output::write_png(&diff_png, &diff_image(&expected, actual))?;
    Ok(Outcome::Differs { diff, diff_png })
}
