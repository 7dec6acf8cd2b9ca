//! The shading pass's gather: a batch of visible pixels, each on a triangle of its own, turned
//! into the lanes of a [`Pixels`] (every varying, the derivative varyings at each pixel's quad
//! partners, the depth and the facing).
//!
//! Each lane is the forward path's lane of the quad that holds the pixel, the same bits: its
//! edge values are the same integers (`fragment::pixel_edges`, stepped to the partners by
//! `fragment::partner_edges`), converted to floats once, and every float after that is the
//! same expression of the same floats (`fragment::bary_depth`, `fragment::interpolate_lane`):
//!
//! ```text
//! bᵢ = float(eᵢ)·inv_area    depth = (b₀·z₀ + b₁·z₁) + b₂·z₂
//! pᵢ = bᵢ·inv_wᵢ             r = 1 / ((p₀ + p₁) + p₂)
//! varying k = ((p₀·v₀ₖ + p₁·v₁ₖ) + p₂·v₂ₖ)·r
//! ```
//!
//! The baseline ([`rows`]) interpolates a pixel at a time, its varyings as one row that the
//! compiler vectorises across `k`, and transposes the rows into lanes at the end. With AVX2
//! (`avx2`) eight pixels go at once, one per lane: each pixel's triangle constants and
//! vertex varyings are loaded as rows and transposed in registers, so every expression above
//! is one instruction for eight pixels, and the results are stored straight into the lanes.

use super::fragment::{self, Pixels};
use super::setup::Triangle;
use super::{MAX_VARYINGS, Shader};
use crate::math::simd::Isa;

/// Fills the lanes of `p`'s first `n` pixels (`1 ≤ n ≤ N`), whose `x` and `y` are set:
/// `source(i)` is pixel `i`'s triangle, that triangle's varyings
/// ([`super::setup::Batch::vary_of`]) and whether the pixel is *narrow*: covered by the
/// triangle, with its edge values and its quad partners' all in `i32` range, so that they may
/// be computed in `i32`. Lanes from `n` on hold values of no use.
#[inline(always)]
pub fn fill<'a, S: Shader, const N: usize>(
    isa: Isa,
    source: impl Fn(usize) -> (&'a Triangle, &'a [f32], bool),
    n: usize,
    p: &mut Pixels<N>,
) {
    debug_assert!((1..=N).contains(&n));
    #[cfg(target_arch = "x86_64")]
    if isa.avx2() && N % 8 == 0 {
        // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
        unsafe { avx2::fill::<S, N>(&source, n, p) };
        return;
    }
    let _ = isa;
    rows::<S, N>(source, n, p);
}

/// Whether pixel `(x, y)` is narrow for `tri` ([`fill`]): covered by it, with its own and
/// its quad partners' edge values in `i32` range. The visibility pass knows it without this
/// test (`tile::NARROW`); tests and benches that make batches of their own ask here.
pub fn is_narrow(tri: &Triangle, x: i32, y: i32) -> bool {
    let own = fragment::pixel_edges(tri, x, y);
    let [row, column] = fragment::partner_edges(tri, own, x, y);
    let fits = [own, row, column].iter().flatten().all(|&e| i32::try_from(e).is_ok());
    fits && (0..3).all(|j| own[j] + i64::from(tri.bias[j]) >= 0)
}

/// [`fill`] one pixel at a time: its own varyings interpolated as a row (as the forward path
/// interpolates a quad's lane) and turned into lanes at the end, its partners' derivative
/// varyings written into their lanes as they come.
#[inline(always)]
pub fn rows<'a, S: Shader, const N: usize>(
    source: impl Fn(usize) -> (&'a Triangle, &'a [f32], bool),
    n: usize,
    p: &mut Pixels<N>,
) {
    let mut rows = [[0.0f32; MAX_VARYINGS]; N];
    for i in 0..n {
        let (tri, vary, _) = source(i);
        let (x, y) = (p.x[i], p.y[i]);
        let e = fragment::pixel_edges(tri, x, y);
        let (bary, depth) = fragment::edges_depth(tri, e);
        fragment::interpolate_lane::<S>(tri, vary, &bary, 0..S::VARYINGS, &mut rows[i]);
        if !S::DERIVATIVES.is_empty() {
            // `ddx` reads the row partner, `ddy` the column partner; the diagonal neither.
            let [row, column] = fragment::partner_edges(tri, e, x, y);
            for (side, e) in [(&mut p.row, row), (&mut p.column, column)] {
                let (bary, _) = fragment::edges_depth(tri, e);
                let mut partner = [0.0; MAX_VARYINGS];
                fragment::interpolate_lane::<S>(tri, vary, &bary, S::DERIVATIVES, &mut partner);
                for k in S::DERIVATIVES {
                    side[k][i] = partner[k];
                }
            }
        }
        (p.depth[i], p.front[i]) = (depth, tri.front);
    }
    for k in 0..S::VARYINGS {
        p.vary[k] = core::array::from_fn(|i| rows[i][k]);
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::super::fragment::{self, Pixels};
    use super::super::setup::Triangle;
    use super::{MAX_VARYINGS, Shader};
    use core::arch::x86_64::{
        __m256, __m256i, _mm256_add_epi32, _mm256_add_ps, _mm256_and_si256, _mm256_castps_si256, _mm256_cmpgt_epi32,
        _mm256_cvtepi32_ps, _mm256_div_ps, _mm256_loadu_ps, _mm256_loadu_si256, _mm256_maskload_ps, _mm256_mul_ps,
        _mm256_mullo_epi32, _mm256_permute2f128_ps, _mm256_set1_epi32, _mm256_set1_ps, _mm256_setr_epi32,
        _mm256_setzero_ps, _mm256_setzero_si256, _mm256_shuffle_ps, _mm256_slli_epi32, _mm256_storeu_ps,
        _mm256_sub_epi32, _mm256_unpackhi_ps, _mm256_unpacklo_ps, _mm256_xor_si256,
    };

    // SAFETY (every `unsafe` block but the loads and stores, which say why they are in
    // bounds): AVX2 register arithmetic, in functions compiled with AVX2 and called only where
    // the CPU has it.

    /// [`super::fill`] in AVX2, eight pixels at a time.
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    pub fn fill<'a, S: Shader, const N: usize>(
        source: &impl Fn(usize) -> (&'a Triangle, &'a [f32], bool),
        n: usize,
        p: &mut Pixels<N>,
    ) {
        const { assert!(N % 8 == 0) };
        for g in (0..n).step_by(8) {
            eight::<S, N>(source, n, g, p);
        }
    }

    // No closure here carries an intrinsic: a closure is compiled without its function's
    // target features unless it is inlined, and `array::from_fn`'s often are not, which turns
    // every intrinsic in them into a call. Helpers are `#[inline(always)]` functions instead.

    /// Eight rows of eight floats as eight columns: `out[k]` lane `l` is `rows[l][k]`.
    #[inline(always)]
    fn transpose(r: &[__m256; 8]) -> [__m256; 8] {
        unsafe {
            // a0 b0 a1 b1 | a4 b4 a5 b5 and a2 b2 a3 b3 | a6 b6 a7 b7, per pair of rows.
            let (t0, t1) = (_mm256_unpacklo_ps(r[0], r[1]), _mm256_unpackhi_ps(r[0], r[1]));
            let (t2, t3) = (_mm256_unpacklo_ps(r[2], r[3]), _mm256_unpackhi_ps(r[2], r[3]));
            let (t4, t5) = (_mm256_unpacklo_ps(r[4], r[5]), _mm256_unpackhi_ps(r[4], r[5]));
            let (t6, t7) = (_mm256_unpacklo_ps(r[6], r[7]), _mm256_unpackhi_ps(r[6], r[7]));
            // Column c of four rows in the low half, c + 4 in the high.
            let s0 = _mm256_shuffle_ps::<0x44>(t0, t2);
            let s1 = _mm256_shuffle_ps::<0xee>(t0, t2);
            let s2 = _mm256_shuffle_ps::<0x44>(t1, t3);
            let s3 = _mm256_shuffle_ps::<0xee>(t1, t3);
            let s4 = _mm256_shuffle_ps::<0x44>(t4, t6);
            let s5 = _mm256_shuffle_ps::<0xee>(t4, t6);
            let s6 = _mm256_shuffle_ps::<0x44>(t5, t7);
            let s7 = _mm256_shuffle_ps::<0xee>(t5, t7);
            [
                _mm256_permute2f128_ps::<0x20>(s0, s4),
                _mm256_permute2f128_ps::<0x20>(s1, s5),
                _mm256_permute2f128_ps::<0x20>(s2, s6),
                _mm256_permute2f128_ps::<0x20>(s3, s7),
                _mm256_permute2f128_ps::<0x31>(s0, s4),
                _mm256_permute2f128_ps::<0x31>(s1, s5),
                _mm256_permute2f128_ps::<0x31>(s2, s6),
                _mm256_permute2f128_ps::<0x31>(s3, s7),
            ]
        }
    }

    /// Varyings `c..c + 8` of vertex `j` of each lane's triangle, as lanes.
    ///
    /// SAFETY: each `vertices[l]` must point at its triangle's `3 · S::VARYINGS` varyings.
    /// The loads are rows, masked off (zeros) past `S::VARYINGS`, so none leaves them.
    #[inline(always)]
    unsafe fn vertex<S: Shader>(vertices: &[*const f32; 8], j: usize, c: usize) -> [__m256; 8] {
        unsafe {
            let live = _mm256_cmpgt_epi32(
                _mm256_set1_epi32((S::VARYINGS - c) as i32),
                _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
            );
            let mut rows = [_mm256_setzero_ps(); 8];
            for l in 0..8 {
                let at = vertices[l].add(j * S::VARYINGS + c);
                rows[l] = if c + 8 <= S::VARYINGS {
                    _mm256_loadu_ps(at)
                } else {
                    _mm256_maskload_ps(at, live)
                };
            }
            transpose(&rows)
        }
    }

    /// One point's barycentrics `b = float(e)·inv_area`, perspective weights `p = b·inv_w`
    /// and `r = 1 / ((p₀ + p₁) + p₂)`, from its three edge values per lane (as floats).
    #[inline(always)]
    fn weights(e: &[__m256; 3], inv_area: __m256, inv_w: &[__m256; 3]) -> ([__m256; 3], [__m256; 3], __m256) {
        unsafe {
            let mut b = [_mm256_setzero_ps(); 3];
            let mut p = [_mm256_setzero_ps(); 3];
            for j in 0..3 {
                b[j] = _mm256_mul_ps(e[j], inv_area);
                p[j] = _mm256_mul_ps(b[j], inv_w[j]);
            }
            let r = _mm256_div_ps(_mm256_set1_ps(1.0), _mm256_add_ps(_mm256_add_ps(p[0], p[1]), p[2]));
            (b, p, r)
        }
    }

    /// The edge values of eight narrow pixels (`x`, `y`) of the triangles `tris`, as floats:
    /// `[point][edge]`, at each pixel and at its row and column partners.
    ///
    /// `E = 256·(da·x + db·y) + c`, and the partners `E ± 256·da`, `E ± 256·db`, computed
    /// modulo 2^32: a narrow pixel's true values fit in `i32`, so the wrapped results are
    /// them, and `i32` converts to the float `i64` would (`fragment::LaneFloats`).
    #[inline(always)]
    fn narrow_edges(tris: &[&Triangle; 8], x: __m256i, y: __m256i) -> [[__m256; 3]; 3] {
        unsafe {
            // Each triangle's first 64 bytes as two rows of eight words: edge 0's `c` (low,
            // high), `da`, `db`, edge 1's the same; edge 2's, then the bounding box.
            let mut rows = [[_mm256_setzero_ps(); 8]; 2];
            for l in 0..8 {
                let at = core::ptr::from_ref(tris[l]).cast::<__m256>();
                // SAFETY: 64 of the triangle's 96 bytes.
                rows[0][l] = _mm256_loadu_ps(at.cast());
                rows[1][l] = _mm256_loadu_ps(at.add(1).cast());
            }
            let (low, high) = (transpose(&rows[0]), transpose(&rows[1]));
            let edge = [
                [low[0], low[2], low[3]],
                [low[4], low[6], low[7]],
                [high[0], high[2], high[3]],
            ];
            // Towards a partner on the right (even x) +a, on the left −a: (a ^ m) − m with m
            // all ones where x is odd; the same with y and b.
            let one = _mm256_set1_epi32(1);
            let mx = _mm256_sub_epi32(_mm256_setzero_si256(), _mm256_and_si256(x, one));
            let my = _mm256_sub_epi32(_mm256_setzero_si256(), _mm256_and_si256(y, one));
            let mut out = [[_mm256_setzero_ps(); 3]; 3];
            for j in 0..3 {
                let c = _mm256_castps_si256(edge[j][0]);
                let a = _mm256_slli_epi32::<8>(_mm256_castps_si256(edge[j][1]));
                let b = _mm256_slli_epi32::<8>(_mm256_castps_si256(edge[j][2]));
                let e = _mm256_add_epi32(_mm256_add_epi32(_mm256_mullo_epi32(a, x), _mm256_mullo_epi32(b, y)), c);
                let row = _mm256_add_epi32(e, _mm256_sub_epi32(_mm256_xor_si256(a, mx), mx));
                let column = _mm256_add_epi32(e, _mm256_sub_epi32(_mm256_xor_si256(b, my), my));
                out[0][j] = _mm256_cvtepi32_ps(e);
                out[1][j] = _mm256_cvtepi32_ps(row);
                out[2][j] = _mm256_cvtepi32_ps(column);
            }
            out
        }
    }

    /// `((w₀·v₀ + w₁·v₁) + w₂·v₂)·r`: a varying at a point, or with the vertices' `z` for
    /// `w` and `r = 1`, its depth.
    #[inline(always)]
    fn interpolate(v: [__m256; 3], w: &[__m256; 3], r: Option<__m256>) -> __m256 {
        unsafe {
            let sum = _mm256_add_ps(
                _mm256_add_ps(_mm256_mul_ps(w[0], v[0]), _mm256_mul_ps(w[1], v[1])),
                _mm256_mul_ps(w[2], v[2]),
            );
            match r {
                Some(r) => _mm256_mul_ps(sum, r),
                None => sum,
            }
        }
    }

    /// Stores lanes `g..g + 8` of a batch array.
    #[inline(always)]
    fn store<const N: usize>(to: &mut [f32; N], g: usize, v: __m256) {
        assert!(g + 8 <= N);
        // SAFETY: eight floats in bounds, checked just above.
        unsafe { _mm256_storeu_ps(to.as_mut_ptr().add(g), v) }
    }

    /// Pixels `g..g + 8` of the batch (the last valid one again where they pass `n`).
    #[inline(always)]
    fn eight<'a, S: Shader, const N: usize>(
        source: &impl Fn(usize) -> (&'a Triangle, &'a [f32], bool),
        n: usize,
        g: usize,
        p: &mut Pixels<N>,
    ) {
        // A plain loop, not `array::from_fn`: LLVM left that closure out of line, and the
        // pixels' sources went through memory (17.7 M instructions of a fabric frame).
        let pixel = |l: usize| (g + l).min(n - 1);
        let first = source(pixel(0));
        let mut picked = [first; 8];
        for l in 1..8 {
            picked[l] = source(pixel(l));
        }
        let tris = picked.map(|(tri, _, _)| tri);
        let mut consts = [core::ptr::null::<f32>(); 8];
        let mut vertices = [core::ptr::null::<f32>(); 8];
        let (mut x, mut y) = ([0i32; 8], [0i32; 8]);
        let mut narrow = true;
        for (l, &(tri, vary, fits)) in picked.iter().enumerate() {
            let i = pixel(l);
            assert!(vary.len() >= 3 * S::VARYINGS, "a triangle's varyings are cut short");
            (x[l], y[l]) = (p.x[i], p.y[i]);
            narrow &= fits;
            p.front[g + l] = tri.front;
            // The row of `z`, `inv_w`, `inv_area` and four more bytes of the triangle
            // (`setup::Triangle`'s layout), through a pointer to the whole triangle.
            consts[l] = unsafe {
                core::ptr::from_ref(tri)
                    .cast::<u8>()
                    .add(core::mem::offset_of!(Triangle, z))
                    .cast::<f32>()
            };
            vertices[l] = vary.as_ptr();
        }
        let edges = if narrow {
            // SAFETY: eight `i32` each.
            let (x, y) = unsafe {
                (
                    _mm256_loadu_si256(x.as_ptr().cast()),
                    _mm256_loadu_si256(y.as_ptr().cast()),
                )
            };
            narrow_edges(&tris, x, y)
        } else {
            // `[point][edge][lane]`, at each pixel and at its row and column partners.
            let mut e = [[[0.0f32; 8]; 3]; 3];
            for l in 0..8 {
                let own = fragment::pixel_edges(tris[l], x[l], y[l]);
                let [row, column] = fragment::partner_edges(tris[l], own, x[l], y[l]);
                for j in 0..3 {
                    (e[0][j][l], e[1][j][l], e[2][j][l]) = (own[j] as f32, row[j] as f32, column[j] as f32);
                }
            }
            let mut v = [[unsafe { _mm256_setzero_ps() }; 3]; 3];
            for point in 0..3 {
                for j in 0..3 {
                    // SAFETY: eight floats each.
                    v[point][j] = unsafe { _mm256_loadu_ps(e[point][j].as_ptr()) };
                }
            }
            v
        };
        let mut rows = [unsafe { _mm256_setzero_ps() }; 8];
        for l in 0..8 {
            // SAFETY: 32 bytes inside the triangle (`Triangle`'s layout assertions).
            rows[l] = unsafe { _mm256_loadu_ps(consts[l]) };
        }
        let [z0, z1, z2, w0, w1, w2, inv_area, _] = transpose(&rows);
        let inv_w = [w0, w1, w2];
        let (b, own, r) = weights(&edges[0], inv_area, &inv_w);
        store(&mut p.depth, g, interpolate([z0, z1, z2], &b, None));
        let (_, row, r_row) = weights(&edges[1], inv_area, &inv_w);
        let (_, column, r_column) = weights(&edges[2], inv_area, &inv_w);
        // Chunks of eight varyings, unrolled (constant trip counts) so that every lane stays
        // in registers and the derivative test is resolved at compile time.
        for chunk in 0..MAX_VARYINGS / 8 {
            let c = 8 * chunk;
            if c >= S::VARYINGS {
                break;
            }
            // SAFETY: `vertices` point at each triangle's varyings, asserted long enough.
            let v = unsafe {
                [
                    vertex::<S>(&vertices, 0, c),
                    vertex::<S>(&vertices, 1, c),
                    vertex::<S>(&vertices, 2, c),
                ]
            };
            for kk in 0..8 {
                let k = c + kk;
                if k >= S::VARYINGS {
                    break;
                }
                let v = [v[0][kk], v[1][kk], v[2][kk]];
                store(&mut p.vary[k], g, interpolate(v, &own, Some(r)));
                if S::DERIVATIVES.contains(&k) {
                    store(&mut p.row[k], g, interpolate(v, &row, Some(r_row)));
                    store(&mut p.column[k], g, interpolate(v, &column, Some(r_column)));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::simd::Simd;
    use crate::math::xorshift::XorShift32;
    use glam::Vec3;

    /// A shader with every slot a varying and two of them differentiated, so that the gather
    /// fills every kind of lane.
    struct Wide<const V: usize>;

    impl<const V: usize> Shader for Wide<V> {
        type Vertex = ();
        const VARYINGS: usize = V;
        const DERIVATIVES: core::ops::Range<usize> = 1..3;
        fn vertex(&self, _: &()) -> super::super::ClipVertex {
            super::super::ClipVertex::new(glam::Vec4::ONE)
        }
        fn fragment(&self, _: &super::super::Fragment<'_>) -> Vec3 {
            Vec3::ZERO
        }
        fn clear_color(&self) -> Vec3 {
            Vec3::ZERO
        }
    }

    /// Every instruction set's gather fills the same bits as the baseline's, for batches of
    /// every length whose pixels each sit on a random triangle of their own (random depths,
    /// `1/w` and varyings, some pixels far outside), with 3, 8, 12 and 16 varyings.
    #[test]
    fn every_gather_fills_the_baseline_lanes() {
        fn check<const V: usize>(rng: &mut XorShift32) {
            let mut unit = || (rng.bits() >> 8) as f32 / (1 << 24) as f32;
            let mut tris = Vec::new();
            let mut vary = Vec::new();
            // Each triangle with a pixel near it (inside where it covers a pixel centre).
            let mut near = Vec::new();
            for t in 0..40 {
                let scale = [64, 2048, 8192, 1 << 20, 1 << 27][t % 5] as f32;
                let (cx, cy) = ((unit() - 0.5) * 1e5, (unit() - 0.5) * 1e5);
                let mut p = || {
                    [
                        (cx + (unit() - 0.5) * scale) as i64,
                        (cy + (unit() - 0.5) * scale) as i64,
                    ]
                };
                let v = [p(), p(), p()];
                let mut tri = Triangle::for_test(v);
                tri.z = [unit(), unit(), unit()];
                tri.inv_w = [0.1 + unit(), 0.1 + unit(), 0.1 + unit()];
                tri.front = t % 3 == 0;
                tris.push(tri);
                vary.extend((0..3 * V).map(|_| 4.0 * unit() - 2.0));
                let w = [unit(), unit(), unit()];
                let at = |c: usize| {
                    ((w[0] * v[0][c] as f32 + w[1] * v[1][c] as f32 + w[2] * v[2][c] as f32)
                        / (w[0] + w[1] + w[2])
                        / 256.0)
                        .floor() as i32
                };
                near.push((at(0), at(1)));
            }
            // Batches whose pixels are all narrow (the `i32` path) and the others.
            let mut seen = [0; 2];
            for n in 1..=32 {
                // Odd lengths draw narrow pixels only (so the `i32` path runs), even ones any.
                let mut picks: Vec<(usize, i32, i32)> = Vec::new();
                let mut narrow: Vec<bool> = Vec::new();
                while picks.len() < n {
                    let t = rng.bits() as usize % tris.len();
                    let (x, y) = (
                        near[t].0 + (rng.bits() % 5) as i32 - 2,
                        near[t].1 + (rng.bits() % 5) as i32 - 2,
                    );
                    // Narrow pixels take the `i32` path, the others the `i64` one.
                    let is = is_narrow(&tris[t], x, y);
                    if n % 2 == 0 || is {
                        picks.push((t, x, y));
                        narrow.push(is);
                    }
                }
                seen[usize::from(narrow.iter().all(|&n| n))] += 1;
                let source = |i: usize| {
                    let t = picks[i].0;
                    (&tris[t], &vary[3 * V * t..3 * V * (t + 1)], narrow[i])
                };
                let fill_in = |simd: Simd| {
                    let mut p = Pixels::<32>::new();
                    for (i, &(_, x, y)) in picks.iter().enumerate() {
                        (p.x[i], p.y[i]) = (x, y);
                    }
                    fill::<Wide<V>, 32>(simd.resolve().unwrap(), source, n, &mut p);
                    p
                };
                let want = fill_in(Simd::Baseline);
                for simd in Simd::available() {
                    let got = fill_in(simd);
                    // Pixels outside tiny triangles may divide by zero: NaNs compare as one.
                    let bits = |v: &[f32]| {
                        v[..n]
                            .iter()
                            .map(|v| if v.is_nan() { u32::MAX } else { v.to_bits() })
                            .collect::<Vec<_>>()
                    };
                    for k in 0..V {
                        assert_eq!(
                            bits(&got.vary[k]),
                            bits(&want.vary[k]),
                            "{simd:?}, {V} varyings, n {n}, varying {k}"
                        );
                    }
                    for k in Wide::<V>::DERIVATIVES {
                        assert_eq!(
                            bits(&got.row[k]),
                            bits(&want.row[k]),
                            "{simd:?}, n {n}, row partner {k}"
                        );
                        assert_eq!(
                            bits(&got.column[k]),
                            bits(&want.column[k]),
                            "{simd:?}, n {n}, column partner {k}"
                        );
                    }
                    assert_eq!(bits(&got.depth), bits(&want.depth), "{simd:?}, n {n}, depth");
                    assert_eq!(got.front[..n], want.front[..n], "{simd:?}, n {n}, facing");
                }
            }
            assert!(
                seen[0] > 0 && seen[1] > 0,
                "{V} varyings: batches narrow and not: {seen:?}"
            );
        }
        let mut rng = XorShift32(0x5eed_6a7e);
        check::<3>(&mut rng);
        check::<8>(&mut rng);
        check::<12>(&mut rng);
        check::<16>(&mut rng);
    }
}
