//! Plots of the microfacet distribution over the unit disk of `(h.x, h.y)`, the view of the
//! paper's Figs. 2a and 4: a heat map of `D(T⁻¹(h))` (pixel by pixel, exact) with the disk's
//! rim, the axes and the deformed centre drawn over it with tiny-skia.

use crate::fabric::deform;
use crate::fabric::mdf::{Lobe, yarn_lobe};
use tiny_skia::{Paint, PathBuilder, Pixmap, Stroke, Transform};

/// One MDF plot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MdfPlot {
    /// The weft lobe's exponents (eq. 1).
    pub lobe: Lobe,
    /// Plot the warp lobe (eq. 2) instead of the weft's.
    pub warp: bool,
    /// The deformation `(Δx, Δy)` (eq. 3); clamped to |d| ≤ 0.99.
    pub deform: (f32, f32),
    /// Side in pixels.
    pub size: u32,
}

/// A perceptual dark-to-bright ramp (after matplotlib's "inferno"), t ∈ [0, 1].
fn ramp(t: f32) -> [u8; 3] {
    const STOPS: [[f32; 3]; 6] = [
        [0.0, 0.0, 0.02],
        [0.26, 0.04, 0.41],
        [0.58, 0.15, 0.40],
        [0.87, 0.32, 0.23],
        [0.99, 0.64, 0.04],
        [0.99, 1.0, 0.64],
    ];
    let x = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f32;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f32;
    let c = [0, 1, 2].map(|i| STOPS[k][i] + (STOPS[k + 1][i] - STOPS[k][i]) * f);
    c.map(|v| (v * 255.0 + 0.5) as u8)
}

impl MdfPlot {
    /// The plot as an image: `sqrt(D / D_max)` through the ramp inside the disk.
    pub fn render(&self) -> image::RgbImage {
        let n = self.size.max(16);
        let lobe = yarn_lobe(self.lobe, self.warp);
        let d = deform::clamp(self.deform);
        let peak = lobe.norm();
        let mut pm = Pixmap::new(n, n).expect("a plot has a positive size");
        let half = n as f32 / 2.0;
        let radius = half - 6.0;
        for (i, px) in pm.pixels_mut().iter_mut().enumerate() {
            let (x, y) = ((i as u32 % n) as f32 + 0.5, (i as u32 / n) as f32 + 0.5);
            let p = ((x - half) / radius, (half - y) / radius);
            let rgb = if p.0 * p.0 + p.1 * p.1 <= 1.0 {
                let q = deform::inverse(p, d);
                let qz = (1.0 - q.0 * q.0 - q.1 * q.1).max(0.0).sqrt();
                ramp((lobe.d(q.0, q.1, qz) / peak).sqrt())
            } else {
                [24, 24, 28]
            };
            *px = tiny_skia::PremultipliedColorU8::from_rgba(rgb[0], rgb[1], rgb[2], 255).expect("opaque");
        }
        let mut paint = Paint::default();
        let stroke = Stroke {
            width: 1.0,
            ..Stroke::default()
        };
        paint.set_color_rgba8(150, 150, 160, 255);
        let mut axes = PathBuilder::new();
        axes.move_to(half - radius, half);
        axes.line_to(half + radius, half);
        axes.move_to(half, half - radius);
        axes.line_to(half, half + radius);
        if let Some(path) = axes.finish() {
            pm.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
        }
        paint.set_color_rgba8(235, 235, 240, 255);
        if let Some(rim) = PathBuilder::from_circle(half, half, radius) {
            let s = Stroke {
                width: 1.5,
                ..Stroke::default()
            };
            pm.stroke_path(&rim, &paint, &s, Transform::identity(), None);
        }
        if d != (0.0, 0.0) {
            let (cx, cy) = (half + d.0 * radius, half - d.1 * radius);
            let mut cross = PathBuilder::new();
            cross.move_to(cx - 5.0, cy);
            cross.line_to(cx + 5.0, cy);
            cross.move_to(cx, cy - 5.0);
            cross.line_to(cx, cy + 5.0);
            if let Some(path) = cross.finish() {
                pm.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
            }
        }
        let mut img = image::RgbImage::new(n, n);
        for (dst, src) in img.pixels_mut().zip(pm.pixels()) {
            *dst = image::Rgb([src.red(), src.green(), src.blue()]);
        }
        img
    }
}

/// Images side by side with a `gap`-pixel dark border between them, top-aligned.
pub fn hstack(images: &[image::RgbImage], gap: u32) -> image::RgbImage {
    let w = images.iter().map(|i| i.width()).sum::<u32>() + gap * images.len().saturating_sub(1) as u32;
    let h = images.iter().map(|i| i.height()).max().unwrap_or(1);
    let mut out = image::RgbImage::from_pixel(w.max(1), h, image::Rgb([16, 16, 18]));
    let mut x = 0;
    for img in images {
        for (px, py, p) in img.enumerate_pixels() {
            out.put_pixel(x + px, py, *p);
        }
        x += img.width() + gap;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_sits_at_the_deformed_centre() {
        let plot = MdfPlot {
            lobe: Lobe { ex: 20.0, ey: 20.0 },
            warp: false,
            deform: (0.5, 0.0),
            size: 101,
        };
        let img = plot.render();
        // The centre of the disk is no longer the brightest point; the point at +0.5 in x is.
        let radius = 101.0 / 2.0 - 6.0;
        let at = |x: f32| {
            let p = img.get_pixel((50.5 + x * radius) as u32, 50).0;
            p[0] as u32 + p[1] as u32
        };
        assert!(at(0.5) > at(0.0) && at(0.5) > at(-0.3));
    }

    #[test]
    fn ramp_runs_dark_to_bright() {
        let sum = |c: [u8; 3]| c.iter().map(|&v| v as u32).sum::<u32>();
        assert!(sum(ramp(0.0)) < 20 && sum(ramp(1.0)) > 600);
        for k in 0..20 {
            assert!(sum(ramp(k as f32 / 20.0)) <= sum(ramp((k + 1) as f32 / 20.0)));
        }
    }
}
