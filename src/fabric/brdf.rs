//! The BRDF: Ashikhmin–Shirley with only D deformed (paper §3.2: "we simply apply usual
//! microfacet based procedural BRDF with D(T⁻¹(ω_h, Δx, Δy))"; spec §6).
//!
//! ```text
//! f = AO · ( ρ_d + D(T⁻¹(h; d)) · F(k·h) / (4 (k·h) max(N·k1, N·k2)) )
//! F(x) = R_s + (1 − R_s)(1 − x)^5
//! ρ_d = 28 R_d / (23π) · (1 − R_s) · (1 − (1 − N·k1/2)^5) · (1 − (1 − N·k2/2)^5)
//! ```
//!
//! Everything but D uses the flat normal N = z: the deformed points "are still on a flat plane"
//! (paper, on Fig. 6). The model is reciprocal in (k1, k2). All vectors are in tangent space.

use super::deform;
use super::mdf::Lobe;
use core::f32::consts::PI;
use glam::Vec3;

#[inline]
fn pow5(x: f32) -> f32 {
    let x2 = x * x;
    x2 * x2 * x
}

/// Schlick's Fresnel with normal reflectance `r_s`.
#[inline]
pub fn fresnel(r_s: f32, k_dot_h: f32) -> f32 {
    r_s + (1.0 - r_s) * pow5(1.0 - k_dot_h)
}

/// The AS diffuse term per unit `R_d` (multiply by the yarn colour).
#[inline]
pub fn diffuse(r_s: f32, n1: f32, n2: f32) -> f32 {
    28.0 / (23.0 * PI) * (1.0 - r_s) * (1.0 - pow5(1.0 - 0.5 * n1)) * (1.0 - pow5(1.0 - 0.5 * n2))
}

/// The AS specular term with the MDF of `lobe` deformed by `d` (`|d| < 1`).
#[inline]
pub fn specular(lobe: Lobe, d: (f32, f32), r_s: f32, k1: Vec3, k2: Vec3) -> f32 {
    let (n1, n2) = (k1.z, k2.z);
    let h = (k1 + k2).normalize_or_zero();
    let kh = k1.dot(h).max(1e-8);
    // D at the preimage of h under the deformation (eq. 4), on the unit hemisphere again.
    let p = deform::inverse((h.x, h.y), d);
    let pz = (1.0 - p.0 * p.0 - p.1 * p.1).max(0.0).sqrt();
    lobe.d(p.0, p.1, pz) * fresnel(r_s, kh) / (4.0 * kh * n1.max(n2))
}

/// `f(k1, k2)` for a yarn point: colour `r_d`, lobe, deformation `d`, occlusion `ao`. Zero when
/// either direction is below the surface.
#[inline]
pub fn eval(r_d: Vec3, lobe: Lobe, d: (f32, f32), ao: f32, r_s: f32, k1: Vec3, k2: Vec3) -> Vec3 {
    if k1.z <= 0.0 || k2.z <= 0.0 {
        return Vec3::ZERO;
    }
    (r_d * diffuse(r_s, k1.z, k2.z) + Vec3::splat(specular(lobe, d, r_s, k1, k2))) * ao
}
