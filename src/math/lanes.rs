//! Lanes: `N` values side by side, each computed by the same `+ − × ÷ sqrt` in the same order
//! as the scalar code it mirrors, with branches turned into selects. The compiler vectorises
//! such straight-line array code (SSE2 on any x86-64); whether it does or not, each lane is
//! the scalar result bit for bit, because IEEE 754 rounds every operation the same way.
//!
//! [`V3`] mirrors the glam operations woven uses (`dot`, `cross`, `normalize_or_zero`, …)
//! operation for operation, so that lane code can stand in for glam code exactly.

use glam::Vec3;

/// `f(i)` for each lane `i`. A plain loop over an initialised array: `array::from_fn`'s
/// `MaybeUninit` plumbing survives optimisation at one lane and costs more than the work.
#[inline(always)]
pub fn each<T: Copy + Default, const N: usize>(mut f: impl FnMut(usize) -> T) -> [T; N] {
    let mut out = [T::default(); N];
    for (i, o) in out.iter_mut().enumerate() {
        *o = f(i);
    }
    out
}

/// Whether any lane of `m` is set: an OR of every lane, without the early exit of
/// `contains`, so that it compiles to one vector OR and a `movmsk` rather than a branch per
/// lane.
#[inline(always)]
pub fn any<const N: usize>(m: [bool; N]) -> bool {
    m.iter().fold(false, |a, &b| a | b)
}

/// Whether every lane of `m` is set: [`any`]'s AND, for the same reason.
#[inline(always)]
pub fn all<const N: usize>(m: [bool; N]) -> bool {
    m.iter().fold(true, |a, &b| a & b)
}

/// `if m { a } else { b }`, lane by lane.
#[inline(always)]
pub fn select<const N: usize>(m: [bool; N], a: [f32; N], b: [f32; N]) -> [f32; N] {
    each(|i| if m[i] { a[i] } else { b[i] })
}

/// `f32::floor`, exactly (−0.0 included), in float adds and selects, which every SIMD set
/// has: for |x| < 2^23, `x ± 2^23` has a unit last place, so the sum rounds `x` to an
/// integer, and taking `2^23` back off is exact; one step down where that went above `x`
/// makes it the floor, and `copysign` keeps the sign of a zero. Every float of magnitude
/// ≥ 2^23 (and every NaN and ∞) is already an integer and passes through.
///
/// (Through `trunc_small` instead, LLVM kept a branch per lane around the conversion.)
#[inline(always)]
pub fn floor<const N: usize>(x: [f32; N]) -> [f32; N] {
    const TWO_23: f32 = 8_388_608.0;
    each(|i| {
        let x = x[i];
        let c = TWO_23.copysign(x);
        let t = (x + c) - c;
        let t = t - if t > x { 1.0 } else { 0.0 };
        if x.abs() < TWO_23 { t.copysign(x) } else { x }
    })
}

/// [`floor`] as `f32::floor` a lane, for code compiled with SSE4.1 (woven's AVX2 and AVX-512
/// copies), where LLVM lowers it to one `roundps` a register; [`floor`]'s adds and selects take
/// about fifteen. Without SSE4.1 it is a call of libm's `floorf` a lane, so the baseline copies
/// keep [`floor`]. The same numbers: IEEE 754's floor both (`floor_is_std_floor`), and
/// `f32::floor` is what the scalar model takes. A quiet NaN comes out of either as it went
/// in; only a signalling one, which no arithmetic result is, would come out quieted here.
#[inline(always)]
pub fn floor_rounded<const N: usize>(x: [f32; N]) -> [f32; N] {
    each(|i| x[i].floor())
}

/// `x as i32` for `|x| < 2^31`, which the caller guarantees (NaN excluded): the one
/// instruction that truncates (`cvttps2dq`). `as` must also saturate and send NaN to 0, and
/// the compiler then converts lane by lane.
#[inline(always)]
pub fn trunc_small(x: f32) -> i32 {
    debug_assert!(x.abs() < 2_147_483_648.0, "{x}");
    // SAFETY: finite and within i32's range, the caller's promise (checked in debug builds).
    unsafe { x.to_int_unchecked::<i32>() }
}

/// `x.is_finite()`, from its bits. LLVM turns float class tests (`is_finite`, or `x > 0.0 &&
/// x < ∞`) into an `is.fpclass` that it then evaluates one lane at a time on integer registers;
/// a signed compare of the bits stays in vector registers (SSE2 `pcmpgtd`).
#[inline(always)]
pub fn is_finite(x: f32) -> bool {
    ((x.to_bits() & 0x7fff_ffff) as i32) < 0x7f80_0000
}

/// `x.is_finite() && x > 0.0`, from its bits as [`is_finite`]: the positive finite floats
/// are exactly the bit patterns `1 ..= 0x7f7f_ffff` (negative ones have the sign bit, ∞ and
/// NaN have every exponent bit).
#[inline(always)]
pub fn is_positive_finite(x: f32) -> bool {
    let b = x.to_bits() as i32;
    (b > 0) & (b < 0x7f80_0000)
}

/// Three lanes of `N` floats: `N` glam `Vec3`s in structure-of-arrays form.
#[derive(Clone, Copy, Debug)]
pub struct V3<const N: usize> {
    pub x: [f32; N],
    pub y: [f32; N],
    pub z: [f32; N],
}

impl<const N: usize> V3<N> {
    #[inline(always)]
    pub fn new(x: [f32; N], y: [f32; N], z: [f32; N]) -> Self {
        V3 { x, y, z }
    }
    #[inline(always)]
    pub fn splat(v: Vec3) -> Self {
        V3::new([v.x; N], [v.y; N], [v.z; N])
    }
    #[inline(always)]
    pub fn from_vecs(v: [Vec3; N]) -> Self {
        V3::new(each(|i| v[i].x), each(|i| v[i].y), each(|i| v[i].z))
    }
    /// Slots `k`, `k + 1`, `k + 2` of per-slot lanes (a vector varying of a deferred batch,
    /// `raster::Pixels::vary`).
    #[inline(always)]
    pub fn from_slots(slots: &[[f32; N]], k: usize) -> Self {
        V3::new(slots[k], slots[k + 1], slots[k + 2])
    }
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }
    /// `Vec3::dot`: `(x·x') + (y·y') + (z·z')`.
    #[inline(always)]
    pub fn dot(self, o: Self) -> [f32; N] {
        each(|i| (self.x[i] * o.x[i]) + (self.y[i] * o.y[i]) + (self.z[i] * o.z[i]))
    }
    /// `Vec3::cross`.
    #[inline(always)]
    pub fn cross(self, o: Self) -> Self {
        V3::new(
            each(|i| self.y[i] * o.z[i] - o.y[i] * self.z[i]),
            each(|i| self.z[i] * o.x[i] - o.z[i] * self.x[i]),
            each(|i| self.x[i] * o.y[i] - o.x[i] * self.y[i]),
        )
    }
    /// `Vec3 * f32`, a scalar per lane.
    #[inline(always)]
    pub fn scale(self, s: [f32; N]) -> Self {
        V3::new(
            each(|i| self.x[i] * s[i]),
            each(|i| self.y[i] * s[i]),
            each(|i| self.z[i] * s[i]),
        )
    }
    /// `Vec3 / f32`, a scalar per lane (a division per component, as glam does).
    #[inline(always)]
    pub fn div_each(self, s: [f32; N]) -> Self {
        V3::new(
            each(|i| self.x[i] / s[i]),
            each(|i| self.y[i] / s[i]),
            each(|i| self.z[i] / s[i]),
        )
    }
    /// `Vec3::normalize_or_zero`: `self · (1 / sqrt(self·self))` when that factor is finite
    /// and positive, else zero.
    #[inline(always)]
    pub fn normalize_or_zero(self) -> Self {
        let dot = self.dot(self);
        let len: [f32; N] = each(|i| dot[i].sqrt());
        let rcp: [f32; N] = each(|i| 1.0 / len[i]);
        let ok = each(|i| is_positive_finite(rcp[i]));
        let zero = [0.0; N];
        let s = self.scale(rcp);
        V3::new(select(ok, s.x, zero), select(ok, s.y, zero), select(ok, s.z, zero))
    }
    /// `if m { a } else { b }`, lane by lane.
    #[inline(always)]
    pub fn select(m: [bool; N], a: Self, b: Self) -> Self {
        V3::new(select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z))
    }
}

impl<const N: usize> core::ops::Add for V3<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        V3::new(
            each(|i| self.x[i] + o.x[i]),
            each(|i| self.y[i] + o.y[i]),
            each(|i| self.z[i] + o.z[i]),
        )
    }
}

impl<const N: usize> core::ops::Sub for V3<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        V3::new(
            each(|i| self.x[i] - o.x[i]),
            each(|i| self.y[i] - o.y[i]),
            each(|i| self.z[i] - o.z[i]),
        )
    }
}

/// `Vec3 * Vec3`, component by component.
impl<const N: usize> core::ops::Mul for V3<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        V3::new(
            each(|i| self.x[i] * o.x[i]),
            each(|i| self.y[i] * o.y[i]),
            each(|i| self.z[i] * o.z[i]),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_is_std_floor() {
        let mut rng = crate::math::xorshift::XorShift32(0x9e37_79b9);
        for _ in 0..200_000 {
            let x = f32::from_bits(rng.bits());
            let got = floor([x])[0];
            let want = x.floor();
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "floor({x:e})"
            );
        }
        // Sixteen lanes (the shaders' batch, compiled as SIMD), mixing every magnitude.
        for _ in 0..20_000 {
            let x: [f32; 16] = each(|i| {
                let bits = rng.bits();
                if i % 2 == 0 {
                    f32::from_bits(bits)
                } else {
                    (bits % 2_000_000) as f32 / 64.0 - 15_625.0
                }
            });
            let got = floor(x);
            for i in 0..16 {
                let want = x[i].floor();
                assert!(
                    got[i].to_bits() == want.to_bits() || (got[i].is_nan() && want.is_nan()),
                    "floor({:e})",
                    x[i]
                );
            }
        }
        for x in [
            -0.0f32,
            0.0,
            -0.5,
            0.5,
            -1.0,
            1.0,
            -8_388_607.5,
            8_388_607.5,
            f32::INFINITY,
            -1e-45,
        ] {
            assert_eq!(floor([x])[0].to_bits(), x.floor().to_bits(), "floor({x:e})");
        }
    }

    #[test]
    fn bit_class_tests_are_std_ones() {
        let mut rng = crate::math::xorshift::XorShift32(0x2545_f491);
        let specials = [
            0.0f32,
            -0.0,
            f32::MIN_POSITIVE,
            1e-45,
            -1e-45,
            f32::MAX,
            f32::MIN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            -f32::NAN,
            f32::from_bits(0x7f80_0001),
            f32::from_bits(0xffff_ffff),
        ];
        for x in specials
            .into_iter()
            .chain((0..1_000_000).map(|_| f32::from_bits(rng.bits())))
        {
            assert_eq!(is_finite(x), x.is_finite(), "is_finite({:#x})", x.to_bits());
            assert_eq!(is_positive_finite(x), x.is_finite() && x > 0.0, "{:#x}", x.to_bits());
        }
    }

    #[test]
    fn v3_matches_glam() {
        let a = Vec3::new(0.3, -1.7, 2.25);
        let b = Vec3::new(-4.0, 0.125, 1e-3);
        let (va, vb) = (V3::<2>::from_vecs([a, b]), V3::<2>::from_vecs([b, a]));
        assert_eq!(va.dot(vb)[0], a.dot(b));
        assert_eq!(va.cross(vb).lane(0), a.cross(b));
        assert_eq!(va.normalize_or_zero().lane(1), b.normalize_or_zero());
        // Zero, a length whose reciprocal overflows, one that overflows itself, and NaN.
        for v in [
            Vec3::ZERO,
            Vec3::new(1e-39, 0.0, -1e-40),
            Vec3::new(3e38, -3e38, 1.0),
            Vec3::new(f32::NAN, 1.0, 0.0),
            Vec3::new(f32::INFINITY, 0.0, 0.0),
        ] {
            let got = V3::<1>::splat(v).normalize_or_zero().lane(0);
            let want = v.normalize_or_zero();
            assert_eq!(
                got.to_array().map(f32::to_bits),
                want.to_array().map(f32::to_bits),
                "{v}"
            );
        }
        assert_eq!(va.div_each([3.0, 7.0]).lane(1), b / 7.0);
    }
}
