//! Colour and depth buffers, and the resolve from linear f32 to 8-bit pixels.

use super::fragment::Target;
use super::{Encoding, Shader};
use crate::color;
use crate::math::lanes::V3;
use glam::Vec3;

/// The depth buffer's initial value. Clipping already keeps `z/w ≤ 1`, so clearing to +∞ (and
/// not to 1) lets a surface exactly on the far plane pass the LESS test.
pub const DEPTH_CLEAR: f32 = f32::INFINITY;

/// Colour and depth of a window of the frame (a tile, or the whole frame for the oracle), row
/// major with [`Buffers::stride`]. Both sides are padded to even, so that every 2×2 quad at
/// even coordinates inside the window has its four pixels in the buffers, however an odd frame
/// edge cuts it: a quad's depths are read and written as four lanes with no per-lane branch
/// (`fragment::depth_pass`). Rows have two more pixels, so that a 4×2 block of the
/// visibility pass (`block`) starting at any even column of the window reads and writes its
/// rows as 16 bytes. The padding is never covered (the coverage masks exclude pixels outside
/// the window) and never resolved.
pub struct Buffers {
    pub color: Vec<Vec3>,
    pub depth: Vec<f32>,
    /// The visible triangle of each pixel (deferred tiles only; see `tile`). Never cleared:
    /// it is written with the depth, so it holds an id exactly where the depth is no longer
    /// [`DEPTH_CLEAR`].
    pub ids: Vec<u32>,
    /// Pixels from one row to the next: the window's width, rounded up to even, plus two.
    pub stride: usize,
}

impl Buffers {
    /// Buffers for a `width` × `height` window, cleared.
    pub fn new(width: usize, height: usize, clear: Vec3) -> Self {
        let mut b = Buffers {
            color: Vec::new(),
            depth: Vec::new(),
            ids: Vec::new(),
            stride: 0,
        };
        b.reset(width, height, clear, true, false);
        b
    }

    /// Clears the buffers for a new `width` × `height` window, growing them if needed; the
    /// tiled path keeps one `Buffers` per worker and reuses it for every tile it draws. With
    /// `color` false the colours are left as they are (the caller resolves unwritten pixels
    /// from the depth, see [`resolve_row`]); with `ids` there are ids to hold too.
    pub fn reset(&mut self, width: usize, height: usize, clear: Vec3, color: bool, ids: bool) {
        self.stride = width.next_multiple_of(2) + 2;
        let pixels = self.stride * height.next_multiple_of(2);
        if self.color.len() < pixels {
            self.color.resize(pixels, clear);
            self.depth.resize(pixels, DEPTH_CLEAR);
        }
        if color {
            self.color[..pixels].fill(clear);
        }
        self.depth[..pixels].fill(DEPTH_CLEAR);
        if ids && self.ids.len() < pixels {
            self.ids.resize(pixels, 0);
        }
    }

    /// The quads' view of these buffers, for the window whose top-left pixel is `(x0, y0)`
    /// (even, so that quads are aligned alike in the window and in the frame), and the ids.
    pub fn target(&mut self, x0: i32, y0: i32) -> (Target<'_>, &mut [u32]) {
        debug_assert!(x0 % 2 == 0 && y0 % 2 == 0 && self.stride % 2 == 0);
        let target = Target {
            color: &mut self.color,
            depth: &mut self.depth,
            x0,
            y0,
            stride: self.stride,
        };
        (target, &mut self.ids)
    }
}

/// The pixels of a run of at most 32 depths that no triangle reached: bit `i` is set where
/// `depth[i]` is still [`DEPTH_CLEAR`]. One comparison per depth folded into a mask, which
/// LLVM does in vector registers, where a test per pixel was a load and a branch each: the
/// resolve and the deferred shading pass skip the background a run at a time.
///
/// Whole runs (the resolve's `RUN` of 16, the shading pass's 32) take `cleared_run`. Folded
/// over a slice, LLVM made the resolve's runs a loop with a variable shift a step: 40 of the
/// 96 instructions a Gouraud frame's resolve spent on a run.
#[inline(always)]
pub fn cleared(depth: &[f32]) -> u32 {
    debug_assert!(depth.len() <= 32);
    if let Ok(run) = <&[f32; 32]>::try_from(depth) {
        return cleared_run(run);
    }
    if let Ok(run) = <&[f32; RUN]>::try_from(depth) {
        return cleared_run(run);
    }
    cleared_in(depth)
}

/// [`cleared`] of a whole run, written out in SSE2 (the baseline of every x86-64): a compare
/// and a `movmskps` per four depths. The fold of [`cleared_in`] over an array of known
/// length, which the compiler could unroll, came out as shuffles and a dozen single-bit
/// moves.
#[inline(always)]
fn cleared_run<const N: usize>(depth: &[f32; N]) -> u32 {
    const { assert!(N % 4 == 0 && N <= 32) };
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    {
        use core::arch::x86_64::{_mm_cmpeq_ps, _mm_loadu_ps, _mm_movemask_ps, _mm_set1_ps};
        let mut m = 0;
        for j in 0..N / 4 {
            // SAFETY: SSE2 is enabled for the whole build; the load reads `depth[4j..4j + 4]`.
            let clear = unsafe { _mm_cmpeq_ps(_mm_loadu_ps(depth.as_ptr().add(4 * j)), _mm_set1_ps(DEPTH_CLEAR)) };
            m |= (unsafe { _mm_movemask_ps(clear) } as u32) << (4 * j);
        }
        m
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    cleared_in(depth)
}

/// [`cleared`] of a slice, or of an array inlined as one.
#[inline(always)]
fn cleared_in(depth: &[f32]) -> u32 {
    let clear = |d: f32| u32::from(d == DEPTH_CLEAR);
    let quads = depth.chunks_exact(4);
    let (rest, whole) = (quads.remainder(), 4 * quads.len());
    // Four at a time, each four a constant shift: LLVM makes one `movmskps` of each.
    let m = quads.enumerate().fold(0, |m, (j, q)| {
        m | (clear(q[0]) | clear(q[1]) << 1 | clear(q[2]) << 2 | clear(q[3]) << 3) << (4 * j)
    });
    rest.iter()
        .enumerate()
        .fold(m, |m, (i, &d)| m | clear(d) << (whole + i))
}

/// Writes lane `k`'s colour of `c` to `color[at[k]]`, for each `k < n`: a deferred batch's
/// colours into the tile's buffer. `at` must rise from lane to lane (the shading pass's scan
/// order), so that eight lanes whose indices span eight are eight neighbours.
///
/// Eight neighbours (most of a batch: its pixels run along the tile's rows) take an AVX2
/// transpose to `x y z` order and three 32-byte stores, some 2 instructions a pixel where a
/// copy a pixel took 12; the others, and every lane without AVX2, a copy each.
#[inline(always)]
pub fn write_colors<const N: usize>(
    isa: crate::math::simd::Isa,
    c: &V3<N>,
    at: &[u32; N],
    n: usize,
    color: &mut [Vec3],
) {
    assert!(n <= N);
    debug_assert!(at[..n].windows(2).all(|w| w[0] < w[1]), "{:?}", &at[..n]);
    let mut k = 0;
    #[cfg(target_arch = "x86_64")]
    if isa.avx2() {
        while k + 8 <= n {
            if at[k + 7] == at[k] + 7 {
                let to = &mut color[at[k] as usize..at[k] as usize + 8];
                // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`);
                // `k + 8 ≤ n ≤ N` lanes are read, and `to` is eight colours.
                unsafe { avx2::eight(c, k, to) };
            } else {
                for j in k..k + 8 {
                    color[at[j] as usize] = c.lane(j);
                }
            }
            k += 8;
        }
    }
    let _ = isa;
    for j in k..n {
        color[at[j] as usize] = c.lane(j);
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use crate::math::lanes::V3;
    use core::arch::x86_64::{
        _mm256_blend_ps, _mm256_loadu_ps, _mm256_permute_ps, _mm256_permute2f128_ps, _mm256_storeu_ps,
    };
    use glam::Vec3;

    const _: () = assert!(size_of::<Vec3>() == 12 && align_of::<Vec3>() == 4);

    /// Lanes `k..k + 8` of `c` into `to` as `x y z` triples. In each 128-bit half (four
    /// pixels, `a b c d`), `x` turned to `a d c b`, `y` to `b a d c` and `z` to `c b a d`
    /// put every component where two blends pick it: `xa ya za xb | yb zb xc yc | zc xd yd
    /// zd`. The halves' twelve floats then go out as three registers.
    ///
    /// SAFETY: the CPU must have AVX2, and `k + 8 ≤ N`.
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    pub unsafe fn eight<const N: usize>(c: &V3<N>, k: usize, to: &mut [Vec3]) {
        assert!(to.len() == 8);
        // SAFETY: eight floats from lane `k` of each component (the caller's `k + 8 ≤ N`).
        let (x, y, z) = unsafe {
            (
                _mm256_loadu_ps(c.x.as_ptr().add(k)),
                _mm256_loadu_ps(c.y.as_ptr().add(k)),
                _mm256_loadu_ps(c.z.as_ptr().add(k)),
            )
        };
        let (x, y, z) = (
            _mm256_permute_ps::<0b01_10_11_00>(x),
            _mm256_permute_ps::<0b10_11_00_01>(y),
            _mm256_permute_ps::<0b11_00_01_10>(z),
        );
        // Per half: the first, second and third four floats of its twelve.
        let first = _mm256_blend_ps::<0x44>(_mm256_blend_ps::<0x22>(x, y), z);
        let second = _mm256_blend_ps::<0x44>(_mm256_blend_ps::<0x22>(y, z), x);
        let third = _mm256_blend_ps::<0x44>(_mm256_blend_ps::<0x22>(z, x), y);
        let out = to.as_mut_ptr().cast::<f32>();
        // SAFETY: `to` is eight `Vec3`s, 24 floats (`Vec3` is three `f32`, asserted above).
        unsafe {
            _mm256_storeu_ps(out, _mm256_permute2f128_ps::<0x20>(first, second));
            _mm256_storeu_ps(out.add(8), _mm256_blend_ps::<0xf0>(third, first));
            _mm256_storeu_ps(out.add(16), _mm256_permute2f128_ps::<0x31>(second, third));
        }
    }
}

/// The 8-bit value of one pixel's accumulated colour under shader `S`.
#[inline]
pub fn resolve_pixel<S: Shader>(shader: &S, c: Vec3) -> [u8; 3] {
    let v = shader.resolve(c);
    match S::ENCODING {
        Encoding::Srgb => color::encode_rgb([v.x, v.y, v.z]),
        Encoding::Direct => [
            color::encode_direct(v.x),
            color::encode_direct(v.y),
            color::encode_direct(v.z),
        ],
    }
}

/// Pixels per run of [`resolve_row_srgb`].
const RUN: usize = 16;

/// The clear colour's bytes ([`resolve_pixel`]), alone and as a run of 16 pixels: made
/// once per frame. Made per row, the run's 48 one-byte stores stalled the wide loads that
/// copied it into the row (store forwarding).
pub struct Clear {
    px: [u8; 3],
    run: [u8; 3 * RUN],
}

impl Clear {
    pub fn new<S: Shader>(shader: &S, clear: Vec3) -> Clear {
        let px = resolve_pixel(shader, clear);
        Clear {
            px,
            run: core::array::from_fn(|i| px[i % 3]),
        }
    }
}

/// [`resolve_row`] of an sRGB shader, in runs of [`RUN`] pixels. The row is resolved in place
/// (nothing to do for the usual identity resolve) and read as its floats. A run that no
/// triangle reached ([`cleared`]) takes the clear colour's 48 bytes in one copy; any other
/// is encoded together ([`color::encode_slice`], eight channels at a time where the shader's
/// [`Shader::isa`] has AVX2), then its unwritten pixels get the clear colour's bytes. Each
/// byte is [`resolve_pixel`]'s: the same resolve and per-channel encoding.
///
/// The whole runs are taken as arrays and the rest after them, so that every length in a
/// whole run is known when it is compiled. As chunks of a length known at run time, a run's
/// bounds, lengths and their checks were 37 of its 56 instructions outside the encoder and
/// the mask (callgrind, a Gouraud frame, twenty-seventh pass: the resolve 10.5 M instructions
/// with the masks' loop and these, 6.7 M now).
fn resolve_row_srgb<S: Shader>(shader: &S, src: &mut [Vec3], unwritten: Option<(&[f32], &Clear)>, dst: &mut [u8]) {
    let isa = shader.isa();
    for c in src.iter_mut() {
        *c = shader.resolve(*c);
    }
    let flat: &[f32] = bytemuck::cast_slice(src);
    assert_eq!(flat.len(), dst.len(), "one byte per channel");
    let depth_at = |k: usize, n: usize| unwritten.map(|(depth, clear)| (&depth[k * RUN..][..n], clear));
    let (mut runs, mut out) = (flat.chunks_exact(3 * RUN), dst.chunks_exact_mut(3 * RUN));
    let whole = runs.len();
    for (k, (run, out)) in (&mut runs).zip(&mut out).enumerate() {
        // Chunks of exactly `3 · RUN`: the conversions cannot fail.
        let (run, out): (&[f32; 3 * RUN], &mut [u8; 3 * RUN]) = (run.try_into().unwrap(), out.try_into().unwrap());
        resolve_run(isa, run, out, depth_at(k, RUN));
    }
    let (rest, out_rest) = (runs.remainder(), out.into_remainder());
    if !rest.is_empty() {
        resolve_run(isa, rest, out_rest, depth_at(whole, rest.len() / 3));
    }
}

/// One run of [`resolve_row_srgb`]: `flat`'s channels into `dst`, and `unwritten`'s depths
/// of its pixels.
#[inline(always)]
fn resolve_run(isa: crate::math::simd::Isa, flat: &[f32], dst: &mut [u8], unwritten: Option<(&[f32], &Clear)>) {
    let mut fill = 0u32;
    if let Some((depth, clear)) = unwritten {
        fill = cleared(depth);
        // Most of a frame is background, in long runs: no need to encode those.
        if fill == u32::MAX >> (32 - depth.len()) {
            // A whole run is a copy of known length, three 16-byte moves, where a length
            // known only at run time is a call of `memcpy`.
            match <&mut [u8; 3 * RUN]>::try_from(&mut *dst) {
                Ok(whole) => *whole = clear.run,
                Err(_) => dst.copy_from_slice(&clear.run[..dst.len()]),
            }
            return;
        }
    }
    color::encode_slice(isa, flat, dst);
    if let Some((_, clear)) = unwritten {
        while fill != 0 {
            let i = 3 * fill.trailing_zeros() as usize;
            dst[i..i + 3].copy_from_slice(&clear.px);
            fill &= fill - 1;
        }
    }
}

/// Resolves a row of pixels into `dst` (3 bytes each), each the bytes of [`resolve_pixel`].
/// The row's colours are scratch afterwards: sRGB shaders resolve them in place.
///
/// With `unwritten = Some((depth, clear))` a pixel whose depth is still [`DEPTH_CLEAR`] is the
/// clear colour ([`Clear`]) whatever its colour entry holds: with a LESS test every written
/// pixel has a finite depth (z/w ≤ 1 after clipping), so the colour buffer need not be
/// cleared. Such pixels get the clear colour's bytes, encoded once per frame. sRGB shaders
/// encode the others in runs (`resolve_row_srgb`); display-referred ones (the debug views) one
/// by one, and without a depth test (blending, the overdraw view), where neighbouring pixels
/// are often equal, through a cache of the last encoded value keyed on the exact bits. On the
/// lit surface that cache measured slower than encoding every pixel.
#[inline]
pub fn resolve_row<S: Shader>(shader: &S, src: &mut [Vec3], unwritten: Option<(&[f32], &Clear)>, dst: &mut [u8]) {
    if S::ENCODING == Encoding::Srgb {
        return resolve_row_srgb(shader, src, unwritten, dst);
    }
    let dst = dst.chunks_exact_mut(3);
    if let Some((depth, clear)) = unwritten {
        // The background comes in runs, the surface hardly ever repeats a colour (lit or
        // interpolated), so written pixels are encoded without looking for one.
        for ((out, &c), &d) in dst.zip(&*src).zip(depth) {
            let px = if d == DEPTH_CLEAR {
                clear.px
            } else {
                resolve_pixel(shader, c)
            };
            out.copy_from_slice(&px);
        }
        return;
    }
    let mut last_key = None;
    let mut last = [0u8; 3];
    for (out, &c) in dst.zip(&*src) {
        let key = c.to_array().map(f32::to_bits);
        if last_key != Some(key) {
            last = resolve_pixel(shader, c);
            last_key = Some(key);
        }
        out.copy_from_slice(&last);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::xorshift::XorShift32;

    /// Every instruction set's `write_colors` puts lane `k`'s colour at `at[k]` for each
    /// `k < n` and writes nothing else: batches of every length whose indices rise in runs of
    /// neighbours broken by gaps, so that groups of eight are whole runs, cut runs and none.
    #[test]
    fn colors_go_to_their_pixels_and_nowhere_else() {
        use crate::math::simd::Simd;
        let mut rng = XorShift32(0xc010_0125);
        let mut unit = || (rng.bits() >> 8) as f32 / (1 << 24) as f32;
        let mut seen = [0usize; 2];
        for round in 0..400usize {
            let n = round % 33;
            let c = V3::<32>::new(
                core::array::from_fn(|_| unit()),
                core::array::from_fn(|_| unit()),
                core::array::from_fn(|_| unit()),
            );
            let mut at = [0u32; 32];
            let mut next = (unit() * 5.0) as u32;
            for a in &mut at {
                *a = next;
                // Mostly the next pixel, sometimes a gap (a row's end, a hidden pixel).
                next += if unit() < 0.9 { 1 } else { 2 + (unit() * 40.0) as u32 };
            }
            for g in (0..n.saturating_sub(7)).step_by(8) {
                seen[usize::from(at[g + 7] - at[g] == 7)] += 1;
            }
            let mut want = vec![Vec3::splat(-1.0); at[31] as usize + 9];
            for k in 0..n {
                want[at[k] as usize] = c.lane(k);
            }
            for simd in Simd::available() {
                let mut got = vec![Vec3::splat(-1.0); want.len()];
                write_colors(simd.resolve().unwrap(), &c, &at, n, &mut got);
                assert_eq!(got, want, "{simd:?}, n {n}, at {at:?}");
            }
        }
        assert!(seen[0] > 0 && seen[1] > 0, "groups cut and whole: {seen:?}");
    }

    /// Bit `i` of `cleared` is `depth[i] == DEPTH_CLEAR`, for every run length up to 32 and
    /// depths that are cleared, finite, −∞, NaN or ±0, in random patterns.
    #[test]
    fn cleared_is_the_comparison_of_each_depth() {
        let mut rng = XorShift32(0xc1ea_0001);
        let values = [DEPTH_CLEAR, 0.5, 1.0, 0.0, -0.0, f32::NEG_INFINITY, f32::NAN, f32::MAX];
        for len in 0..=32 {
            for _ in 0..200 {
                let depth: Vec<f32> = (0..len).map(|_| values[(rng.bits() % 8) as usize]).collect();
                let want = (0..len).fold(0u32, |m, i| m | u32::from(depth[i] == DEPTH_CLEAR) << i);
                assert_eq!(cleared(&depth), want, "{depth:?}");
            }
        }
    }
}
