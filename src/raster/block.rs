//! The visibility pass's walk in 4×2 blocks, eight pixels in the eight lanes of an AVX2
//! register per edge.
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
//! Each lane's value is its pixel's edge function, an integer, converted to a float as the quad
//! walk converts it (`step`); its depth is the same expression of the same floats
//! ([`super::fragment::bary_depth`]); and each pixel of a triangle is tested once, against the
//! depth the triangles before it left. So the depths and ids are the quad walk's, bit for bit,
//! which the tests check. Only walks whose lane values fit in `i32`
//! ([`super::step::fits_i32`], with the block's reach) run here, and only where the CPU has
//! AVX2 (an [`Isa`] says so); the others take the quad walk.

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

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::super::fragment::Target;
    use super::super::step;
    use super::{TileRect, Triangle};
    use core::arch::x86_64::{
        __m128i, __m256, __m256i, _CMP_LT_OQ, _mm_loadu_ps, _mm_loadu_si128, _mm_storeu_ps, _mm_storeu_si128,
        _mm256_add_epi32, _mm256_add_ps, _mm256_and_si256, _mm256_blendv_ps, _mm256_castps_si256,
        _mm256_castps256_ps128, _mm256_castsi256_ps, _mm256_castsi256_si128, _mm256_cmp_ps, _mm256_cmpeq_epi32,
        _mm256_cvtepi32_ps, _mm256_extractf128_ps, _mm256_extracti128_si256, _mm256_movemask_ps, _mm256_mul_ps,
        _mm256_or_si256, _mm256_set_epi32, _mm256_set_m128, _mm256_set_m128i, _mm256_set1_epi32, _mm256_set1_ps,
        _mm256_setzero_si256, _mm256_sub_epi32,
    };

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
        #[inline(always)]
        fn new(tri: &Triangle) -> Blocks {
            let bias = tri.bias.map(i32::from);
            // The offsets and steps wrap modulo 2^32 as in `step::Stepper32`: wherever a
            // lane's true value fits in `i32`, which the caller checked for every lane the walk
            // reads, the wrapped sum is that value.
            // Lane `l` is `dx·a + dy·b` with `dx = l % 4 = (l & 1) + 2·(l >> 1 & 1)` and
            // `dy = l / 4`: `a`, `2a` and `b` each masked onto the lanes that take them. A
            // plain loop: a closure here, left out of line, would lose this function's AVX2.
            let mut lanes = [unsafe { _mm256_setzero_si256() }; 3];
            for (i, lane) in lanes.iter_mut().enumerate() {
                let (a, b) = (tri.edges[i].a() as i32, tri.edges[i].b() as i32);
                *lane = unsafe {
                    let one_a = _mm256_and_si256(_mm256_set1_epi32(a), _mm256_set_epi32(-1, 0, -1, 0, -1, 0, -1, 0));
                    let two_a = _mm256_and_si256(
                        _mm256_set1_epi32(a.wrapping_mul(2)),
                        _mm256_set_epi32(-1, -1, 0, 0, -1, -1, 0, 0),
                    );
                    let one_b = _mm256_and_si256(_mm256_set1_epi32(b), _mm256_set_epi32(-1, -1, -1, -1, 0, 0, 0, 0));
                    _mm256_add_epi32(
                        _mm256_add_epi32(one_a, two_a),
                        _mm256_add_epi32(one_b, _mm256_set1_epi32(bias[i])),
                    )
                };
            }
            unsafe {
                Blocks {
                    lanes,
                    bias: bias.map(|b| _mm256_set1_epi32(b)),
                    right: tri.edges.map(|e| _mm256_set1_epi32((4 * e.a()) as i32)),
                    down: tri.edges.map(|e| _mm256_set1_epi32((2 * e.b()) as i32)),
                    inv_area: _mm256_set1_ps(tri.inv_area),
                    z: tri.z.map(|z| _mm256_set1_ps(z)),
                }
            }
        }

        /// The lanes inside the triangle: every biased edge value `≥ 0`, so no sign bit in
        /// their OR.
        #[inline(always)]
        fn mask(&self, e: &[__m256i; 3]) -> u32 {
            let [e0, e1, e2] = *e;
            let out = unsafe { _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_or_si256(_mm256_or_si256(e0, e1), e2))) };
            !out as u32 & 0xff
        }

        /// Each lane's depth: `(b0·z0 + b1·z1) + b2·z2` with `bi = float(ei)·inv_area`, the
        /// expression of `fragment::bary_depth`.
        #[inline(always)]
        fn depths(&self, e: &[__m256i; 3]) -> __m256 {
            let term = |i: usize| unsafe {
                let b = _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_sub_epi32(e[i], self.bias[i])), self.inv_area);
                _mm256_mul_ps(b, self.z[i])
            };
            unsafe { _mm256_add_ps(_mm256_add_ps(term(0), term(1)), term(2)) }
        }
    }

    #[inline(always)]
    fn step(v: &[__m256i; 3], by: &[__m256i; 3]) -> [__m256i; 3] {
        core::array::from_fn(|i| unsafe { _mm256_add_epi32(v[i], by[i]) })
    }

    /// The LESS test of a block's covered lanes (`mask`) whose top-left pixel is at buffer
    /// index `i`, storing the depth and `id` of the lanes that pass.
    ///
    /// SAFETY: `depth` and `ids` must each hold four values from `i` and from `i + stride`
    /// (the walk checks its whole rectangle once, [`visible`]: a bounds check per block was a
    /// fifth of a covered block's instructions).
    #[inline(always)]
    unsafe fn test(depth: *mut f32, ids: *mut u32, i: usize, stride: usize, z: __m256, mask: u32, id: __m256i) {
        // SAFETY: the four values at `i` and at `i + stride`, in bounds by the caller's promise.
        unsafe {
            let (top, bottom) = (depth.add(i), depth.add(i + stride));
            let (top_id, bottom_id) = (ids.add(i).cast::<__m128i>(), ids.add(i + stride).cast::<__m128i>());
            let old = _mm256_set_m128(_mm_loadu_ps(bottom), _mm_loadu_ps(top));
            let bit = _mm256_set_epi32(128, 64, 32, 16, 8, 4, 2, 1);
            // `_CMP_LT_OQ`: the ordered `<`, false for NaN, like Rust's and `cmpltps`.
            let pass = mask & _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(z, old)) as u32;
            let keep = _mm256_castsi256_ps(_mm256_cmpeq_epi32(
                _mm256_and_si256(_mm256_set1_epi32(pass as i32), bit),
                bit,
            ));
            let new = _mm256_blendv_ps(old, z, keep);
            _mm_storeu_ps(top, _mm256_castps256_ps128(new));
            _mm_storeu_ps(bottom, _mm256_extractf128_ps::<1>(new));
            let old: __m256i = _mm256_set_m128i(_mm_loadu_si128(bottom_id), _mm_loadu_si128(top_id));
            let new = _mm256_castps_si256(_mm256_blendv_ps(
                _mm256_castsi256_ps(old),
                _mm256_castsi256_ps(id),
                keep,
            ));
            _mm_storeu_si128(top_id, _mm256_castsi256_si128(new));
            _mm_storeu_si128(bottom_id, _mm256_extracti128_si256::<1>(new));
        }
    }

    /// [`super::visible`] in AVX2.
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    pub fn visible(
        tri: &Triangle,
        rect: TileRect,
        [x0, y0, x1, y1]: [i32; 4],
        target: &mut Target<'_>,
        ids: &mut [u32],
        id: u32,
    ) -> bool {
        // Blocks start at even columns and rows (`x0`, `y0`), as quads do.
        // The lanes the walk reads: up to its last block's right column and bottom row (the
        // steps past them wrap harmlessly, unread).
        let (last_x, last_y) = (x0 + (x1 - x0) / 4 * 4, y1 & !1);
        if !step::fits_i32(tri, [x0, y0, last_x + 3, last_y + 1]) {
            return false;
        }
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
        // largest, so one check here holds for every block (`test`'s promise).
        let stride = target.stride;
        assert!(x0 >= target.x0 && y0 >= target.y0, "a walk starts inside its tile");
        let (mut row_i, end) = (target.index(x0, y0), target.index(last_x, last_y) + stride + 4);
        assert!(
            end <= target.depth.len() && end <= ids.len(),
            "a walk ends inside its tile"
        );
        let (depth, ids) = (target.depth.as_mut_ptr(), ids.as_mut_ptr());
        let w = Blocks::new(tri);
        let id = _mm256_set1_epi32(id as i32);
        let mut row: [__m256i; 3] =
            core::array::from_fn(|i| _mm256_add_epi32(_mm256_set1_epi32(tri.edges[i].at(x0, y0) as i32), w.lanes[i]));
        let mut y = y0;
        loop {
            let rows = if y < last_y { 0xff } else { bottom };
            let mut e = row;
            let (mut x, mut i) = (x0, row_i);
            loop {
                let last = x == last_x;
                let mask = w.mask(&e) & rows & if last { cols } else { 0xff };
                if mask != 0 {
                    // SAFETY: block `(x, y)` of the walk, inside the rectangle checked above.
                    unsafe { test(depth, ids, i, stride, w.depths(&e), mask, id) };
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
}
