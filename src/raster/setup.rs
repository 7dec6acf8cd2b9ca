//! Triangle setup in fixed point: snap to 1/256 pixel, integer edge functions with the top-left
//! fill rule, facing, culling and a pixel bounding box.
//!
//! Screen space has x to the right and y down, pixel `(x, y)` has its centre at
//! `(x + ½, y + ½)`. A snapped vertex is `round(256 · screen)`, an i64. For the edge `a → b` and
//! a point `p` (all in 1/256 px),
//!
//! ```text
//! E(p) = (a.y − b.y)·p.x + (b.x − a.x)·p.y + (a.x·b.y − a.y·b.x)     (= orient2d(a, b, p))
//! ```
//!
//! is exact in i64, so two triangles sharing an edge agree on which side of it every pixel centre
//! lies: rasterization is watertight by construction. After setup the vertices are ordered so
//! that the area `E_ab(c)` is positive, inside means `E ≥ 0` on all three edges, and a pixel
//! centre exactly on an edge belongs to the triangle only if the edge is a *top* edge (horizontal,
//! with the triangle below it) or a *left* edge. For a shared edge exactly one of its two
//! triangles sees it as top-left, so its pixels are drawn exactly once.
//!
//! Range: the guard band keeps |screen coordinate| ≤ 2^19 px, so snapped coordinates fit in 28
//! bits, edge coefficients in 29, the constant term in 58: no i64 overflow is possible.

use super::bin::{self as bins, Bins};
use super::clip::{self, ClipVolume, Clipped};
use super::vertex::ClipVertex;
use super::{Cull, RasterConfig, Shader, Stats};
use crate::math::lanes::{all, each, trunc_small};
use crate::math::simd::Isa;
use rayon::prelude::*;

/// Half-extent of the guard band in pixels (see the module docs for why it bounds overflow).
pub const GUARD_BAND_PX: f32 = (1u32 << 19) as f32;

const SUB: f32 = (1u32 << super::SUBPIXEL_BITS) as f32;
const HALF: i64 = 1 << (super::SUBPIXEL_BITS - 1);

/// One edge function, pre-scaled so that it is evaluated at pixel centres with integer pixel
/// coordinates: `E(x, y) = a·x + b·y + c` with `a = 256·da`, `b = 256·db`.
///
/// `da` and `db` are the edge's extents in 1/256 px, below 2^29 by the guard band, so they are
/// kept in `i32`: a set-up triangle is 96 bytes, and the tiles, which read each one once per
/// tile it touches, stream a third of the memory they would with `i64` steps and varyings
/// inline (those live in [`Batch::vary`]).
///
/// `repr(C)`, `c` first: the shading pass's AVX2 gather reads a triangle's edges as words
/// (`gather::avx2`), `c`'s low half, its high half, `da`, `db` (layout asserted below).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C)]
pub struct Edge {
    pub c: i64,
    da: i32,
    db: i32,
}

impl Edge {
    /// The edge `p → q` (snapped 1/256-px coordinates), and its fill-rule bias: 0 for a
    /// top-left edge, −1 otherwise, so that inside ⇔ `E + bias ≥ 0`.
    fn new(p: [i64; 2], q: [i64; 2]) -> (Edge, i8) {
        let a = p[1] - q[1];
        let b = q[0] - p[0];
        let c = p[0] * q[1] - p[1] * q[0];
        let top_left = a > 0 || (a == 0 && b > 0);
        debug_assert!(a.abs() < 1 << 29 && b.abs() < 1 << 29, "outside the guard band");
        let edge = Edge {
            c: c + HALF * a + HALF * b,
            da: a as i32,
            db: b as i32,
        };
        (edge, if top_left { 0 } else { -1 })
    }

    /// `∂E/∂x`: the change from one pixel centre to the next on the right.
    #[inline(always)]
    pub fn a(&self) -> i64 {
        (self.da as i64) << super::SUBPIXEL_BITS
    }

    /// `∂E/∂y`: the change from one pixel centre to the next below.
    #[inline(always)]
    pub fn b(&self) -> i64 {
        (self.db as i64) << super::SUBPIXEL_BITS
    }

    /// The edge function at the centre of pixel `(x, y)`.
    #[inline(always)]
    pub fn at(&self, x: i32, y: i32) -> i64 {
        self.a() * x as i64 + self.b() * y as i64 + self.c
    }
}

/// A triangle ready to rasterize; its varyings are in its [`Batch`].
///
/// `repr(C)`, in this order, so that the eight 4-byte words from `z` to the end are the
/// interpolation constants (`z`, `inv_w`, `inv_area`) and then the fill-rule biases with the
/// facing: the shading pass's AVX2 gather loads them as one row of eight
/// (`gather::avx2`), and a triangle is still 96 bytes.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
pub struct Triangle {
    /// `edges[i]` is the edge opposite vertex `i`, so `edges[i](p) / area` is the barycentric
    /// weight of vertex `i` at `p` (in screen space).
    pub edges: [Edge; 3],
    /// Inclusive pixel bounding box, clipped to the viewport; never empty.
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
    /// Screen-space depth `z/w` of each vertex, in [0, 1].
    pub z: [f32; 3],
    /// `1/w` of each vertex, for perspective-correct interpolation.
    pub inv_w: [f32; 3],
    /// `1 / area` (area in 1/256-px units squared, as f32).
    pub inv_area: f32,
    /// Each edge's fill-rule bias (see `Edge::new`).
    pub bias: [i8; 3],
    /// Whether the triangle faces the viewer (counter-clockwise in NDC, as in OpenGL).
    pub front: bool,
}

/// The interpolation constants' row: `z`, `inv_w` and `inv_area` in that order, then four
/// bytes that end the triangle.
const _: () = {
    use core::mem::{offset_of, size_of};
    assert!(offset_of!(Triangle, inv_w) == offset_of!(Triangle, z) + 12);
    assert!(offset_of!(Triangle, inv_area) == offset_of!(Triangle, z) + 24);
    assert!(offset_of!(Triangle, z) + 32 == size_of::<Triangle>());
    assert!(size_of::<Triangle>() == 96);
    assert!(offset_of!(Triangle, edges) == 0 && size_of::<Edge>() == 16);
    assert!(offset_of!(Edge, c) == 0 && offset_of!(Edge, da) == 8 && offset_of!(Edge, db) == 12);
};

/// Clips and sets up every triangle into one batch, in submission order (the naive oracle's
/// input). Chunks run in parallel and are concatenated in order, so the list is the same for
/// any thread count.
pub fn run<S: Shader>(clip: &[ClipVertex], triangles: &[[u32; 3]], cfg: &RasterConfig) -> (Batch, Stats) {
    let (mut batches, mut verts) = (Vec::new(), Vertices::default());
    // The oracle sets up one triangle at a time, whatever the CPU (`avx2::set_up_eight`).
    let stats = run_binned::<S>(clip, triangles, cfg, &mut batches, &mut verts, false, Isa::BASELINE);
    let mut all = Batch {
        nvary: S::INTERPOLATED,
        ..Batch::default()
    };
    all.tris.reserve_exact(batches.iter().map(|b| b.tris.len()).sum());
    all.vary.reserve_exact(batches.iter().map(|b| b.vary.len()).sum());
    for b in &batches {
        all.tris.extend_from_slice(&b.tris);
        all.vary.extend_from_slice(&b.vary);
    }
    (all, stats)
}

/// Triangles per parallel setup chunk.
const CHUNK: usize = 2048;

/// The set-up triangles of one chunk of the input, and (in the tiled pipeline) their bins.
#[derive(Default)]
pub struct Batch {
    pub tris: Vec<Triangle>,
    /// The varyings of `tris[i]`'s three vertices, `nvary` floats each, in the vertex order
    /// of its edges: [`Batch::vary_of`]. A two-sided shader's are those of the side the
    /// triangle shows ([`Shader::TWO_SIDED`]). Kept apart from the triangles, so that coverage and
    /// depth, which need none of them, do not stream them through the cache.
    pub vary: Vec<f32>,
    /// The shader's [`Shader::INTERPOLATED`].
    pub nvary: usize,
    pub bins: Bins,
}

impl Batch {
    /// The varyings of triangle `i`: vertex `j`'s are `[j·nvary, (j + 1)·nvary)`.
    #[inline(always)]
    pub fn vary_of(&self, i: usize) -> &[f32] {
        let n = 3 * self.nvary;
        &self.vary[i * n..i * n + n]
    }
}

/// Each clip-space vertex's outcode and its snapped position: computed once per vertex rather
/// than once per corner of each of its (about six) triangles, and kept from frame to frame.
/// A vertex outside the clip volume is snapped too, harmlessly (`as` saturates), and never
/// used: only triangles with all three vertices inside take their snaps from here.
#[derive(Default)]
pub struct Vertices {
    codes: Vec<u8>,
    snapped: Vec<Snapped>,
}

/// Clips, sets up and (with `bin`) bins every triangle, one [`Batch`] per chunk of `CHUNK`
/// input triangles, in parallel. The batches are kept from frame to frame, so that a steady
/// stream of frames allocates nothing here, and nothing is concatenated: the tiles read the
/// batches in order. So is `verts` ([`Vertices`]). With AVX2 in `isa`, runs of eight
/// triangles inside the clip volume are set up together (`avx2::set_up_eight`); the
/// triangles are the same.
pub fn run_binned<S: Shader>(
    clip: &[ClipVertex],
    triangles: &[[u32; 3]],
    cfg: &RasterConfig,
    batches: &mut Vec<Batch>,
    verts: &mut Vertices,
    bin: bool,
    isa: Isa,
) -> Stats {
    const {
        assert!(
            !S::TWO_SIDED || S::VARYINGS % 2 == 0,
            "two-sided varyings come in two halves"
        );
        assert!(S::INTERPOLATED == if S::TWO_SIDED { S::VARYINGS / 2 } else { S::VARYINGS });
    };
    let vol = clip_volume(cfg);
    // Every element is written below: the kept buffers are only resized, not cleared.
    verts.codes.resize(clip.len(), 0);
    verts.snapped.resize(clip.len(), Snapped::default());
    verts
        .codes
        .par_chunks_mut(4096)
        .zip(verts.snapped.par_chunks_mut(4096))
        .zip(clip.par_chunks(4096))
        .for_each(|((codes, snapped), clip)| {
            let (mut c8, mut s8, mut v8) = (
                codes.chunks_exact_mut(LANES),
                snapped.chunks_exact_mut(LANES),
                clip.chunks_exact(LANES),
            );
            for ((c, s), v) in (&mut c8).zip(&mut s8).zip(&mut v8) {
                // Chunks of exactly `LANES`: the conversions cannot fail.
                let (c, s, v) = (c.try_into().unwrap(), s.try_into().unwrap(), v.try_into().unwrap());
                outcode_and_snap(&vol, cfg, v, c, s);
            }
            let rest = c8
                .into_remainder()
                .iter_mut()
                .zip(s8.into_remainder())
                .zip(v8.remainder());
            for ((c, s), v) in rest {
                *c = vol.outcode(v.pos);
                *s = snap(v, cfg);
            }
        });
    let (codes, snapped) = (&verts.codes[..], &verts.snapped[..]);
    #[cfg(target_arch = "x86_64")]
    let lanes = isa.avx2() && avx2::can_gather(snapped);
    #[cfg(not(target_arch = "x86_64"))]
    let _ = isa;
    batches.resize_with(triangles.len().div_ceil(CHUNK), Batch::default);
    triangles
        .par_chunks(CHUNK)
        .zip(batches.par_iter_mut())
        .map(|(chunk, out)| {
            out.tris.clear();
            out.vary.clear();
            // Room for every triangle of the chunk drawn whole (clipping may add a few, which
            // the `Vec`s grow for). Without it a pipeline's first frame grew each chunk's
            // `Vec`s by doubling, 5–10 M instructions of copying in all, which every one-frame
            // `woven render` paid; later frames keep the room and reserve nothing.
            out.tris.reserve(chunk.len());
            out.vary.reserve(3 * S::INTERPOLATED * chunk.len());
            out.nvary = S::INTERPOLATED;
            let mut stats = Stats::default();
            // Runs of `GROUP` triangles inside the clip volume are set up together where
            // `lanes`; the others one at a time, a group of `GROUP` where a group has one that
            // is not, and whatever follows the last whole group.
            #[cfg(target_arch = "x86_64")]
            let rest = if lanes {
                let mut groups = chunk.chunks_exact(GROUP);
                for g in &mut groups {
                    // Chunks of exactly `GROUP`: the conversion cannot fail.
                    let g: &[[u32; 3]; GROUP] = g.try_into().unwrap();
                    // A plain loop: `array::map` here was left out of line, a call per triangle
                    // and a tenth of the stage's time (perf).
                    let (mut t, mut code) = ([[0; 3]; GROUP], 0);
                    for (t, g) in t.iter_mut().zip(g) {
                        *t = [g[0] as usize, g[1] as usize, g[2] as usize];
                        code |= codes[t[0]] | codes[t[1]] | codes[t[2]];
                    }
                    if code == 0 {
                        // SAFETY: `lanes` says the CPU has AVX2 and `can_gather` holds; the
                        // indices are in range of `codes` (just read), which is as long as
                        // `clip` and `snapped`.
                        unsafe { avx2::set_up_eight::<S>(&t, clip, snapped, cfg, out, &mut stats) };
                        continue;
                    }
                    for t in g {
                        one_triangle::<S>(t, (clip, codes, snapped), &vol, cfg, out, &mut stats);
                    }
                }
                groups.remainder()
            } else {
                chunk
            };
            #[cfg(not(target_arch = "x86_64"))]
            let rest = chunk;
            for t in rest {
                one_triangle::<S>(t, (clip, codes, snapped), &vol, cfg, out, &mut stats);
            }
            if bin {
                bins::bin_into(&out.tris, cfg, &mut out.bins);
            }
            stats
        })
        .reduce(Stats::default, |mut a, b| {
            a += b;
            a
        })
}

/// [`clip_and_setup`] of triangle `t` (indices into the clip-space vertices `v.0`, whose
/// outcodes and snaps are `v.1` and `v.2`). A function, inlined: as a closure LLVM kept it out
/// of line, a call per triangle.
#[inline(always)]
fn one_triangle<S: Shader>(
    t: &[u32; 3],
    (clip, codes, snapped): (&[ClipVertex], &[u8], &[Snapped]),
    vol: &ClipVolume,
    cfg: &RasterConfig,
    out: &mut Batch,
    stats: &mut Stats,
) {
    let t = t.map(|i| i as usize);
    let v = [&clip[t[0]], &clip[t[1]], &clip[t[2]]];
    stats.triangles_in += 1;
    let pre = Corners {
        codes: t.map(|i| codes[i]),
        snapped: t.map(|i| &snapped[i]),
    };
    clip_and_setup::<S>(vol, v, &pre, cfg, out, stats);
}

/// The clip volume of a frame: near, far, and a guard band of [`GUARD_BAND_PX`].
pub fn clip_volume(cfg: &RasterConfig) -> ClipVolume {
    let gx = GUARD_BAND_PX / (cfg.width as f32 * 0.5) - 1.0;
    let gy = GUARD_BAND_PX / (cfg.height as f32 * 0.5) - 1.0;
    ClipVolume::new(gx, gy)
}

/// What [`run_binned`] knows of a triangle's three vertices before clipping it. The snaps are
/// borrowed: copied into the stack per triangle, their narrow stores and wide reloads stalled
/// on store forwarding (clip, setup and binning of the bench scene, 1 thread: 2.61 → 2.06 ms).
pub struct Corners<'a> {
    pub codes: [u8; 3],
    pub snapped: [&'a Snapped; 3],
}

/// Clips one triangle (whose vertices' outcodes and snaps are `pre`) and appends the set-up
/// pieces, with shader `S`'s varyings, to `out`. Generic over the shader for the varying count
/// only: copies of a known length compile to a few moves instead of three `memcpy` calls.
/// Inlined into each loop of [`run_binned`]: called, it cost ~5% more instructions.
#[inline(always)]
pub fn clip_and_setup<S: Shader>(
    vol: &ClipVolume,
    v: [&ClipVertex; 3],
    pre: &Corners<'_>,
    cfg: &RasterConfig,
    out: &mut Batch,
    stats: &mut Stats,
) {
    debug_assert_eq!(out.nvary, S::INTERPOLATED);
    let codes = pre.codes;
    match clip::classify(codes) {
        Clipped::Inside => push::<S>(&v, &pre.snapped, cfg, out, stats),
        Clipped::Outside => {}
        Clipped::Cut => {
            stats.triangles_clipped += 1;
            let poly = clip::clip_triangle(vol, v, codes[0] | codes[1] | codes[2], S::VARYINGS);
            for i in 1..poly.len.saturating_sub(1) {
                let piece = [&poly.verts[0], &poly.verts[i], &poly.verts[i + 1]];
                let snapped = piece.map(|v| snap(v, cfg));
                push::<S>(&piece, &snapped.each_ref(), cfg, out, stats);
            }
        }
    }
}

/// Sets up one piece of a triangle and appends it, with its varyings (for a two-sided shader,
/// the shown side's: [`Shader::TWO_SIDED`]), to `out`. A function
/// inlined into both of its calls, not a closure: LLVM kept the closure out of line and copied
/// its arrays of vertex pointers into its frame, 8 bytes at a time, where the first 16-byte
/// load of them waited on those stores (store forwarding again).
#[inline(always)]
fn push<S: Shader>(
    piece: &[&ClipVertex; 3],
    snapped: &[&Snapped; 3],
    cfg: &RasterConfig,
    out: &mut Batch,
    stats: &mut Stats,
) {
    if let Some((t, order)) = setup(*snapped, cfg) {
        append::<S>(t, order, piece, out, stats);
    }
}

/// Appends a set-up triangle whose vertices, in its order `order`, are `piece`'s, with their
/// varyings ([`append_vary`]), to `out`.
#[inline(always)]
fn append<S: Shader>(t: Triangle, order: [usize; 3], piece: &[&ClipVertex; 3], out: &mut Batch, stats: &mut Stats) {
    let front = t.front;
    out.tris.push(t);
    append_vary::<S>(front, order, piece, out);
    stats.triangles_drawn += 1;
}

/// Appends the varyings of a set-up triangle whose vertices, in its order `order`, are
/// `piece`'s (for a two-sided shader the shown side's, by `front`: [`Shader::TWO_SIDED`]).
#[inline(always)]
fn append_vary<S: Shader>(front: bool, order: [usize; 3], piece: &[&ClipVertex; 3], out: &mut Batch) {
    let first = if S::TWO_SIDED && !front { S::INTERPOLATED } else { 0 };
    for i in order {
        out.vary
            .extend_from_slice(&piece[i].vary[first..first + S::INTERPOLATED]);
    }
}

/// Triangles per [`avx2::set_up_eight`] call.
const GROUP: usize = 8;

/// [`setup`] of eight triangles at once, one per lane of an AVX2 register: the same integers
/// and the same `1 / area`, so the same triangles, appended in the same order.
///
/// One at a time, a triangle's set-up took ~320 instructions (callgrind, the bench scene): its
/// area, bounding box, three edges and fill rules, each a few dependent scalar operations and
/// a branch. Written over arrays of eight lanes, LLVM left most of it scalar; here each step is
/// a few instructions for all eight, and a triangle is written out as three 32-byte rows of a
/// transpose.
///
/// Only triangles inside the clip volume come here, whose vertices are inside the guard band:
/// their snapped coordinates fit in 28 bits (module docs), so they are `i32` lanes (the low
/// words of [`Snapped::p`]), as are the edges' extents (29 bits); the area and the edges'
/// constant terms are `i64` lanes, sums of products of sign-extended `i32`s (`vpmuldq`).
///
/// Clip, setup and bin of the bench scene's Gouraud frame: 26.9 → 19.3 M instructions
/// (callgrind, 1 thread); the set-up's share of a 1-thread bench's perf samples ~−22%. What is
/// left is mostly copying each triangle's varyings, and the vertices' cache misses there.
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2 {
    use super::super::vertex::ClipVertex;
    use super::super::{Cull, RasterConfig, Shader, Stats};
    use super::{Batch, GROUP, HALF, Snapped, Triangle, append_vary};
    use core::arch::x86_64::{
        __m256i, _mm256_add_epi32, _mm256_add_epi64, _mm256_and_si256, _mm256_andnot_si256, _mm256_blend_epi32,
        _mm256_blendv_ps, _mm256_castps_si256, _mm256_castsi256_ps, _mm256_cmpeq_epi32, _mm256_cmpeq_epi64,
        _mm256_cmpgt_epi32, _mm256_cmpgt_epi64, _mm256_div_ps, _mm256_i32gather_epi32, _mm256_loadu_ps,
        _mm256_loadu_si256, _mm256_max_epi32, _mm256_min_epi32, _mm256_movemask_ps, _mm256_mul_epi32, _mm256_or_si256,
        _mm256_permute2x128_si256, _mm256_set1_epi32, _mm256_set1_ps, _mm256_setzero_si256, _mm256_srai_epi32,
        _mm256_srli_epi64, _mm256_storeu_si256, _mm256_sub_epi32, _mm256_sub_epi64, _mm256_unpackhi_epi32,
        _mm256_unpackhi_epi64, _mm256_unpacklo_epi32, _mm256_unpacklo_epi64,
    };

    // SAFETY (every `unsafe` block but the gathers and the stores, which say why they are in
    // bounds): AVX2 register arithmetic, in functions compiled with AVX2 and called only where
    // the CPU has it.

    /// Four-byte words of a [`Snapped`]: where [`set_up_eight`] gathers from.
    const WORDS: usize = size_of::<Snapped>() / 4;
    const _: () = {
        use core::mem::offset_of;
        assert!(size_of::<Snapped>() == 24 && offset_of!(Snapped, p) == 0);
        assert!(offset_of!(Snapped, z) == 16 && offset_of!(Snapped, inv_w) == 20);
        // A triangle is written as three rows of eight words.
        assert!(size_of::<Triangle>() == 3 * 32);
    };

    /// Whether [`set_up_eight`] can gather from `snapped`: every word's index fits in `i32`.
    pub fn can_gather(snapped: &[Snapped]) -> bool {
        snapped.len() < i32::MAX as usize / WORDS
    }

    /// `a·b − c·d` per lane, in `i64`: the even lanes' products and the odd lanes'.
    #[inline(always)]
    fn cross(a: __m256i, b: __m256i, c: __m256i, d: __m256i) -> [__m256i; 2] {
        // No closure for the odd lanes' shift: one left out of line would lose the AVX2 of
        // the function it is inlined into.
        unsafe {
            let (oa, ob) = (_mm256_srli_epi64::<32>(a), _mm256_srli_epi64::<32>(b));
            let (oc, od) = (_mm256_srli_epi64::<32>(c), _mm256_srli_epi64::<32>(d));
            [
                _mm256_sub_epi64(_mm256_mul_epi32(a, b), _mm256_mul_epi32(c, d)),
                _mm256_sub_epi64(_mm256_mul_epi32(oa, ob), _mm256_mul_epi32(oc, od)),
            ]
        }
    }

    /// Each `i32` lane's mask from the `i64` comparisons of its even and odd halves.
    #[inline(always)]
    fn lanes_of(even: __m256i, odd: __m256i) -> __m256i {
        unsafe { _mm256_blend_epi32::<0b1010_1010>(even, odd) }
    }

    /// The 8 × 8 transpose of `r` (row `i` is word `i` of eight triangles): word `k` of the
    /// result holds triangle `k`'s eight words.
    #[inline(always)]
    fn transpose(r: [__m256i; 8]) -> [__m256i; 8] {
        unsafe {
            // Pairs of rows interleaved word by word, then pairs of those by two words: each
            // 128-bit half then holds four words of one triangle (the low half of triangles
            // 0–3, the high of 4–7), which the last step puts together. Plain loops: closures
            // here could be left out of line, without this function's AVX2.
            let (mut t, mut u, mut out) = ([_mm256_setzero_si256(); 8], [_mm256_setzero_si256(); 8], r);
            for k in 0..4 {
                t[2 * k] = _mm256_unpacklo_epi32(r[2 * k], r[2 * k + 1]);
                t[2 * k + 1] = _mm256_unpackhi_epi32(r[2 * k], r[2 * k + 1]);
            }
            for h in [0, 4] {
                for k in 0..2 {
                    u[h + 2 * k] = _mm256_unpacklo_epi64(t[h + k], t[h + k + 2]);
                    u[h + 2 * k + 1] = _mm256_unpackhi_epi64(t[h + k], t[h + k + 2]);
                }
            }
            for k in 0..4 {
                out[k] = _mm256_permute2x128_si256::<0x20>(u[k], u[k + 4]);
                out[k + 4] = _mm256_permute2x128_si256::<0x31>(u[k], u[k + 4]);
            }
            out
        }
    }

    /// An edge's `c` as its low and high words per lane, from its even and odd lanes.
    #[inline(always)]
    fn words_of([even, odd]: [__m256i; 2]) -> [__m256i; 2] {
        unsafe {
            let (a, b) = (_mm256_unpacklo_epi32(even, odd), _mm256_unpackhi_epi32(even, odd));
            [_mm256_unpacklo_epi64(a, b), _mm256_unpackhi_epi64(a, b)]
        }
    }

    /// `if m { a } else { b }` per lane (`m` all ones or all zeros).
    #[inline(always)]
    fn select(m: __m256i, a: __m256i, b: __m256i) -> __m256i {
        unsafe {
            _mm256_castps_si256(_mm256_blendv_ps(
                _mm256_castsi256_ps(b),
                _mm256_castsi256_ps(a),
                _mm256_castsi256_ps(m),
            ))
        }
    }

    #[inline(always)]
    fn sub(a: __m256i, b: __m256i) -> __m256i {
        unsafe { _mm256_sub_epi32(a, b) }
    }

    /// Vertex `v` of each lane's triangle: its snapped `x`, `y` and its `z`, `1/w` (as bits).
    ///
    /// SAFETY: as [`set_up_eight`]'s.
    #[inline(always)]
    unsafe fn gather(snapped: &[Snapped], t: &[[usize; 3]; GROUP], v: usize) -> [__m256i; 4] {
        let at: [i32; GROUP] = core::array::from_fn(|l| (t[l][v] * WORDS) as i32);
        let base = snapped.as_ptr().cast::<i32>();
        // SAFETY: each index is a `Snapped` of `snapped` whose word index fits in `i32` (the
        // caller's promise); words 0, 2, 4 and 5 of one are `p[0]`'s low half, `p[1]`'s, `z`
        // and `inv_w` (layout asserted above).
        unsafe {
            let at = _mm256_loadu_si256(at.as_ptr().cast());
            [
                _mm256_i32gather_epi32::<4>(base, at),
                _mm256_i32gather_epi32::<4>(base.add(2), at),
                _mm256_i32gather_epi32::<4>(base.add(4), at),
                _mm256_i32gather_epi32::<4>(base.add(5), at),
            ]
        }
    }

    /// `lo` as `setup`'s first pixel: `−⌊(128 − lo) / 256⌋`, at least 0 (the arithmetic shift
    /// is `div_euclid` by 256).
    #[inline(always)]
    fn first_pixel(lo: __m256i) -> __m256i {
        unsafe {
            let q = _mm256_srai_epi32::<8>(sub(_mm256_set1_epi32(HALF as i32), lo));
            _mm256_max_epi32(sub(_mm256_setzero_si256(), q), _mm256_setzero_si256())
        }
    }

    /// `hi` as `setup`'s last pixel: `⌊(hi − 128) / 256⌋`, below `end`.
    #[inline(always)]
    fn last_pixel(hi: __m256i, end: u32) -> __m256i {
        unsafe {
            let q = _mm256_srai_epi32::<8>(sub(hi, _mm256_set1_epi32(HALF as i32)));
            _mm256_min_epi32(q, _mm256_set1_epi32(end as i32 - 1))
        }
    }

    /// The edge from `p` to `q` (`[x, y]` lanes): `Edge::new`'s `da`, `db`, `c` as its two
    /// words, and its fill-rule bias (all ones for −1).
    #[inline(always)]
    fn edge(p: [__m256i; 2], q: [__m256i; 2]) -> [__m256i; 5] {
        unsafe {
            let (da, db) = (sub(p[1], q[1]), sub(q[0], p[0]));
            let c = cross(p[0], q[1], p[1], q[0]);
            // `HALF·da + HALF·db`: the sum is below 2^30, and its product by 128 an `i64`.
            let (sum, half) = (_mm256_add_epi32(da, db), _mm256_set1_epi32(HALF as i32));
            let c = [
                _mm256_add_epi64(c[0], _mm256_mul_epi32(sum, half)),
                _mm256_add_epi64(c[1], _mm256_mul_epi32(_mm256_srli_epi64::<32>(sum), half)),
            ];
            let [lo, hi] = words_of(c);
            let zero = _mm256_setzero_si256();
            let top_left = _mm256_or_si256(
                _mm256_cmpgt_epi32(da, zero),
                _mm256_and_si256(_mm256_cmpeq_epi32(da, zero), _mm256_cmpgt_epi32(db, zero)),
            );
            [lo, hi, da, db, _mm256_andnot_si256(top_left, _mm256_set1_epi32(-1))]
        }
    }

    /// Sets up the triangles `t` (indices into `clip` and `snapped`), all inside the clip
    /// volume, as `super::push` sets up each, and appends them with their varyings to `out`.
    ///
    /// SAFETY: the CPU must have AVX2; every index must be in range of `clip` and `snapped`,
    /// and [`can_gather`] hold of `snapped`.
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    pub unsafe fn set_up_eight<S: Shader>(
        t: &[[usize; 3]; GROUP],
        clip: &[ClipVertex],
        snapped: &[Snapped],
        cfg: &RasterConfig,
        out: &mut Batch,
        stats: &mut Stats,
    ) {
        stats.triangles_in += GROUP as u64;
        // SAFETY: the caller's promise.
        let [[x0, y0, z0, w0], [x1, y1, z1, w1], [x2, y2, z2, w2]] =
            unsafe { [gather(snapped, t, 0), gather(snapped, t, 1), gather(snapped, t, 2)] };
        let zero = _mm256_setzero_si256();
        // doubled_area; y points down on screen, so a front face's area is negative.
        let area = cross(sub(x1, x0), sub(y2, y0), sub(y1, y0), sub(x2, x0));
        let front = lanes_of(_mm256_cmpgt_epi64(zero, area[0]), _mm256_cmpgt_epi64(zero, area[1]));
        let empty = lanes_of(_mm256_cmpeq_epi64(area[0], zero), _mm256_cmpeq_epi64(area[1], zero));
        let culled = match cfg.cull {
            Cull::None => zero,
            Cull::Back => _mm256_andnot_si256(front, _mm256_set1_epi32(-1)),
            Cull::Front => front,
        };
        let bounds = [
            first_pixel(_mm256_min_epi32(_mm256_min_epi32(x0, x1), x2)),
            first_pixel(_mm256_min_epi32(_mm256_min_epi32(y0, y1), y2)),
            last_pixel(_mm256_max_epi32(_mm256_max_epi32(x0, x1), x2), cfg.width),
            last_pixel(_mm256_max_epi32(_mm256_max_epi32(y0, y1), y2), cfg.height),
        ];
        let dropped = _mm256_or_si256(
            _mm256_or_si256(empty, culled),
            _mm256_or_si256(
                _mm256_cmpgt_epi32(bounds[0], bounds[2]),
                _mm256_cmpgt_epi32(bounds[1], bounds[3]),
            ),
        );
        let keep = !_mm256_movemask_ps(_mm256_castsi256_ps(dropped)) as u32 & 0xff;
        if keep == 0 {
            return;
        }
        // The vertices in positive order: 0, 1, 2, or 0, 2, 1 where the area is negative.
        let swap = front;
        let p = [
            [x0, y0],
            [select(swap, x2, x1), select(swap, y2, y1)],
            [select(swap, x1, x2), select(swap, y1, y2)],
        ];
        // edges_of: edge `i` opposite vertex `i`.
        let [e0, e1, e2] = [edge(p[1], p[2]), edge(p[2], p[0]), edge(p[0], p[1])];
        let (z1, z2, w1, w2) = (
            select(swap, z2, z1),
            select(swap, z1, z2),
            select(swap, w2, w1),
            select(swap, w1, w2),
        );
        // `1 / area` as `setup` takes it, `|area|` rounded to f32 a lane at a time (AVX2
        // converts no `i64`), then divided in lanes.
        let mut halves = [[0i64; 4]; 2];
        // SAFETY: two 32-byte stores into `[i64; 4]`s.
        unsafe {
            _mm256_storeu_si256(halves[0].as_mut_ptr().cast(), area[0]);
            _mm256_storeu_si256(halves[1].as_mut_ptr().cast(), area[1]);
        }
        let magnitude: [f32; GROUP] = core::array::from_fn(|l| halves[l % 2][l / 2].abs() as f32);
        // SAFETY: a 32-byte load of `[f32; 8]`.
        let inv_area = unsafe { _mm256_div_ps(_mm256_set1_ps(1.0), _mm256_loadu_ps(magnitude.as_ptr())) };
        // The last word: the three biases' bytes and the facing's.
        let flags = _mm256_or_si256(
            _mm256_or_si256(
                _mm256_and_si256(e0[4], _mm256_set1_epi32(0xff)),
                _mm256_and_si256(e1[4], _mm256_set1_epi32(0xff00)),
            ),
            _mm256_or_si256(
                _mm256_and_si256(e2[4], _mm256_set1_epi32(0xff_0000)),
                _mm256_and_si256(front, _mm256_set1_epi32(0x0100_0000)),
            ),
        );
        // A triangle's 24 words, in `Triangle`'s layout, as three rows of eight.
        let rows = [
            transpose([e0[0], e0[1], e0[2], e0[3], e1[0], e1[1], e1[2], e1[3]]),
            transpose([e2[0], e2[1], e2[2], e2[3], bounds[0], bounds[1], bounds[2], bounds[3]]),
            transpose([z0, z1, z2, w0, w1, w2, _mm256_castps_si256(inv_area), flags]),
        ];
        out.tris.reserve(GROUP);
        let len = out.tris.len();
        let dst = out.tris.spare_capacity_mut().as_mut_ptr().cast::<__m256i>();
        let mut n = 0;
        for l in 0..GROUP {
            // SAFETY: triangle `n < GROUP` of the spare capacity reserved above, 96 bytes
            // written as three 32-byte rows. A dropped lane's are written over by the next
            // kept one, or left past the length.
            unsafe {
                for (k, row) in rows.iter().enumerate() {
                    _mm256_storeu_si256(dst.add(3 * n + k), row[l]);
                }
            }
            n += (keep >> l & 1) as usize;
        }
        // SAFETY: the first `n` spare triangles are written, every byte (the layout has no
        // padding: `Triangle`'s assertions), with valid values: `front` is 0 or 1.
        unsafe { out.tris.set_len(len + n) };
        let swapped = _mm256_movemask_ps(_mm256_castsi256_ps(swap)) as u32;
        let mut left = keep;
        while left != 0 {
            let l = left.trailing_zeros() as usize;
            left &= left - 1;
            let order = if swapped >> l & 1 != 0 { [0, 2, 1] } else { [0, 1, 2] };
            let piece = [&clip[t[l][0]], &clip[t[l][1]], &clip[t[l][2]]];
            append_vary::<S>(swapped >> l & 1 != 0, order, &piece, out);
        }
        stats.triangles_drawn += n as u64;
    }
}

/// `x.round() as i64` (half away from zero) without the libm call `f32::round` is on
/// baseline x86-64: below 2^23 the fraction `x − trunc(x)` is exact (Sterbenz), above it every
/// float is an integer already. The guard band keeps snapped coordinates below 2^28.
#[inline(always)]
fn round_to_i64(x: f32) -> i64 {
    let i = x as i64;
    if x.abs() >= 8_388_608.0 {
        return i;
    }
    let frac = x - i as f32;
    i + (frac >= 0.5) as i64 - (frac <= -0.5) as i64
}

/// A clip-space vertex on the screen: its position snapped to 1/256 pixel, `z/w` and `1/w`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Snapped {
    p: [i64; 2],
    z: f32,
    inv_w: f32,
}

/// Snaps a clip-space vertex.
#[inline]
fn snap(v: &ClipVertex, cfg: &RasterConfig) -> Snapped {
    let p = v.pos;
    let [x, y, z, inv_w] = to_screen([p.x], [p.y], [p.z], [p.w], cfg).map(|s| s[0]);
    Snapped {
        p: [round_to_i64(x), round_to_i64(y)],
        z,
        inv_w,
    }
}

/// Clip-space points on the screen, in lanes, before rounding: `x` and `y` in 1/256 px,
/// `z/w`, `1/w`.
#[inline(always)]
fn to_screen<const N: usize>(x: [f32; N], y: [f32; N], z: [f32; N], w: [f32; N], cfg: &RasterConfig) -> [[f32; N]; 4] {
    let (half_w, half_h) = (cfg.width as f32 * 0.5, cfg.height as f32 * 0.5);
    let inv_w: [f32; N] = each(|i| 1.0 / w[i]);
    let sx: [f32; N] = each(|i| x[i] * inv_w[i] * half_w + half_w);
    let sy: [f32; N] = each(|i| half_h - y[i] * inv_w[i] * half_h);
    [
        each(|i| sx[i] * SUB),
        each(|i| sy[i] * SUB),
        each(|i| z[i] * inv_w[i]),
        inv_w,
    ]
}

/// Vertices per [`outcode_and_snap`] call.
const LANES: usize = 8;

/// [`ClipVolume::outcode`] and [`snap`] of [`LANES`] vertices in lanes
/// ([`ClipVolume::outcodes`], [`to_screen`]: the same operations in the same order, so the
/// same codes and snaps), with no branch per plane or per rounding, which one vertex at a
/// time took (~140 instructions a vertex of the bench scene).
///
/// The rounding is [`round_to_i64`]'s through `i32`: where `|x| < 2^31`, `t = x as i32` is
/// `x` truncated, and `x − t` is exact (Sterbenz below 2^23; above it `x` is an integer and
/// the difference 0), so `t` plus the same two fraction tests is the same integer. A vertex in
/// the clip volume is inside the guard band (below 2^28 in 1/256 px); where a lane is not (a
/// vertex outside, never used, or NaN), the eight take [`snap`] one by one.
#[inline(always)]
fn outcode_and_snap(
    vol: &ClipVolume,
    cfg: &RasterConfig,
    v: &[ClipVertex; LANES],
    codes: &mut [u8; LANES],
    out: &mut [Snapped; LANES],
) {
    let (x, y, z, w) = (
        each(|i| v[i].pos.x),
        each(|i| v[i].pos.y),
        each(|i| v[i].pos.z),
        each(|i| v[i].pos.w),
    );
    *codes = vol.outcodes(x, y, z, w);
    let [sx, sy, sz, inv_w] = to_screen(x, y, z, w, cfg);
    let small: [bool; LANES] = each(|i| (sx[i].abs() < 2_147_483_648.0) & (sy[i].abs() < 2_147_483_648.0));
    if !all(small) {
        for i in 0..LANES {
            out[i] = snap(&v[i], cfg);
        }
        return;
    }
    let round = |x: [f32; LANES]| -> [i32; LANES] {
        each(|i| {
            let t = trunc_small(x[i]);
            let frac = x[i] - t as f32;
            t + (frac >= 0.5) as i32 - (frac <= -0.5) as i32
        })
    };
    let (px, py) = (round(sx), round(sy));
    for i in 0..LANES {
        out[i] = Snapped {
            p: [i64::from(px[i]), i64::from(py[i])],
            z: sz[i],
            inv_w: inv_w[i],
        };
    }
}

/// Sets up one triangle that lies inside the clip volume, from its snapped vertices, and gives
/// the order of its vertices in it (the order of its varyings). `None` if it has zero area, is
/// culled, or covers no pixel centre of the viewport.
///
/// Inlined into its caller, so that the triangle is stored once, into the batch: returned
/// through the stack, its narrow field stores stalled the wide loads that copied it into
/// the batch (clip, setup and binning at 1 thread: 1.99 → 1.72 ms for gouraud).
#[inline(always)]
pub fn setup(s: [&Snapped; 3], cfg: &RasterConfig) -> Option<(Triangle, [usize; 3])> {
    let area = doubled_area(s.map(|s| s.p));
    if area == 0 {
        return None;
    }
    // y points down on screen, so counter-clockwise in NDC is a negative screen area.
    let front = area < 0;
    match cfg.cull {
        Cull::Back if !front => return None,
        Cull::Front if front => return None,
        _ => {}
    }
    // Order the vertices so that the area is positive.
    let order = if area > 0 { [0, 1, 2] } else { [0, 2, 1] };
    let p = order.map(|i| s[i].p);
    let lo_x = p[0][0].min(p[1][0]).min(p[2][0]);
    let hi_x = p[0][0].max(p[1][0]).max(p[2][0]);
    let lo_y = p[0][1].min(p[1][1]).min(p[2][1]);
    let hi_y = p[0][1].max(p[1][1]).max(p[2][1]);
    // Pixels whose centres 256·x + 128 lie inside [lo, hi].
    let first = |lo: i64| -((HALF - lo).div_euclid(1 << super::SUBPIXEL_BITS));
    let last = |hi: i64| (hi - HALF).div_euclid(1 << super::SUBPIXEL_BITS);
    let x0 = first(lo_x).max(0);
    let y0 = first(lo_y).max(0);
    let x1 = last(hi_x).min(cfg.width as i64 - 1);
    let y1 = last(hi_y).min(cfg.height as i64 - 1);
    if x0 > x1 || y0 > y1 {
        return None;
    }
    let (edges, bias) = edges_of(p);
    let tri = Triangle {
        edges,
        bias,
        x0: x0 as i32,
        y0: y0 as i32,
        x1: x1 as i32,
        y1: y1 as i32,
        z: order.map(|i| s[i].z),
        inv_w: order.map(|i| s[i].inv_w),
        inv_area: 1.0 / area.abs() as f32,
        front,
    };
    Some((tri, order))
}

/// Twice the signed area of the snapped triangle `p` (positive for y-down counter-clockwise).
#[inline(always)]
fn doubled_area([p0, p1, p2]: [[i64; 2]; 3]) -> i64 {
    (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0])
}

/// The edge functions of a positively ordered triangle, edge `i` opposite vertex `i`, and
/// their fill-rule biases.
#[inline(always)]
fn edges_of(p: [[i64; 2]; 3]) -> ([Edge; 3], [i8; 3]) {
    let edges = [Edge::new(p[1], p[2]), Edge::new(p[2], p[0]), Edge::new(p[0], p[1])];
    (edges.map(|e| e.0), edges.map(|e| e.1))
}

#[cfg(test)]
impl Triangle {
    /// A triangle on snapped 1/256-px points, put in positive order as [`setup`] does, with no
    /// viewport: for tests of what the walk computes from its edges.
    pub(crate) fn for_test(p: [[i64; 2]; 3]) -> Triangle {
        let area = doubled_area(p);
        let p = if area >= 0 { p } else { [p[0], p[2], p[1]] };
        let (edges, bias) = edges_of(p);
        Triangle {
            edges,
            bias,
            x0: i32::MIN,
            y0: i32::MIN,
            x1: i32::MAX,
            y1: i32::MAX,
            z: [0.0; 3],
            inv_w: [1.0; 3],
            inv_area: 1.0 / area.abs().max(1) as f32,
            front: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_to_i64_is_std_round() {
        let mut rng = crate::math::xorshift::XorShift32(0x2545_f491);
        for _ in 0..1_000_000 {
            let s = rng.bits();
            // Finite floats within the guard band's range, and every one near a half.
            let x = f32::from_bits(s);
            if x.is_finite() && x.abs() < 2.0e9 {
                assert_eq!(round_to_i64(x), x.round() as i64, "{x:e}");
            }
            let h = (s % 100_000) as f32 - 50_000.5;
            for y in [h, f32::from_bits(h.to_bits() + 1), f32::from_bits(h.to_bits() - 1)] {
                assert_eq!(round_to_i64(y), y.round() as i64, "{y:e}");
            }
        }
    }

    /// The vertex pass in lanes gives every vertex the outcode and snap it gets alone: random
    /// clip-space points (of every magnitude, NaN and infinities among them), and points that
    /// land exactly on a half of 1/256 px, where the rounding turns, in groups that mix both.
    #[test]
    fn lanes_snap_as_one_vertex_does() {
        let cfg = RasterConfig {
            width: 512,
            height: 256,
            tile: 16,
            cull: Cull::None,
        };
        let vol = clip_volume(&cfg);
        let mut rng = crate::math::xorshift::XorShift32(0x9e37_79b9);
        let mut random = |kind: u32| match kind % 4 {
            0 => f32::from_bits(rng.bits()),
            1 => (rng.bits() % 20_000) as f32 / 1000.0 - 10.0,
            // x = (j + ½) / 65536 in NDC: 65536·(x + 1) is a half of 1/256 px at 512 px.
            2 => ((rng.bits() % 131_072) as f32 - 65_536.0 + 0.5) / 65_536.0,
            _ => [0.0, -0.0, 1.0, -1.0, f32::NAN, f32::INFINITY, 1e30, 1e-30][rng.bits() as usize % 8],
        };
        for group in 0..20_000u32 {
            let v: [ClipVertex; LANES] = core::array::from_fn(|i| {
                let kind = if group % 3 == 0 { group } else { group + i as u32 };
                let w = if kind % 4 == 2 { 1.0 } else { random(kind) };
                ClipVertex::new(glam::Vec4::new(random(kind), random(kind), random(kind + 1), w))
            });
            let (mut codes, mut snapped) = ([0; LANES], [Snapped::default(); LANES]);
            outcode_and_snap(&vol, &cfg, &v, &mut codes, &mut snapped);
            for i in 0..LANES {
                let (got, want) = (snapped[i], snap(&v[i], &cfg));
                let p = v[i].pos;
                assert_eq!(codes[i], vol.outcode(p), "outcode of {p}");
                assert_eq!(got.p, want.p, "snap of {p}");
                assert_eq!(got.z.to_bits(), want.z.to_bits(), "z/w of {p}");
                assert_eq!(got.inv_w.to_bits(), want.inv_w.to_bits(), "1/w of {p}");
            }
        }
    }

    /// A two-sided shader of one varying a side: the front's value in slot 0, the back's in 1.
    struct TwoSided;

    impl Shader for TwoSided {
        type Vertex = ();
        const VARYINGS: usize = 2;
        const TWO_SIDED: bool = true;
        fn vertex(&self, _: &()) -> ClipVertex {
            ClipVertex::new(glam::Vec4::ONE)
        }
        fn fragment(&self, _: &super::super::Fragment<'_>) -> glam::Vec3 {
            glam::Vec3::ZERO
        }
        fn clear_color(&self) -> glam::Vec3 {
            glam::Vec3::ZERO
        }
    }

    /// Setup keeps a two-sided shader's front set for a triangle that faces the viewer and its
    /// back set for one that does not, in vertex order, with the triangle's whole clipped
    /// polygon doing the same (one triangle is cut by the near plane).
    #[test]
    fn two_sided_setup_keeps_the_shown_side() {
        let cfg = RasterConfig {
            width: 64,
            height: 64,
            tile: 16,
            cull: Cull::None,
        };
        let vertex = |x: f32, y: f32, z: f32, k: f32| ClipVertex {
            pos: glam::Vec4::new(x, y, z, 1.0),
            vary: core::array::from_fn(|i| [k, -k][i.min(1)]),
        };
        let clip = [
            vertex(-0.5, -0.5, 0.5, 1.0),
            vertex(0.5, -0.5, 0.5, 2.0),
            vertex(0.0, 0.5, 0.5, 3.0),
            vertex(0.5, 0.5, -0.5, 4.0),
        ];
        // Counter-clockwise in NDC (front), the same reversed (back), and a front one that
        // crosses the near plane.
        let triangles = [[0, 1, 2], [0, 2, 1], [0, 1, 3]];
        let (batch, _) = run::<TwoSided>(&clip, &triangles, &cfg);
        assert_eq!(batch.nvary, 1);
        assert!(batch.tris.len() >= 3, "the cut triangle leaves a piece");
        for (i, tri) in batch.tris.iter().enumerate() {
            let sign = if tri.front { 1.0 } else { -1.0 };
            assert_eq!(tri.front, i != 1, "triangle {i}'s facing");
            for &v in batch.vary_of(i) {
                assert!(v * sign > 0.0, "triangle {i} carries {v}, not its shown side's");
            }
        }
        // The back triangle's vertices in setup's positive order: as submitted, 0, 2, 1.
        assert_eq!(batch.vary_of(1), [-1.0, -3.0, -2.0]);
    }

    /// Every field of a set-up triangle, floats as bits.
    fn fields(t: &Triangle) -> ([Edge; 3], [i32; 4], [u32; 7], [i8; 3], bool) {
        let f = |v: [f32; 3]| v.map(f32::to_bits);
        let (z, w) = (f(t.z), f(t.inv_w));
        let floats = [z[0], z[1], z[2], w[0], w[1], w[2], t.inv_area.to_bits()];
        (t.edges, [t.x0, t.y0, t.x1, t.y1], floats, t.bias, t.front)
    }

    /// Eight triangles at a time in AVX2 lanes give the triangles, varyings and counts of
    /// the one-triangle setup: random vertices of every reach inside the guard band (most
    /// near the frame, some far outside it, some on one point or one line), both windings,
    /// every cull mode, odd frame sizes.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn eight_at_a_time_set_up_as_one_does() {
        if !Isa::detect().avx2() {
            return;
        }
        let mut rng = crate::math::xorshift::XorShift32(0x5e7_0b1e);
        let mut kept = 0;
        for round in 0..3000u32 {
            let cfg = RasterConfig {
                width: [64, 1280, 33][round as usize % 3],
                height: [48, 720, 17][round as usize % 3],
                tile: 16,
                cull: [Cull::None, Cull::Back, Cull::Front][(round / 3) as usize % 3],
            };
            let reach = [1 << 10, 1 << 14, 1 << 20, 1 << 27][(round / 9) as usize % 4] as u32;
            let coord = |rng: &mut crate::math::xorshift::XorShift32| {
                let c = (rng.bits() % (2 * reach)) as i64 - reach as i64;
                // A third of the points on a pixel centre or a pixel edge.
                if rng.bits() % 3 == 0 { c & !127 } else { c }
            };
            let snapped: Vec<Snapped> = (0..12)
                .map(|_| Snapped {
                    p: [coord(&mut rng), coord(&mut rng)],
                    z: f32::from_bits(rng.bits() % 0x3f80_0000),
                    inv_w: f32::from_bits(rng.bits()),
                })
                .collect();
            let clip: Vec<ClipVertex> = (0..12)
                .map(|i| ClipVertex {
                    pos: glam::Vec4::ONE,
                    vary: core::array::from_fn(|k| [i as f32 + 1.0, -(i as f32) - 1.0][k.min(1)]),
                })
                .collect();
            // Indices from 12 vertices: some triangles repeat a vertex (zero area).
            let t: [[usize; 3]; GROUP] = core::array::from_fn(|_| core::array::from_fn(|_| rng.bits() as usize % 12));
            let (mut one, mut eight) = (Batch::default(), Batch::default());
            (one.nvary, eight.nvary) = (1, 1);
            let (mut one_stats, mut eight_stats) = (Stats::default(), Stats::default());
            for t in &t {
                one_stats.triangles_in += 1;
                let piece = t.map(|i| &clip[i]);
                push::<TwoSided>(&piece, &t.map(|i| &snapped[i]), &cfg, &mut one, &mut one_stats);
            }
            // SAFETY: AVX2 is there (checked above); the indices are in range; 12 snaps gather.
            unsafe { avx2::set_up_eight::<TwoSided>(&t, &clip, &snapped, &cfg, &mut eight, &mut eight_stats) };
            assert_eq!(eight_stats, one_stats, "round {round}");
            let (a, b): (Vec<_>, Vec<_>) = (
                one.tris.iter().map(fields).collect(),
                eight.tris.iter().map(fields).collect(),
            );
            assert_eq!(b, a, "round {round}: {t:?}");
            assert_eq!(eight.vary, one.vary, "round {round}");
            kept += one.tris.len();
        }
        assert!(kept > 3000, "only {kept} of 24000 triangles were kept");
    }

    #[test]
    fn top_left_classification() {
        // Positive-area triangle (0,0) → (1,0) → (0,1) in y-down screen space: v0→v1 is its top
        // edge, v2→v0 its left edge, v1→v2 its bottom-right edge.
        let (a, b, c) = ([0, 0], [256, 0], [0, 256]);
        assert_eq!(Edge::new(a, b).1, 0);
        assert_eq!(Edge::new(c, a).1, 0);
        assert_eq!(Edge::new(b, c).1, -1);
        // Reversed edges (as the neighbouring triangle sees them) flip the rule.
        assert_eq!(Edge::new(b, a).1, -1);
        assert_eq!(Edge::new(a, c).1, -1);
        assert_eq!(Edge::new(c, b).1, 0);
    }

    #[test]
    fn edge_at_pixel_centre_matches_orient2d() {
        let (p, q) = ([300, 700], [2000, -50]);
        let (e, _) = Edge::new(p, q);
        for (x, y) in [(0, 0), (3, 9), (-4, 2), (17, 1)] {
            let c = [x as i64 * 256 + 128, y as i64 * 256 + 128];
            let orient = (q[0] - p[0]) * (c[1] - p[1]) - (q[1] - p[1]) * (c[0] - p[0]);
            assert_eq!(e.at(x, y), orient);
        }
    }
}
