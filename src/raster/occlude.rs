//! Whole-triangle occlusion: a triangle that cannot pass the LESS test at any pixel of its
//! walk is skipped before the walk starts.
//!
//! On the bench scene most of a tile's triangles are hidden when they arrive: the sphere is
//! drawn after the cloth that lies over it, and the cloth's folds after the cloth in front of
//! them. Of a Gouraud frame's 59k walks, 41k shaded nothing and 36k were behind every depth
//! already in their bounding box. Such a walk still paid its set-up, a mask test for each quad
//! it visited and a depth for each quad it covered.
//!
//! The test is exact, so no image changes: a triangle is skipped only if its depth at every
//! pixel it covers is provably at or behind the depth buffer there, so that the walk would
//! have written nothing. Two steps decide it:
//!
//! * [`depth_floor`]: a lower bound on the depth the rasterizer computes at any covered pixel
//!   (`fragment::lane_depths`, in floats, rounding included), from the vertex depths alone;
//! * [`at_most`]: whether every depth in the buffer over the walk's pixels is at or below that
//!   floor, read straight from the buffer, so nothing has to be kept up to date as triangles
//!   are drawn (a hierarchical depth buffer would have to be). A row at a time, four depths an
//!   instruction (eight with AVX2), with an answer at the first row that holds a nearer depth
//!   (with AVX2, up to 16 wide, after every row: see `avx2::at_most`).
//!
//! On that frame the test skips 35k of the 59k walks, at about 100 instructions a walk; the
//! tile stage went from 101.0 M to 78.4 M instructions (callgrind, 1 thread). The naive
//! oracle has no such test, and the tiled images equal its images.

use super::fragment::Target;
use super::setup::Triangle;
use crate::math::simd::Isa;

/// Below this smallest vertex depth the floor is 0 (see [`depth_floor`]'s proof: the products
/// may then be subnormal, and their absolute rounding error is not covered by the margin).
const TINY: f32 = 1.0 / (1u128 << 100) as f32;

/// The floor's relative margin below the smallest vertex depth, `32u` for the unit roundoff
/// `u = 2^-24`: exact in f32.
const MARGIN: f32 = 1.0 - 32.0 * (f32::EPSILON / 2.0);

/// A number at or below the depth `fragment::lane_depths` gives `tri` at any pixel it covers,
/// or −∞ where no bound is claimed (a vertex depth negative, infinite or NaN).
///
/// Why it holds, for vertex depths `z_j ≥ 0` with smallest `m`, and `u = 2^-24`. At a covered
/// pixel the edge values are integers `E_j ≥ 0` (the fill-rule bias only removes pixels) whose
/// sum is the triangle's integer area `A ≥ 1`. The rasterizer computes
/// `b_j = fl(fl(E_j) · fl(1 / fl(A)))` and `z = fl(fl(b_0 z_0 + b_1 z_1) + b_2 z_2)` with each
/// product rounded. Every operand is non-negative, so every rounding is relative, at most `u`,
/// except that a product may fall below the normal range and lose up to `η = 2^-150` more.
/// Then `Σ b_j ≥ (1 − u)³ / (1 + u) − 3η` and
///
/// ```text
/// z ≥ (1 − u)² · ((1 − u) · m · Σ b_j − 3η) ≥ m · (1 − 8u) − 3η.
/// ```
///
/// The floor is `fl(m · (1 − 32u)) ≤ m · (1 − 31u)`, below that bound by `23u · m ≥ 3η`
/// once `m ≥ 2^-100`. For a smaller `m` the floor is 0, and `z`, a sum of non-negative
/// products, is at least 0 (IEEE `−0 ≥ 0` too).
#[inline(always)]
pub fn depth_floor(tri: &Triangle) -> f32 {
    let [a, b, c] = tri.z;
    // False for NaN as well.
    let bounded = |z: f32| (0.0..=f32::MAX).contains(&z);
    if !(bounded(a) & bounded(b) & bounded(c)) {
        return f32::NEG_INFINITY;
    }
    // No NaN is left, so the plain `<` minimum (`minss`) is `f32::min`.
    let min = |p: f32, q: f32| if p < q { p } else { q };
    let m = min(min(a, b), c);
    if m < TINY { 0.0 } else { m * MARGIN }
}

/// Whether every depth in `target` over the rows `y0..=y1` and the columns `x0..=x1 | 1`
/// (`x0` even, both inside the target's window) is at most `floor`; the answer comes as soon as
/// a row holds a depth beyond it, which for a visible triangle is usually the first (with
/// AVX2, a walk up to 16 wide reads all its rows first).
///
/// Each row is read four depths at a time and then two (rows are padded so that both fit);
/// with AVX2, eight at a time and a masked tail.
/// The depths are never NaN, so `>` decides.
#[inline(always)]
pub fn at_most(isa: Isa, target: &Target<'_>, [x0, y0, x1, y1]: [i32; 4], floor: f32) -> bool {
    debug_assert!(x0 % 2 == 0 && y0 <= y1 && x0 <= x1);
    let n = ((x1 | 1) - x0 + 1) as usize;
    let rows = (y1 - y0 + 1) as usize;
    let start = target.index(x0, y0);
    #[cfg(target_arch = "x86_64")]
    if isa.avx2() {
        // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
        return unsafe { avx2::at_most(target.depth, start, target.stride, [n, rows], floor) };
    }
    let _ = isa;
    imp::at_most(target.depth, start, target.stride, [n, rows], floor)
}

/// Whether no pixel of `tri` in `bounds` (`[x0, y0, x1, y1]` as the walk takes it: `x0` even,
/// inclusive, inside the window) can pass the LESS test against `target`: its
/// [`depth_floor`] is at or behind every depth there, which are never NaN (a NaN never passes
/// the test that writes them, and the clear is +∞).
#[inline(always)]
pub fn hidden(isa: Isa, tri: &Triangle, target: &Target<'_>, bounds: [i32; 4]) -> bool {
    let floor = depth_floor(tri);
    floor > f32::NEG_INFINITY && at_most(isa, target, bounds, floor)
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod imp {
    use core::arch::x86_64::{
        _mm_castsi128_ps, _mm_cmpgt_ps, _mm_loadl_epi64, _mm_loadu_ps, _mm_max_ps, _mm_movemask_ps, _mm_set1_ps,
        _mm_unpacklo_epi64,
    };

    /// [`super::at_most`] over `rows` rows of `n` depths (even) from `depth[start]`, `stride`
    /// apart: `maxps` four at a time, one `cmpgtps` and `movmskps` per row.
    #[inline(always)]
    pub fn at_most(depth: &[f32], start: usize, stride: usize, [n, rows]: [usize; 2], floor: f32) -> bool {
        assert!(n % 2 == 0 && rows >= 1 && start + (rows - 1) * stride + n <= depth.len());
        // SAFETY: SSE2 is enabled for the whole build. Row `r` is `depth[start + r·stride..][..n]`,
        // inside `depth` by the assertion; each load reads 16 or (the last two) 8 bytes of it.
        // The row pointer steps past the last row unread, with `wrapping_add`, which may leave
        // the buffer.
        unsafe {
            let (f, mut row) = (_mm_set1_ps(floor), depth.as_ptr().add(start));
            let mut v = f;
            for _ in 0..rows {
                for c in 0..n / 4 {
                    v = _mm_max_ps(v, _mm_loadu_ps(row.add(4 * c)));
                }
                if n % 4 != 0 {
                    let pair = _mm_loadl_epi64(row.add(n - 2).cast());
                    v = _mm_max_ps(v, _mm_castsi128_ps(_mm_unpacklo_epi64(pair, pair)));
                }
                if _mm_movemask_ps(_mm_cmpgt_ps(v, f)) != 0 {
                    return false;
                }
                row = row.wrapping_add(stride);
            }
            true
        }
    }
}

/// [`imp::at_most`] eight depths an instruction: a row of a walk up to 8 wide is one masked
/// load and one compare, where SSE2 takes a loop of four-wide loads and a pair. The lanes past
/// `n` are masked off in the load, which reads nothing there, and in the compare's bits.
///
/// Up to 16 wide (one load a row up to 8, two past it) the rows' compares are ORed and tested
/// once, after the last row: most walks are hidden and read every row anyway, and a test a
/// row, like the loads' loop for a triangle's width, was a branch that the bench scene's
/// triangles mispredicted.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use core::arch::x86_64::{
        __m256i, _CMP_GT_OQ, _mm256_and_ps, _mm256_castsi256_ps, _mm256_cmp_ps, _mm256_cmpgt_epi32, _mm256_loadu_ps,
        _mm256_maskload_ps, _mm256_movemask_ps, _mm256_or_ps, _mm256_set1_epi32, _mm256_set1_ps, _mm256_setr_epi32,
        _mm256_setzero_ps,
    };

    /// The first `k` lanes (`k ≤ 8`), their sign bits set: a masked load's mask.
    #[inline(always)]
    fn first_lanes(k: usize) -> __m256i {
        // SAFETY: the callers are compiled with AVX2 (`at_most`), which the CPU has.
        unsafe { _mm256_cmpgt_epi32(_mm256_set1_epi32(k as i32), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)) }
    }

    /// [`super::imp::at_most`] in AVX2; inlined into the AVX2 visibility pass.
    #[inline]
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    pub fn at_most(depth: &[f32], start: usize, stride: usize, [n, rows]: [usize; 2], floor: f32) -> bool {
        assert!(rows >= 1 && start + (rows - 1) * stride + n <= depth.len());
        let (whole, rest) = (n / 8, n % 8);
        let f = _mm256_set1_ps(floor);
        // The first `rest` lanes of the last load.
        let tail = first_lanes(rest);
        let keep = (1u32 << rest) - 1;
        // SAFETY: row `r` is `depth[start + r·stride..][..n]`, inside `depth` by the assertion;
        // each full load reads 8 depths of it, and each masked load only its lanes below `n`
        // (up to 8 wide), its lanes from 8 on below `n` (up to 16) or its last `rest`. The row
        // pointer steps past the last row unread, so it steps with `wrapping_add`, which may
        // leave the buffer.
        unsafe {
            let mut row = depth.as_ptr().add(start);
            if n <= 8 {
                // A row of a small triangle's walk is one masked load: every row is read and
                // the answer taken once, without a branch per row on its depths or on its
                // loads, which the bench scene's mix of triangle widths mispredicts.
                let live = first_lanes(n);
                let mut over = _mm256_setzero_ps();
                for _ in 0..rows {
                    over = _mm256_or_ps(over, _mm256_cmp_ps::<_CMP_GT_OQ>(_mm256_maskload_ps(row, live), f));
                    row = row.wrapping_add(stride);
                }
                return _mm256_movemask_ps(_mm256_and_ps(over, _mm256_castsi256_ps(live))) == 0;
            }
            if n <= 16 {
                // Up to 16 wide, the same with two loads a row: a whole one and a masked one.
                // Through the row loop below, with its test and branch a row, a walk of 9 to
                // 16 columns (19,048 of a bench-scene frame's 55,266 visits) took about 23
                // instructions a row, and about 5 now, reading every row.
                let live = first_lanes(n - 8);
                let (mut left, mut right) = (_mm256_setzero_ps(), _mm256_setzero_ps());
                for _ in 0..rows {
                    left = _mm256_or_ps(left, _mm256_cmp_ps::<_CMP_GT_OQ>(_mm256_loadu_ps(row), f));
                    right = _mm256_or_ps(
                        right,
                        _mm256_cmp_ps::<_CMP_GT_OQ>(_mm256_maskload_ps(row.add(8), live), f),
                    );
                    row = row.wrapping_add(stride);
                }
                let right = _mm256_and_ps(right, _mm256_castsi256_ps(live));
                return _mm256_movemask_ps(_mm256_or_ps(left, right)) == 0;
            }
            for _ in 0..rows {
                let mut over = _mm256_setzero_ps();
                for c in 0..whole {
                    over = _mm256_or_ps(over, _mm256_cmp_ps::<_CMP_GT_OQ>(_mm256_loadu_ps(row.add(8 * c)), f));
                }
                let mut beyond = _mm256_movemask_ps(over) as u32;
                if rest != 0 {
                    let last = _mm256_maskload_ps(row.add(8 * whole), tail);
                    beyond |= _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(last, f)) as u32 & keep;
                }
                if beyond != 0 {
                    return false;
                }
                row = row.wrapping_add(stride);
            }
            true
        }
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
mod imp {
    pub use super::portable::at_most;
}

/// [`imp::at_most`] one depth at a time: what other targets run, and the tests' reference
/// (`<=` is `!(>)` here: the depths are never NaN, and neither is a claimed floor).
#[cfg_attr(all(target_arch = "x86_64", target_feature = "sse2"), allow(dead_code))]
mod portable {
    #[inline(always)]
    pub fn at_most(depth: &[f32], start: usize, stride: usize, [n, rows]: [usize; 2], floor: f32) -> bool {
        (0..rows).all(|r| depth[start + r * stride..][..n].iter().all(|&d| d <= floor))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::xorshift::XorShift32;
    use crate::raster::fragment::{self, LANE_DX, LANE_DY};

    /// The floor is at or below the depth of every covered pixel of random triangles, of every
    /// size (to the guard band's 2^28 sub-pixels), with vertex depths from 0 through the
    /// subnormals to 1 and beyond, some of them equal: the bound the proof gives, checked on
    /// the rasterizer's own arithmetic. The floor also comes within `2^-17` of the smallest
    /// vertex depth, so that it rejects what it should.
    #[test]
    fn the_floor_is_below_every_covered_depth() {
        let mut rng = XorShift32(0x0cc1_0de5);
        let depths = [
            0.0f32,
            1e-45,
            1e-39,
            1e-31,
            7.9e-31,
            1e-20,
            0.25,
            0.5,
            0.999_999_9,
            1.0,
            3.0,
        ];
        let mut covered = 0u64;
        for case in 0..20_000 {
            let scale = [4i64, 64, 4096, 1 << 16, 1 << 27][case % 5];
            let r = |rng: &mut XorShift32| (rng.bits() % (2 * scale as u32)) as i64 - scale;
            let v: [[i64; 2]; 3] = core::array::from_fn(|_| [r(&mut rng), r(&mut rng)]);
            let mut tri = Triangle::for_test(v);
            let mut z = || {
                let b = rng.bits();
                if b % 3 == 0 {
                    depths[(b >> 4) as usize % depths.len()]
                } else {
                    f32::from_bits(rng.bits() % 0x3f80_0001)
                }
            };
            tri.z = [z(), z(), z()];
            let floor = depth_floor(&tri);
            let m = tri.z[0].min(tri.z[1]).min(tri.z[2]);
            assert!(
                floor <= m && (m < TINY || floor >= m * (1.0 - 1.0 / 131_072.0)),
                "case {case}"
            );
            // Quads at random points of the triangle (random convex weights of its vertices)
            // and around them, where the coverage is.
            for _ in 0..8 {
                let w: [i64; 3] = core::array::from_fn(|_| i64::from(rng.bits() % 1024));
                let total = (w[0] + w[1] + w[2]).max(1);
                let at = |k: usize| ((w[0] * v[0][k] + w[1] * v[1][k] + w[2] * v[2][k]) / total).div_euclid(256);
                let (qx, qy) = (at(0) as i32 & !1, at(1) as i32 & !1);
                let e = fragment::edges_at(&tri, qx, qy);
                let mask = fragment::coverage(&tri, &e);
                let (_, zq) = fragment::lane_depths(&tri, &fragment::lane_floats(&e));
                for l in 0..4 {
                    if mask & (1 << l) != 0 {
                        covered += 1;
                        assert!(
                            zq[l] >= floor || zq[l].is_nan(),
                            "case {case}: depth {} at ({}, {}) below the floor {floor}",
                            zq[l],
                            qx + LANE_DX[l],
                            qy + LANE_DY[l]
                        );
                    }
                }
            }
        }
        assert!(covered > 100_000, "only {covered} covered pixels tested");
    }

    /// A vertex depth that is negative, infinite or NaN claims no floor.
    #[test]
    fn odd_depths_claim_no_floor() {
        let mut tri = Triangle::for_test([[0, 0], [2560, 0], [0, 2560]]);
        for bad in [-1e-30f32, -0.5, f32::INFINITY, f32::NAN, f32::NEG_INFINITY] {
            for k in 0..3 {
                tri.z = [0.5; 3];
                tri.z[k] = bad;
                assert_eq!(depth_floor(&tri), f32::NEG_INFINITY, "z[{k}] = {bad}");
            }
        }
        tri.z = [0.5, -0.0, 0.25];
        assert_eq!(depth_floor(&tri), 0.0);
    }

    /// [`at_most`]'s answer in each instruction set this CPU has: SSE2 on any x86-64, AVX2
    /// where [`Isa::detect`] finds it, else the one-by-one test.
    fn each_isa(depth: &[f32], start: usize, stride: usize, window: [usize; 2], floor: f32) -> Vec<bool> {
        let mut got = vec![imp::at_most(depth, start, stride, window, floor)];
        #[cfg(target_arch = "x86_64")]
        if Isa::detect().avx2() {
            // SAFETY: the CPU has AVX2 (`Isa::detect`).
            got.push(unsafe { avx2::at_most(depth, start, stride, window, floor) });
        }
        got
    }

    /// The SIMD tests are the one-by-one test, on windows of every even width and height with
    /// depths at, just above and below the floor, zeros of both signs and +∞.
    #[test]
    fn at_most_is_the_depth_by_depth_test() {
        let mut rng = XorShift32(0x3a9_b00b);
        let pick = [
            0.0f32,
            -0.0,
            0.5,
            0.5f32.next_up(),
            0.5f32.next_down(),
            1.0,
            f32::INFINITY,
            1e-40,
        ];
        let (stride, mut both) = (26, [0; 2]);
        for case in 0..20_000 {
            let depth: Vec<f32> = (0..stride * 6)
                .map(|_| pick[rng.bits() as usize % pick.len()])
                .collect();
            let (n, rows) = (2 * (1 + rng.bits() as usize % 12), 1 + rng.bits() as usize % 6);
            let start = (rng.bits() as usize % (stride - n + 1)) + stride * (rng.bits() as usize % (7 - rows));
            let floor = pick[case % pick.len()];
            let want = portable::at_most(&depth, start, stride, [n, rows], floor);
            for got in each_isa(&depth, start, stride, [n, rows], floor) {
                assert_eq!(got, want, "case {case}");
            }
            both[want as usize] += 1;
        }
        assert!(both[0] > 1000 && both[1] > 1000, "{both:?}");
    }

    /// Windows whose answer turns on one or two depths just beyond the floor, all others at
    /// or below it: placed anywhere in the buffer, or in the window's last column, or in the
    /// columns just outside it on either side. A lane read past the window's width (AVX2's
    /// masked tail, SSE2's last pair) or one left out of it changes the answer.
    #[test]
    fn one_depth_beyond_the_floor_decides() {
        let mut rng = XorShift32(0x0cc1_5e7d);
        let (stride, rows_max) = (40, 6);
        let mut both = [0; 2];
        for case in 0..20_000 {
            let floor = [0.0f32, 0.5, 1.0][case % 3];
            let mut depth: Vec<f32> = (0..stride * rows_max)
                .map(|_| if rng.bits() % 2 == 0 { floor } else { floor * 0.5 })
                .collect();
            let (n, rows) = (2 * (1 + rng.bits() as usize % 16), 1 + rng.bits() as usize % rows_max);
            let column = rng.bits() as usize % (stride - n + 1);
            let start = column + stride * (rng.bits() as usize % (rows_max + 1 - rows));
            for _ in 0..rng.bits() % 3 {
                let row = start + stride * (rng.bits() as usize % rows);
                let at = match rng.bits() % 4 {
                    0 => rng.bits() as usize % depth.len(),
                    1 => row + n - 1,
                    2 => row + n,
                    _ => row.wrapping_sub(1),
                };
                if let Some(d) = depth.get_mut(at) {
                    *d = floor.next_up();
                }
            }
            let want = portable::at_most(&depth, start, stride, [n, rows], floor);
            for got in each_isa(&depth, start, stride, [n, rows], floor) {
                assert_eq!(got, want, "case {case}: {n} x {rows} at {start}");
            }
            both[want as usize] += 1;
        }
        assert!(both[0] > 5000 && both[1] > 5000, "{both:?}");
    }
}
