//! The model of [`super::model`] for `N` points at once, in lanes (see [`crate::math::lanes`]):
//! the fast path of the `aniso` and `fabric` modes. [`super::model`] stays the reference, the
//! one to read next to the paper; this is the same arithmetic in the same order, with the
//! branches on the yarn, the clamp and the horizon turned into selects, so that every lane
//! equals [`Model::point`] and [`Model::brdf`] bit for bit
//! (`shade::fabric::tests::lanes_equal_the_scalar_model`). Where it skips an operation or
//! takes another (a product for a division by a power of two, a constant for a quotient
//! every lane shares, the identity for eq. 4's inverse at `d = 0`), the comment there says
//! why the result is the same number.
//!

use super::model::{FarField, Model};
use crate::math::lanes::{V3, all, each, floor, floor_rounded, is_finite, select, trunc_small};
use crate::math::pow::{Log2, log2_lanes, pow_of_log2};
use crate::math::simd::Isa;
use core::f32::consts::PI;

/// [`super::model::Point`] for `N` points, the near-field part of it.
#[derive(Clone, Copy, Debug)]
pub struct Points<const N: usize> {
    pub warp: [bool; N],
    pub gap: [bool; N],
    /// The lobe's exponents (turned for the warp, widened by the band).
    pub ex: [f32; N],
    pub ey: [f32; N],
    /// The lobe's normalisation ([`super::mdf::Lobe::norm`]): the same for every light, so
    /// computed here once, not in each light's BRDF (a division and a square root a lane).
    pub norm: [f32; N],
    /// The MDF deformation (eq. 3, clamped).
    pub d: ([f32; N], [f32; N]),
    pub ao: [f32; N],
    pub color: V3<N>,
    /// The band's far-field weight.
    pub mix: [f32; N],
}

/// [`super::filter::fade`].
///
/// Where every lane is at or below the band (`x ≤ lo`: the near field, most batches), each
/// lane's `t` clamps to 0 (or −0, which `clamp` keeps), and `1 − t·t·(3 − 2t)` is exactly 1:
/// that, without a division a lane. (A NaN lane is not `≤ lo`, and takes the formula.)
#[inline(always)]
fn fade<const N: usize>(x: [f32; N], lo: f32, hi: f32) -> [f32; N] {
    if all(each::<bool, N>(|i| x[i] <= lo)) {
        return [1.0; N];
    }
    each(|i| {
        let t = ((x[i] - lo) / (hi - lo)).clamp(0.0, 1.0);
        1.0 - t * t * (3.0 - 2.0 * t)
    })
}

/// [`super::filter::widen`] of the exponents whose `1 / (e + 2)` is `inv`.
#[inline(always)]
fn widen<const N: usize>(inv: [f32; N], var: [f32; N]) -> [f32; N] {
    each(|i| (1.0 / (inv[i] + var[i]) - 2.0).max(1e-3))
}

/// [`super::filter::mean_abs_deformation`].
#[inline(always)]
fn mean_abs_deformation<const N: usize>(a: [f32; N], b: [f32; N]) -> [f32; N] {
    each(|i| {
        let (a, b) = (a[i], b[i]);
        let r2 = a * a + b * b;
        let m = 0.5 * r2.sqrt() * (1.0 + 0.0822 * 2.0 * a * b / r2);
        if r2 == 0.0 { 0.0 } else { m }
    })
}

/// `x / d` in every lane, as a product where `d` is a power of two with a normal reciprocal:
/// then `1/d` is exact and `x · (1/d)` is the same real number as `x / d`, rounded the same
/// way. The weave's yarn widths (1 by default) and its repeats (2 for plain weave, 4 for
/// 2/2 twill) usually are.
#[inline(always)]
fn div_by<const N: usize>(x: [f32; N], d: f32) -> [f32; N] {
    let r = 1.0 / d;
    if d.is_normal() && r.is_normal() && d.to_bits() & 0x007f_ffff == 0 {
        each(|i| x[i] * r)
    } else {
        each(|i| x[i] / d)
    }
}

/// [`floor_rounded`] where `ROUND` (the copies compiled with SSE4.1), else [`floor`]: the same
/// numbers either way. A function, not a closure, which LLVM may leave out of line without its
/// caller's target features.
#[inline(always)]
fn floor_as<const ROUND: bool, const N: usize>(x: [f32; N]) -> [f32; N] {
    if ROUND { floor_rounded(x) } else { floor(x) }
}

/// [`super::mdf::Lobe::norm`] of each lane's exponents.
#[inline(always)]
fn norm<const N: usize>(ex: [f32; N], ey: [f32; N]) -> [f32; N] {
    each(|i| super::mdf::Lobe { ex: ex[i], ey: ey[i] }.norm())
}

/// [`super::brdf::pow5`].
#[inline(always)]
fn pow5(x: f32) -> f32 {
    let x2 = x * x;
    x2 * x2 * x
}

/// [`super::noise::uniform`] in lanes (its hash is integer arithmetic: exact in lanes by
/// nature), of the low 32 bits of the index and the extra key.
#[inline(always)]
fn uniform<const N: usize>(warp: [bool; N], index: [u32; N], seed: u32, extra: [u32; N]) -> [f32; N] {
    each(|i| super::noise::uniform_bits(warp[i], index[i], seed, extra[i]))
}

/// The low 32 bits of `x as i64` for integer-valued `x` (`floor`'s), as SIMD converts them:
/// through `i32` when every lane fits (`x as i64` is the same integer then), else lane by lane.
///
/// The test is an `all`: as `contains(&false)`, once the slub's knot came from `roundps`
/// ([`floor_rounded`]), LLVM converted its 32 lanes one by one (`cvttss2si`), and the
/// fabric's points took 20.28 M instructions a frame, not 17.87 M.
#[inline(always)]
fn low_bits<const N: usize>(x: [f32; N]) -> [u32; N] {
    let fits: [bool; N] = each(|i| x[i].abs() < 2_147_483_648.0);
    if !all(fits) {
        each(|i| x[i] as i64 as u32)
    } else {
        each(|i| trunc_small(x[i]) as u32)
    }
}

/// Below this magnitude a cell index and its remainder by a repeat's side are exact in `f32`
/// arithmetic (products of integers below 2^24).
const SMALL_CELL: f32 = 8_388_608.0;

/// The weave lookup of [`super::weave::classify`], `pattern.warp_up(fi as i64, fj as i64)`,
/// with the low 32 bits of `fi as i64` and `fj as i64` (all the noise hash reads), for the
/// integer-valued `fi`, `fj` of [`floor`].
///
/// SIMD has no integer division, and `rem_euclid`'s two per pixel cost more than the rest of
/// the lookup. So where every lane is below 2^23 (every cell of any sane UV layout) the
/// remainder is taken in floats: `x − m·trunc(x/m)` is exact (integers below 2^24), and since
/// the division rounds monotonically the quotient is at most one too far from zero, which
/// leaves the remainder in (−m, m): one `+ m` where it is negative puts it in [0, m), the
/// same integer `rem_euclid` gives. Otherwise every lane takes the scalar path.
#[inline(always)]
fn lookup<const N: usize>(p: &super::weave::Pattern, fi: [f32; N], fj: [f32; N]) -> ([bool; N], [u32; N], [u32; N]) {
    let small: [bool; N] = each(|i| (fi[i].abs() < SMALL_CELL) & (fj[i].abs() < SMALL_CELL));
    let sides_small = p.w < (1 << 20) && p.h < (1 << 20);
    if small.contains(&false) || !sides_small {
        let (end, pick): ([i64; N], [i64; N]) = (each(|i| fi[i] as i64), each(|i| fj[i] as i64));
        return (
            each(|i| p.warp_up(end[i], pick[i])),
            each(|i| end[i] as u32),
            each(|i| pick[i] as u32),
        );
    }
    let wrap = |x: [f32; N], m: usize| -> [i32; N] {
        let m = m as f32;
        let q = div_by(x, m);
        each(|i| {
            let r = x[i] - m * trunc_small(q[i]) as f32;
            trunc_small(if r < 0.0 { r + m } else { r })
        })
    };
    let (i, j) = (wrap(fi, p.w), wrap(fj, p.h));
    // A repeat of up to 32 cells (plain weave, twills, satins) as the bits of one word: a
    // variable shift a lane, where the table is a load a lane with its bounds check; its cell
    // index (below 32) in 32-bit lanes, where `usize` ones take twice the registers.
    let up = if p.warp_up.len() <= 32 {
        let bits = p.warp_up.iter().rev().fold(0u32, |b, &up| b << 1 | up as u32);
        let w = p.w as u32;
        each(|k| bits.wrapping_shr(j[k] as u32 * w + i[k] as u32) & 1 != 0)
    } else {
        each(|k| p.warp_up[j[k] as usize * p.w + i[k] as usize])
    };
    (
        up,
        each(|k| trunc_small(fi[k]) as u32),
        each(|k| trunc_small(fj[k]) as u32),
    )
}

impl Model {
    /// [`Model::points`] as a call of its own, compiled for `isa` ([`crate::math::simd`]).
    ///
    /// A shader's batch measured faster calling the model's stages as calls of their own than
    /// with the whole model inlined into it, in either instruction set: each stage's lanes
    /// then fit the registers with fewer spills. At 1 thread, AVX2: fabric 40.2 → 36.9 ms
    /// per frame, aniso 38.4 → 36.6; baseline: fabric 47.3 → 46.0, aniso 41.6 → 40.8. (The
    /// BRDF stage is now inlined into the shader's call per light, which holds less than a
    /// whole batch does: `shade::fabric`'s `light_in`.)
    #[inline]
    pub fn points_in<const N: usize>(
        &self,
        isa: Isa,
        u: &[f32; N],
        v: &[f32; N],
        cells: [f32; N],
        full: bool,
    ) -> Points<N> {
        #[cfg(target_arch = "x86_64")]
        if isa.avx512() {
            // SAFETY: an `Isa` says AVX-512 only where the CPU has it (`math::simd`).
            return unsafe { self.points_avx512(u, v, cells, full) };
        }
        #[cfg(target_arch = "x86_64")]
        if isa.avx2() {
            // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
            return unsafe { self.points_avx2(u, v, cells, full) };
        }
        let _ = isa;
        self.points_call(u, v, cells, full)
    }

    #[inline(never)]
    fn points_call<const N: usize>(&self, u: &[f32; N], v: &[f32; N], cells: [f32; N], full: bool) -> Points<N> {
        self.points_with::<N, false>(u, v, cells, full)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    #[inline(never)]
    fn points_avx2<const N: usize>(&self, u: &[f32; N], v: &[f32; N], cells: [f32; N], full: bool) -> Points<N> {
        self.points_with::<N, true>(u, v, cells, full)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512bw,avx512dq,avx512vl,avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    #[inline(never)]
    fn points_avx512<const N: usize>(&self, u: &[f32; N], v: &[f32; N], cells: [f32; N], full: bool) -> Points<N> {
        self.points_with::<N, true>(u, v, cells, full)
    }

    /// [`Model::point`] for `N` points.
    #[inline(always)]
    pub fn points<const N: usize>(&self, u: [f32; N], v: [f32; N], cells: [f32; N], full: bool) -> Points<N> {
        self.points_with::<N, false>(&u, &v, cells, full)
    }

    /// [`Model::points`], its floors taken as `ROUND` says: [`floor_rounded`] in the copies
    /// compiled with SSE4.1, [`floor`] in the others (the same numbers). One `roundps` a
    /// register for each of the four floors took the fabric's points from 20.08 M to 17.87 M
    /// instructions a frame and aniso's from 8.85 M to 7.81 M (one light, 1 thread).
    #[inline(always)]
    fn points_with<const N: usize, const ROUND: bool>(
        &self,
        u: &[f32; N],
        v: &[f32; N],
        cells: [f32; N],
        full: bool,
    ) -> Points<N> {
        // weave::classify
        let g = &self.grid;
        let big_u: [f32; N] = each(|i| u[i] * g.ends);
        let big_v: [f32; N] = each(|i| v[i] * g.picks);
        let (fi, fj) = (floor_as::<ROUND, N>(big_u), floor_as::<ROUND, N>(big_v));
        let sigma_u: [f32; N] = div_by(each(|i| 2.0 * (big_u[i] - fi[i]) - 1.0), g.w_warp);
        let sigma_v: [f32; N] = div_by(each(|i| 2.0 * (big_v[i] - fj[i]) - 1.0), g.w_weft);
        let (warp_top, end, pick) = lookup(&self.pattern, fi, fj);
        let finite: [bool; N] = each(|i| is_finite(big_u[i]) & is_finite(big_v[i]));
        let on_warp: [bool; N] = each(|i| sigma_u[i].abs() <= 1.0);
        let on_weft: [bool; N] = each(|i| sigma_v[i].abs() <= 1.0);
        let warp: [bool; N] = each(|i| finite[i] && on_warp[i] && (warp_top[i] || !on_weft[i]));
        let gap: [bool; N] = each(|i| !(warp[i] || finite[i] && on_weft[i]));

        // filter::Band::at: the far-field weight here, which both modes read, and the twist's
        // and the curvature's fading below, which only the full method reads (`full` is a
        // value, not a type, so LLVM kept them in `aniso`'s copy: two fades a batch).
        let mix = if self.filter {
            // `each`, not `array::map`, whose closure LLVM left out of line, compiled without
            // the AVX2 of the copy that calls it.
            let far = fade(cells, 0.35, 0.7);
            each(|i| 1.0 - far[i])
        } else {
            [0.0; N]
        };

        // mdf::yarn_lobe
        let (lx, ly) = (self.lobe.ex, self.lobe.ey);
        let base_ex = each(|i| if warp[i] { ly } else { lx });
        let base_ey = each(|i| if warp[i] { lx } else { ly });
        let yarn_color = V3::select(warp, V3::splat(self.warp_color), V3::splat(self.weft_color));
        let gap_color = V3::splat(self.gap_albedo);
        if !full {
            // Every lane's lobe is the weft's or the warp's turned, whose norms are one
            // number: `(ex + 1)·(ey + 1)` is a product of the same two factors.
            return Points {
                warp,
                gap,
                ex: base_ex,
                ey: base_ey,
                norm: [self.lobe.norm(); N],
                d: ([0.0; N], [0.0; N]),
                ao: [1.0; N],
                color: V3::select(gap, gap_color, yarn_color),
                mix,
            };
        }

        let (twist, curvature) = if self.filter {
            let n_s = self.shape.n_s.max(1.0);
            (fade(each(|i| cells[i] * n_s), 0.25, 0.5), fade(cells, 0.25, 0.5))
        } else {
            ([1.0; N], [1.0; N])
        };

        // deform::deformation with the band's fading, then deform::clamp
        let sh = &self.shape;
        let c_y: [f32; N] = each(|i| sh.c_y * curvature[i]);
        let c_f: [f32; N] = each(|i| sh.c_f * twist[i]);
        // A lane's twist runs along its own yarn: the warp's in d1, the weft's in d0. With the
        // position selected first, a lane takes one twist (a floor), not both yarns'.
        let (pl, s_f) = (sh.paper_literal, sh.s_f);
        let along_u: [f32; N] = each(|i| big_u[i] - s_f * if pl { sigma_u[i] } else { sigma_v[i] });
        let along_v: [f32; N] = each(|i| big_v[i] - s_f * if pl { sigma_v[i] } else { sigma_u[i] });
        let x: [f32; N] = each(|i| sh.n_s * if warp[i] { along_v[i] } else { along_u[i] });
        let fx = floor_as::<ROUND, N>(x);
        let twisted: [f32; N] = each(|i| c_f[i] * (2.0 * (x[i] - fx[i]) - 1.0));
        let d0: [f32; N] = each(|i| if warp[i] { c_y[i] * sigma_u[i] } else { twisted[i] });
        let d1: [f32; N] = each(|i| if warp[i] { twisted[i] } else { c_y[i] * sigma_v[i] });
        let len: [f32; N] = each(|i| (d0[i] * d0[i] + d1[i] * d1[i]).sqrt());
        let long: [bool; N] = each(|i| len[i] > 0.99);
        // Most shapes never reach the clamp (`c_y`, `c_f` below 0.7): no division then. A lane
        // the clamp leaves alone keeps its `d`, whose length, Fig. 6's `|d|`, is then `len`
        // itself: the same square root of the same sum, not taken twice.
        let (d0, d1, d_len) = if long.contains(&true) {
            let k: [f32; N] = each(|i| 0.99 / len[i]);
            let (c0, c1) = (each(|i| d0[i] * k[i]), each(|i| d1[i] * k[i]));
            let clamped_len: [f32; N] = each(|i| (c0[i] * c0[i] + c1[i] * c1[i]).sqrt());
            (
                select(long, c0, d0),
                select(long, c1, d1),
                select(long, clamped_len, len),
            )
        } else {
            (d0, d1, len)
        };

        // The variance the fading removed, moved into the lobe (filter::widen_lobe). Close up
        // nothing is faded (`twist`, `curvature` 1: `c_f`, `c_y` are the shape's own), so
        // nothing is removed: every variance is 0, each lane's lobe is the weft's or the
        // warp's, and the faded mean deformation is the full one. A batch wholly so (a quarter
        // of the bench scene's) takes those numbers, not five divisions and a root a lane.
        let (cy, cf) = (sh.c_y, sh.c_f);
        let (inv_x, inv_y) = (1.0 / (lx + 2.0), 1.0 / (ly + 2.0));
        let full_mean = mean_abs_deformation([cf], [cy])[0];
        let [wx, wy] = widen([inv_x, inv_y], [0.0; 2]);
        let curvature_unfaded = all(each::<bool, N>(|i| curvature[i] == 1.0));
        let (ex, ey, faded_mean) = if curvature_unfaded && all(each::<bool, N>(|i| twist[i] == 1.0)) {
            (
                select(warp, [wy; N], [wx; N]),
                select(warp, [wx; N], [wy; N]),
                [full_mean; N],
            )
        } else if curvature_unfaded {
            // The twist fades first (at 1/N_s of the cells the curvature does): in most of the
            // band's batches (three in five of the bench scene's) only the twist has faded. The
            // curvature's variance is then `(c_y² − c_y²)/3 = +0` in every lane, which leaves
            // its exponent the one `widen` gives at 0: `wy`, in ex for the warp and in ey for
            // the weft, where the twist's widened one goes in the other. Two divisions a lane
            // fewer, the same numbers.
            let var_twist: [f32; N] = each(|i| (cf * cf - c_f[i] * c_f[i]) / 3.0);
            let twisted = widen([inv_x; N], var_twist);
            (
                select(warp, [wy; N], twisted),
                select(warp, twisted, [wy; N]),
                mean_abs_deformation(c_f, c_y),
            )
        } else {
            let var_twist: [f32; N] = each(|i| (cf * cf - c_f[i] * c_f[i]) / 3.0);
            let var_curv: [f32; N] = each(|i| (cy * cy - c_y[i] * c_y[i]) / 3.0);
            let vx = select(warp, var_curv, var_twist);
            let vy = select(warp, var_twist, var_curv);
            // widen's inner reciprocal, `1 / (e + 2)`, is of the weft's or the warp's
            // exponent: two numbers, not a division a lane.
            let ex = widen(select(warp, [inv_y; N], [inv_x; N]), vx);
            let ey = widen(select(warp, [inv_x; N], [inv_y; N]), vy);
            (ex, ey, mean_abs_deformation(c_f, c_y))
        };

        // Fig. 6, keeping the mean occlusion of the full deformation when it is faded.
        let ao = if self.ao {
            each(|i| {
                let lost = full_mean - faded_mean[i];
                let occl = (1.0 - d_len[i]).max(0.0);
                (occl - lost).max(0.0)
            })
        } else {
            [1.0; N]
        };

        // noise::factor, then its fading with the band. The keys `1 + k` and `2 + k` of the
        // slub's knots are i64 sums, whose low 32 bits are those of k plus 1 and 2.
        let index: [u32; N] = each(|i| if warp[i] { end[i] } else { pick[i] });
        // The grain's key (extra 0) is one of two numbers: taken once, not hashed a lane at a time.
        let (weft_key, warp_key) = (
            super::noise::key(false, self.seed, 0),
            super::noise::key(true, self.seed, 0),
        );
        let grain: [f32; N] = each(|i| super::noise::keyed(index[i], if warp[i] { warp_key } else { weft_key }));
        let mut f: [f32; N] = each(|i| 1.0 + self.noise * (grain[i] - 0.5));
        if self.slub > 0.0 {
            let along = select(warp, big_v, big_u);
            let t: [f32; N] = each(|i| along[i] * self.slub_freq);
            let k = floor_as::<ROUND, N>(t);
            let s: [f32; N] = each(|i| {
                let s = t[i] - k[i];
                s * s * (3.0 - 2.0 * s)
            });
            let knot = low_bits(k);
            let a = uniform(warp, index, self.seed, each(|i| knot[i].wrapping_add(1)));
            let b = uniform(warp, index, self.seed, each(|i| knot[i].wrapping_add(2)));
            f = each(|i| f[i] * (1.0 + self.slub * (a[i] + (b[i] - a[i]) * s[i] - 0.5)));
        }
        let noise: [f32; N] = each(|i| 1.0 + (f[i] - 1.0) * (1.0 - mix[i]));
        let zero = [0.0; N];
        let (ex, ey) = (select(gap, base_ex, ex), select(gap, base_ey, ey));
        Points {
            warp,
            gap,
            ex,
            ey,
            norm: norm(ex, ey),
            d: (select(gap, zero, d0), select(gap, zero, d1)),
            ao: select(gap, [1.0; N], ao),
            color: V3::select(gap, gap_color, yarn_color.scale(noise)),
            mix,
        }
    }

    /// [`Model::brdf`] for `N` points: the near field, mixed with the far field where the
    /// band asks for it (`full`: the proposed method's far field, else `aniso`'s).
    #[inline(always)]
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(mix <= 0)` is Model::brdf's test, NaN included
    pub fn brdf_lanes<const N: usize>(&self, p: &Points<N>, k1: V3<N>, k2: V3<N>, full: bool) -> V3<N> {
        // The half vector, which the near field and both far-field lobes read.
        let h = (k1 + k2).normalize_or_zero();
        let mixing: [bool; N] = each(|i| !(p.mix[i] <= 0.0));
        if !mixing.contains(&true) {
            return self.brdf_near(p, k1, k2, h, None);
        }
        // The far field's lobes are undeformed: each raises the same base, the z of the half
        // vector itself, to its own exponent, so that base's log2 (half of `pow`) is taken
        // once for both, and for the near field's lobe where it is undeformed too (every lane
        // of `aniso`).
        let far = log2_lanes(specular_base(yarn_lit(k1.z, k2.z), hz_of(h.x, h.y)));
        let near = self.brdf_near(p, k1, k2, h, Some(&far));
        let m = p.mix;
        let mixed = near.scale(each(|i| 1.0 - m[i])) + self.far_lanes(k1, k2, h, full, &far).scale(m);
        V3::select(mixing, mixed, near)
    }

    /// `Model::far`: the area-weighted warp, weft and gap BRDFs, each lobe widened by all of
    /// its deformation's variance, with the mean occlusion, summed in that order.
    ///
    /// The two lobes' terms written out, each [`Self::far_lobe`] inlined, so that LLVM shares
    /// what they read of the directions alone (`hz`, Fresnel, the denominator, the diffuse
    /// term): a loop over the two kept them apart, 224 more of a mixing batch's 1,433
    /// instructions a light. The half vector `h` and its base's `log` come from
    /// [`Self::brdf_lanes`], made once for the near field and both lobes: LLVM did not share
    /// them across those calls. A closure called twice was left out of
    /// line, where it was compiled without the AVX2 of the batch that calls it (69 M
    /// instructions of a fabric frame at SSE width).
    #[inline(always)]
    fn far_lanes<const N: usize>(&self, k1: V3<N>, k2: V3<N>, h: V3<N>, full: bool, log: &Log2<N>) -> V3<N> {
        let FarField { warp, weft, ao } = self.far_field(full);
        let [fw, ff, fg] = self.fractions;
        let warp = self
            .far_lobe(true, warp, self.warp_color, ao, [k1, k2, h], log)
            .scale([fw; N]);
        let weft = self
            .far_lobe(false, weft, self.weft_color, ao, [k1, k2, h], log)
            .scale([ff; N]);
        // The gap's term is `brdf_near`'s for gap lanes, Lambert, without the yarn's
        // specular that `brdf_near` would compute for every lane and then drop.
        let gap_lit: [bool; N] = each(|i| k1.z[i] > 0.0 && k2.z[i] > 0.0);
        let lambert = V3::splat(self.gap_albedo).scale([1.0 / PI; N]);
        let gap = V3::select(gap_lit, lambert, V3::splat(glam::Vec3::ZERO)).scale([fg; N]);
        warp + weft + gap
    }

    /// One yarn's term of [`Self::far_lanes`]: its widened lobe, undeformed, in every lane,
    /// for the light, view and half vectors `[k1, k2, h]`, with `log` the log2 of its
    /// specular base ([`Self::brdf_lanes`]).
    #[inline(always)]
    fn far_lobe<const N: usize>(
        &self,
        warp: bool,
        lobe: super::mdf::Lobe,
        color: glam::Vec3,
        ao: f32,
        [k1, k2, h]: [V3<N>; 3],
        log: &Log2<N>,
    ) -> V3<N> {
        let p = Points {
            warp: [warp; N],
            gap: [false; N],
            ex: [lobe.ex; N],
            ey: [lobe.ey; N],
            norm: [lobe.norm(); N],
            d: ([0.0; N], [0.0; N]),
            ao: [ao; N],
            color: V3::splat(color),
            mix: [0.0; N],
        };
        self.brdf_near(&p, k1, k2, h, Some(log))
    }

    /// [`Model::brdf`]'s near field for `N` points, with `h` the half vector of `k1` and `k2`
    /// (`(k1 + k2).normalize_or_zero()`). `far` is the log2 of the far field's specular base
    /// ([`Self::brdf_lanes`]), which is this lobe's too where every lane is undeformed.
    #[inline(always)]
    pub fn brdf_near<const N: usize>(
        &self,
        p: &Points<N>,
        k1: V3<N>,
        k2: V3<N>,
        h: V3<N>,
        far: Option<&Log2<N>>,
    ) -> V3<N> {
        let (n1, n2) = (k1.z, k2.z);
        let yarn_lit = yarn_lit(n1, n2);
        let r_s = self.r_s;

        // brdf::specular: D at the preimage of h (eq. 4), Schlick's Fresnel, AS's denominator.
        let k1h = k1.dot(h);
        let kh: [f32; N] = each(|i| k1h[i].max(1e-8));
        let (d0, d1) = p.d;
        // deform::inverse. Undeformed (`d = 0`: every lane of `aniso`, the far field's lobes,
        // a batch of gaps) it is the identity up to the sign of a zero: `s = |w|²/√|w|²` is
        // finite (h is finite, |h| ≤ 1), so `(1 − s)·d` is a signed zero. Only the squares of
        // `hx`, `hy` are read below, so skipping it gives the same bits, without its division
        // and square root. Tested with `all`, not `contains`, whose early exit LLVM made a
        // packing of the 32 lanes into bytes (aniso's frame 0.6–1.5 M instructions more).
        let undeformed = all(each::<bool, N>(|i| (d0[i] == 0.0) & (d1[i] == 0.0)));
        let (hx, hy) = if undeformed {
            (h.x, h.y)
        } else {
            // Two arrays written by one loop: an array of pairs, split after, made LLVM
            // interleave and de-interleave the lanes.
            let (mut hx, mut hy) = ([0.0; N], [0.0; N]);
            for i in 0..N {
                let (px, py) = (h.x[i], h.y[i]);
                let w = (px - d0[i], py - d1[i]);
                let ww = w.0 * w.0 + w.1 * w.1;
                let dw = d0[i] * w.0 + d1[i] * w.1;
                let c = 1.0 - (d0[i] * d0[i] + d1[i] * d1[i]);
                let s = ww / (-dw + (dw * dw + ww * c).sqrt());
                let s = if ww > 0.0 { s } else { 0.0 };
                (hx[i], hy[i]) = (px - (1.0 - s) * d0[i], py - (1.0 - s) * d1[i]);
            }
            (hx, hy)
        };
        let hz = hz_of(hx, hy);
        // mdf::Lobe::d
        let (ex, ey) = (p.ex, p.ey);
        let r2: [f32; N] = each(|i| hx[i] * hx[i] + hy[i] * hy[i]);
        let exponent: [f32; N] = each(|i| {
            let e = (ex[i] * hx[i] * hx[i] + ey[i] * hy[i] * hy[i]) / r2[i];
            if r2[i] > 0.0 { e } else { ex[i] }
        });
        // Lanes that take no specular raise ½ to 1.5: pow's fast path, never used. With the
        // log2 of the far field's base, a lit gap lane raises its `hz` instead, also unused.
        let specular: [bool; N] = each(|i| yarn_lit[i] && !p.gap[i]);
        let exponent = select(specular, exponent, [1.5; N]);
        let pw = match far {
            Some(log) if undeformed => pow_of_log2(specular_base(yarn_lit, hz), log, exponent),
            // `pow` from its halves in this order, not `pow_lanes_inline`, which takes the
            // exponent's bits first: so scheduled, the fabric's light took about 2 M
            // instructions more a frame.
            _ => {
                let base = specular_base(specular, hz);
                pow_of_log2(base, &log2_lanes(base), exponent)
            }
        };
        let spec: [f32; N] = each(|i| {
            let norm = p.norm[i];
            let fresnel = r_s + (1.0 - r_s) * pow5(1.0 - kh[i]);
            norm * pw[i] * fresnel / (4.0 * kh[i] * n1[i].max(n2[i]))
        });
        // brdf::diffuse, then brdf::eval
        let diffuse: [f32; N] = each(|i| {
            28.0 / (23.0 * PI) * (1.0 - r_s) * (1.0 - pow5(1.0 - 0.5 * n1[i])) * (1.0 - pow5(1.0 - 0.5 * n2[i]))
        });
        let yarn = (p.color.scale(diffuse) + V3::new(spec, spec, spec)).scale(p.ao);
        // Model::eval's gap: Lambert. Model::eval tests the gap's horizon one way and
        // brdf::eval the yarn's the other; they differ only for NaN, and are kept apart so
        // that even NaN agrees. Tested here, at its one use: made at the top, its mask lived
        // through `pow` (0.1–0.5 M instructions a frame).
        let gap_lit: [bool; N] = each(|i| n1[i] > 0.0 && n2[i] > 0.0);
        let gap = p.color.scale([1.0 / PI; N]);
        let zero = V3::splat(glam::Vec3::ZERO);
        V3::select(p.gap, V3::select(gap_lit, gap, zero), V3::select(yarn_lit, yarn, zero))
    }
}

/// Where a lane's light and view are both above the yarn (`brdf::eval`'s horizon test).
#[inline(always)]
fn yarn_lit<const N: usize>(n1: [f32; N], n2: [f32; N]) -> [bool; N] {
    each(|i| !(n1[i] <= 0.0 || n2[i] <= 0.0))
}

/// The `z` of the half vector's preimage `(hx, hy)` under eq. 4, on the unit hemisphere.
#[inline(always)]
fn hz_of<const N: usize>(hx: [f32; N], hy: [f32; N]) -> [f32; N] {
    each(|i| (1.0 - hx[i] * hx[i] - hy[i] * hy[i]).max(0.0).sqrt())
}

/// What `brdf::specular` raises to the lobe's exponent in the lanes `specular`, and ½ in the
/// others.
#[inline(always)]
fn specular_base<const N: usize>(specular: [bool; N], hz: [f32; N]) -> [f32; N] {
    select(specular, each(|i| hz[i].max(1e-8)), [0.5; N])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fabric::weave::Pattern;
    use crate::math::xorshift::XorShift32;

    /// The float remainder of [`lookup`] is `rem_euclid`: cells of every sign and magnitude,
    /// most near multiples of the repeat (where a rounded quotient is one off) and near 2^23,
    /// in batches mixing both, and any batch with a lane past it on the scalar path; repeats
    /// of a power-of-two side and not, in a word of bits and past one.
    #[test]
    fn lookup_is_the_scalar_lookup() {
        let mut rng = XorShift32(0x0bad_5eed);
        let patterns = [
            Pattern::plain(),
            Pattern::twill(2, 1, 1),
            Pattern::kang(Some(3), 2, 1),
            Pattern::kang(Some(4), 3, 2),
            Pattern::kang(None, 1, 1),
            // 36 and 49 cells: past the one-word table.
            Pattern::twill(4, 2, 1),
            Pattern::satin(7, 3),
        ];
        let cell = |rng: &mut XorShift32, m: usize| -> f32 {
            let bits = rng.bits();
            let x = match bits % 5 {
                0 => (bits >> 3) as i32 as f32,
                1 => (rng.bits() % 16_777_216) as f32 - 8_388_608.0,
                2 => ((rng.bits() % 100_000) as f32 - 50_000.0) * m as f32 + (bits >> 8 & 3) as f32 - 1.0,
                3 => ((rng.bits() % 2_000) as f32 - 1_000.0) * 4096.0 * m as f32 - 1.0,
                _ => (rng.bits() % 200) as f32 - 100.0,
            };
            if bits % 997 == 0 { f32::NAN } else { x }
        };
        for p in &patterns {
            for _ in 0..20_000 {
                let fi: [f32; 8] = each(|_| cell(&mut rng, p.w));
                let fj: [f32; 8] = each(|_| cell(&mut rng, p.h));
                let (up, end, pick) = lookup(p, fi, fj);
                for k in 0..8 {
                    let (e, q) = (fi[k] as i64, fj[k] as i64);
                    assert_eq!(up[k], p.warp_up(e, q), "warp_up({}, {}) of {p:?}", fi[k], fj[k]);
                    assert_eq!((end[k], pick[k]), (e as u32, q as u32), "{} {}", fi[k], fj[k]);
                }
            }
        }
    }
}
