//! `powf` in lanes, bit for bit the `libm` crate's (FreeBSD's `e_powf.c`, Sun's fdlibm: error
//! below 1 ulp, not correctly rounded).
//!
//! Golden images hold libm's bits, so a faster `pow` must give exactly those bits, and a
//! polynomial of our own would not. This is libm's algorithm with its special cases taken out:
//! its common path (finite positive normal `x ≠ 1`, finite `y` with `0 < |y| ≤ 2^27` and not
//! ±1, 2 or ½, no overflow) is nothing but `+ − × ÷` and bit masks, the same operations in
//! the same order, so it rounds identically on every IEEE 754 platform. Written once over
//! `[f32; N]` lanes: [`pow`] is `N = 1`, [`pow_lanes`] the same code over any number of lanes
//! (the shaders' batches take 32), which the compiler turns into SIMD (SSE2 on any x86-64).
//! Every lane outside the common path (NaN, ±0, ∞, negative or subnormal `x`, huge `y`,
//! overflow, `y·log2 x` exactly −150) falls back to `libm::powf` itself, so the function
//! equals libm's for every input.
//! `tests::matches_libm_everywhere` checks this on exhaustive and random inputs.

use super::lanes::{any, each, trunc_small};

// libm's constants, by bit pattern so that they are exactly libm's.
const BP: [f32; 2] = [1.0, 1.5];
const DP_H: [f32; 2] = [0.0, f32::from_bits(0x3f15_c000)];
const DP_L: [f32; 2] = [0.0, f32::from_bits(0x35d1_cfdc)];
const L1: f32 = f32::from_bits(0x3f19_999a);
const L2: f32 = f32::from_bits(0x3edb_6db7);
const L3: f32 = f32::from_bits(0x3eaa_aaab);
const L4: f32 = f32::from_bits(0x3e8b_a305);
const L5: f32 = f32::from_bits(0x3e6c_3255);
const L6: f32 = f32::from_bits(0x3e53_f142);
const P1: f32 = f32::from_bits(0x3e2a_aaab);
const P2: f32 = f32::from_bits(0xbb36_0b61);
const P3: f32 = f32::from_bits(0x388a_b355);
const P4: f32 = f32::from_bits(0xb5dd_ea0e);
const P5: f32 = f32::from_bits(0x3331_bb4c);
const LG2: f32 = f32::from_bits(0x3f31_7218);
const LG2_H: f32 = f32::from_bits(0x3f31_7200);
const LG2_L: f32 = f32::from_bits(0x35bf_be8c);
const CP: f32 = f32::from_bits(0x3f76_384f);
const CP_H: f32 = f32::from_bits(0x3f76_4000);
const CP_L: f32 = f32::from_bits(0xb8f6_23c6);

/// Keeps the high bits of `x` (`mask` over its bit pattern): libm's splitting into head and
/// tail, which makes products of heads exact.
#[inline(always)]
fn keep(x: f32, mask: u32) -> f32 {
    f32::from_bits(x.to_bits() & mask)
}

/// `x^y` lane by lane, each lane equal to `libm::powf(x[i], y[i])`, as a call of its own: the
/// one-lane [`pow`] and the benches. The shaders inline [`pow_lanes_inline`] into a call per
/// light, compiled in their own instruction set.
#[inline(never)]
pub fn pow_lanes<const N: usize>(x: [f32; N], y: [f32; N]) -> [f32; N] {
    pow_lanes_inline(x, y)
}

/// [`pow_lanes`], always inlined: for code compiled in more than one instruction set
/// ([`super::simd`]), each copy of which must hold its own.
///
/// The shaders call it over their whole 32-lane batch, four AVX2 registers a value. Each step
/// of `pow` waits on the one before, so its time is the chain's latency more than its count;
/// four registers a statement are four chains in flight. Its thirty live values then spill,
/// and over 16 lanes at a time (two calls for a batch) half as many did, but two chains
/// measured slower than four with the spills (twenty-third pass: criterion's
/// `pow16k/avx2/arrays16` 90 µs, `arrays32` 74 µs; aniso's frame −4%, phong's −4%).
#[inline(always)]
pub fn pow_lanes_inline<const N: usize>(x: [f32; N], y: [f32; N]) -> [f32; N] {
    // `y`'s bits, read only by the common-path test at the end, taken first: after the log2
    // (as [`pow_of_log2`] takes them), Phong's lights took 0.6 M instructions more a frame.
    // LLVM's schedule, not the arithmetic; the fabric's lights measured the other way.
    let hy = bits(y);
    let log = log2_lanes(x);
    exp2_of(x, &log, y, hy)
}

/// The bit patterns of `x`, as `i32` lanes.
#[inline(always)]
fn bits<const N: usize>(x: [f32; N]) -> [i32; N] {
    each(|i| x[i].to_bits() as i32)
}

/// libm's `log2 x` in `pow` as the sum `t1 + t2` of a head of 12 significant bits and a tail,
/// lane by lane: the half of `pow` that reads `x` alone.
///
/// Lanes that raise one base to several exponents take it once ([`pow_of_log2`]): the fabric
/// model's far field raises the half vector's `z` to each of its two lobes' exponents (and in
/// `aniso` the near field's lobe too). Each is the same number `pow_lanes_inline` computes on
/// its way, so the powers are the same bits.
#[derive(Clone, Copy, Debug)]
pub struct Log2<const N: usize> {
    t1: [f32; N],
    t2: [f32; N],
}

/// [`Log2`] of each lane of `x`.
#[inline(always)]
pub fn log2_lanes<const N: usize>(x: [f32; N]) -> Log2<N> {
    let hx = bits(x);

    // log2(x) = n + log2(ax), ax in [sqrt(2)/2, sqrt(2)) by the interval choice k.
    let j: [i32; N] = each(|i| hx[i] & 0x007f_ffff);
    let k: [bool; N] = each(|i| j[i] > 0x1c_c471 && j[i] < 0x5d_b3d7);
    let past: [bool; N] = each(|i| j[i] >= 0x5d_b3d7);
    let n: [i32; N] = each(|i| ((hx[i] >> 23) - 0x7f) + past[i] as i32);
    let ix: [i32; N] = each(|i| (j[i] | 0x3f80_0000) - if past[i] { 0x0080_0000 } else { 0 });
    let ax: [f32; N] = each(|i| f32::from_bits(ix[i] as u32));
    // The tables of two, as selects: an index per lane would be a gather. `k` is a `bool`,
    // not libm's index: as a `usize` its lanes were 64 bits wide, twice the registers.
    let pick = |table: [f32; 2], i: usize| if k[i] { table[1] } else { table[0] };
    let bp: [f32; N] = each(|i| pick(BP, i));

    // s = s_h + s_l = (ax − bp) / (ax + bp).
    let u: [f32; N] = each(|i| ax[i] - bp[i]);
    let v: [f32; N] = each(|i| 1.0 / (ax[i] + bp[i]));
    let s: [f32; N] = each(|i| u[i] * v[i]);
    let s_h: [f32; N] = each(|i| keep(s[i], 0xffff_f000));
    let t_h: [f32; N] = each(|i| {
        let is = ((ix[i] as u32 >> 1) & 0xffff_f000) | 0x2000_0000;
        f32::from_bits(is.wrapping_add(0x0040_0000).wrapping_add((k[i] as u32) << 21))
    });
    let t_l: [f32; N] = each(|i| ax[i] - (t_h[i] - bp[i]));
    let s_l: [f32; N] = each(|i| v[i] * ((u[i] - s_h[i] * t_h[i]) - s_h[i] * t_l[i]));

    // log(ax) as a polynomial in s, then log2(x) = t1 + t2.
    let s2: [f32; N] = each(|i| s[i] * s[i]);
    let r: [f32; N] = each(|i| {
        let s2 = s2[i];
        let r = s2 * s2 * (L1 + s2 * (L2 + s2 * (L3 + s2 * (L4 + s2 * (L5 + s2 * L6)))));
        r + s_l[i] * (s_h[i] + s[i])
    });
    let sh2: [f32; N] = each(|i| s_h[i] * s_h[i]);
    let t_h: [f32; N] = each(|i| keep(3.0 + sh2[i] + r[i], 0xffff_f000));
    let t_l: [f32; N] = each(|i| r[i] - ((t_h[i] - 3.0) - sh2[i]));
    let u: [f32; N] = each(|i| s_h[i] * t_h[i]);
    let v: [f32; N] = each(|i| s_l[i] * t_h[i] + t_l[i] * s[i]);
    let p_h: [f32; N] = each(|i| keep(u[i] + v[i], 0xffff_f000));
    let p_l: [f32; N] = each(|i| v[i] - (p_h[i] - u[i]));
    let z_h: [f32; N] = each(|i| CP_H * p_h[i]);
    let z_l: [f32; N] = each(|i| CP_L * p_h[i] + p_l[i] * CP + pick(DP_L, i));
    let t: [f32; N] = each(|i| n[i] as f32);
    let t1: [f32; N] = each(|i| keep(((z_h[i] + z_l[i]) + pick(DP_H, i)) + t[i], 0xffff_f000));
    let t2: [f32; N] = each(|i| z_l[i] - (((t1[i] - t[i]) - pick(DP_H, i)) - z_h[i]));
    Log2 { t1, t2 }
}

/// `x^y` lane by lane from `log`, which must be [`log2_lanes`] of `x`: [`pow_lanes_inline`]'s
/// second half, the same operations in the same order, so the same bits.
#[inline(always)]
pub fn pow_of_log2<const N: usize>(x: [f32; N], log: &Log2<N>, y: [f32; N]) -> [f32; N] {
    exp2_of(x, log, y, bits(y))
}

/// [`pow_of_log2`] with `hy` the bits of `y`.
#[inline(always)]
fn exp2_of<const N: usize>(x: [f32; N], log: &Log2<N>, y: [f32; N], hy: [i32; N]) -> [f32; N] {
    let Log2 { t1, t2 } = log;
    let iy: [i32; N] = each(|i| hy[i] & 0x7fff_ffff);

    // y·log2(x) = p_h + p_l, with y split so that y1·t1 is exact.
    let y1: [f32; N] = each(|i| keep(y[i], 0xffff_f000));
    let p_l: [f32; N] = each(|i| (y[i] - y1[i]) * t1[i] + y[i] * t2[i]);
    let p_h: [f32; N] = each(|i| y1[i] * t1[i]);
    let z: [f32; N] = each(|i| p_l[i] + p_h[i]);
    let jz: [i32; N] = each(|i| z[i].to_bits() as i32);
    // libm's overflow test (z ≥ 128), left to libm, and its underflow test (z ≤ −150), whose
    // z < −150 is answered below.
    let in_range: [bool; N] = each(|i| jz[i] < 0x4300_0000 && (jz[i] & 0x7fff_ffff) < 0x4316_0000);

    // 2^(p_h + p_l): split off the integer n nearest to z when |z| > ½.
    let iz: [i32; N] = each(|i| jz[i] & 0x7fff_ffff);
    let big: [bool; N] = each(|i| iz[i] > 0x3f00_0000);
    // libm adds ½ to |z| in z's own bits (`jz + (0x0080_0000 >> (k + 1))`) and masks off the
    // fraction, with shifts by a per-lane amount, which SSE2 does not have. That is |z| rounded
    // half away from zero (a sum that crosses a power of two overshoots it by less than 1, and
    // stays below the next integer), so here it is `trunc(|z|)` plus whether the exact
    // fraction `|z| − trunc(|z|)` is at least ½: the same integer on every lane where it is
    // used (|z| < 150 there).
    let az: [f32; N] = each(|i| f32::from_bits(iz[i] as u32));
    // Lanes out of range (|z| ≥ 128, NaN included) go to libm or to 0 below, so their integer
    // part only has to be harmless: 0, and every conversion is the one-instruction `trunc_small`.
    let whole: [i32; N] = each(|i| trunc_small(if az[i] < 256.0 { az[i] } else { 0.0 }));
    let n_z: [i32; N] = each(|i| whole[i].wrapping_add((az[i] - whole[i] as f32 >= 0.5) as i32));
    let m: [i32; N] = each(|i| {
        let m = if jz[i] < 0 { n_z[i].wrapping_neg() } else { n_z[i] };
        if big[i] { m } else { 0 }
    });
    let p_h: [f32; N] = each(|i| if big[i] { p_h[i] - m[i] as f32 } else { p_h[i] });
    let t: [f32; N] = each(|i| keep(p_l[i] + p_h[i], 0xffff_8000));
    let u: [f32; N] = each(|i| t[i] * LG2_H);
    let v: [f32; N] = each(|i| (p_l[i] - (t[i] - p_h[i])) * LG2 + t[i] * LG2_L);
    let z: [f32; N] = each(|i| u[i] + v[i]);
    let w: [f32; N] = each(|i| v[i] - (z[i] - u[i]));
    let tt: [f32; N] = each(|i| z[i] * z[i]);
    let t1: [f32; N] = each(|i| {
        let t = tt[i];
        z[i] - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))))
    });
    let r: [f32; N] = each(|i| (z[i] * t1[i]) / (t1[i] - 2.0) - (w[i] + z[i] * w[i]));
    let z: [f32; N] = each(|i| 1.0 - (r[i] - z[i]));
    let jr: [i32; N] = each(|i| (z[i].to_bits() as i32).wrapping_add(m[i].wrapping_shl(23)));
    // A subnormal result is libm's `scalbnf(z, m)`, m in [−150, −126]: `z · 2^−102`, exact for
    // z in [½, 2), then one rounding to `· 2^(m + 102)`. (At m = −126 libm multiplies by 2^−126
    // at once: the same single rounding of the same exact product.)
    let normal: [bool; N] = each(|i| (jr[i] >> 23) > 0);
    let tiny: [f32; N] = each(|i| {
        let scale = f32::from_bits((0x7f + 102 + m[i]).wrapping_shl(23) as u32);
        (z[i] * f32::from_bits(0x0c80_0000)) * scale
    });
    // libm's underflow (`z < −150`, tested on z's bits, so also −∞ and negative NaN): it
    // returns `1e-30 · 1e-30`, +0. Both are common in lanes (aniso's large lobe exponents:
    // ~3% of its lanes, 21k a frame), and measured cheaper computed in every lane than behind
    // a test, which mispredicts there.
    let underflow: [bool; N] = each(|i| jz[i] < 0 && iz[i] > 0x4316_0000);

    let mut out: [f32; N] = each(|i| match (underflow[i], normal[i]) {
        (true, _) => 0.0,
        (false, true) => f32::from_bits(jr[i] as u32),
        (false, false) => tiny[i],
    });
    // The common path: x positive, normal, finite, not 1; y finite, nonzero, |y| ≤ 2^27, and
    // none of the values libm answers directly (±1, 2, ½). Tested here, at its one use: at
    // the top, its 32 lanes lived through the whole function, spilled as packed bytes (the
    // deferred modes' frames 0.3–1.1 M instructions more). `x`'s bits are taken again here
    // rather than kept from the log2: kept, they lived through `pow` (0.15 M a frame more).
    let hx = bits(x);
    let common: [bool; N] = each(|i| {
        hx[i] >= 0x0080_0000
            && hx[i] < 0x7f80_0000
            && hx[i] != 0x3f80_0000
            && iy[i] != 0
            && iy[i] <= 0x4d00_0000
            && iy[i] != 0x3f80_0000
            && hy[i] != 0x4000_0000
            && hy[i] != 0x3f00_0000
    });
    let rare: [bool; N] = each(|i| !(common[i] & (in_range[i] | underflow[i])));
    if any(rare) {
        for i in 0..N {
            if rare[i] {
                out[i] = libm::powf(x[i], y[i]);
            }
        }
    }
    out
}

/// `x^y`, equal to `libm::powf(x, y)` for every input: [`pow_lanes`] over one lane.
#[inline]
pub fn pow(x: f32, y: f32) -> f32 {
    pow_lanes([x], [y])[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn same(got: f32, want: f32) -> bool {
        got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan())
    }

    /// Four pairs through the 4-lane path and the scalar path, each against libm.
    fn check4(x: [f32; 4], y: [f32; 4]) {
        let lanes = pow_lanes(x, y);
        for i in 0..4 {
            let want = libm::powf(x[i], y[i]);
            let (a, b) = (x[i], y[i]);
            assert!(
                same(lanes[i], want),
                "lane {i}: pow({a:e}, {b:e}) = {:e}, libm says {want:e}",
                lanes[i]
            );
            assert!(
                same(pow(a, b), want),
                "pow({a:e}, {b:e}) = {:e}, libm says {want:e}",
                pow(a, b)
            );
        }
    }

    /// Checks `x^y` for the `x` of every bit pattern from `from` to `to` stepping by `step`.
    fn sweep(from: f32, to: f32, step: u32, y: f32) {
        let mut bits = from.to_bits();
        while bits < to.to_bits() {
            let x = [0, 1, 2, 3].map(|k| f32::from_bits(bits + k * step));
            check4(x, [y; 4]);
            bits += 4 * step;
        }
    }

    /// The special values against each other, dense sweeps of x, and a million random pairs.
    #[test]
    fn matches_libm_everywhere() {
        let specials = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            2.0,
            0.5,
            -0.5,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            f32::MIN_POSITIVE,
            1e-40,
            f32::MAX,
            1.0 - f32::EPSILON,
            1.0 + f32::EPSILON,
            128.0,
            -150.0,
            1e30,
            3.0,
            28.0,
            100.0,
            0.1,
        ];
        for &x in &specials {
            for &y in &specials {
                check4([x, 0.5, x, 2.0], [y, 3.0, y, 0.25]);
            }
        }
        // Every float in [½, 1), where shading's bases lie, to a shininess; every 3rd to a
        // lobe exponent; every 7th in [2^-3, 2); every 997th of all positive floats.
        sweep(0.5, 1.0, 1, 28.0);
        sweep(0.5, 1.0, 3, 100.0);
        sweep(0.125, 2.0, 7, 5.7);
        sweep(f32::from_bits(1), f32::MAX, 997, 37.3);
        // Every float whose 100th power is subnormal or underflows (libm's scalbnf and
        // `z < −150` paths, both on the lanes' path), with their edges.
        sweep(0.33, 0.42, 1, 100.0);
        // A fixed-seed LCG: random bit patterns, then random exponents over (0, 1e6].
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (s >> 32) as u32
        };
        for _ in 0..125_000 {
            let x = [0; 4].map(|_| f32::from_bits(next()));
            let y = [0; 4].map(|_| f32::from_bits(next()));
            check4(x, y);
        }
        for _ in 0..125_000 {
            let x = [0; 4].map(|_| next() as f32 / u32::MAX as f32);
            let y = [0; 4].map(|_| (next() as f32 / u32::MAX as f32) * 1e6);
            check4(x, y);
        }
    }

    /// [`pow_lanes_inline`] at the shaders' widths, 32 (their batches) and 16 (Gouraud's
    /// vertices), and at 8: every lane libm's, with the special values among random ones so
    /// that some chunks take the fallback and their neighbours do not.
    #[test]
    fn wide_lanes_are_libm_in_every_lane() {
        fn check<const N: usize>(x: [f32; N], y: [f32; N]) {
            let got = pow_lanes_inline(x, y);
            for i in 0..N {
                let want = libm::powf(x[i], y[i]);
                assert!(
                    same(got[i], want),
                    "N = {N}, lane {i}: pow({:e}, {:e}) = {:e}, libm says {want:e}",
                    x[i],
                    y[i],
                    got[i]
                );
            }
        }
        let specials = [0.0f32, -1.0, f32::INFINITY, f32::NAN, 1e-40, 1.0];
        let mut rng = crate::math::xorshift::XorShift32(0xb16_0001);
        let pick = |rng: &mut crate::math::xorshift::XorShift32| {
            let b = rng.bits();
            if b % 17 == 0 {
                specials[(b >> 8) as usize % specials.len()]
            } else {
                0.25 + 0.75 * (b >> 8) as f32 / (1 << 24) as f32
            }
        };
        for _ in 0..4000 {
            let x: [f32; 32] = core::array::from_fn(|_| pick(&mut rng));
            let y: [f32; 32] = core::array::from_fn(|i| [32.0, 5.7, 100.0, 0.3][i % 4]);
            check(x, y);
            check::<16>(core::array::from_fn(|i| x[i]), core::array::from_fn(|i| y[i]));
            check::<8>(core::array::from_fn(|i| x[i]), core::array::from_fn(|i| y[i]));
        }
    }
}
