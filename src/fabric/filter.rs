//! Band-limiting by the pixel footprint (spec §10), so that the cloth of Fig. 10 ("varying
//! observation distance") does not turn into moiré when a yarn gets smaller than a pixel.
//!
//! Every term of the model is periodic and discontinuous: the twist sawtooth (period 1/N_s of a
//! cell), the σ ramp (one cell), the weave lookup (a repeat). As the footprint `ρ` (cells per
//! pixel, from the screen-space derivatives of the UVs) grows, each is faded out before it
//! aliases (period below ~2 px), and the variance it carried is moved into the lobe instead:
//! `1/(e' + 2) = 1/(e + 2) + Var`, with `Var = c²/3` for a ramp uniform on [−c, c]. Far away
//! only the area-weighted mix of the warp and weft lobes remains.

use super::mdf::Lobe;

/// 1 below `lo`, 0 above `hi`, smooth in between.
#[inline]
pub fn fade(x: f32, lo: f32, hi: f32) -> f32 {
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    1.0 - t * t * (3.0 - 2.0 * t)
}

/// Yarn cells per pixel: the longer of the two screen axes of the UV footprint, in cells.
#[inline]
pub fn cells_per_pixel(du_dx: f32, dv_dx: f32, du_dy: f32, dv_dy: f32, ends: f32, picks: f32) -> f32 {
    let ax = (du_dx * ends) * (du_dx * ends) + (dv_dx * picks) * (dv_dx * picks);
    let ay = (du_dy * ends) * (du_dy * ends) + (dv_dy * picks) * (dv_dy * picks);
    let r = ax.max(ay).sqrt();
    // The bit test, not `f32::is_finite`: the same answer, and it stays in vector registers
    // where the lane model inlines this (`math::lanes::is_finite`).
    if crate::math::lanes::is_finite(r) { r } else { 0.0 }
}

/// How much of each term survives at a footprint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// Scale of the twist amplitude `c_f`.
    pub twist: f32,
    /// Scale of the curvature `c_y`.
    pub curvature: f32,
    /// Weight of the area-averaged weave (0: the point-sampled yarn, 1: the average).
    pub mix: f32,
}

impl Band {
    /// Everything, as seen from close up.
    pub const FULL: Band = Band {
        twist: 1.0,
        curvature: 1.0,
        mix: 0.0,
    };

    /// The band at `cells` cells per pixel for `n_s` twists per cell.
    #[inline]
    pub fn at(cells: f32, n_s: f32) -> Band {
        Band {
            twist: fade(cells * n_s.max(1.0), 0.25, 0.5),
            curvature: fade(cells, 0.25, 0.5),
            mix: 1.0 - fade(cells, 0.35, 0.7),
        }
    }
}

/// The exponent whose lobe also carries slope variance `var`: `1/(e'+2) = 1/(e+2) + var`.
#[inline]
pub fn widen(e: f32, var: f32) -> f32 {
    (1.0 / (1.0 / (e + 2.0) + var) - 2.0).max(1e-3)
}

/// A yarn lobe (already turned for the warp) widened by what the band removed: `var_along` on
/// the axis of the twist, `var_across` on the axis of the curvature. `warp` tells which axis is
/// which: the weft's twist tilts x and its curvature y; the warp's the other way round.
#[inline]
pub fn widen_lobe(lobe: Lobe, warp: bool, var_twist: f32, var_curv: f32) -> Lobe {
    let (vx, vy) = if warp {
        (var_curv, var_twist)
    } else {
        (var_twist, var_curv)
    };
    Lobe {
        ex: widen(lobe.ex, vx),
        ey: widen(lobe.ey, vy),
    }
}

/// `E|d|` for `d = (a·s, b·t)` with s, t uniform on [−1, 1]: the mean that the occlusion
/// `1 − |d|` loses (exact on the axes, within 1% between).
#[inline]
pub fn mean_abs_deformation(a: f32, b: f32) -> f32 {
    let r2 = a * a + b * b;
    if r2 == 0.0 {
        return 0.0;
    }
    0.5 * r2.sqrt() * (1.0 + 0.0822 * 2.0 * a * b / r2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_keeps_everything_far_keeps_only_the_mix() {
        assert_eq!(Band::at(0.01, 4.0), Band::FULL);
        let far = Band::at(2.0, 4.0);
        assert_eq!((far.twist, far.curvature, far.mix), (0.0, 0.0, 1.0));
    }

    #[test]
    fn widening_adds_variance() {
        assert!((widen(100.0, 0.0) - 100.0).abs() < 1e-3);
        let e = widen(100.0, 0.05);
        assert!((1.0 / (e + 2.0) - (1.0 / 102.0 + 0.05)).abs() < 1e-6);
        assert!(widen(0.1, 10.0) > 0.0);
    }

    #[test]
    fn mean_abs_deformation_matches_numeric_average() {
        for (a, b) in [(0.5f32, 0.0f32), (0.0, 0.75), (0.5, 0.5), (0.75, 0.25), (0.3, 0.9)] {
            let n = 400;
            let mut sum = 0.0f64;
            for i in 0..n {
                for j in 0..n {
                    let s = 2.0 * (i as f32 + 0.5) / n as f32 - 1.0;
                    let t = 2.0 * (j as f32 + 0.5) / n as f32 - 1.0;
                    sum += ((a * s).powi(2) + (b * t).powi(2)).sqrt() as f64;
                }
            }
            let want = (sum / (n * n) as f64) as f32;
            let got = mean_abs_deformation(a, b);
            assert!((got - want).abs() < 0.01 * want.max(0.1), "({a}, {b}): {got} vs {want}");
        }
    }
}
