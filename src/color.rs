//! Linear light → sRGB 8-bit: the one place where woven's f32 image becomes bytes.
//!
//! The quantisation is defined so that it can be reproduced exactly by any other implementation:
//!
//! * the transfer function is the sRGB one (IEC 61966-2-1): `12.92·c` below `0.0031308`,
//!   `1.055·c^(1/2.4) − 0.055` above;
//! * the 8-bit code of a linear value `c` is the number of thresholds `T_k ≤ c`, `k = 1..=255`,
//!   where `T_k` is the linear value whose sRGB encoding is exactly `(k − ½)/255`, computed in f64
//!   and rounded once to f32. This is "encode, scale by 255, round half up", evaluated in linear
//!   space so that no `pow` runs per pixel;
//! * values below `T_1` (including negatives, NaN and −∞) give 0, values at or above `T_255`
//!   (including +∞) give 255.
//!
//! Evaluating that rule fast, and still exactly: the top 16 bits of a positive f32 below 1 (its
//! exponent and 7 mantissa bits) pick one of 16,256 buckets, each a range of floats 0.8% wide;
//! no bucket holds more than one threshold (checked when the table is built), so a table of the
//! code at each bucket's first float and the bucket's threshold, if any, finishes the count
//! with one comparison. The plain binary search over the thresholds,
//! [`encode_channel_reference`], is the definition the fast path is tested against. Debug
//! views, whose values are already display values, use [`encode_direct`] instead.

use crate::math::simd::Isa;
use std::sync::OnceLock;

/// sRGB decoding (sRGB-encoded value in [0, 1] → linear), in f64.
fn srgb_to_linear_f64(s: f64) -> f64 {
    if s <= 0.04045 {
        s / 12.92
    } else {
        libm::pow((s + 0.055) / 1.055, 2.4)
    }
}

/// sRGB encoding (linear → encoded), in f64; used by tests and by code that reasons about
/// displayed values.
pub fn linear_to_srgb_f64(c: f64) -> f64 {
    if c <= 0.0031308 {
        12.92 * c
    } else {
        1.055 * libm::pow(c, 1.0 / 2.4) - 0.055
    }
}

/// `table[0] = −∞`, `table[k] = T_k` for k = 1..=255: searching it for the last entry `≤ c`
/// gives the code directly.
fn thresholds() -> &'static [f32; 256] {
    static TABLE: OnceLock<[f32; 256]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = [f32::NEG_INFINITY; 256];
        for (k, slot) in t.iter_mut().enumerate().skip(1) {
            *slot = srgb_to_linear_f64((k as f64 - 0.5) / 255.0) as f32;
        }
        t
    })
}

/// Buckets: positive floats below 1.0 have `bits >> 16` below this.
const BUCKETS: usize = (0x3f80_0000u32 >> 16) as usize;

/// Per bucket, one word: `code << 17 | low`. `code` is the code of the bucket's first float;
/// `low` is the low 16 bits of the one threshold inside the bucket, or `1 << 16` if there is
/// none. No bucket holds two (checked when the table is built: consecutive thresholds are at
/// least 1.5 buckets apart), so a value's code is `code`, plus one if its own low 16 bits reach
/// `low`: within a bucket the top 16 bits are the same, and positive floats order as their
/// bits. One table read and an integer comparison, with nothing read after it.
///
/// One more bucket than [`BUCKETS`]: the one of 1.0, where every value at or above 1 is
/// clamped, with code 255 and no threshold.
struct Tables {
    bucket: Box<[u32; BUCKETS + 1]>,
}

/// `low` of a bucket without a threshold: above every float's low 16 bits.
const NONE: u32 = 1 << 16;

fn tables() -> &'static Tables {
    static TABLES: OnceLock<Tables> = OnceLock::new();
    TABLES.get_or_init(|| {
        let t = thresholds();
        let mut bucket = Box::new([0u32; BUCKETS + 1]);
        for (b, word) in bucket.iter_mut().enumerate() {
            let b = b as u32;
            let code = encode_with(t, f32::from_bits(b << 16));
            // The first threshold after the bucket's first float, if it is inside the bucket.
            let next = t.get(usize::from(code) + 1).map(|n| n.to_bits());
            let low = match next {
                Some(n) if n >> 16 == b => n & 0xffff,
                _ => NONE,
            };
            if b < BUCKETS as u32 {
                let last = encode_with(t, f32::from_bits(b << 16 | 0xffff));
                assert!(last - code <= 1, "bucket {b} holds more than one threshold");
            }
            *word = u32::from(code) << 17 | low;
        }
        Tables { bucket }
    })
}

/// The 8-bit sRGB code of one linear channel value (see the module docs for the exact rule).
#[inline]
pub fn encode_channel(c: f32) -> u8 {
    encode_fast(tables(), c)
}

/// Without a branch (the channels of neighbouring lit pixels fall on both sides of 0 and 1
/// unpredictably): the value is clamped to `[0, 1]` in its bits, then looked up.
#[inline(always)]
fn encode_fast(tab: &Tables, c: f32) -> u8 {
    // `max` returns the other operand for NaN, so NaN and the negatives become a zero (of
    // either sign: the mask clears it); everything from 1.0 up, +∞ included, becomes 1.0,
    // whose bucket has code 255 and no threshold.
    const ONE: u32 = 0x3f80_0000;
    let bits = (c.max(0.0).to_bits() & 0x7fff_ffff).min(ONE);
    let word = tab.bucket[(bits >> 16) as usize];
    ((word >> 17) + u32::from(bits & 0xffff >= word & 0x1_ffff)) as u8
}

/// [`encode_channel`] of each value of `src` into the byte of `dst` at the same index: a row
/// of RGB floats becomes its RGB bytes. Lengths must match.
///
/// With AVX2 ([`Isa::avx2`]) eight values at a time: the clamp, the comparison and the packing
/// in vector registers, the table read a gather. The same read and comparison as
/// [`encode_channel`], so the same bytes.
pub fn encode_slice(isa: Isa, src: &[f32], dst: &mut [u8]) {
    assert_eq!(src.len(), dst.len(), "encode_slice: one byte per value");
    let tab = tables();
    #[cfg(target_arch = "x86_64")]
    if isa.avx2() {
        // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
        return unsafe { encode_slice_avx2(tab, src, dst) };
    }
    let _ = isa;
    for (d, &c) in dst.iter_mut().zip(src) {
        *d = encode_fast(tab, c);
    }
}

/// [`encode_slice`] in AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
fn encode_slice_avx2(tab: &Tables, src: &[f32], dst: &mut [u8]) {
    use core::arch::x86_64::{
        __m128i, _mm_storel_epi64, _mm_unpacklo_epi32, _mm256_add_epi32, _mm256_and_si256, _mm256_castps_si256,
        _mm256_castsi256_si128, _mm256_cmpgt_epi32, _mm256_extracti128_si256, _mm256_i32gather_epi32, _mm256_loadu_ps,
        _mm256_max_ps, _mm256_min_epi32, _mm256_packus_epi16, _mm256_packus_epi32, _mm256_set1_epi32,
        _mm256_setzero_ps, _mm256_srli_epi32, _mm256_sub_epi32,
    };
    let n = src.len() / 8 * 8;
    let words = tab.bucket.as_ptr().cast::<i32>();
    for i in (0..n).step_by(8) {
        // SAFETY: `i + 8 ≤ n ≤ src.len() = dst.len()`, so the load reads `src[i..i + 8]` and
        // the store writes `dst[i..i + 8]`. The gather: a bucket is at most `BUCKETS` (the
        // bits are clamped to 1.0's), the table's last word.
        unsafe {
            // encode_fast: clamp in the bits, then the bucket's word. `max` returns its second
            // operand (0) for NaN, as `f32::max` does here.
            let bits = _mm256_min_epi32(
                _mm256_and_si256(
                    _mm256_castps_si256(_mm256_max_ps(_mm256_loadu_ps(src.as_ptr().add(i)), _mm256_setzero_ps())),
                    _mm256_set1_epi32(0x7fff_ffff),
                ),
                _mm256_set1_epi32(0x3f80_0000),
            );
            let word = _mm256_i32gather_epi32::<4>(words, _mm256_srli_epi32::<16>(bits));
            // `low ≤ own` as `own + 1 > low` (both below 2^17, so the signed comparison is
            // the unsigned one), all ones, −1, where true: subtracting it counts the threshold.
            let own = _mm256_add_epi32(_mm256_and_si256(bits, _mm256_set1_epi32(0xffff)), _mm256_set1_epi32(1));
            let low = _mm256_and_si256(word, _mm256_set1_epi32(0x1_ffff));
            let k = _mm256_sub_epi32(_mm256_srli_epi32::<17>(word), _mm256_cmpgt_epi32(own, low));
            // Eight codes (each ≤ 255) to eight bytes: the packs work within 128-bit halves.
            let b = _mm256_packus_epi16(_mm256_packus_epi32(k, k), _mm256_packus_epi32(k, k));
            let out = _mm_unpacklo_epi32(_mm256_castsi256_si128(b), _mm256_extracti128_si256::<1>(b));
            _mm_storel_epi64(dst.as_mut_ptr().add(i).cast::<__m128i>(), out);
        }
    }
    for (d, &c) in dst[n..].iter_mut().zip(&src[n..]) {
        *d = encode_fast(tab, c);
    }
}

/// The definition: the number of thresholds `≤ c`, by binary search.
pub fn encode_channel_reference(c: f32) -> u8 {
    encode_with(thresholds(), c)
}

#[inline]
fn encode_with(t: &[f32; 256], c: f32) -> u8 {
    // Binary search for the largest k with t[k] <= c; t[0] = -inf so k >= 0 always holds
    // except for NaN, whose comparisons are all false and which therefore stays at 0.
    let mut k = 0usize;
    let mut step = 128usize;
    while step > 0 {
        let probe = k + step;
        k = if t[probe] <= c { probe } else { k };
        step >>= 1;
    }
    k as u8
}

/// Encodes a linear RGB triple.
#[inline]
pub fn encode_rgb(rgb: [f32; 3]) -> [u8; 3] {
    let t = tables();
    [encode_fast(t, rgb[0]), encode_fast(t, rgb[1]), encode_fast(t, rgb[2])]
}

/// The 8-bit code of a value that is already display-referred (debug views):
/// `floor(clamp(v, 0, 1) · 255 + ½)`, with NaN giving 0.
#[inline]
pub fn encode_direct(v: f32) -> u8 {
    // NaN survives the clamp, and Rust's float → int cast turns it into 0.
    (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

/// The linear value that a code displays (the centre of its bucket, not a threshold).
pub fn decode_channel(code: u8) -> f32 {
    srgb_to_linear_f64(code as f64 / 255.0) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_encode_then_round_half_up() {
        // Away from the thresholds themselves (where f32 rounding of T_k decides), the table
        // must agree with the textbook formula evaluated in f64.
        for i in 0..=100_000 {
            let c = i as f64 / 100_000.0;
            let exact = linear_to_srgb_f64(c) * 255.0;
            let frac = exact - exact.floor();
            if (frac - 0.5).abs() < 1e-4 {
                continue;
            }
            let want = (exact + 0.5).floor().clamp(0.0, 255.0) as u8;
            assert_eq!(encode_channel(c as f32), want, "c = {c}");
        }
    }

    #[test]
    fn fast_path_equals_the_definition() {
        // Every float within 4 ulps of every threshold, where a mistake would show first...
        for &t in thresholds().iter().skip(1) {
            for d in -4i32..=4 {
                let c = f32::from_bits((t.to_bits() as i32 + d) as u32);
                assert_eq!(encode_channel(c), encode_channel_reference(c), "c = {c:e}");
            }
        }
        // ...and a dense sweep over the bit patterns of [0, 1.5], and their negatives.
        let mut bits = 0u32;
        while bits < 1.5f32.to_bits() {
            let c = f32::from_bits(bits);
            assert_eq!(encode_channel(c), encode_channel_reference(c), "c = {c:e}");
            assert_eq!(encode_channel(-c), 0);
            bits += 97;
        }
        for c in [
            f32::NAN,
            -f32::NAN,
            0.0,
            -0.0,
            f32::from_bits(1),
            f32::MAX,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MIN_POSITIVE,
            1.0,
            0.99999994,
        ] {
            assert_eq!(encode_channel(c), encode_channel_reference(c), "c = {c:e}");
        }
    }

    /// The slice encoder, in every instruction set this machine has, is the definition: on
    /// the values next to every threshold, a sweep of [0, 1.5] and its negatives, the special
    /// values and random bit patterns, at every length up to 17 (the vector body and its tail).
    #[test]
    fn slices_are_the_definition() {
        let mut v: Vec<f32> = thresholds()
            .iter()
            .skip(1)
            .flat_map(|t| (-4i32..=4).map(move |d| f32::from_bits((t.to_bits() as i32 + d) as u32)))
            .collect();
        v.extend(
            (0..1.5f32.to_bits())
                .step_by(97)
                .flat_map(|b| [f32::from_bits(b), -f32::from_bits(b)]),
        );
        v.extend([
            f32::NAN,
            -f32::NAN,
            -0.0,
            f32::MAX,
            f32::INFINITY,
            f32::NEG_INFINITY,
            1.0,
            0.99999994,
        ]);
        let mut rng = crate::math::xorshift::XorShift32(0xc0de_cafe);
        v.extend((0..100_000).map(|_| f32::from_bits(rng.bits())));
        let want: Vec<u8> = v.iter().map(|&c| encode_channel_reference(c)).collect();
        for simd in crate::math::simd::Simd::available() {
            let isa = simd.resolve().unwrap();
            let mut got = vec![0u8; v.len()];
            encode_slice(isa, &v, &mut got);
            for (i, (&g, &w)) in got.iter().zip(&want).enumerate() {
                assert_eq!(g, w, "{}: c = {:e} ({:#x})", simd.name(), v[i], v[i].to_bits());
            }
            for len in 0..=17 {
                let mut got = vec![0u8; len];
                encode_slice(isa, &v[1000..1000 + len], &mut got);
                assert_eq!(got, want[1000..1000 + len], "{}, length {len}", simd.name());
            }
        }
    }

    #[test]
    fn extremes_and_non_finite() {
        assert_eq!(encode_channel(0.0), 0);
        assert_eq!(encode_channel(-1.0), 0);
        assert_eq!(encode_channel(f32::NAN), 0);
        assert_eq!(encode_channel(f32::NEG_INFINITY), 0);
        assert_eq!(encode_channel(1.0), 255);
        assert_eq!(encode_channel(7.5), 255);
        assert_eq!(encode_channel(f32::INFINITY), 255);
    }

    #[test]
    fn decode_is_a_right_inverse() {
        for code in 0..=255u8 {
            assert_eq!(encode_channel(decode_channel(code)), code);
        }
    }

    #[test]
    fn direct_rounds_half_up_and_clamps() {
        assert_eq!(encode_direct(0.5), 128);
        assert_eq!(encode_direct(127.0 / 255.0), 127);
        assert_eq!(encode_direct(-3.0), 0);
        assert_eq!(encode_direct(f32::NAN), 0);
        assert_eq!(encode_direct(2.0), 255);
    }

    #[test]
    fn monotone() {
        let mut last = 0u8;
        for i in 0..=20_000 {
            let c = encode_channel(i as f32 / 20_000.0);
            assert!(c >= last);
            last = c;
        }
        assert_eq!(last, 255);
    }
}
