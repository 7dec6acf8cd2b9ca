//! The fabric model tested as mathematics: the integrals of eqs. 1–2, the invariance of the
//! deformed MDF (eqs. 3–4), and the BRDF's reciprocity, positivity, energy and numerics.
//! Quadrature in f64 over the f32 functions the renderer uses.

use glam::Vec3;
use woven::fabric::brdf;
use woven::fabric::deform;
use woven::fabric::mdf::{self, Lobe};

const TAU: f64 = std::f64::consts::TAU;

/// `∫ D(h) (h·n)^k dω_h` over the hemisphere, with `t = cos θ`, `dω = dt dφ`. Midpoint rule
/// in `(x, φ)` with `t = 1 − x⁴`, which crowds samples towards `t = 1`, where a lobe of
/// exponent 1000 lives, and still resolves the `t^0.1` of a very wide one.
fn hemisphere_integral(lobe: Lobe, k: i32) -> f64 {
    let (nx, n_phi) = (4000, 720);
    let mut sum = 0.0;
    for i in 0..n_phi {
        let phi = (i as f64 + 0.5) / n_phi as f64 * TAU;
        let (c, s) = (phi.cos(), phi.sin());
        for j in 0..nx {
            let x = (j as f64 + 0.5) / nx as f64;
            let t = 1.0 - x.powi(4);
            let dt = 4.0 * x.powi(3) / nx as f64;
            let r = (1.0 - t * t).max(0.0).sqrt();
            let d = lobe.d((r * c) as f32, (r * s) as f32, t as f32) as f64;
            sum += d * t.powi(k) * dt;
        }
    }
    sum * TAU / n_phi as f64
}

const LOBES: [(f32, f32); 5] = [(100.0, 0.1), (0.1, 100.0), (20.0, 2.0), (1.0, 1.0), (1000.0, 10.0)];

#[test]
fn eq1_integrates_to_one() {
    for (ex, ey) in LOBES {
        let i = hemisphere_integral(Lobe { ex, ey }, 0);
        assert!((i - 1.0).abs() < 2e-4, "∫ D dω = {i} for ({ex}, {ey})");
    }
}

#[test]
fn eq1_projected_integral_has_its_closed_form() {
    for (ex, ey) in LOBES {
        let lobe = Lobe { ex, ey };
        let i = hemisphere_integral(lobe, 1);
        let want = mdf::projected_integral(lobe);
        assert!(
            (i - want).abs() < 2e-4,
            "∫ D (h·n) dω = {i}, closed form {want} for ({ex}, {ey})"
        );
    }
    assert!((mdf::projected_integral(Lobe { ex: 100.0, ey: 0.1 }) - 0.7202).abs() < 1e-4);
    assert!((mdf::projected_integral(Lobe { ex: 1.0, ey: 1.0 }) - 2.0 / 3.0).abs() < 1e-12);
}

#[test]
fn eq2_weft_and_warp_lobes_integrate_alike() {
    for (ex, ey) in LOBES {
        let weft = mdf::yarn_lobe(Lobe { ex, ey }, false);
        let warp = mdf::yarn_lobe(Lobe { ex, ey }, true);
        assert_eq!(warp, Lobe { ex: ey, ey: ex });
        for k in [0, 1] {
            let (a, b) = (hemisphere_integral(weft, k), hemisphere_integral(warp, k));
            assert!((a - b).abs() < 1e-5, "({ex}, {ey}), k = {k}: weft {a}, warp {b}");
        }
        // The warp lobe is the weft lobe turned by 90°.
        for (x, y) in [(0.3f32, 0.1f32), (-0.2, 0.5), (0.05, -0.7)] {
            let z = (1.0 - x * x - y * y).sqrt();
            assert_eq!(warp.d(x, y, z), weft.d(y, -x, z));
        }
    }
}

/// `∫ D(T⁻¹(p)) dA(p)` over the unit disk of p = (h.x, h.y): since `(h·n) dω = dA`, this is
/// `∫ D(T⁻¹h)(h·n) dω`. Polar midpoint rule, radii crowded towards the rim.
fn deformed_projected_integral(lobe: Lobe, d: (f32, f32)) -> f64 {
    let (nr, nt) = (1600, 1600);
    let mut sum = 0.0;
    for i in 0..nr {
        let x = (i as f64 + 0.5) / nr as f64;
        let r = 1.0 - (1.0 - x) * (1.0 - x);
        let dr = 2.0 * (1.0 - x) / nr as f64;
        for j in 0..nt {
            let th = (j as f64 + 0.5) / nt as f64 * TAU;
            let p = ((r * th.cos()) as f32, (r * th.sin()) as f32);
            let q = deform::inverse(p, d);
            let qz = (1.0 - q.0 * q.0 - q.1 * q.1).max(0.0).sqrt();
            sum += lobe.d(q.0, q.1, qz) as f64 * r * dr;
        }
    }
    sum * TAU / nt as f64
}

#[test]
fn deformation_keeps_the_projected_integral() {
    for (ex, ey) in [(20.0, 2.0), (100.0, 0.1)] {
        let lobe = Lobe { ex, ey };
        let base = mdf::projected_integral(lobe);
        for d in [(0.0, 0.0), (0.3, 0.0), (0.0, -0.45), (0.4, 0.4), (-0.6, 0.2)] {
            let i = deformed_projected_integral(lobe, d);
            assert!((i - base).abs() < 1e-3, "({ex}, {ey}), d = {d:?}: {i} vs {base}");
        }
    }
}

/// Deterministic pseudo-random unit vectors of the upper hemisphere.
fn directions(n: usize, seed: u64) -> Vec<Vec3> {
    let mut s = seed;
    let mut next = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    (0..n)
        .map(|_| {
            let (t, phi) = (next(), next() * std::f32::consts::TAU);
            let r = (1.0 - t * t).sqrt();
            Vec3::new(r * phi.cos(), r * phi.sin(), t.max(1e-4))
        })
        .collect()
}

#[test]
fn brdf_is_reciprocal_non_negative_and_finite() {
    let ks = directions(300, 7);
    let lobes = [
        Lobe { ex: 100.0, ey: 0.1 },
        Lobe { ex: 20.0, ey: 2.0 },
        Lobe { ex: 1.0, ey: 1.0 },
    ];
    let ds = [(0.0, 0.0), (0.5, 0.0), (-0.3, 0.6), (0.7, -0.6)];
    for lobe in lobes {
        for d in ds {
            let d = deform::clamp(d);
            for w in ks.windows(2) {
                let (a, b) = (w[0], w[1]);
                let f = brdf::eval(
                    Vec3::new(0.8, 0.5, 0.2),
                    lobe,
                    d,
                    deform::ambient_occlusion(d),
                    0.04,
                    a,
                    b,
                );
                let g = brdf::eval(
                    Vec3::new(0.8, 0.5, 0.2),
                    lobe,
                    d,
                    deform::ambient_occlusion(d),
                    0.04,
                    b,
                    a,
                );
                assert!(f.is_finite() && f.min_element() >= 0.0, "{f} at {a}, {b}");
                assert!(
                    (f - g).abs().max_element() <= 1e-5 * f.max_element().max(1e-3),
                    "{f} vs {g}"
                );
            }
        }
    }
}

/// `∫ f(k1, k2) (N·k2) dω2` for a white yarn.
fn albedo(lobe: Lobe, d: (f32, f32), ao: f32, k1: Vec3) -> f64 {
    let (nt, np) = (400, 800);
    let mut sum = 0.0;
    for i in 0..nt {
        let t = (i as f64 + 0.5) / nt as f64;
        let s = (1.0 - t * t).sqrt();
        for j in 0..np {
            let phi = (j as f64 + 0.5) / np as f64 * TAU;
            let k2 = Vec3::new((s * phi.cos()) as f32, (s * phi.sin()) as f32, t as f32);
            sum += brdf::eval(Vec3::ONE, lobe, d, ao, 0.04, k1, k2).x as f64 * t;
        }
    }
    sum * TAU / (nt * np) as f64
}

#[test]
fn white_furnace_albedo_never_exceeds_one() {
    for lobe in [Lobe { ex: 100.0, ey: 0.1 }, Lobe { ex: 20.0, ey: 2.0 }] {
        for d in [(0.0, 0.0), (0.4, 0.0), (0.0, 0.7), (-0.5, 0.5)] {
            for theta in [0.0f32, 30.0, 60.0, 80.0, 89.0] {
                let th = theta.to_radians();
                let k1 = Vec3::new(th.sin(), 0.0, th.cos());
                for ao in [1.0, deform::ambient_occlusion(d)] {
                    let a = albedo(lobe, d, ao, k1);
                    assert!(
                        a <= 1.0 && a > 0.0,
                        "albedo {a} at θ = {theta}°, d = {d:?}, ao = {ao}, {lobe:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn nothing_returns_nan_or_inf_at_the_edges() {
    let n = Vec3::Z;
    let grazing = Vec3::new((1.0f32 - 1e-14).sqrt(), 0.0, 1e-7);
    for (ex, ey) in [(1e-4, 1e-4), (1e6, 1e6), (1e6, 1e-4), (100.0, 0.1)] {
        let lobe = Lobe { ex, ey };
        assert!(lobe.d(0.0, 0.0, 1.0).is_finite(), "h = n");
        assert!(
            lobe.d(1.0, 0.0, 0.0).is_finite() && lobe.d(1.0, 0.0, 0.0) >= 0.0,
            "grazing h"
        );
        for d in [(0.0, 0.0), (0.98, 0.0), (0.6, -0.7)] {
            // p' = d: the half vector exactly at the deformed centre.
            let c = Vec3::new(d.0, d.1, (1.0 - d.0 * d.0 - d.1 * d.1).sqrt());
            for (k1, k2) in [
                (n, n),
                (c, c),
                (grazing, n),
                (grazing, grazing),
                (n, -grazing * Vec3::new(1.0, 1.0, -1.0)),
            ] {
                let f = brdf::eval(Vec3::ONE, lobe, d, 1.0, 0.04, k1, k2);
                assert!(
                    f.is_finite() && f.min_element() >= 0.0,
                    "{f} for {lobe:?}, d {d:?}, {k1} {k2}"
                );
            }
        }
    }
    assert_eq!(deform::inverse((0.3, 0.2), (0.3, 0.2)), (0.0, 0.0));
}
