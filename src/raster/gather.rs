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

/// A triangle that lanes may come from, with its varyings
/// ([`super::setup::Batch::vary_of`]).
pub type Source<'a> = (&'a Triangle, &'a [f32]);

/// The top bit of a lane's id ([`Sources::set`]): set where the pixel is *narrow*, covered by
/// its triangle, with its edge values and its quad partners' all in `i32` range, so that they
/// may be computed in `i32`. The rest of the id is the lane's entry in the table.
pub const NARROW: u32 = 1 << 31;

/// Where each lane of a batch comes from: a table of [`Source`]s (the deferred tile's drawn
/// triangles) and each lane's id, its entry in the table and whether it is narrow
/// ([`NARROW`]).
///
/// The ids are what the visibility pass wrote at the pixels, so the scan hands a batch's
/// lanes over as they are (`scan::Queue`), checked against the table 32 at a time in vector
/// registers, and the gather looks up each lane's triangle and varyings itself. Looked up in
/// the scan a pixel at a time, the entries cost some 16 instructions a pixel more: copied
/// out and into the lanes, and a loop of their own.
#[derive(Clone, Copy)]
pub struct Sources<'a, const N: usize> {
    table: &'a [Source<'a>],
    /// Each lane's id: below `table.len()` but for [`NARROW`] (`set` and `set_all` check).
    id: [u32; N],
    /// How many floats every entry's varyings hold at least: the first's (`new` checks).
    len: usize,
}

impl<'a, const N: usize> Sources<'a, N> {
    /// Lanes from `table` (at least one entry, every entry with as many varyings as the first
    /// or more), every lane from its first entry and not narrow.
    pub fn new(table: &'a [Source<'a>]) -> Self {
        assert!(!table.is_empty(), "a batch's lanes need a triangle to come from");
        let len = table[0].1.len();
        assert!(
            table.iter().all(|d| d.1.len() >= len),
            "a triangle's varyings are cut short"
        );
        // So that an id can name every entry, and `set_all`'s count of them is a `u32`.
        assert!(table.len() <= NARROW as usize, "more triangles than the ids can name");
        Sources { table, id: [0; N], len }
    }

    /// Lane `i` from the table's entry `id & !NARROW`, narrow if `id` has [`NARROW`].
    #[inline(always)]
    pub fn set(&mut self, i: usize, id: u32) {
        assert!(
            ((id & !NARROW) as usize) < self.table.len(),
            "a lane's id is not in the table"
        );
        self.id[i] = id;
    }

    /// Every lane's id at once, as [`Sources::set`] takes them.
    #[inline(always)]
    pub fn set_all(&mut self, ids: &[u32; N]) {
        // One `or` of a comparison a lane, which LLVM keeps in vector registers.
        let n = self.table.len() as u32;
        let outside = ids.iter().fold(false, |out, &id| out | ((id & !NARROW) >= n));
        assert!(!outside, "a lane's id is not in the table");
        self.id = *ids;
    }

    /// How many varyings every lane has at least: the first entry's.
    #[inline(always)]
    pub fn varyings(&self) -> usize {
        self.len
    }

    /// Lane `i`'s triangle, its varyings (the first entry's many) and whether it is narrow.
    #[inline(always)]
    pub fn get(&self, i: usize) -> (&'a Triangle, &'a [f32], bool) {
        let id = self.id[i];
        // SAFETY: every id is in the table but for its top bit (`set`, `set_all`).
        let (tri, vary) = unsafe { *self.table.get_unchecked((id & !NARROW) as usize) };
        // SAFETY: every entry's varyings are `len` or more (`new`).
        unsafe { core::hint::assert_unchecked(vary.len() >= self.len) };
        (tri, &vary[..self.len], id & NARROW != 0)
    }
}

/// Fills the lanes of `p`'s first `n` pixels (`1 ≤ n ≤ N`), whose `x` and `y` are set, from
/// their [`Sources`]. Lanes from `n` on hold values of no use.
#[inline(always)]
pub fn fill<S: Shader, const N: usize>(isa: Isa, src: &Sources<'_, N>, n: usize, p: &mut Pixels<N>) {
    assert!((1..=N).contains(&n), "a batch of 1..={N} pixels");
    assert!(src.len >= 3 * S::INTERPOLATED, "a triangle's varyings are cut short");
    #[cfg(target_arch = "x86_64")]
    if isa.avx512() && N % 8 == 0 {
        // SAFETY: an `Isa` says AVX-512 only where the CPU has it (`math::simd`).
        unsafe { avx2::fill_avx512::<S, N>(src, n, p) };
        return;
    }
    #[cfg(target_arch = "x86_64")]
    if isa.avx2() && N % 8 == 0 {
        // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
        unsafe { avx2::fill::<S, N>(src, n, p) };
        return;
    }
    let _ = isa;
    rows::<S, N>(src, n, p);
}

/// Whether pixel `(x, y)` is narrow for `tri` ([`fill`]): covered by it, with its own and
/// its quad partners' edge values in `i32` range. The visibility pass knows it without this
/// test (`tile`'s block walk); tests and benches that make batches of their own ask here.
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
pub fn rows<S: Shader, const N: usize>(src: &Sources<'_, N>, n: usize, p: &mut Pixels<N>) {
    let mut rows = [[0.0f32; MAX_VARYINGS]; N];
    for i in 0..n {
        let (tri, vary, _) = src.get(i);
        let (x, y) = (p.x[i], p.y[i]);
        let e = fragment::pixel_edges(tri, x, y);
        let (bary, depth) = fragment::edges_depth(tri, e);
        fragment::interpolate_lane::<S>(tri, vary, &bary, 0..S::INTERPOLATED, &mut rows[i]);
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
    for k in 0..S::INTERPOLATED {
        p.vary[k] = core::array::from_fn(|i| rows[i][k]);
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::super::fragment::{self, Pixels};
    use super::super::setup::Triangle;
    use super::{MAX_VARYINGS, NARROW, Shader, Sources};
    use core::arch::x86_64::{
        __m256, __m256i, _mm_cmpgt_epi32, _mm_loadu_ps, _mm_maskload_ps, _mm_set1_epi32, _mm_setr_epi32,
        _mm_storel_epi64, _mm_unpacklo_epi32, _mm256_add_epi32, _mm256_add_ps, _mm256_and_si256, _mm256_castps_si256,
        _mm256_castps128_ps256, _mm256_castsi256_si128, _mm256_cvtepi32_ps, _mm256_div_ps, _mm256_extracti128_si256,
        _mm256_insertf128_ps, _mm256_loadu_ps, _mm256_loadu_si256, _mm256_movemask_ps, _mm256_mul_ps,
        _mm256_mullo_epi32, _mm256_set1_epi32, _mm256_set1_ps, _mm256_setr_epi8, _mm256_setzero_ps,
        _mm256_setzero_si256, _mm256_shuffle_epi8, _mm256_shuffle_ps, _mm256_slli_epi32, _mm256_storeu_ps,
        _mm256_sub_epi32, _mm256_unpackhi_ps, _mm256_unpacklo_ps, _mm256_xor_si256,
    };

    // SAFETY (every `unsafe` block but the loads and stores, which say why they are in
    // bounds): AVX2 register arithmetic, in functions compiled with AVX2 and called only where
    // the CPU has it.

    /// [`super::fill`] in AVX2, eight pixels at a time.
    ///
    /// SAFETY: `src.len` must be at least `3 · S::INTERPOLATED` (`super::fill` asserts it).
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    pub unsafe fn fill<S: Shader, const N: usize>(src: &Sources<'_, N>, n: usize, p: &mut Pixels<N>) {
        const { assert!(N % 8 == 0) };
        for g in (0..n).step_by(8) {
            // SAFETY: the caller's promise.
            unsafe { eight::<S, N>(src, g, p) };
        }
    }

    /// [`fill`] compiled with AVX-512 enabled: the same AVX2 intrinsics, with 32 vector
    /// registers for them. The fabric's gather, 12 varyings a pixel, took 26% less time so on
    /// the Zen 5 (`gather/fabric/avx512` against `…/avx2`); Phong's six, no less.
    ///
    /// SAFETY: `src.len` must be at least `3 · S::INTERPOLATED` (`super::fill` asserts it).
    #[target_feature(enable = "avx512f,avx512bw,avx512dq,avx512vl,avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    pub unsafe fn fill_avx512<S: Shader, const N: usize>(src: &Sources<'_, N>, n: usize, p: &mut Pixels<N>) {
        const { assert!(N % 8 == 0) };
        for g in (0..n).step_by(8) {
            // SAFETY: the caller's promise.
            unsafe { eight::<S, N>(src, g, p) };
        }
    }

    /// Lanes `g..g + 8` of `a`, as they are. Lanes from `n` on hold an earlier batch's pixels
    /// (or the first [`Sources::new`] made), whose sources are as sound, and what they give
    /// goes unread ([`super::fill`]). Made the last valid lane again there, each lane's
    /// address was a select of its own: with the copies, some 150 instructions a group.
    #[inline(always)]
    fn group<T, const N: usize>(a: &[T; N], g: usize) -> &[T; 8] {
        a[g..g + 8].try_into().expect("a group of eight lanes")
    }

    // No closure here carries an intrinsic: a closure is compiled without its function's
    // target features unless it is inlined, and `array::from_fn`'s often are not, which turns
    // every intrinsic in them into a call. Helpers are `#[inline(always)]` functions instead.

    /// Four floats from each of eight rows as four registers of eight lanes: `out[i]` lane `l`
    /// is `rows[l][i]`, the floats from `live` on (`1 ≤ live ≤ 4`) read as zeros.
    ///
    /// Four columns at a time, not eight: a chunk's registers are used as soon as they are
    /// made, so the chunk, its sums and its weights stay in registers (eight columns of each
    /// of three vertices, 24 registers, spilled), and twelve varyings (the fabric's) load
    /// nothing they do not use.
    ///
    /// SAFETY: each `rows[l]` must point at `live` readable floats.
    #[inline(always)]
    unsafe fn columns(rows: &[*const f32; 8], live: usize) -> [__m256; 4] {
        unsafe {
            let mask = _mm_cmpgt_epi32(_mm_set1_epi32(live as i32), _mm_setr_epi32(0, 1, 2, 3));
            // Rows `l` and `l + 4` as the low and high halves of one register.
            let mut pair = [_mm256_setzero_ps(); 4];
            for l in 0..4 {
                let (low, high) = if live >= 4 {
                    (_mm_loadu_ps(rows[l]), _mm_loadu_ps(rows[l + 4]))
                } else {
                    (_mm_maskload_ps(rows[l], mask), _mm_maskload_ps(rows[l + 4], mask))
                };
                pair[l] = _mm256_insertf128_ps::<1>(_mm256_castps128_ps256(low), high);
            }
            // A 4×4 transpose in each half: a0 b0 a1 b1 and a2 b2 a3 b3 per pair of rows,
            // then each column's four.
            let (t0, t1) = (
                _mm256_unpacklo_ps(pair[0], pair[1]),
                _mm256_unpackhi_ps(pair[0], pair[1]),
            );
            let (t2, t3) = (
                _mm256_unpacklo_ps(pair[2], pair[3]),
                _mm256_unpackhi_ps(pair[2], pair[3]),
            );
            [
                _mm256_shuffle_ps::<0x44>(t0, t2),
                _mm256_shuffle_ps::<0xee>(t0, t2),
                _mm256_shuffle_ps::<0x44>(t1, t3),
                _mm256_shuffle_ps::<0xee>(t1, t3),
            ]
        }
    }

    /// Each row pointer `by` floats on (computed without dereferencing; [`columns`] reads).
    #[inline(always)]
    fn offset(rows: &[*const f32; 8], by: usize) -> [*const f32; 8] {
        let mut out = *rows;
        for row in &mut out {
            *row = row.wrapping_add(by);
        }
        out
    }

    /// A pointer `at` bytes into each lane's triangle, for [`columns`] to read its words
    /// through a pointer to the whole triangle (`setup::Triangle`'s layout).
    #[inline(always)]
    fn words(tris: &[&Triangle; 8], at: usize) -> [*const f32; 8] {
        let mut out = [core::ptr::null::<f32>(); 8];
        for (row, &tri) in out.iter_mut().zip(tris) {
            *row = core::ptr::from_ref(tri).cast::<u8>().wrapping_add(at).cast();
        }
        out
    }

    /// One point's perspective weights `pᵢ = bᵢ·inv_wᵢ` and `r = 1 / ((p₀ + p₁) + p₂)`, per
    /// lane, and its barycentrics `bᵢ = float(eᵢ)·inv_area` (for the depth).
    struct Point {
        b: [__m256; 3],
        p: [__m256; 3],
        r: __m256,
    }

    /// [`Point`] from its three edge values per lane (as floats).
    #[inline(always)]
    fn weights(e: &[__m256; 3], inv_area: __m256, inv_w: &[__m256; 3]) -> Point {
        unsafe {
            let mut b = [_mm256_setzero_ps(); 3];
            let mut p = [_mm256_setzero_ps(); 3];
            for j in 0..3 {
                b[j] = _mm256_mul_ps(e[j], inv_area);
                p[j] = _mm256_mul_ps(b[j], inv_w[j]);
            }
            let r = _mm256_div_ps(_mm256_set1_ps(1.0), _mm256_add_ps(_mm256_add_ps(p[0], p[1]), p[2]));
            Point { b, p, r }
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
            // Towards a partner on the right (even x) +a, on the left −a: (a ^ m) − m with m
            // all ones where x is odd; the same with y and b.
            let one = _mm256_set1_epi32(1);
            let mx = _mm256_sub_epi32(_mm256_setzero_si256(), _mm256_and_si256(x, one));
            let my = _mm256_sub_epi32(_mm256_setzero_si256(), _mm256_and_si256(y, one));
            let mut out = [[_mm256_setzero_ps(); 3]; 3];
            for j in 0..3 {
                // SAFETY: an edge is four words (`Triangle`'s layout assertions): `c` (low,
                // high), `da`, `db`.
                let [c, _, a, b] = columns(&words(tris, core::mem::offset_of!(Triangle, edges) + 16 * j), 4);
                let c = _mm256_castps_si256(c);
                let a = _mm256_slli_epi32::<8>(_mm256_castps_si256(a));
                let b = _mm256_slli_epi32::<8>(_mm256_castps_si256(b));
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

    /// `acc + w·v`, or `w·v` at the first vertex: `(w₀·v₀ + w₁·v₁) + w₂·v₂` summed a vertex
    /// at a time, in that order, so the same bits as the sum written out.
    #[inline(always)]
    fn term(acc: __m256, w: __m256, v: __m256, first: bool) -> __m256 {
        unsafe {
            let t = _mm256_mul_ps(w, v);
            if first { t } else { _mm256_add_ps(acc, t) }
        }
    }

    /// Stores lanes `g..g + 8` of a batch array.
    #[inline(always)]
    fn store<const N: usize>(to: &mut [f32; N], g: usize, v: __m256) {
        assert!(g + 8 <= N);
        // SAFETY: eight floats in bounds, checked just above.
        unsafe { _mm256_storeu_ps(to.as_mut_ptr().add(g), v) }
    }

    /// Stores lanes `g..g + 8` of `p.front` from the triangles' last words, `last`: `bias`'s
    /// three bytes and `front`'s (`Triangle`'s layout assertions), the fourth byte of each
    /// lane. The transpose that makes the constants' lanes made this word's too; read a lane
    /// at a time from each triangle, the flags took 16 instructions a group, here five.
    #[inline(always)]
    fn store_fronts<const N: usize>(to: &mut [bool; N], g: usize, last: __m256) {
        const { assert!(core::mem::offset_of!(Triangle, front) == core::mem::size_of::<Triangle>() - 1) };
        assert!(g + 8 <= N);
        unsafe {
            // Byte 3 of each word to the low four bytes of its half, the others zero.
            let pick = _mm256_setr_epi8(
                3, 7, 11, 15, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, //
                3, 7, 11, 15, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1,
            );
            let bytes = _mm256_shuffle_epi8(_mm256_castps_si256(last), pick);
            let eight = _mm_unpacklo_epi32(_mm256_castsi256_si128(bytes), _mm256_extracti128_si256::<1>(bytes));
            // SAFETY: eight bytes in bounds, checked just above; each a `bool`'s byte, 0 or 1,
            // copied from one.
            _mm_storel_epi64(to.as_mut_ptr().add(g).cast(), eight);
        }
    }

    /// Varyings `4·Q ..` (four, or those left below `S::INTERPOLATED`) at each lane's pixel
    /// (`at[0]`), and the derivative ones at its row and column partners (`at[1]`, `at[2]`),
    /// stored into lanes `g..g + 8`: `((p₀·v₀ + p₁·v₁) + p₂·v₂)·r`.
    ///
    /// SAFETY: each `vertices[l]` must point at its triangle's `3 · S::INTERPOLATED` varyings.
    #[inline(always)]
    unsafe fn quartet<S: Shader, const Q: usize, const N: usize>(
        vertices: &[*const f32; 8],
        at: &[Point; 3],
        g: usize,
        p: &mut Pixels<N>,
    ) {
        let c = 4 * Q;
        if c >= S::INTERPOLATED {
            return;
        }
        let live = (S::INTERPOLATED - c).min(4);
        let zero = unsafe { _mm256_setzero_ps() };
        let (mut own, mut row, mut column) = ([zero; 4], [zero; 4], [zero; 4]);
        for j in 0..3 {
            // SAFETY: varyings `c..c + live` of vertex `j`, inside the triangle's.
            let v = unsafe { columns(&offset(vertices, j * S::INTERPOLATED + c), live) };
            for i in 0..live {
                own[i] = term(own[i], at[0].p[j], v[i], j == 0);
                if S::DERIVATIVES.contains(&(c + i)) {
                    row[i] = term(row[i], at[1].p[j], v[i], j == 0);
                    column[i] = term(column[i], at[2].p[j], v[i], j == 0);
                }
            }
        }
        for i in 0..live {
            let k = c + i;
            unsafe {
                store(&mut p.vary[k], g, _mm256_mul_ps(own[i], at[0].r));
                if S::DERIVATIVES.contains(&k) {
                    store(&mut p.row[k], g, _mm256_mul_ps(row[i], at[1].r));
                    store(&mut p.column[k], g, _mm256_mul_ps(column[i], at[2].r));
                }
            }
        }
    }

    /// Pixels `g..g + 8` of the batch (those from `n` on of no use).
    ///
    /// SAFETY: `src.len` must be at least `3 · S::INTERPOLATED`.
    #[inline(always)]
    unsafe fn eight<S: Shader, const N: usize>(src: &Sources<'_, N>, g: usize, p: &mut Pixels<N>) {
        let ids = *group(&src.id, g);
        let mut tris = [src.table[0].0; 8];
        let mut vertices = [core::ptr::null::<f32>(); 8];
        for l in 0..8 {
            let (tri, vary, _) = src.get(g + l);
            (tris[l], vertices[l]) = (tri, vary.as_ptr());
        }
        let (x, y) = (*group(&p.x, g), *group(&p.y, g));
        // Every lane's top bit, as the sign bits of one register. As a fold over the ids it
        // was seven scalar `and`s and a test a group, and the group took 12 instructions more.
        const { assert!(NARROW == 1 << 31, "NARROW is the sign bit") };
        // SAFETY: eight `u32`s.
        let narrow = unsafe { _mm256_movemask_ps(_mm256_loadu_ps(ids.as_ptr().cast())) } == 0xff;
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
        // The row of `z`, `inv_w`, `inv_area` and four more bytes of each triangle.
        // SAFETY: 32 bytes inside each triangle (`Triangle`'s layout assertions).
        let consts = words(&tris, core::mem::offset_of!(Triangle, z));
        let ([z0, z1, z2, w0], [w1, w2, inv_area, last]) =
            unsafe { (columns(&consts, 4), columns(&offset(&consts, 4), 4)) };
        store_fronts(&mut p.front, g, last);
        let inv_w = [w0, w1, w2];
        let at = [
            weights(&edges[0], inv_area, &inv_w),
            weights(&edges[1], inv_area, &inv_w),
            weights(&edges[2], inv_area, &inv_w),
        ];
        // `(b₀·z₀ + b₁·z₁) + b₂·z₂`, `fragment::bary_depth`'s sum.
        let b = &at[0].b;
        let first = term(unsafe { _mm256_setzero_ps() }, b[0], z0, true);
        store(&mut p.depth, g, term(term(first, b[1], z1, false), b[2], z2, false));
        // One call per four varyings, so that each call's count is known when it is compiled.
        const { assert!(MAX_VARYINGS <= 16) };
        // SAFETY: `vertices` point at each triangle's varyings, asserted long enough.
        unsafe {
            quartet::<S, 0, N>(&vertices, &at, g, p);
            quartet::<S, 1, N>(&vertices, &at, g, p);
            quartet::<S, 2, N>(&vertices, &at, g, p);
            quartet::<S, 3, N>(&vertices, &at, g, p);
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
                let table: Vec<Source<'_>> = (0..tris.len())
                    .map(|t| (&tris[t], &vary[3 * V * t..3 * V * (t + 1)]))
                    .collect();
                // The lanes past `n` keep another triangle's source, which no lane may read.
                let mut src = Sources::<32>::new(&table);
                src.set_all(&[39; 32]);
                for (i, &(t, _, _)) in picks.iter().enumerate() {
                    src.set(i, t as u32 | if narrow[i] { NARROW } else { 0 });
                }
                let fill_in = |simd: Simd| {
                    let mut p = Pixels::<32>::new();
                    for (i, &(_, x, y)) in picks.iter().enumerate() {
                        (p.x[i], p.y[i]) = (x, y);
                    }
                    fill::<Wide<V>, 32>(simd.resolve().unwrap(), &src, n, &mut p);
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

    /// The gather reads each lane's varyings through a pointer, so both ends refuse varyings
    /// too short: a table entry with fewer than the first, and a batch with fewer than the
    /// shader's; and no lane may name an entry outside the table.
    #[test]
    #[should_panic(expected = "cut short")]
    fn an_entry_with_fewer_varyings_is_refused() {
        let tri = Triangle::for_test([[0, 0], [256, 0], [0, 256]]);
        let (long, short) = ([0.0; 12], [0.0; 9]);
        let _ = Sources::<8>::new(&[(&tri, &long[..]), (&tri, &short[..])]);
    }

    /// An id names its entry whether narrow or not, and one past the table's end is refused,
    /// a lane at a time and a batch at once.
    #[test]
    fn ids_outside_the_table_are_refused() {
        let tri = Triangle::for_test([[0, 0], [256, 0], [0, 256]]);
        let vary = [0.0; 12];
        let table = [(&tri, &vary[..]); 3];
        let mut src = Sources::<8>::new(&table);
        src.set(1, 2 | NARROW);
        src.set(2, 2);
        assert_eq!((src.get(1).2, src.get(2).2, src.get(0).2), (true, false, false));
        let mut ids = [2 | NARROW; 8];
        src.set_all(&ids);
        let refused = |f: &dyn Fn()| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).is_err();
        assert!(refused(&|| Sources::<8>::new(&table).set(2, 3)));
        assert!(refused(&|| Sources::<8>::new(&table).set(2, 3 | NARROW)));
        ids[5] = 3;
        assert!(refused(&|| Sources::<8>::new(&table).set_all(&ids)));
    }

    #[test]
    #[should_panic(expected = "cut short")]
    fn a_batch_with_fewer_varyings_than_the_shader_is_refused() {
        let tri = Triangle::for_test([[0, 0], [256, 0], [0, 256]]);
        let vary = [0.0; 3 * 7];
        let table = [(&tri, &vary[..])];
        let src = Sources::<8>::new(&table);
        fill::<Wide<8>, 8>(Isa::BASELINE, &src, 1, &mut Pixels::new());
    }
}
