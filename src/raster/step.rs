//! The tiled walk's edge functions, stepped from quad to quad, and each quad's coverage mask.
//!
//! A visited quad needs twelve edge values (three edges × four lanes) and the sign of each,
//! biased by the fill rule. On this scene's ~8-pixel triangles the walk visits two quads for
//! every one it covers, so this test is the walk's inner loop. On x86-64 it runs in SSE2,
//! which every x86-64 CPU has, so there is nothing to dispatch, with one of two steppers
//! ([`Step`]):
//!
//! * [`Stepper32`], for a walk whose lane values all fit in `i32` (most: an edge function is
//!   affine, so its extremes over the walked rectangle are at the corners, which
//!   [`fits_i32`] checks once per walk). Each edge's four biased lane values sit in one
//!   register: a step is one add per edge, the mask two ORs and a `movmskps`, and the floats
//!   for interpolation four conversions at a time.
//! * [`Stepper`], for the others, in two-lane `i64`: each edge's value in both halves of a
//!   register, the lane offsets and biases added per quad, the three edges OR-ed and
//!   `movmskpd` reading the sign bits; the floats converted one lane at a time.
//!
//! Elsewhere the same arithmetic runs on plain integers. Integers in every case (the narrow
//! steps wrap only past a walk's last quad, whose values are never read), so the values and
//! masks equal [`fragment::edges_at`] and [`fragment::coverage`] of the same quad exactly, the
//! definitions the naive oracle uses, and converting an integer gives the same float from
//! either width. The tests below hold every stepper to them.

use super::fragment::{self, LaneFloats, Lanes};
use super::setup::Triangle;

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod imp {
    use super::{LaneFloats, Lanes, Triangle};
    use core::arch::x86_64::{
        __m128i, _mm_add_epi32, _mm_add_epi64, _mm_castsi128_pd, _mm_castsi128_ps, _mm_cvtepi32_ps, _mm_cvtsi128_si64,
        _mm_movemask_pd, _mm_movemask_ps, _mm_or_si128, _mm_set_epi32, _mm_set_epi64x, _mm_set1_epi32, _mm_set1_epi64x,
        _mm_storeu_ps, _mm_storeu_si128, _mm_sub_epi32,
    };

    // SAFETY (every `unsafe` block below): the intrinsics are SSE2 register arithmetic (the one
    // memory access is `floats`' store into its own four-float array), and this module is
    // compiled only where SSE2 is enabled for the whole build.

    /// Each edge's value at a quad's top-left pixel, in both halves of a register.
    #[derive(Clone, Copy)]
    pub struct Values([__m128i; 3]);

    /// One triangle's per-walk constants, for walks whose lanes need `i64`.
    pub struct Stepper {
        /// Lane offsets plus the fill-rule bias, lanes 0 and 1 (`[bias, a + bias]`).
        top: [__m128i; 3],
        /// The same for lanes 2 and 3 (`[b + bias, a + b + bias]`).
        bottom: [__m128i; 3],
        /// One quad to the right (`2a`) and one down (`2b`).
        right: [__m128i; 3],
        down: [__m128i; 3],
        /// The unbiased lane offsets `[0, a, b, a + b]`, for [`super::Step::lanes`].
        offsets: [[i64; 4]; 3],
    }

    impl Stepper {
        #[inline(always)]
        pub fn new(tri: &Triangle) -> Stepper {
            let offsets = super::offsets(tri);
            let bias = tri.bias.map(i64::from);
            // SAFETY: see the module comment.
            unsafe {
                Stepper {
                    top: core::array::from_fn(|i| _mm_set_epi64x(offsets[i][1] + bias[i], offsets[i][0] + bias[i])),
                    bottom: core::array::from_fn(|i| _mm_set_epi64x(offsets[i][3] + bias[i], offsets[i][2] + bias[i])),
                    right: tri.edges.map(|e| _mm_set1_epi64x(2 * e.a())),
                    down: tri.edges.map(|e| _mm_set1_epi64x(2 * e.b())),
                    offsets,
                }
            }
        }
    }

    impl super::Step for Stepper {
        type Values = Values;

        #[inline(always)]
        fn at(&self, tri: &Triangle, x: i32, y: i32) -> Values {
            // SAFETY: see the module comment.
            Values(tri.edges.map(|e| unsafe { _mm_set1_epi64x(e.at(x, y)) }))
        }

        #[inline(always)]
        fn mask(&self, v: &Values) -> u32 {
            let [e0, e1, e2] = v.0;
            // A lane is outside when any of its biased edge values is negative: the OR of the
            // three has its sign bit set, which `movmskpd` reads for both lanes at once.
            // SAFETY: see the module comment.
            let half = |off: &[__m128i; 3]| unsafe {
                let t = _mm_or_si128(
                    _mm_or_si128(_mm_add_epi64(e0, off[0]), _mm_add_epi64(e1, off[1])),
                    _mm_add_epi64(e2, off[2]),
                );
                _mm_movemask_pd(_mm_castsi128_pd(t)) as u32
            };
            !(half(&self.top) | half(&self.bottom) << 2) & 0b1111
        }

        #[inline(always)]
        fn right(&self, v: &Values) -> Values {
            // SAFETY: see the module comment.
            Values(core::array::from_fn(|i| unsafe {
                _mm_add_epi64(v.0[i], self.right[i])
            }))
        }

        #[inline(always)]
        fn down(&self, v: &Values) -> Values {
            // SAFETY: see the module comment.
            Values(core::array::from_fn(|i| unsafe { _mm_add_epi64(v.0[i], self.down[i]) }))
        }

        #[inline(always)]
        fn floats(&self, v: &Values) -> LaneFloats {
            super::fragment::lane_floats(&self.lanes(v))
        }

        #[inline(always)]
        fn lanes(&self, v: &Values) -> Lanes {
            core::array::from_fn(|i| {
                // SAFETY: see the module comment.
                let e = unsafe { _mm_cvtsi128_si64(v.0[i]) };
                self.offsets[i].map(|o| e + o)
            })
        }
    }

    /// A narrow walk's lanes: each edge's four lane values, biased by the fill rule, as
    /// `i32` in one register, so that a quad's mask is two ORs and a `movmskps`.
    #[derive(Clone, Copy)]
    pub struct Narrow([__m128i; 3]);

    /// The stepper of a walk whose every lane value fits in `i32` ([`super::fits_i32`]).
    /// The steps wrap past the walk's last quad, whose values are never read.
    pub struct Stepper32 {
        /// Lane offsets plus the fill-rule bias (`[bias, a + bias, b + bias, a + b + bias]`).
        lanes: [__m128i; 3],
        bias: [__m128i; 3],
        right: [__m128i; 3],
        down: [__m128i; 3],
    }

    impl Stepper32 {
        /// The caller must have checked the walk's lanes with [`super::fits_i32`].
        #[inline(always)]
        pub fn new(tri: &Triangle) -> Stepper32 {
            let offsets = super::offsets(tri);
            let bias = tri.bias.map(i32::from);
            // SAFETY: see the module comment. The offsets and steps are taken modulo 2^32 (a
            // step of a one-quad-wide walk may not fit), and so is every sum below: wherever a
            // lane's true value fits in `i32`, which `fits_i32` checked for every lane the walk
            // reads, the wrapped sum is that value.
            unsafe {
                Stepper32 {
                    lanes: core::array::from_fn(|i| {
                        let w = offsets[i].map(|o| (o as i32).wrapping_add(bias[i]));
                        _mm_set_epi32(w[3], w[2], w[1], w[0])
                    }),
                    bias: bias.map(|b| _mm_set1_epi32(b)),
                    right: tri.edges.map(|e| _mm_set1_epi32((2 * e.a()) as i32)),
                    down: tri.edges.map(|e| _mm_set1_epi32((2 * e.b()) as i32)),
                }
            }
        }
    }

    impl super::Step for Stepper32 {
        type Values = Narrow;

        #[inline(always)]
        fn at(&self, tri: &Triangle, x: i32, y: i32) -> Narrow {
            // SAFETY: see the module comment.
            Narrow(core::array::from_fn(|i| unsafe {
                _mm_add_epi32(_mm_set1_epi32(tri.edges[i].at(x, y) as i32), self.lanes[i])
            }))
        }

        #[inline(always)]
        fn mask(&self, v: &Narrow) -> u32 {
            let [e0, e1, e2] = v.0;
            // SAFETY: see the module comment.
            let out = unsafe { _mm_movemask_ps(_mm_castsi128_ps(_mm_or_si128(_mm_or_si128(e0, e1), e2))) as u32 };
            !out & 0b1111
        }

        #[inline(always)]
        fn right(&self, v: &Narrow) -> Narrow {
            // SAFETY: see the module comment.
            Narrow(core::array::from_fn(|i| unsafe {
                _mm_add_epi32(v.0[i], self.right[i])
            }))
        }

        #[inline(always)]
        fn down(&self, v: &Narrow) -> Narrow {
            // SAFETY: see the module comment.
            Narrow(core::array::from_fn(|i| unsafe { _mm_add_epi32(v.0[i], self.down[i]) }))
        }

        #[inline(always)]
        fn floats(&self, v: &Narrow) -> LaneFloats {
            let mut out = [[0.0; 4]; 3];
            for (i, o) in out.iter_mut().enumerate() {
                // SAFETY: see the module comment; the store writes `o`'s four floats.
                unsafe { _mm_storeu_ps(o.as_mut_ptr(), _mm_cvtepi32_ps(_mm_sub_epi32(v.0[i], self.bias[i]))) };
            }
            out
        }

        #[inline(always)]
        fn lanes(&self, v: &Narrow) -> Lanes {
            let mut out = [[0i32; 4]; 3];
            for (i, o) in out.iter_mut().enumerate() {
                // SAFETY: see the module comment; the store writes `o`'s four integers.
                unsafe { _mm_storeu_si128(o.as_mut_ptr().cast(), _mm_sub_epi32(v.0[i], self.bias[i])) };
            }
            out.map(|l| l.map(i64::from))
        }
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
mod imp {
    pub use super::portable::{Stepper, Values};
    /// Other targets walk narrow rectangles with the plain stepper too.
    pub type Stepper32 = Stepper;
}

/// What the walk asks of a stepper: the wide one ([`Stepper`], `i64` lanes) or, where the
/// walk's lanes fit, the narrow one ([`Stepper32`]).
pub trait Step {
    type Values: Copy;
    /// The values of the quad whose top-left pixel is `(x, y)`.
    fn at(&self, tri: &Triangle, x: i32, y: i32) -> Self::Values;
    /// The quad's coverage mask (bit `l` = lane `l`), with the fill rule.
    fn mask(&self, v: &Self::Values) -> u32;
    /// One quad to the right, and one down.
    fn right(&self, v: &Self::Values) -> Self::Values;
    fn down(&self, v: &Self::Values) -> Self::Values;
    /// The lanes' edge values as floats ([`fragment::LaneFloats`]).
    fn floats(&self, v: &Self::Values) -> LaneFloats;
    /// The lanes' edge values ([`fragment::Lanes`]).
    fn lanes(&self, v: &Self::Values) -> Lanes;
}

/// The same stepper on plain integers: what other targets run, and what the SIMD one is
/// tested against on x86-64.
#[cfg_attr(all(target_arch = "x86_64", target_feature = "sse2"), allow(dead_code))]
mod portable {
    use super::{LaneFloats, Lanes, Triangle, fragment};

    #[derive(Clone, Copy)]
    pub struct Values([i64; 3]);

    pub struct Stepper {
        offsets: [[i64; 4]; 3],
        bias: [i8; 3],
    }

    impl Stepper {
        #[inline(always)]
        pub fn new(tri: &Triangle) -> Stepper {
            Stepper {
                offsets: super::offsets(tri),
                bias: tri.bias,
            }
        }
    }

    impl super::Step for Stepper {
        type Values = Values;

        #[inline(always)]
        fn at(&self, tri: &Triangle, x: i32, y: i32) -> Values {
            Values(tri.edges.map(|e| e.at(x, y)))
        }

        #[inline(always)]
        fn mask(&self, v: &Values) -> u32 {
            fragment::coverage_biased(self.bias, &self.lanes(v))
        }

        #[inline(always)]
        fn right(&self, v: &Values) -> Values {
            Values(core::array::from_fn(|i| v.0[i] + 2 * self.offsets[i][1]))
        }

        #[inline(always)]
        fn down(&self, v: &Values) -> Values {
            Values(core::array::from_fn(|i| v.0[i] + 2 * self.offsets[i][2]))
        }

        #[inline(always)]
        fn lanes(&self, v: &Values) -> Lanes {
            core::array::from_fn(|i| self.offsets[i].map(|o| v.0[i] + o))
        }

        #[inline(always)]
        fn floats(&self, v: &Values) -> LaneFloats {
            fragment::lane_floats(&self.lanes(v))
        }
    }
}

/// Whether every edge value of `tri` at the pixels in `bounds` (`[x0, y0, x1, y1]`,
/// inclusive), and the value less its fill-rule bias of −1, fits in `i32`: affine functions
/// take their extremes at the corners. Such a walk can run on [`Stepper32`].
#[inline(always)]
pub fn fits_i32(tri: &Triangle, [x0, y0, x1, y1]: [i32; 4]) -> bool {
    let fits = |v: i64| v > i64::from(i32::MIN) && v <= i64::from(i32::MAX);
    tri.edges
        .iter()
        .all(|e| fits(e.at(x0, y0)) & fits(e.at(x1, y0)) & fits(e.at(x0, y1)) & fits(e.at(x1, y1)))
}

/// Each edge's change from a quad's top-left pixel to lanes 0–3: `[0, a, b, a + b]`.
#[inline(always)]
fn offsets(tri: &Triangle) -> [[i64; 4]; 3] {
    tri.edges.map(|e| [0, e.a(), e.b(), e.a() + e.b()])
}

pub use imp::{Stepper, Stepper32, Values};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::xorshift::XorShift32;

    /// A walk of 3 × 2 quads from `(x, y)` with `step`: each quad's stepped values, floats and
    /// mask are the definitions'.
    fn check(step: &impl Step, tri: &Triangle, x: i32, y: i32, what: &str) {
        let mut v = step.at(tri, x, y);
        for k in 0..6 {
            let (qx, qy) = (x + 2 * (k % 3), y + 2 * (k / 3));
            let e = fragment::edges_at(tri, qx, qy);
            assert_eq!(step.lanes(&v), e, "{what}, quad {k}");
            let floats = fragment::lane_floats(&e).map(|l| l.map(f32::to_bits));
            assert_eq!(step.floats(&v).map(|l| l.map(f32::to_bits)), floats, "{what}, quad {k}");
            assert_eq!(step.mask(&v), fragment::coverage(tri, &e), "{what}, quad {k}");
            v = if k == 2 {
                step.down(&step.at(tri, x, y))
            } else {
                step.right(&v)
            };
        }
    }

    /// Triangles of every size class, both orientations of every edge, and edge values up to
    /// the guard band's 2^58, some walks straddling `i32`'s range: the walk's stepped values,
    /// masks and floats must be the definitions', with the wide and the plain stepper, and
    /// with the narrow one wherever `fits_i32` lets the walk use it.
    #[test]
    fn stepped_quads_equal_the_definitions() {
        let mut rng = XorShift32(0x5eed_1234);
        let mut narrow = 0;
        for case in 0..5000 {
            let scale = [4, 64, 4096, 1 << 16, 1 << 27][case % 5];
            let mut p = || {
                let r = |rng: &mut XorShift32| (rng.bits() % (2 * scale as u32)) as i64 - scale;
                [r(&mut rng), r(&mut rng)]
            };
            let tri = Triangle::for_test([p(), p(), p()]);
            let (x, y) = ((rng.bits() % 64) as i32 * 2 - 64, (rng.bits() % 64) as i32 * 2 - 64);
            let bounds = [x, y, x + 5, y + 3];
            check(&Stepper::new(&tri), &tri, x, y, &format!("case {case}, wide"));
            check(
                &portable::Stepper::new(&tri),
                &tri,
                x,
                y,
                &format!("case {case}, portable"),
            );
            if fits_i32(&tri, bounds) {
                narrow += 1;
                check(&Stepper32::new(&tri), &tri, x, y, &format!("case {case}, narrow"));
            }
        }
        assert!((1500..4500).contains(&narrow), "{narrow} narrow walks of 5000");
    }

    /// `fits_i32` is its definition: every pixel's edge values in the bounds, read one by one,
    /// in `(i32::MIN, i32::MAX]`, on triangles and bounds whose values straddle that range.
    #[test]
    fn fits_i32_is_every_pixel_fitting() {
        let mut rng = XorShift32(0x0f17_5132);
        let mut seen = [0; 2];
        for case in 0..20_000 {
            let scale = [1 << 12, 1 << 16, 1 << 19, 1 << 22][case % 4];
            let mut p = || {
                let r = |rng: &mut XorShift32| (rng.bits() % (2 * scale as u32)) as i64 - scale;
                [r(&mut rng), r(&mut rng)]
            };
            let mut tri = Triangle::for_test([p(), p(), p()]);
            let mut c = |m: u32| (rng.bits() % m) as i32 - (m / 2) as i32;
            let (x0, y0) = (c(4096), c(4096));
            let (x1, y1) = (x0 + c(16).abs(), y0 + c(16).abs());
            // A third of the cases moved so that one edge's least or greatest value is at
            // either side of a bound of the range.
            if case % 3 == 0 {
                let e = &mut tri.edges[case / 3 % 3];
                let values = (y0..=y1).flat_map(|y| (x0..=x1).map(move |x| (x, y)));
                let (least, greatest) = values.fold((i64::MAX, i64::MIN), |(l, g), (x, y)| {
                    (l.min(e.at(x, y)), g.max(e.at(x, y)))
                });
                let min = i64::from(i32::MIN);
                let max = i64::from(i32::MAX);
                e.c += match case / 9 % 4 {
                    0 => min - least,
                    1 => min + 1 - least,
                    2 => max - greatest,
                    _ => max + 1 - greatest,
                };
            }
            let want = (y0..=y1).all(|y| {
                (x0..=x1).all(|x| {
                    tri.edges
                        .iter()
                        .all(|e| e.at(x, y) > i64::from(i32::MIN) && e.at(x, y) <= i64::from(i32::MAX))
                })
            });
            assert_eq!(fits_i32(&tri, [x0, y0, x1, y1]), want, "case {case}");
            seen[usize::from(want)] += 1;
        }
        assert!(seen[0] > 1000 && seen[1] > 1000, "fitting and not: {seen:?}");
    }
}
