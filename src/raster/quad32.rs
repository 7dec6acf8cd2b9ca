//! A quad's four 4-byte values (depths, triangle ids) as one register: loaded from the two
//! rows of a padded tile buffer, compared, and stored back under a lane mask.
//!
//! Every covered quad is depth-tested and most are stored, so these are the inner loop of
//! the visibility pass and of forward tiles. Written lane by lane, the compiler kept four
//! compares and a shift each, and four conditional stores. On x86-64 they are SSE2, which
//! every x86-64 CPU has: two 8-byte loads, one `cmpltps` and `movmskps` for the test, and
//! an AND/ANDNOT/OR blend with two 8-byte stores for the write. Elsewhere (and as the
//! tests' reference) the same lane-by-lane code runs. Comparisons and copies only, so the
//! bits are the same either way; `cmpltps` is the ordered `<`, false for NaN, like Rust's.
//!
//! Lanes are numbered as in [`super::fragment`]: `0 = (x, y)`, `1 = (x+1, y)`, `2 = (x, y+1)`,
//! `3 = (x+1, y+1)`. A buffer is row-major with `stride`, and `i` is the index of the quad's
//! top-left pixel; `buf[i..i + 2]` and `buf[i + stride..i + stride + 2]` must exist (the
//! tile buffers' padding to even sides guarantees it), or the call panics.

/// The lanes `l` of `mask` where `z[l] < buf[lane l]`.
#[inline(always)]
pub fn less(buf: &[f32], i: usize, stride: usize, z: &[f32; 4], mask: u32) -> u32 {
    imp::less(buf, i, stride, z, mask)
}

/// Writes `value[l]` into lane `l` of `buf` for the lanes in `mask` (bits 0–3), leaving the
/// others as they were.
#[inline(always)]
pub fn store<T: Copy>(buf: &mut [T], i: usize, stride: usize, mask: u32, value: [T; 4]) {
    const { assert!(size_of::<T>() == 4, "quad32 stores 4-byte lanes") };
    imp::store(buf, i, stride, mask, value)
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod imp {
    use core::arch::x86_64::{
        __m128i, _mm_and_si128, _mm_andnot_si128, _mm_castsi128_ps, _mm_cmpeq_epi32, _mm_cmplt_ps, _mm_loadl_epi64,
        _mm_loadu_ps, _mm_loadu_si128, _mm_movemask_ps, _mm_or_si128, _mm_set_epi32, _mm_set1_epi32, _mm_storel_epi64,
        _mm_unpackhi_epi64, _mm_unpacklo_epi64,
    };

    /// The quad's rows, as raw pointers to two 8-byte runs of `buf`: bounds-checked here, so
    /// that the loads and stores below stay inside `buf`.
    #[inline(always)]
    fn rows<T>(buf: &[T], i: usize, stride: usize) -> (*const u8, *const u8) {
        let (top, bottom) = (&buf[i..i + 2], &buf[i + stride..i + stride + 2]);
        (top.as_ptr().cast(), bottom.as_ptr().cast())
    }

    /// SAFETY: `top` and `bottom` must each point to 8 readable bytes.
    #[inline(always)]
    unsafe fn load(top: *const u8, bottom: *const u8) -> __m128i {
        // SAFETY: the caller's promise; `_mm_loadl_epi64` reads 8 bytes, unaligned.
        unsafe { _mm_unpacklo_epi64(_mm_loadl_epi64(top.cast()), _mm_loadl_epi64(bottom.cast())) }
    }

    #[inline(always)]
    pub fn less(buf: &[f32], i: usize, stride: usize, z: &[f32; 4], mask: u32) -> u32 {
        let (top, bottom) = rows(buf, i, stride);
        // SAFETY: `rows` checked both 8-byte runs; `z` is 16 bytes.
        let pass = unsafe {
            _mm_movemask_ps(_mm_cmplt_ps(
                _mm_loadu_ps(z.as_ptr()),
                _mm_castsi128_ps(load(top, bottom)),
            ))
        };
        mask & pass as u32
    }

    #[inline(always)]
    pub fn store<T: Copy>(buf: &mut [T], i: usize, stride: usize, mask: u32, value: [T; 4]) {
        let (top, bottom) = rows(buf, i, stride);
        let (top, bottom) = (top.cast_mut(), bottom.cast_mut());
        // SAFETY: `rows` checked both 8-byte runs of `buf`, borrowed mutably here, so the
        // pointers may be written; `value` is 16 bytes (`T` is 4, checked by the caller).
        unsafe {
            let bit = _mm_set_epi32(8, 4, 2, 1);
            let keep = _mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(mask as i32), bit), bit);
            let new = _mm_loadu_si128(value.as_ptr().cast());
            let out = _mm_or_si128(_mm_and_si128(keep, new), _mm_andnot_si128(keep, load(top, bottom)));
            _mm_storel_epi64(top.cast(), out);
            _mm_storel_epi64(bottom.cast(), _mm_unpackhi_epi64(out, out));
        }
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
mod imp {
    pub use super::portable::{less, store};
}

/// The same lane by lane (the store is `fragment::store_lanes`, the generic one): what other
/// targets run, and the reference of the tests.
#[cfg_attr(all(target_arch = "x86_64", target_feature = "sse2"), allow(dead_code))]
mod portable {
    #[inline(always)]
    pub fn less(buf: &[f32], i: usize, stride: usize, z: &[f32; 4], mask: u32) -> u32 {
        let d = [buf[i], buf[i + 1], buf[i + stride], buf[i + stride + 1]];
        let mut pass = 0;
        for l in 0..4 {
            pass |= ((z[l] < d[l]) as u32) << l;
        }
        mask & pass
    }

    #[cfg_attr(all(target_arch = "x86_64", target_feature = "sse2"), allow(unused_imports))]
    pub use super::super::fragment::store_lanes as store;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::xorshift::XorShift32;

    /// Random depths (NaN, ±0, ∞ and ties among them) and masks in a padded 6-wide buffer:
    /// the test and the stores equal the lane-by-lane reference, and touch nothing else.
    #[test]
    fn equals_the_lane_by_lane_reference() {
        let mut rng = XorShift32(0x0dd_ba11);
        let pick = [0.0f32, -0.0, 0.5, 1.0, f32::INFINITY, f32::NAN, 0.25, -1.0];
        let value = |rng: &mut XorShift32| {
            let b = rng.bits();
            if b % 3 == 0 {
                f32::from_bits(rng.bits())
            } else {
                pick[(b >> 8) as usize % pick.len()]
            }
        };
        let stride = 6;
        for _ in 0..20_000 {
            let buf: Vec<f32> = (0..stride * 4).map(|_| value(&mut rng)).collect();
            let z: [f32; 4] = core::array::from_fn(|_| value(&mut rng));
            let (i, mask) = (
                (rng.bits() % 3) as usize * 2 + stride * (rng.bits() % 3) as usize,
                rng.bits() & 15,
            );
            assert_eq!(
                less(&buf, i, stride, &z, mask),
                portable::less(&buf, i, stride, &z, mask)
            );
            let (mut a, mut b) = (buf.clone(), buf.clone());
            store(&mut a, i, stride, mask, z);
            portable::store(&mut b, i, stride, mask, z);
            assert_eq!(
                a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                b.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            );
            let ids: [u32; 4] = core::array::from_fn(|_| rng.bits());
            let (mut a, mut b) = (vec![7u32; stride * 4], vec![7u32; stride * 4]);
            store(&mut a, i, stride, mask, ids);
            portable::store(&mut b, i, stride, mask, ids);
            assert_eq!(a, b);
        }
    }
}
