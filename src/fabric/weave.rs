//! Weave patterns and the classification of a point on the cloth into warp, weft or gap
//! (paper §3.1: "First we determine whether the sampled point is weft yarn, warp yarn, or
//! inter-yarn gap"; spec §§2–3).
//!
//! A pattern is a boolean repeat `warp_up[j][i]` (W ends × H picks): true where the warp end `i`
//! lies over the weft pick `j`. Warp ends run along v (the y tangent), weft picks along u (x).

/// A weave repeat.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pattern {
    /// Ends (warp threads) in one repeat.
    pub w: usize,
    /// Picks (weft threads) in one repeat.
    pub h: usize,
    /// Row-major by pick: `warp_up[j * w + i]`.
    pub warp_up: Vec<bool>,
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 { a } else { gcd(b, a % b) }
}

impl Pattern {
    /// Whether warp end `i` is over weft pick `j` (any integers: the repeat tiles the plane).
    #[inline]
    pub fn warp_up(&self, i: i64, j: i64) -> bool {
        let (i, j) = (
            i.rem_euclid(self.w as i64) as usize,
            j.rem_euclid(self.h as i64) as usize,
        );
        self.warp_up[j * self.w + i]
    }

    /// Plain weave: a checkerboard, `kang(1, 1, 1)`.
    pub fn plain() -> Pattern {
        Pattern::kang(Some(1), 1, 1)
    }

    /// The paper's pattern (Fig. 11): warp up at `(i, j)` iff `((i − n_σ·j) mod (n_w + n_π)) < n_w`;
    /// `n_w = None` is the paper's `n_w = ∞`, warp everywhere (its "satin" of Fig. 11a).
    pub fn kang(n_w: Option<u32>, n_pi: u32, n_sigma: u32) -> Pattern {
        let Some(n_w) = n_w else {
            return Pattern {
                w: 1,
                h: 1,
                warp_up: vec![true],
            };
        };
        let period = (n_w + n_pi) as usize;
        let mut warp_up = Vec::with_capacity(period * period);
        for j in 0..period as i64 {
            for i in 0..period as i64 {
                warp_up.push((i - n_sigma as i64 * j).rem_euclid(period as i64) < n_w as i64);
            }
        }
        Pattern {
            w: period,
            h: period,
            warp_up,
        }
    }

    /// A twill: each end floats over `over` picks and under `under`, and the interlacing moves
    /// `step` ends per pick (the diagonal "wale").
    pub fn twill(over: u32, under: u32, step: u32) -> Pattern {
        Pattern::kang(Some(over), under, step)
    }

    /// A warp-faced satin of `n` ends with move `m` (`gcd(n, m) = 1`): in every pick exactly one
    /// end goes under, at `i ≡ m·j (mod n)`, so each end and each pick interlace once per repeat.
    pub fn satin(n: u32, m: u32) -> Pattern {
        debug_assert!(gcd(n, m) == 1);
        let n = n as usize;
        let mut warp_up = vec![true; n * n];
        for j in 0..n {
            warp_up[j * n + (m as usize * j) % n] = false;
        }
        Pattern { w: n, h: n, warp_up }
    }

    /// A pattern from rows of `1` (warp up) and `0` (weft up), first row = pick 0.
    pub fn from_matrix(rows: &[Vec<bool>]) -> Option<Pattern> {
        let h = rows.len();
        let w = rows.first()?.len();
        if w == 0 || rows.iter().any(|r| r.len() != w) {
            return None;
        }
        Some(Pattern {
            w,
            h,
            warp_up: rows.iter().flatten().copied().collect(),
        })
    }

    /// Fraction of the repeat where the warp is on top.
    pub fn warp_fraction(&self) -> f32 {
        self.warp_up.iter().filter(|&&b| b).count() as f32 / self.warp_up.len() as f32
    }
}

/// Which yarn a point shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Yarn {
    Warp,
    Weft,
    Gap,
}

/// A classified point (spec §3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub yarn: Yarn,
    /// Offset across the warp end, −1..1 on the yarn, 0 on its axis (the paper's σ^u).
    pub sigma_u: f32,
    /// Offset across the weft pick (the paper's σ^v).
    pub sigma_v: f32,
    /// Position along the weft, in ends (continuous: `U`; the paper's u_w).
    pub u_w: f32,
    /// Position along the warp, in picks (`V`; the paper's v_w).
    pub v_w: f32,
    /// Warp end index `floor(U)` and weft pick index `floor(V)`.
    pub end: i64,
    pub pick: i64,
}

/// The geometry of the yarn grid: densities and yarn widths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Warp ends per unit of u and weft picks per unit of v.
    pub ends: f32,
    pub picks: f32,
    /// Yarn widths as fractions of a cell, in (0, 1]; below 1 the cloth has holes.
    pub w_warp: f32,
    pub w_weft: f32,
}

/// Classifies the point at texture coordinates `(u, v)` (spec §3): the top yarn where it covers
/// the point, else the yarn underneath seen through the gap, else the gap itself.
#[inline]
pub fn classify(p: &Pattern, g: &Grid, u: f32, v: f32) -> Sample {
    let (big_u, big_v) = (u * g.ends, v * g.picks);
    let (fi, fj) = (big_u.floor(), big_v.floor());
    let (fu, fv) = (big_u - fi, big_v - fj);
    let sigma_u = (2.0 * fu - 1.0) / g.w_warp;
    let sigma_v = (2.0 * fv - 1.0) / g.w_weft;
    // Non-finite UVs have no yarn; `as i64` saturates, so nothing below can misbehave.
    let (end, pick) = (fi as i64, fj as i64);
    let on_warp = sigma_u.abs() <= 1.0;
    let on_weft = sigma_v.abs() <= 1.0;
    let warp_top = p.warp_up(end, pick);
    let yarn = match (warp_top, on_warp, on_weft) {
        (true, true, _) | (false, true, false) => Yarn::Warp,
        (false, _, true) | (true, false, true) => Yarn::Weft,
        _ => Yarn::Gap,
    };
    let yarn = if big_u.is_finite() && big_v.is_finite() {
        yarn
    } else {
        Yarn::Gap
    };
    Sample {
        yarn,
        sigma_u,
        sigma_v,
        u_w: big_u,
        v_w: big_v,
        end,
        pick,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FULL: Grid = Grid {
        ends: 8.0,
        picks: 8.0,
        w_warp: 1.0,
        w_weft: 1.0,
    };

    fn at_cell(p: &Pattern, g: &Grid, i: i64, j: i64) -> Yarn {
        let (u, v) = ((i as f32 + 0.5) / g.ends, (j as f32 + 0.5) / g.picks);
        classify(p, g, u, v).yarn
    }

    #[test]
    fn plain_is_a_checkerboard() {
        let p = Pattern::plain();
        for j in 0..8 {
            for i in 0..8 {
                assert_eq!(p.warp_up(i, j), (i + j) % 2 == 0, "({i}, {j})");
            }
        }
    }

    #[test]
    fn twill_2_1_1_is_two_thirds_warp_and_its_diagonal_moves_one_end_per_pick() {
        let p = Pattern::twill(2, 1, 1);
        assert!((p.warp_fraction() - 2.0 / 3.0).abs() < 1e-6);
        for j in 0..9 {
            for i in 0..9 {
                assert_eq!(p.warp_up(i, j), p.warp_up(i + 1, j + 1), "diagonal at ({i}, {j})");
            }
            // The first warp-up end of pick j+1 is one further than that of pick j.
            let first = |j| (0..3).find(|&i| p.warp_up(i, j) && !p.warp_up(i - 1, j)).unwrap();
            assert_eq!((first(j) + 1).rem_euclid(3), first(j + 1));
        }
    }

    #[test]
    fn satin_interlaces_once_per_end_and_per_pick() {
        for (n, m) in [(5, 2), (5, 3), (8, 3), (7, 2)] {
            let p = Pattern::satin(n, m);
            for k in 0..n as i64 {
                assert_eq!(
                    (0..n as i64).filter(|&i| !p.warp_up(i, k)).count(),
                    1,
                    "pick {k} of satin {n}/{m}"
                );
                assert_eq!(
                    (0..n as i64).filter(|&j| !p.warp_up(k, j)).count(),
                    1,
                    "end {k} of satin {n}/{m}"
                );
            }
            // No two interlacings touch (the point of a satin): neighbours in the next pick are `m` apart.
            assert!(m > 1 && m < n - 1);
        }
    }

    #[test]
    fn infinite_n_w_is_all_warp() {
        let p = Pattern::kang(None, 1, 1);
        let g = Grid { w_warp: 0.7, ..FULL };
        for k in 0..200 {
            let (u, v) = (k as f32 * 0.0137, k as f32 * 0.0291);
            let s = classify(&p, &g, u, v);
            assert!(p.warp_up(s.end, s.pick));
            // With only warp on top, the weft shows exactly where the warp ends leave a gap.
            assert_eq!(s.yarn == Yarn::Weft, s.sigma_u.abs() > 1.0, "at ({u}, {v})");
        }
        assert!(at_cell(&p, &FULL, 3, 5) == Yarn::Warp);
    }

    #[test]
    fn hole_fraction_is_the_product_of_the_gaps() {
        let p = Pattern::plain();
        for (ww, wf) in [(0.8, 0.6), (0.5, 0.9), (1.0, 0.7), (0.3, 0.3)] {
            let g = Grid {
                ends: 4.0,
                picks: 4.0,
                w_warp: ww,
                w_weft: wf,
            };
            let n = 400;
            let mut holes = 0;
            for y in 0..n {
                for x in 0..n {
                    let (u, v) = ((x as f32 + 0.5) / n as f32, (y as f32 + 0.5) / n as f32);
                    holes += (classify(&p, &g, u, v).yarn == Yarn::Gap) as u32;
                }
            }
            let want = (1.0 - ww) * (1.0 - wf);
            let got = holes as f32 / (n * n) as f32;
            assert!(
                (got - want).abs() < 0.01,
                "widths ({ww}, {wf}): holes {got}, want {want}"
            );
        }
    }

    #[test]
    fn sigma_is_zero_on_the_axis_and_one_at_the_rims() {
        let p = Pattern::plain();
        let s = classify(&p, &FULL, 0.5 / 8.0, 0.25 / 8.0);
        assert!(s.sigma_u.abs() < 1e-6 && (s.sigma_v + 0.5).abs() < 1e-6);
        let s = classify(&p, &FULL, 0.999 / 8.0, 0.0);
        assert!((s.sigma_u - 0.998).abs() < 1e-3 && (s.sigma_v + 1.0).abs() < 1e-6);
        assert_eq!((s.end, s.pick), (0, 0));
    }

    #[test]
    fn from_matrix_round_trips_and_rejects_ragged_rows() {
        let rows = vec![vec![true, false, false], vec![false, true, false]];
        let p = Pattern::from_matrix(&rows).unwrap();
        assert_eq!((p.w, p.h), (3, 2));
        assert!(p.warp_up(0, 0) && p.warp_up(1, 1) && !p.warp_up(2, 1) && p.warp_up(3, 2));
        assert!(Pattern::from_matrix(&[vec![true], vec![true, false]]).is_none());
        assert!(Pattern::from_matrix(&[]).is_none());
    }

    #[test]
    fn non_finite_uv_is_a_gap() {
        let s = classify(&Pattern::plain(), &FULL, f32::NAN, 0.5);
        assert_eq!(s.yarn, Yarn::Gap);
        let s = classify(&Pattern::plain(), &FULL, f32::INFINITY, 0.5);
        assert_eq!(s.yarn, Yarn::Gap);
    }
}
