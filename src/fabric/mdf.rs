//! The microfacet distribution (paper eqs. 1 and 2; spec §4).
//!
//! Eq. 1, Ashikhmin–Shirley's anisotropic Phong lobe:
//!
//! ```text
//! D(h) = sqrt((e_x + 1)(e_y + 1)) / (2π) · (h·n)^(e_x cos²φ + e_y sin²φ)
//! ```
//!
//! with φ the azimuth of h in tangent space, so `cos²φ = h.x² / (h.x² + h.y²)`. With this
//! (e + 1) constant `∫ D dω = 1` over the hemisphere (pbrt and Mitsuba use (e + 2), which
//! normalises `∫ D (h·n) dω` instead: never mix the two). Eq. 2 alternates the lobe between the
//! yarns by swapping the exponents: `D_weft` has `e_x` along x, the weft direction, `D_warp` the
//! same lobe turned by 90°.

use crate::math;
use core::f32::consts::PI;

/// The exponents of one lobe. Both must be positive ([`super::params`] checks).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lobe {
    pub ex: f32,
    pub ey: f32,
}

impl Lobe {
    /// The same lobe turned by 90° (eq. 2: `D_warp` from `D_weft`).
    #[inline]
    pub fn turned(self) -> Lobe {
        Lobe {
            ex: self.ey,
            ey: self.ex,
        }
    }

    /// `sqrt((e_x + 1)(e_y + 1)) / 2π`, the normalisation of eq. 1.
    #[inline]
    pub fn norm(self) -> f32 {
        ((self.ex + 1.0) * (self.ey + 1.0)).sqrt() / (2.0 * PI)
    }

    /// Eq. 1 at the tangent-space half vector `(hx, hy, hz)` (unit, `hz ≥ 0`).
    ///
    /// At `h = n` the azimuth is undefined and irrelevant (`(h·n)^e = 1` for any e): D is its
    /// constant. `h·n` is clamped to 1e-8 so a grazing h gives a tiny D rather than NaN.
    #[inline]
    pub fn d(self, hx: f32, hy: f32, hz: f32) -> f32 {
        let r2 = hx * hx + hy * hy;
        let exponent = if r2 > 0.0 {
            (self.ex * hx * hx + self.ey * hy * hy) / r2
        } else {
            self.ex
        };
        self.norm() * math::pow(hz.max(1e-8), exponent)
    }
}

/// Eq. 2: the lobe of a yarn: `D_weft` is `lobe` itself, `D_warp` the lobe turned by 90°.
#[inline]
pub fn yarn_lobe(lobe: Lobe, warp: bool) -> Lobe {
    if warp { lobe.turned() } else { lobe }
}

/// The closed form of `∫ D(h)(h·n) dω_h` for eq. 1 (spec §4, derived): used by the tests and by
/// anyone checking an implementation against woven.
pub fn projected_integral(l: Lobe) -> f64 {
    let (ex, ey) = (l.ex as f64, l.ey as f64);
    ((ex + 1.0) * (ey + 1.0) / ((ex + 2.0) * (ey + 2.0))).sqrt()
}
