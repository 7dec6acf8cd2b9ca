//! Triangles walked in 4×2 blocks, eight pixels in the eight lanes of an AVX2 register per
//! edge: the visibility pass's walk ([`visible`]) and the forward path's where the rasterizer
//! knows the colour itself ([`colors`]).
//!
//! The visibility pass (`tile::visibility`) needs no quads: nothing is interpolated and
//! nothing differentiated, only each pixel's coverage, its depth, the LESS test against the
//! tile's depth buffer and, where it passes, the triangle's id. So it can walk the shape that
//! is cheapest. A 4×2 block is two quads side by side: one mask test for eight pixels, the
//! depths of all eight in one register, and each row's four depths and ids contiguous in the
//! row-major buffers, loaded and stored 16 bytes at a time with the passing lanes blended in.
//! A walk visits about half as many blocks as quads, with one unpredictable branch per block
//! where the quad walk had one per quad.
//!
//! A forward tile needs quads only for its shader's derivatives and calls. Where the colour is
//! a constant or the first three varyings as interpolated ([`Shader::COLOR`]: Gouraud), there
//! is no call to make, so its blocks interpolate the three in eight lanes, with
//! `fragment::interpolate`'s products and sums in its order, and blend the passing lanes'
//! colours into the row's, as the visibility pass blends its depths and ids.
//!
//! Each lane's value is its pixel's edge function, an integer, converted to a float as the quad
//! walk converts it (`step`); its depth is the same expression of the same floats
//! ([`super::fragment::bary_depth`]); and each pixel of a triangle is tested once, against the
//! depth the triangles before it left. So the depths, ids and colours are the quad walk's, bit
//! for bit, which the tests check. Only walks whose lane values fit in `i32`
//! ([`super::step::fits_i32`], with the block's reach) run here, and only where the CPU has
//! AVX2 (an [`Isa`] says so); the others take the quad walk.
//!
//! [`Shader::COLOR`]: super::Shader::COLOR

use super::Color;
use super::bin::TileRect;
use super::fragment::Target;
use super::setup::Triangle;
use crate::math::simd::Isa;

/// Walks `tri` over `bounds` (the walk's rectangle inside `rect`, `tile::walk_bounds`) in 4×2
/// blocks, writing the depth and `id` of every pixel it covers that passes the LESS test.
/// `false`, with nothing written, if the walk cannot run in blocks: `isa` has no AVX2, or the
/// walk's lane values do not all fit in `i32`.
///
/// Every row of the buffers must have three pixels past the rectangle's last even column
/// (`target::Buffers` pads them), for a block's 16-byte row accesses.
#[inline(always)]
pub fn visible(
    isa: Isa,
    tri: &Triangle,
    rect: TileRect,
    bounds: [i32; 4],
    target: &mut Target<'_>,
    ids: &mut [u32],
    id: u32,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if isa.avx2() {
        // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
        return unsafe { avx2::visible(tri, rect, bounds, target, ids, id) };
    }
    let _ = (isa, tri, rect, bounds, target, ids, id);
    false
}

/// Walks `tri` over `bounds` as [`visible`] does, writing the depth and colour of every pixel
/// it covers that passes the LESS test: `color`, which is not [`Color::Shaded`]; for
/// [`Color::Varyings`], the first three of the `n` varyings per vertex in `vary` (the
/// triangle's, `setup::Batch::vary_of`), interpolated. `None`, with nothing written, where
/// [`visible`] would return `false`; otherwise the number of pixels written.
#[inline(always)]
pub fn colors(
    isa: Isa,
    tri: &Triangle,
    rect: TileRect,
    bounds: [i32; 4],
    target: &mut Target<'_>,
    color: Color,
    (vary, n): (&[f32], usize),
) -> Option<u64> {
    #[cfg(target_arch = "x86_64")]
    if isa.avx2() {
        // SAFETY (both): an `Isa` says AVX2 only where the CPU has it (`math::simd`).
        return match color {
            Color::Shaded => None,
            Color::Varyings => {
                assert!(n >= 3 && vary.len() >= 2 * n + 3, "a triangle's colours are cut short");
                let v = core::array::from_fn(|j| core::array::from_fn(|k| vary[j * n + k]));
                unsafe { avx2::colors(tri, rect, bounds, target, avx2::Interpolated(v)) }
            }
            Color::Constant(c) => unsafe { avx2::colors(tri, rect, bounds, target, avx2::Constant(c)) },
        };
    }
    let _ = (isa, tri, rect, bounds, target, color, vary, n);
    None
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::super::fragment::Target;
    use super::{TileRect, Triangle};
    use core::arch::x86_64::{
        __m128i, __m256, __m256i, _CMP_LT_OQ, _mm_loadu_ps, _mm_loadu_si128, _mm_storeu_ps, _mm256_add_epi32,
        _mm256_add_epi64, _mm256_add_ps, _mm256_and_si256, _mm256_andnot_ps, _mm256_blendv_ps, _mm256_castps256_ps128,
        _mm256_castsi256_ps, _mm256_cmp_ps, _mm256_cmpgt_epi64, _mm256_cvtepi32_ps, _mm256_div_ps,
        _mm256_extractf128_ps, _mm256_movemask_ps, _mm256_mul_epi32, _mm256_mul_ps, _mm256_or_si256,
        _mm256_permutevar8x32_epi32, _mm256_set_epi32, _mm256_set_m128, _mm256_set_m128i, _mm256_set1_epi32,
        _mm256_set1_epi64x, _mm256_set1_ps, _mm256_setzero_si256, _mm256_shuffle_ps, _mm256_slli_epi32,
        _mm256_slli_epi64, _mm256_srli_epi64, _mm256_sub_epi32, _mm256_sub_epi64, _mm256_testz_si256,
        _mm256_unpackhi_epi64, _mm256_unpackhi_ps, _mm256_unpacklo_epi64, _mm256_unpacklo_ps,
    };
    use glam::Vec3;

    // SAFETY (every `unsafe` block but the loads and stores, which say why they are in
    // bounds): AVX2 register arithmetic, in functions compiled with AVX2 and called only where
    // the CPU has it.

    /// One walk's constants. Lanes 0–3 are the block's top row, left to right; 4–7 its
    /// bottom row.
    struct Blocks {
        /// `[0, a, 2a, 3a, b, a + b, 2a + b, 3a + b] + bias` per edge: each lane's offset from
        /// the block's top-left pixel, biased by the fill rule.
        lanes: [__m256i; 3],
        bias: [__m256i; 3],
        /// One block right (`4a`) and one down (`2b`).
        right: [__m256i; 3],
        down: [__m256i; 3],
        inv_area: __m256,
        z: [__m256; 3],
    }

    impl Blocks {
        /// The constants of a walk of `tri` whose first block's top-left pixel is `(x0, y0)`
        /// and last `(last_x, last_y)`, with each edge's lanes at its first block; `None` where
        /// a lane the walk reads does not fit in `i32`: `step::fits_i32` of `[x0, y0,
        /// last_x + 3, last_y + 1]`, which the tests hold it to.
        ///
        /// All in vector registers, the three edges at once. An edge's values at the corners
        /// are `E`, `E + A`, `E + B` and `E + A + B` (`E` the top-left one, `A` the change
        /// across, `B` down), so the least is `E` plus the negative ones of `A` and `B` and the
        /// greatest `E` plus the positive ones; they are `i64`, from `vpmuldq`'s products of
        /// `i32`s. The steps and offsets then come from the same registers, each edge's
        /// broadcast with one `vpermd`. Done in scalars (the corners one by one, each step and
        /// offset made and broadcast on its own), a forward walk's set-up took 436
        /// instructions and a visibility walk's 383; 278 and 225 now (callgrind,
        /// twenty-seventh pass).
        #[inline(always)]
        fn new(tri: &Triangle, [x0, y0, last_x, last_y]: [i32; 4]) -> Option<(Blocks, [__m256i; 3])> {
            let bias = tri.bias.map(i32::from);
            unsafe {
                let (first, last) = (
                    _mm256_set_m128i(edge(tri, 1), edge(tri, 0)),
                    _mm256_set_m128i(edge(tri, 2), edge(tri, 2)),
                );
                // Four `i64` lanes, of the edges 0, 2, 1 and 2 again: `c`; `da` in the low half
                // and `db` in the high half of each lane (`vpmuldq` reads the low halves).
                let c = _mm256_unpacklo_epi64(first, last);
                let da = _mm256_unpackhi_epi64(first, last);
                let db = _mm256_srli_epi64::<32>(da);
                // `Edge::at`: `a·x + b·y + c` with `a = 256·da` and `b = 256·db`.
                let at = _mm256_add_epi64(
                    _mm256_slli_epi64::<8>(_mm256_add_epi64(
                        _mm256_mul_epi32(da, wide(x0)),
                        _mm256_mul_epi32(db, wide(y0)),
                    )),
                    c,
                );
                let across = _mm256_slli_epi64::<8>(_mm256_mul_epi32(da, wide(last_x + 3 - x0)));
                let down = _mm256_slli_epi64::<8>(_mm256_mul_epi32(db, wide(last_y + 1 - y0)));
                let zero = _mm256_setzero_si256();
                let (across_neg, down_neg) = (
                    _mm256_and_si256(across, _mm256_cmpgt_epi64(zero, across)),
                    _mm256_and_si256(down, _mm256_cmpgt_epi64(zero, down)),
                );
                let least = _mm256_add_epi64(_mm256_add_epi64(at, across_neg), down_neg);
                let greatest = _mm256_add_epi64(
                    _mm256_add_epi64(at, _mm256_sub_epi64(across, across_neg)),
                    _mm256_sub_epi64(down, down_neg),
                );
                // `step::fits_i32`'s range, `(i32::MIN, i32::MAX]`.
                let out = _mm256_or_si256(
                    _mm256_cmpgt_epi64(wide(i32::MIN + 1), least),
                    _mm256_cmpgt_epi64(greatest, wide(i32::MAX)),
                );
                if _mm256_testz_si256(out, out) == 0 {
                    return None;
                }
                // As `i32` lanes, `da` is lane 0, 4, 2 of `da` for the edges 0, 1, 2, `db` the
                // lane after it, and the low half of `at` in the same lane as `da`. The
                // offsets and steps wrap modulo 2^32 as in `step::Stepper32`: wherever a lane's
                // true value fits in `i32`, which was just checked for every lane the walk
                // reads, the wrapped sum is that value.
                let mut w = Blocks {
                    lanes: [zero; 3],
                    bias: bias.map(|b| _mm256_set1_epi32(b)),
                    right: [zero; 3],
                    down: [zero; 3],
                    inv_area: _mm256_set1_ps(tri.inv_area),
                    z: tri.z.map(|z| _mm256_set1_ps(z)),
                };
                let mut row = [zero; 3];
                // A plain loop, and functions for `wide` and `lane`: a closure here, left out of
                // line, would lose this function's AVX2.
                for j in 0..3 {
                    let k = [0, 4, 2][j];
                    let a = _mm256_slli_epi32::<8>(lane(da, k));
                    let b = _mm256_slli_epi32::<8>(lane(da, k + 1));
                    // Lane `l` is `dx·a + dy·b` with `dx = l % 4 = (l & 1) + 2·(l >> 1 & 1)`
                    // and `dy = l / 4`: `a`, `2a` and `b` each masked onto the lanes that take
                    // them.
                    let one_a = _mm256_and_si256(a, _mm256_set_epi32(-1, 0, -1, 0, -1, 0, -1, 0));
                    let two_a =
                        _mm256_and_si256(_mm256_slli_epi32::<1>(a), _mm256_set_epi32(-1, -1, 0, 0, -1, -1, 0, 0));
                    let one_b = _mm256_and_si256(b, _mm256_set_epi32(-1, -1, -1, -1, 0, 0, 0, 0));
                    w.lanes[j] = _mm256_add_epi32(_mm256_add_epi32(one_a, two_a), _mm256_add_epi32(one_b, w.bias[j]));
                    w.right[j] = _mm256_slli_epi32::<2>(a);
                    w.down[j] = _mm256_slli_epi32::<1>(b);
                    row[j] = _mm256_add_epi32(lane(at, k), w.lanes[j]);
                }
                Some((w, row))
            }
        }

        /// The lanes inside the triangle: every biased edge value `≥ 0`, so no sign bit in
        /// their OR ([`outside`]).
        #[inline(always)]
        fn mask(&self, e: &[__m256i; 3]) -> u32 {
            !unsafe { _mm256_movemask_ps(outside(e)) } as u32 & 0xff
        }

        /// Each lane's screen-space barycentrics, `bi = float(ei)·inv_area`, and depth,
        /// `(b0·z0 + b1·z1) + b2·z2`: the expression of `fragment::bary_depth`.
        #[inline(always)]
        fn depths(&self, e: &[__m256i; 3]) -> ([__m256; 3], __m256) {
            let mut b = [unsafe { _mm256_set1_ps(0.0) }; 3];
            for (j, b) in b.iter_mut().enumerate() {
                *b = unsafe { _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_sub_epi32(e[j], self.bias[j])), self.inv_area) };
            }
            let term = |j: usize| unsafe { _mm256_mul_ps(b[j], self.z[j]) };
            (b, unsafe { _mm256_add_ps(_mm256_add_ps(term(0), term(1)), term(2)) })
        }
    }

    /// Edge `j` of `tri` as its 16 bytes (`Triangle`'s layout assertions): `c` (low, high),
    /// `da`, `db`.
    #[inline(always)]
    fn edge(tri: &Triangle, j: usize) -> __m128i {
        // SAFETY: sixteen bytes inside `tri.edges`.
        unsafe { _mm_loadu_si128(tri.edges[j..].as_ptr().cast::<__m128i>()) }
    }

    /// `v` in every `i64` lane.
    #[inline(always)]
    fn wide(v: i32) -> __m256i {
        unsafe { _mm256_set1_epi64x(i64::from(v)) }
    }

    /// `i32` lane `k` of `v` in every lane.
    #[inline(always)]
    fn lane(v: __m256i, k: i32) -> __m256i {
        unsafe { _mm256_permutevar8x32_epi32(v, _mm256_set1_epi32(k)) }
    }

    #[inline(always)]
    fn step(v: &[__m256i; 3], by: &[__m256i; 3]) -> [__m256i; 3] {
        core::array::from_fn(|i| unsafe { _mm256_add_epi32(v[i], by[i]) })
    }

    /// What a walk does with each block that covers a pixel.
    trait Sink {
        /// The block whose top-left pixel is at buffer index `i`, with its lanes' edge values
        /// `e` and its covered lanes `mask`.
        ///
        /// SAFETY: the buffers the sink writes must each hold four values from `i` and from
        /// `i + stride` (the walk checks its whole rectangle once, [`walk`]: a bounds check
        /// per block was a fifth of a covered block's instructions).
        unsafe fn block(&mut self, w: &Blocks, e: &[__m256i; 3], i: usize, stride: usize, mask: u32);

        /// Whether the walk hands the sink the blocks that cover no pixel too, with `mask` 0,
        /// where it must change nothing. Small triangles make the test of a block's mask a
        /// branch that mispredicts often: where a block costs less than that, it is cheaper
        /// to do every block of the walk.
        const EMPTY_BLOCKS: bool;
    }

    /// Walks `tri` over `[x0, y0, x1, y1]` in blocks, handing `sink` each that covers a pixel
    /// (every block, if [`Sink::EMPTY_BLOCKS`]); `false`, with nothing handed, where the
    /// walk's lane values do not all fit in `i32`. `len` is the length of the shortest buffer
    /// `sink` writes, all of them laid out as `target`'s.
    #[inline(always)]
    fn walk<S: Sink>(
        tri: &Triangle,
        rect: TileRect,
        [x0, y0, x1, y1]: [i32; 4],
        target: &Target<'_>,
        len: usize,
        sink: &mut S,
    ) -> bool {
        // Blocks start at even columns and rows (`x0`, `y0`), as quads do.
        // The lanes the walk reads: up to its last block's right column and bottom row (the
        // steps past them wrap harmlessly, unread).
        let (last_x, last_y) = (x0 + (x1 - x0) / 4 * 4, y1 & !1);
        let Some((w, mut row)) = Blocks::new(tri, [x0, y0, last_x, last_y]) else {
            return false;
        };
        // Only a row's last block can reach past the tile's right edge (into the next tile, or
        // past an odd frame's edge), and only the last row of blocks past its bottom edge: their
        // masks are made once, not per block.
        let cols = if last_x + 4 <= rect.x1 {
            0xff
        } else {
            0x11 * (0x0f >> (last_x + 4 - rect.x1))
        };
        let bottom = if last_y + 1 < rect.y1 { 0xff } else { 0x0f };
        // Every block reads and writes four values from its top-left pixel's index and from
        // the one below it; the first block's is the walk's smallest index, the last's the
        // largest, so one check here holds for every block (`Sink::block`'s promise).
        let stride = target.stride;
        assert!(x0 >= target.x0 && y0 >= target.y0, "a walk starts inside its tile");
        let (mut row_i, end) = (target.index(x0, y0), target.index(last_x, last_y) + stride + 4);
        assert!(end <= len, "a walk ends inside its tile");
        let mut y = y0;
        loop {
            let rows = if y < last_y { 0xff } else { bottom };
            let mut e = row;
            let (mut x, mut i) = (x0, row_i);
            loop {
                let last = x == last_x;
                let mask = w.mask(&e) & rows & if last { cols } else { 0xff };
                if S::EMPTY_BLOCKS || mask != 0 {
                    // SAFETY: block `(x, y)` of the walk, inside the rectangle checked above.
                    unsafe { sink.block(&w, &e, i, stride, mask) };
                }
                if last {
                    break;
                }
                e = step(&e, &w.right);
                x += 4;
                i += 4;
            }
            if y == last_y {
                break;
            }
            row = step(&row, &w.down);
            y += 2;
            row_i += 2 * stride;
        }
        true
    }

    /// The OR of a block's biased edge values, as floats: a lane's sign bit is set where the
    /// lane is outside the triangle, which is all that `blendvps` reads of a mask.
    #[inline(always)]
    fn outside(e: &[__m256i; 3]) -> __m256 {
        let [e0, e1, e2] = *e;
        unsafe { _mm256_castsi256_ps(_mm256_or_si256(_mm256_or_si256(e0, e1), e2)) }
    }

    /// The LESS test of a block whose top-left pixel is at buffer index `i` and whose lanes'
    /// edge values are `e`, storing the depth of each lane inside the triangle that passes:
    /// those lanes, as a blend mask (the sign bit of each lane).
    ///
    /// Inside-and-nearer is one `andn` of the edges' OR ([`outside`]) with the comparison.
    /// Through the bits of a coverage mask, it was two `movmskps` and a broadcast and compare
    /// back into lanes, a third of a visibility block. So the lanes past the tile's right or
    /// bottom edge, which a walk's coverage masks leave out, are tested and written too. They
    /// lie in the buffers' padding, which nothing reads: a block starts at an even column,
    /// every row holds three pixels past its last even one and every window an even number
    /// of rows (`target::Buffers`), and the occlusion test, the shading pass and the resolve
    /// read the tile's own pixels only. What counts pixels takes the mask's bits of the
    /// lanes (`Colors`).
    ///
    /// SAFETY: `depth` must hold four values from `i` and from `i + stride`.
    #[inline(always)]
    unsafe fn less(depth: *mut f32, i: usize, stride: usize, z: __m256, e: &[__m256i; 3]) -> __m256 {
        // SAFETY: the four values at `i` and at `i + stride`, in bounds by the caller's promise.
        unsafe {
            let (top, bottom) = (depth.add(i), depth.add(i + stride));
            let old = _mm256_set_m128(_mm_loadu_ps(bottom), _mm_loadu_ps(top));
            // `_CMP_LT_OQ`: the ordered `<`, false for NaN, like Rust's and `cmpltps`.
            let keep = _mm256_andnot_ps(outside(e), _mm256_cmp_ps::<_CMP_LT_OQ>(z, old));
            let new = _mm256_blendv_ps(old, z, keep);
            _mm_storeu_ps(top, _mm256_castps256_ps128(new));
            _mm_storeu_ps(bottom, _mm256_extractf128_ps::<1>(new));
            keep
        }
    }

    /// `new` blended into the four floats at `top` and the four at `bottom` where `keep`'s
    /// lanes (0–3 the top row, 4–7 the bottom) are set: a block's rows read, blended and
    /// stored whole, for the ids and the colours as [`less`] does for the depths.
    ///
    /// SAFETY: `top` and `bottom` must each point at four writable floats.
    #[inline(always)]
    unsafe fn blend_rows(top: *mut f32, bottom: *mut f32, new: __m256, keep: __m256) {
        unsafe {
            let old = _mm256_set_m128(_mm_loadu_ps(bottom), _mm_loadu_ps(top));
            let new = _mm256_blendv_ps(old, new, keep);
            _mm_storeu_ps(top, _mm256_castps256_ps128(new));
            _mm_storeu_ps(bottom, _mm256_extractf128_ps::<1>(new));
        }
    }

    /// The visibility pass's blocks: the depth and id of each pixel that passes.
    struct Ids {
        depth: *mut f32,
        ids: *mut u32,
        id: __m256i,
    }

    impl Sink for Ids {
        /// A block that covers nothing passes no depth test and blends every value back as it
        /// was read. About twenty instructions, against a branch on the mask that the bench
        /// scene's small triangles mispredict (twenty-fourth pass: the deferred modes' frames
        /// 2.6–4.1% faster at 1 thread).
        const EMPTY_BLOCKS: bool = true;

        /// `mask` is not read: [`less`] finds the lanes from `e`.
        #[inline(always)]
        unsafe fn block(&mut self, w: &Blocks, e: &[__m256i; 3], i: usize, stride: usize, _: u32) {
            // SAFETY: the four values at `i` and at `i + stride` of both buffers, in bounds by
            // the caller's promise.
            unsafe {
                let keep = less(self.depth, i, stride, w.depths(e).1, e);
                // The ids' bits as floats: a blend moves bits, whatever they mean.
                blend_rows(
                    self.ids.add(i).cast::<f32>(),
                    self.ids.add(i + stride).cast::<f32>(),
                    _mm256_castsi256_ps(self.id),
                    keep,
                );
            }
        }
    }

    /// [`super::visible`] in AVX2; inlined into the visibility pass's AVX2 loop.
    #[inline]
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    pub fn visible(
        tri: &Triangle,
        rect: TileRect,
        bounds: [i32; 4],
        target: &mut Target<'_>,
        ids: &mut [u32],
        id: u32,
    ) -> bool {
        let len = target.depth.len().min(ids.len());
        let mut sink = Ids {
            depth: target.depth.as_mut_ptr(),
            ids: ids.as_mut_ptr(),
            id: _mm256_set1_epi32(id as i32),
        };
        walk(tri, rect, bounds, target, len, &mut sink)
    }

    /// Where a block's colours come from ([`super::colors`]).
    pub trait Paint {
        /// The colours' three channels at the block's lanes, from their barycentrics `b`.
        fn channels(&self, b: &[__m256; 3], inv_w: &[__m256; 3]) -> [__m256; 3];
    }

    /// Varying `k` of vertex `j` at `[j][k]`, interpolated as `fragment::interpolate` does:
    /// `p_j = b_j·(1/w_j)`, `r = 1/((p0 + p1) + p2)`, `((p0·v0 + p1·v1) + p2·v2)·r`.
    pub struct Interpolated(pub [[f32; 3]; 3]);

    impl Paint for Interpolated {
        #[inline(always)]
        fn channels(&self, b: &[__m256; 3], inv_w: &[__m256; 3]) -> [__m256; 3] {
            let v = &self.0;
            // Plain loops: a closure here, left out of line, would lose the caller's AVX2.
            unsafe {
                let mut p = [_mm256_set1_ps(0.0); 3];
                for j in 0..3 {
                    p[j] = _mm256_mul_ps(b[j], inv_w[j]);
                }
                let r = _mm256_div_ps(_mm256_set1_ps(1.0), _mm256_add_ps(_mm256_add_ps(p[0], p[1]), p[2]));
                let mut c = [_mm256_set1_ps(0.0); 3];
                for (k, c) in c.iter_mut().enumerate() {
                    let s = _mm256_add_ps(
                        _mm256_add_ps(
                            _mm256_mul_ps(p[0], _mm256_set1_ps(v[0][k])),
                            _mm256_mul_ps(p[1], _mm256_set1_ps(v[1][k])),
                        ),
                        _mm256_mul_ps(p[2], _mm256_set1_ps(v[2][k])),
                    );
                    *c = _mm256_mul_ps(s, r);
                }
                c
            }
        }
    }

    /// One colour everywhere.
    pub struct Constant(pub Vec3);

    impl Paint for Constant {
        #[inline(always)]
        fn channels(&self, _: &[__m256; 3], _: &[__m256; 3]) -> [__m256; 3] {
            unsafe {
                [
                    _mm256_set1_ps(self.0.x),
                    _mm256_set1_ps(self.0.y),
                    _mm256_set1_ps(self.0.z),
                ]
            }
        }
    }

    /// Four pixels' channels, lane by lane in each 128-bit half (`r`, `g`, `b`), as the
    /// twelve floats of their `Vec3`s in a row: `r0 g0 b0 r1 | g1 b1 r2 g2 | b2 r3 g3 b3`.
    #[inline(always)]
    fn interleave([r, g, b]: [__m256; 3]) -> [__m256; 3] {
        unsafe {
            let (rg_lo, rg_hi) = (_mm256_unpacklo_ps(r, g), _mm256_unpackhi_ps(r, g));
            let (br_lo, br_hi) = (_mm256_unpacklo_ps(b, r), _mm256_unpackhi_ps(b, r));
            let (gb_lo, gb_hi) = (_mm256_unpacklo_ps(g, b), _mm256_unpackhi_ps(g, b));
            [
                // r0 g0 from rg_lo, b0 r1 from br_lo (b0 r0 b1 r1).
                _mm256_shuffle_ps::<0b11_00_01_00>(rg_lo, br_lo),
                // g1 b1 from gb_lo (g0 b0 g1 b1), r2 g2 from rg_hi (r2 g2 r3 g3).
                _mm256_shuffle_ps::<0b01_00_11_10>(gb_lo, rg_hi),
                // b2 r3 from br_hi (b2 r2 b3 r3), g3 b3 from gb_hi (g2 b2 g3 b3).
                _mm256_shuffle_ps::<0b11_10_11_00>(br_hi, gb_hi),
            ]
        }
    }

    /// The forward blocks: the depth and colour of each pixel that passes.
    struct Colors<P> {
        depth: *mut f32,
        /// The colour buffer's floats, three a pixel.
        color: *mut f32,
        inv_w: [__m256; 3],
        paint: P,
        written: u64,
    }

    impl<P: Paint> Sink for Colors<P> {
        /// Its blocks test their depths first, then interpolate and blend colours where a
        /// pixel passes, behind a branch of their own: handed empty blocks as well, Gouraud's
        /// frame was no faster, and with that branch gone too, 8% slower (twenty-fourth pass).
        const EMPTY_BLOCKS: bool = false;

        #[inline(always)]
        unsafe fn block(&mut self, w: &Blocks, e: &[__m256i; 3], i: usize, stride: usize, mask: u32) {
            // SAFETY: the four values at `i` and at `i + stride` of both buffers (twelve floats
            // from `3i` and from `3(i + stride)` of the colours'), in bounds by the caller's
            // promise. The passing lanes are blended into the colours read back, as the depths
            // are: `vmaskmovps`, which writes only them and reads nothing, is microcoded on
            // AMD's cores, and there took Gouraud's frame 17% longer (Zen 3, `woven bench`);
            // on the Intel Xeon of the seventeenth pass the blend was about 6% slower.
            unsafe {
                let (b, z) = w.depths(e);
                let keep = less(self.depth, i, stride, z, e);
                // The lanes written that are the tile's own (`less`).
                let pass = _mm256_movemask_ps(keep) as u32 & mask;
                if pass == 0 {
                    return;
                }
                self.written += u64::from(pass.count_ones());
                let rgb = interleave(self.paint.channels(&b, &self.inv_w));
                let lanes = interleave([keep; 3]);
                let (top, bottom) = (self.color.add(3 * i), self.color.add(3 * (i + stride)));
                for q in 0..3 {
                    blend_rows(top.add(4 * q), bottom.add(4 * q), rgb[q], lanes[q]);
                }
            }
        }
    }

    /// [`super::colors`] in AVX2; inlined into the forward path's AVX2 loop.
    #[inline]
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    pub fn colors<P: Paint>(
        tri: &Triangle,
        rect: TileRect,
        bounds: [i32; 4],
        target: &mut Target<'_>,
        paint: P,
    ) -> Option<u64> {
        let len = target.depth.len().min(target.color.len());
        let mut sink = Colors {
            depth: target.depth.as_mut_ptr(),
            color: target.color.as_mut_ptr().cast::<f32>(),
            inv_w: tri.inv_w.map(|v| _mm256_set1_ps(v)),
            paint,
            written: 0,
        };
        walk(tri, rect, bounds, target, len, &mut sink).then_some(sink.written)
    }

    #[cfg(test)]
    mod tests {
        use super::super::super::step::fits_i32;
        use super::*;
        use crate::math::xorshift::XorShift32;
        use core::arch::x86_64::_mm256_storeu_si256;

        fn lanes(v: __m256i) -> [i32; 8] {
            let mut out = [0; 8];
            // SAFETY: eight `i32`.
            unsafe { _mm256_storeu_si256(out.as_mut_ptr().cast(), v) };
            out
        }

        /// A walk's constants, in vector registers, are their definitions: it refuses
        /// exactly the walks `fits_i32` refuses (on triangles and walks whose values straddle
        /// `i32`, a third of them moved so that one edge's least or greatest value sits at
        /// either side of a bound), and every other walk's lanes at its first block, offsets,
        /// steps and biases are the edge functions' values.
        #[test]
        fn walk_constants_are_the_edge_functions() {
            if !std::is_x86_feature_detected!("avx2") {
                return;
            }
            let mut rng = XorShift32(0xb10c_5e70);
            let mut seen = [0; 2];
            for case in 0..20_000 {
                let scale = [1 << 8, 1 << 12, 1 << 16, 1 << 19, 1 << 22][case % 5];
                let mut p = || {
                    let r = |rng: &mut XorShift32| (rng.bits() % (2 * scale as u32)) as i64 - scale;
                    [r(&mut rng), r(&mut rng)]
                };
                let mut tri = Triangle::for_test([p(), p(), p()]);
                let mut c = |m: u32| (rng.bits() % m) as i32 - (m / 2) as i32;
                let (x0, y0) = (c(4096) & !1, c(4096) & !1);
                let (last_x, last_y) = (x0 + 4 * c(8).abs(), y0 + 2 * c(8).abs());
                let reach = [x0, y0, last_x + 3, last_y + 1];
                if case % 3 == 0 {
                    let e = &mut tri.edges[case / 3 % 3];
                    let values = (y0..=reach[3]).flat_map(|y| (x0..=reach[2]).map(move |x| (x, y)));
                    let (least, greatest) = values.fold((i64::MAX, i64::MIN), |(l, g), (x, y)| {
                        (l.min(e.at(x, y)), g.max(e.at(x, y)))
                    });
                    let (min, max) = (i64::from(i32::MIN), i64::from(i32::MAX));
                    e.c += [min - least, min + 1 - least, max - greatest, max + 1 - greatest][case / 9 % 4];
                }
                // SAFETY: this CPU has AVX2 (checked above).
                let got = unsafe { constants(&tri, [x0, y0, last_x, last_y]) };
                let fits = fits_i32(&tri, reach);
                assert_eq!(got.is_some(), fits, "case {case}");
                seen[usize::from(fits)] += 1;
                let Some((w, row)) = got else { continue };
                for (j, e) in tri.edges.iter().enumerate() {
                    let bias = i32::from(tri.bias[j]);
                    let offset = |l: usize| (e.at(x0 + l as i32 % 4, y0 + l as i32 / 4) - e.at(x0, y0)) as i32 + bias;
                    let value = |l: usize| e.at(x0 + l as i32 % 4, y0 + l as i32 / 4) as i32 + bias;
                    assert_eq!(lanes(w.lanes[j]), core::array::from_fn(offset), "case {case}, edge {j}");
                    assert_eq!(lanes(row[j]), core::array::from_fn(value), "case {case}, edge {j}");
                    assert_eq!(lanes(w.right[j]), [(4 * e.a()) as i32; 8], "case {case}, edge {j}");
                    assert_eq!(lanes(w.down[j]), [(2 * e.b()) as i32; 8], "case {case}, edge {j}");
                    assert_eq!(lanes(w.bias[j]), [bias; 8], "case {case}, edge {j}");
                }
            }
            assert!(seen[0] > 1000 && seen[1] > 1000, "fitting and not: {seen:?}");
        }

        /// [`Blocks::new`] compiled with AVX2, for the test.
        #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
        fn constants(tri: &Triangle, walk: [i32; 4]) -> Option<(Blocks, [__m256i; 3])> {
            Blocks::new(tri, walk)
        }
    }
}
