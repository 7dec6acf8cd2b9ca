//! The deformed MDF (paper §3.2, eqs. 3 and 4, Figs. 4 and 5; spec §5).
//!
//! A point on a yarn is not on the flat cloth plane: its normal tilts across the yarn (the
//! yarn's round cross-section, Fig. 5a) and, for spun yarn, along it with the twist of its
//! fibres (Fig. 5b). Instead of tilting the normal, the paper moves the centre of the MDF by
//! `d = (Δx, Δy)` in the unit disk of `(h.x, h.y)` and evaluates the base MDF at `T⁻¹(h)`.

use super::weave::Sample;

/// Eq. 3's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    /// Yarn curvature `c_y` ∈ [0, 1]: the tilt at the yarn's rim.
    pub c_y: f32,
    /// Fibre curvature `c_f` ∈ [0, 1] (0: flat, no twist).
    pub c_f: f32,
    /// Twists per weave element `N_s`.
    pub n_s: f32,
    /// Twist slope `s_f = 2θ_f/π` ∈ [0, 1].
    pub s_f: f32,
    /// Use the printed twist phase (see [`deformation`]).
    pub paper_literal: bool,
}

/// `fract(x) = x − floor(x)`.
#[inline]
fn fract(x: f32) -> f32 {
    x - x.floor()
}

/// The twist sawtooth `c_f (2·fract(N_s·t) − 1)` of eq. 3.
#[inline]
fn twist(s: &Shape, t: f32) -> f32 {
    s.c_f * (2.0 * fract(s.n_s * t) - 1.0)
}

/// Eq. 3: the deformation `(Δx, Δy)` of the MDF at a yarn point.
///
/// ```text
/// weft: (c_f(2 fract(N_s(u_w − s_f σ)) − 1), c_y σ^v)
/// warp: (c_y σ^u, c_f(2 fract(N_s(v_w − s_f σ)) − 1))
/// ```
///
/// The paper prints `σ = σ^u` for the weft and `σ^v` for the warp. On a weft, σ^u runs *along*
/// the yarn, so it only rescales the sawtooth and never slants it; a helix needs the phase to be
/// "along − s_f · across", i.e. σ^v for the weft and σ^u for the warp. That is the default
/// (spec §5, decision); `paper_literal` keeps the printed form for comparison.
#[inline]
pub fn deformation(s: &Shape, p: &Sample, warp: bool) -> (f32, f32) {
    if warp {
        let across = if s.paper_literal { p.sigma_v } else { p.sigma_u };
        (s.c_y * p.sigma_u, twist(s, p.v_w - s.s_f * across))
    } else {
        let across = if s.paper_literal { p.sigma_u } else { p.sigma_v };
        (twist(s, p.u_w - s.s_f * across), s.c_y * p.sigma_v)
    }
}

/// The clamp `d ← d · min(1, 0.99/|d|)`: the map [`forward`] folds over for `|d| ≥ 1`.
#[inline]
pub fn clamp(d: (f32, f32)) -> (f32, f32) {
    let len = (d.0 * d.0 + d.1 * d.1).sqrt();
    if len > 0.99 {
        let k = 0.99 / len;
        (d.0 * k, d.1 * k)
    } else {
        d
    }
}

/// The forward map `T(p) = p + (1 − |p|)·d` of Fig. 5c: the unit disk onto itself, the centre
/// to `d`, the rim fixed.
#[inline]
pub fn forward(p: (f32, f32), d: (f32, f32)) -> (f32, f32) {
    let k = 1.0 - (p.0 * p.0 + p.1 * p.1).sqrt();
    (p.0 + k * d.0, p.1 + k * d.1)
}

/// Eq. 4, `T⁻¹(p') = p' − |R − p'| / |R − C'| · d`, in closed form (spec §5).
///
/// With `s = |p|` the radius of the preimage, `T(p) = p'` gives `p = p' − (1 − s)·d`, and
/// `s = |w + s·d|` with `w = p' − d` is the quadratic `(1 − |d|²)s² − 2(d·w)s − |w|² = 0`, whose
/// positive root, written without cancellation, is
/// `s = |w|² / (−d·w + sqrt((d·w)² + |w|²(1 − |d|²)))` (0 when `w = 0`). This equals the paper's
/// ratio of distances to the rim point R on the ray from C' = d through p', with no ray–circle
/// intersection to compute.
#[inline]
pub fn inverse(p: (f32, f32), d: (f32, f32)) -> (f32, f32) {
    let w = (p.0 - d.0, p.1 - d.1);
    let ww = w.0 * w.0 + w.1 * w.1;
    let dw = d.0 * w.0 + d.1 * w.1;
    let c = 1.0 - (d.0 * d.0 + d.1 * d.1);
    let s = if ww > 0.0 {
        ww / (-dw + (dw * dw + ww * c).sqrt())
    } else {
        0.0
    };
    (p.0 - (1.0 - s) * d.0, p.1 - (1.0 - s) * d.1)
}

/// The approximate ambient occlusion of Fig. 6: `max(0, 1 − |d|)`.
#[inline]
pub fn ambient_occlusion(d: (f32, f32)) -> f32 {
    (1.0 - (d.0 * d.0 + d.1 * d.1).sqrt()).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: (f32, f32), b: (f32, f32), tol: f32) -> bool {
        (a.0 - b.0).abs() <= tol && (a.1 - b.1).abs() <= tol
    }

    /// Deterministic points filling the unit disk and deformations up to |d| = 0.95.
    fn grid(n: usize, radius: f32) -> Vec<(f32, f32)> {
        let mut v = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (x, y) = (
                    2.0 * (i as f32 + 0.5) / n as f32 - 1.0,
                    2.0 * (j as f32 + 0.5) / n as f32 - 1.0,
                );
                if x * x + y * y <= 1.0 {
                    v.push((x * radius, y * radius));
                }
            }
        }
        v
    }

    #[test]
    fn inverse_undoes_forward() {
        for d in grid(9, 0.95) {
            for p in grid(21, 1.0) {
                let back = inverse(forward(p, d), d);
                assert!(close(back, p, 2e-5), "p {p:?}, d {d:?}: got {back:?}");
            }
        }
    }

    #[test]
    fn centre_rim_and_identity() {
        for d in grid(9, 0.95) {
            assert!(close(inverse(d, d), (0.0, 0.0), 1e-7), "T⁻¹(d) = 0");
            assert!(close(forward((0.0, 0.0), d), d, 1e-7));
            for k in 0..16 {
                let a = k as f32 * core::f32::consts::TAU / 16.0;
                let rim = (a.cos(), a.sin());
                assert!(close(inverse(rim, d), rim, 2e-6), "rim point fixed");
            }
        }
        for p in grid(15, 1.0) {
            assert_eq!(inverse(p, (0.0, 0.0)), p, "d = 0 is the identity");
        }
    }

    #[test]
    fn clamp_keeps_inside_the_unit_disk() {
        assert_eq!(clamp((0.3, 0.4)), (0.3, 0.4));
        let c = clamp((3.0, 4.0));
        assert!(((c.0 * c.0 + c.1 * c.1).sqrt() - 0.99).abs() < 1e-6);
        assert!(close(c, (0.594, 0.792), 1e-6));
    }

    #[test]
    fn twist_slants_with_the_decided_phase_and_not_with_the_printed_one() {
        use super::super::weave::{Sample, Yarn};
        let s = Shape {
            c_y: 0.0,
            c_f: 1.0,
            n_s: 1.0,
            s_f: 0.25,
            paper_literal: false,
        };
        let at = |u_w: f32, sigma_v: f32| Sample {
            yarn: Yarn::Weft,
            sigma_u: 2.0 * (u_w - u_w.floor()) - 1.0,
            sigma_v,
            u_w,
            v_w: 0.0,
            end: 0,
            pick: 0,
        };
        // Across the weft (σ^v from −1 to 1) at fixed u_w the twist phase shifts: slanted stripes.
        let (a, b) = (
            deformation(&s, &at(0.3, -0.5), false).0,
            deformation(&s, &at(0.3, 0.5), false).0,
        );
        assert!((a - b).abs() > 0.1);
        let lit = Shape {
            paper_literal: true,
            ..s
        };
        let (a, b) = (
            deformation(&lit, &at(0.3, -0.5), false).0,
            deformation(&lit, &at(0.3, 0.5), false).0,
        );
        assert_eq!(
            a, b,
            "the printed phase does not depend on the position across the yarn"
        );
    }
}
