//! The tiled walk's edge functions, stepped from quad to quad, and each quad's coverage mask.
//!
//! A visited quad needs twelve edge values (three edges × four lanes) and the sign of each,
//! biased by the fill rule. On this scene's ~8-pixel triangles the walk visits two quads for
//! every one it covers, so this test is the walk's inner loop. On x86-64 it runs in two-lane
//! `i64` SIMD: SSE2, which every x86-64 CPU has, so there is nothing to dispatch. Each edge's
//! value sits in both halves of a register, the lane offsets and biases are added per quad,
//! the three edges are OR-ed and `movmskpd` reads the sign bits. Elsewhere the same arithmetic
//! runs on plain integers.
//!
//! Integers either way, so the values and masks equal [`fragment::edges_at`] and
//! [`fragment::coverage`] of the same quad exactly, the definitions the naive oracle uses; the
//! tests below hold both implementations to them.
//!
//! A covered quad's twelve values are then converted to floats for interpolation
//! ([`fragment::LaneFloats`]). SSE2 converts `i32` four at a time but `i64` one at a time, so
//! for a walk whose edge values all fit in `i32` (most: an edge function is affine, so its
//! extremes over the walked rectangle are at the corners, which are checked once per walk)
//! the lanes are added and converted as `i32`: the same integers, so the same floats.

use super::fragment::{self, LaneFloats, Lanes};
use super::setup::Triangle;

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod imp {
    use super::{LaneFloats, Lanes, Triangle};
    use core::arch::x86_64::{
        __m128i, _mm_add_epi32, _mm_add_epi64, _mm_castsi128_pd, _mm_cvtepi32_ps, _mm_cvtsi128_si32, _mm_cvtsi128_si64,
        _mm_movemask_pd, _mm_or_si128, _mm_set_epi32, _mm_set_epi64x, _mm_set1_epi32, _mm_set1_epi64x, _mm_storeu_ps,
    };

    // SAFETY (every `unsafe` block below): the intrinsics are SSE2 register arithmetic (the one
    // memory access is `floats`' store into its own four-float array), and this module is
    // compiled only where SSE2 is enabled for the whole build.

    /// Each edge's value at a quad's top-left pixel, in both halves of a register.
    #[derive(Clone, Copy)]
    pub struct Values([__m128i; 3]);

    /// One triangle's per-walk constants.
    pub struct Stepper {
        /// Lane offsets plus the fill-rule bias, lanes 0 and 1 (`[bias, a + bias]`).
        top: [__m128i; 3],
        /// The same for lanes 2 and 3 (`[b + bias, a + b + bias]`).
        bottom: [__m128i; 3],
        /// One quad to the right (`2a`) and one down (`2b`).
        right: [__m128i; 3],
        down: [__m128i; 3],
        /// The unbiased lane offsets `[0, a, b, a + b]`, for [`Stepper::lanes`].
        offsets: [[i64; 4]; 3],
        /// The same offsets wrapped to `i32` (the sums are exact where they fit), and whether
        /// every lane of the walk fits.
        offsets32: [__m128i; 3],
        narrow: bool,
    }

    impl Stepper {
        /// The constants of a walk over the lanes in `bounds` (`[x0, y0, x1, y1]`, inclusive).
        #[inline(always)]
        pub fn new(tri: &Triangle, bounds: [i32; 4]) -> Stepper {
            let offsets = super::offsets(tri);
            let bias = tri.bias.map(i64::from);
            let narrow = super::fits_i32(tri, bounds);
            // SAFETY: see the module comment.
            unsafe {
                Stepper {
                    offsets32: offsets.map(|o| {
                        let w = o.map(|v| v as i32);
                        _mm_set_epi32(w[3], w[2], w[1], w[0])
                    }),
                    narrow,
                    top: core::array::from_fn(|i| _mm_set_epi64x(offsets[i][1] + bias[i], offsets[i][0] + bias[i])),
                    bottom: core::array::from_fn(|i| _mm_set_epi64x(offsets[i][3] + bias[i], offsets[i][2] + bias[i])),
                    right: tri.edges.map(|e| _mm_set1_epi64x(2 * e.a())),
                    down: tri.edges.map(|e| _mm_set1_epi64x(2 * e.b())),
                    offsets,
                }
            }
        }

        #[inline(always)]
        pub fn at(&self, tri: &Triangle, x: i32, y: i32) -> Values {
            // SAFETY: see the module comment.
            Values(tri.edges.map(|e| unsafe { _mm_set1_epi64x(e.at(x, y)) }))
        }

        #[inline(always)]
        pub fn mask(&self, v: &Values) -> u32 {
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
        pub fn right(&self, v: &Values) -> Values {
            // SAFETY: see the module comment.
            Values(core::array::from_fn(|i| unsafe {
                _mm_add_epi64(v.0[i], self.right[i])
            }))
        }

        #[inline(always)]
        pub fn down(&self, v: &Values) -> Values {
            // SAFETY: see the module comment.
            Values(core::array::from_fn(|i| unsafe { _mm_add_epi64(v.0[i], self.down[i]) }))
        }

        #[inline(always)]
        pub fn floats(&self, v: &Values) -> LaneFloats {
            if !self.narrow {
                return super::fragment::lane_floats(&self.lanes(v));
            }
            let mut out = [[0.0; 4]; 3];
            for (i, o) in out.iter_mut().enumerate() {
                // SAFETY: see the module comment; the store writes `o`'s four floats.
                unsafe {
                    let e = _mm_set1_epi32(_mm_cvtsi128_si32(v.0[i]));
                    _mm_storeu_ps(o.as_mut_ptr(), _mm_cvtepi32_ps(_mm_add_epi32(e, self.offsets32[i])));
                }
            }
            out
        }

        #[inline(always)]
        pub fn lanes(&self, v: &Values) -> Lanes {
            core::array::from_fn(|i| {
                // SAFETY: see the module comment.
                let e = unsafe { _mm_cvtsi128_si64(v.0[i]) };
                self.offsets[i].map(|o| e + o)
            })
        }
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
mod imp {
    pub use super::portable::{Stepper, Values};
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
        pub fn new(tri: &Triangle, _bounds: [i32; 4]) -> Stepper {
            Stepper {
                offsets: super::offsets(tri),
                bias: tri.bias,
            }
        }

        #[inline(always)]
        pub fn at(&self, tri: &Triangle, x: i32, y: i32) -> Values {
            Values(tri.edges.map(|e| e.at(x, y)))
        }

        #[inline(always)]
        pub fn mask(&self, v: &Values) -> u32 {
            fragment::coverage_biased(self.bias, &self.lanes(v))
        }

        #[inline(always)]
        pub fn right(&self, v: &Values) -> Values {
            Values(core::array::from_fn(|i| v.0[i] + 2 * self.offsets[i][1]))
        }

        #[inline(always)]
        pub fn down(&self, v: &Values) -> Values {
            Values(core::array::from_fn(|i| v.0[i] + 2 * self.offsets[i][2]))
        }

        #[inline(always)]
        pub fn lanes(&self, v: &Values) -> Lanes {
            core::array::from_fn(|i| self.offsets[i].map(|o| v.0[i] + o))
        }

        #[inline(always)]
        pub fn floats(&self, v: &Values) -> LaneFloats {
            fragment::lane_floats(&self.lanes(v))
        }
    }
}

/// Whether every edge value of `tri` at the pixels in `bounds` (`[x0, y0, x1, y1]`,
/// inclusive) fits in `i32`: affine functions take their extremes at the corners.
#[cfg_attr(not(all(target_arch = "x86_64", target_feature = "sse2")), allow(dead_code))]
#[inline(always)]
fn fits_i32(tri: &Triangle, [x0, y0, x1, y1]: [i32; 4]) -> bool {
    let fits = |v: i64| i32::try_from(v).is_ok();
    tri.edges
        .iter()
        .all(|e| fits(e.at(x0, y0)) & fits(e.at(x1, y0)) & fits(e.at(x0, y1)) & fits(e.at(x1, y1)))
}

/// Each edge's change from a quad's top-left pixel to lanes 0–3: `[0, a, b, a + b]`.
#[inline(always)]
fn offsets(tri: &Triangle) -> [[i64; 4]; 3] {
    tri.edges.map(|e| [0, e.a(), e.b(), e.a() + e.b()])
}

pub use imp::{Stepper, Values};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::xorshift::XorShift32;

    /// Triangles of every size class, both orientations of every edge, and edge values up to
    /// the guard band's 2^58, some walks straddling `i32`'s range: the walk's stepped values,
    /// masks and floats must be the definitions'.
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
            narrow += fits_i32(&tri, bounds) as u32;
            let (simd, plain) = (Stepper::new(&tri, bounds), portable::Stepper::new(&tri, bounds));
            let (mut v, mut w) = (simd.at(&tri, x, y), plain.at(&tri, x, y));
            for k in 0..6 {
                let (qx, qy) = (x + 2 * (k % 3), y + 2 * (k / 3));
                let e = fragment::edges_at(&tri, qx, qy);
                assert_eq!(simd.lanes(&v), e, "case {case}, quad {k}");
                assert_eq!(plain.lanes(&w), e, "case {case}, quad {k}");
                let floats = fragment::lane_floats(&e).map(|l| l.map(f32::to_bits));
                assert_eq!(
                    simd.floats(&v).map(|l| l.map(f32::to_bits)),
                    floats,
                    "case {case}, quad {k}"
                );
                assert_eq!(
                    plain.floats(&w).map(|l| l.map(f32::to_bits)),
                    floats,
                    "case {case}, quad {k}"
                );
                let want = fragment::coverage(&tri, &e);
                assert_eq!(simd.mask(&v), want, "case {case}, quad {k}");
                assert_eq!(plain.mask(&w), want, "case {case}, quad {k}");
                (v, w) = if k == 2 {
                    (simd.down(&simd.at(&tri, x, y)), plain.down(&plain.at(&tri, x, y)))
                } else {
                    (simd.right(&v), plain.right(&w))
                };
            }
        }
        assert!((1500..4500).contains(&narrow), "{narrow} narrow walks of 5000");
    }
}
