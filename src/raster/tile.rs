//! The tiled rasterizer: tiles run in parallel, each owned by one task that replays its bin in
//! submission order over tile-local colour and depth buffers, walking each triangle's bounding
//! box in 2×2 quads with incrementally stepped integer edge functions.
//!
//! A tile is drawn *forward* (each quad that passes the depth test is shaded as it comes, as the
//! naive oracle does) or, for shaders that ask, *deferred*: a visibility pass finds the triangle
//! each pixel ends up showing, then every visible pixel is shaded once, in batches that fill the
//! shader's SIMD lanes however small the triangles are. Both give the oracle's bits.
//!
//! Either way a triangle that cannot pass the depth test anywhere in its walk (behind every depth
//! already there, [`occlude`]) is skipped before its walk.
//!
//! Every pixel is written by one task only, and no float is reduced across tasks, so the image
//! is the same for any thread count and any (even) tile size.

use super::bin::{Grid, TileRect};
use super::block;
use super::fragment::{self, LaneFloats, Pixels, Target};
use super::gather;
use super::occlude;
use super::quad32;
use super::scan;
use super::setup::{Batch, Triangle};
use super::step::{self, Step, Stepper, Stepper32};
use super::target::{Buffers, Clear, cleared, resolve_row};
use super::{Blend, Color, RasterConfig, Shader};
use crate::math::lanes::V3;
use crate::math::simd::Isa;
use rayon::prelude::*;
use std::sync::Mutex;

/// One tile-sized colour and depth buffer per worker thread, and its deferred tiles' table of
/// drawn triangles, kept by the caller from frame to frame: a tile is drawn into its worker's
/// buffer and resolved straight into the image, so a frame allocates nothing per tile.
#[derive(Default)]
pub struct Scratch {
    workers: Vec<Mutex<Worker>>,
}

/// A worker thread's tile buffers, and the allocation of its [`Drawn`] table (empty between
/// tiles, so that it can hold any frame's triangles: [`recycle`]).
struct Worker {
    buf: Buffers,
    drawn: Vec<Drawn<'static>>,
}

impl Scratch {
    fn prepare(&mut self, threads: usize) {
        self.workers.resize_with(threads.max(1), || {
            Mutex::new(Worker {
                buf: Buffers::new(0, 0, glam::Vec3::ZERO),
                drawn: Vec::new(),
            })
        });
    }

    fn worker(&self) -> std::sync::MutexGuard<'_, Worker> {
        let i = rayon::current_thread_index().unwrap_or(0) % self.workers.len();
        // A tile task runs no nested parallel work, so a worker never waits on its own slot;
        // a poisoned slot only means another frame panicked, and the buffer is reset anyway.
        self.workers[i].lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// The output image, written by the tile tasks in place.
struct Canvas {
    bytes: *mut u8,
    len: usize,
    stride: usize,
}

// SAFETY: the tasks write through `Canvas::row` only, each into its own tile's rectangle, and
// the rectangles of `Grid::rect` partition the frame: no byte is written by two tasks, and
// nothing reads the image until every task has finished.
unsafe impl Sync for Canvas {}

impl Canvas {
    /// Row `y` of the tile `r`, as RGB bytes.
    ///
    /// SAFETY: the caller must be the only one writing tile `r`.
    #[allow(clippy::mut_from_ref)]
    unsafe fn row(&self, r: TileRect, y: usize) -> &mut [u8] {
        let at = (r.y0 as usize + y) * self.stride + r.x0 as usize * 3;
        let n = r.width() * 3;
        assert!(at + n <= self.len, "tile row outside the image");
        // SAFETY: in bounds (checked above) and exclusive (the caller's promise).
        unsafe { std::slice::from_raw_parts_mut(self.bytes.add(at), n) }
    }
}

/// Renders all tiles into the 8-bit image. Returns it with the shaded-pixel count.
pub fn render<S: Shader>(
    shader: &S,
    batches: &[Batch],
    cfg: &RasterConfig,
    scratch: &mut Scratch,
    spare: Option<image::RgbImage>,
) -> (image::RgbImage, u64) {
    let grid = Grid::new(cfg);
    scratch.prepare(rayon::current_num_threads());
    let scratch = &*scratch;
    // Every byte is overwritten (the tiles partition the frame), so a recycled image of the
    // right size needs no clearing.
    let mut img = match spare {
        Some(img) if img.dimensions() == (cfg.width, cfg.height) => img,
        _ => image::RgbImage::new(cfg.width, cfg.height),
    };
    let canvas = {
        let bytes: &mut [u8] = &mut img;
        Canvas {
            bytes: bytes.as_mut_ptr(),
            len: bytes.len(),
            stride: cfg.width as usize * 3,
        }
    };
    let canvas = &canvas;
    let clear = Clear::new(shader, shader.clear_color());
    // One task per tile (`with_max_len(1)`): rayon's default split hands each thread long runs
    // of neighbouring tiles, and the frame ended with one thread alone on the cloth's dense
    // rows. Drawing the heaviest tiles first instead (by binned triangles) measured slower.
    let shaded = (0..grid.tiles())
        .into_par_iter()
        .with_max_len(1)
        .map(|t| {
            let rect = grid.rect(t);
            let mut worker = scratch.worker();
            let Worker { buf, drawn } = &mut *worker;
            let shaded = render_tile(shader, batches, t, rect, buf, drawn);
            let (w, stride) = (rect.width(), buf.stride);
            let Buffers { color, depth, .. } = buf;
            for y in 0..rect.height() {
                let row = y * stride..y * stride + w;
                let unwritten = uncleared::<S>().then(|| (&depth[row.clone()], &clear));
                // SAFETY: task `t` is the only one that draws tile `t`.
                resolve_row(shader, &mut color[row], unwritten, unsafe { canvas.row(rect, y) });
            }
            shaded
        })
        .sum();
    (img, shaded)
}

/// Whether shader `S`'s tiles are drawn deferred (if it asks, [`Shader::DEFERRED`]): with a
/// LESS depth test and no blending, a
/// pixel ends up showing the last triangle that passed its depth test, so the tile can first
/// find that triangle for every pixel (the visibility pass) and then shade each visible pixel
/// once, four at a time whatever triangles they belong to. The test sequence is the forward
/// path's, so the winner, its depth and the fragment it is shaded with are the same bits.
const fn deferred<S: Shader>() -> bool {
    S::DEFERRED && uncleared::<S>()
}

/// Whether shader `S`'s colour buffer is left uncleared: with a LESS depth test and no blending,
/// a pixel is written exactly when its depth drops below [`super::target::DEPTH_CLEAR`], so the
/// resolve can tell unwritten pixels by their depth and skip a 12-byte fill per pixel.
const fn uncleared<S: Shader>() -> bool {
    S::DEPTH_TEST && matches!(S::BLEND, Blend::Replace)
}

/// A triangle a deferred tile walks, with its varyings: the visibility pass appends one for
/// each triangle it walks, and a pixel's id is the index of its triangle's entry (and
/// [`NARROW`]), so that the shading pass finds a pixel's triangle and varyings with one lookup.
/// Through the batch and the triangle's index in it, it was three bounds-checked lookups and a
/// product, ~50 instructions a pixel of the gather.
type Drawn<'a> = gather::Source<'a>;

/// `v`'s allocation as an empty table of any lifetime: a worker keeps one from tile to tile,
/// and from frame to frame, without holding on to a frame's triangles. `collect` reuses the
/// buffer of a `vec::IntoIter` mapped to an element of the same size and alignment (the
/// standard library's in-place iteration; the test `recycled_tables_keep_their_allocation`
/// checks it), and the map is never called on an empty vector.
fn recycle<'b>(mut v: Vec<Drawn<'_>>) -> Vec<Drawn<'b>> {
    v.clear();
    v.into_iter().map(|_| unreachable!("the table is empty")).collect()
}

/// Visible pixels shaded together in the deferred pass (at most 32: the mask is a `u32`).
/// 32 measured faster than 16 (phong 24.0 → 22.2 ms per frame at 1 thread, fabric 36.1 →
/// 34.6): each batch's fixed costs (its uniforms splatted into lanes, the calls into the
/// model and `pow`) are shared by twice the pixels.
pub const BATCH: usize = 32;
const _: () = assert!(BATCH >= 1 && BATCH <= 32);
/// The top bit of an id ([`gather::NARROW`]): set where the block walk wrote it, which runs
/// only where every edge value it reads fits in `i32` (`block::visible`). Its blocks hold each
/// pixel it covers with the pixel's quad partners, so the shading pass may evaluate those in
/// `i32` too ([`gather::fill`]).
const NARROW: u32 = gather::NARROW;

/// Draws tile `t`'s triangles into `buf` (row-major within the tile): the batches in order,
/// each batch's list in order, which is submission order. `drawn` is the worker's table
/// ([`Drawn`]), empty, and left empty.
fn render_tile<S: Shader>(
    shader: &S,
    batches: &[Batch],
    t: usize,
    rect: TileRect,
    buf: &mut Buffers,
    drawn: &mut Vec<Drawn<'static>>,
) -> u64 {
    // A tile of more triangles than the ids can name (2^31) is drawn forward.
    let defer = deferred::<S>() && batches.iter().map(|b| b.bins.lists[t].len()).sum::<usize>() < NARROW as usize;
    buf.reset(
        rect.width(),
        rect.height(),
        shader.clear_color(),
        !uncleared::<S>(),
        defer,
    );
    let (mut target, ids) = buf.target(rect.x0, rect.y0);
    if defer {
        let mut table = recycle(core::mem::take(drawn));
        visibility(shader.isa(), batches, t, rect, &mut target, ids, &mut table);
        let shaded = shade_visible(shader, &table, rect, &mut target, ids);
        *drawn = recycle(table);
        return shaded;
    }
    // Colours the rasterizer knows need no quads (`block::colors`). The blocks do the LESS
    // test and replace the pixel; other tests and blends take the quads.
    let blocks = S::COLOR != Color::Shaded && S::DEPTH_TEST && S::BLEND == Blend::Replace;
    let mut sink = Forward {
        shader,
        target: &mut target,
        vary: &[],
        shaded: 0,
    };
    // With AVX2 the blocks' loop is compiled in it, so that each triangle's occlusion test
    // and block walk are inlined into it rather than called (as in `visibility`).
    #[cfg(target_arch = "x86_64")]
    if blocks && shader.isa().avx2() {
        // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
        unsafe { forward_avx2(batches, t, rect, &mut sink) };
        return sink.shaded;
    }
    forward(batches, t, rect, &mut sink, blocks);
    sink.shaded
}

/// The forward path's triangle loop over tile `t`'s lists, in the instruction set of its
/// caller: each triangle skipped if hidden, else walked in colour blocks (`blocks`, where
/// they can run) or in quads.
#[inline(always)]
fn forward<'a, S: Shader>(batches: &'a [Batch], t: usize, rect: TileRect, sink: &mut Forward<'a, '_, S>, blocks: bool) {
    let isa = sink.shader.isa();
    for b in batches {
        for &i in &b.bins.lists[t] {
            let tri = &b.tris[i as usize];
            let bounds = walk_bounds(tri, rect);
            // A triangle behind everything in its bounds would write nothing.
            if S::DEPTH_TEST && occlude::hidden(isa, tri, sink.target, bounds) {
                continue;
            }
            sink.vary = b.vary_of(i as usize);
            if blocks {
                let from = (sink.vary, S::INTERPOLATED);
                if let Some(n) = block::colors(isa, tri, rect, bounds, sink.target, S::COLOR, from) {
                    sink.shaded += n;
                    continue;
                }
            }
            walk(tri, rect, bounds, sink);
        }
    }
}

/// [`forward`] in AVX2, for the shaders whose colours the blocks write (the only ones it is
/// called for, so always with `blocks`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
fn forward_avx2<'a, S: Shader>(batches: &'a [Batch], t: usize, rect: TileRect, sink: &mut Forward<'a, '_, S>) {
    forward(batches, t, rect, sink, true);
}

/// What a tile does with each quad of a triangle that covers a pixel.
trait Quads {
    /// The quad whose top-left pixel is `(qx, qy)`, its edge values and its coverage mask.
    fn quad(&mut self, tri: &Triangle, qx: i32, qy: i32, e: &LaneFloats, mask: u32);
}

/// The forward path: every quad is depth-tested and shaded as it comes.
struct Forward<'a, 'b, S> {
    shader: &'a S,
    target: &'a mut Target<'b>,
    /// The varyings of the triangle being walked.
    vary: &'a [f32],
    shaded: u64,
}

impl<S: Shader> Quads for Forward<'_, '_, S> {
    #[inline(always)]
    fn quad(&mut self, tri: &Triangle, qx: i32, qy: i32, e: &LaneFloats, mask: u32) {
        self.shaded += fragment::shade_quad(self.shader, tri, self.vary, (qx, qy), e, mask, self.target);
    }
}

/// The visibility pass's sink: the LESS test, recording the id of the triangle that passes.
struct Visible<'a, 'b> {
    target: &'a mut Target<'b>,
    ids: &'a mut [u32],
    id: u32,
}

impl Quads for Visible<'_, '_> {
    #[inline(always)]
    fn quad(&mut self, tri: &Triangle, qx: i32, qy: i32, e: &LaneFloats, mask: u32) {
        let (_, z) = fragment::lane_depths(tri, e);
        let pass = fragment::depth_pass(self.target, qx, qy, &z, mask);
        let (i, stride) = (self.target.index(qx, qy), self.target.stride);
        quad32::store(self.target.depth, i, stride, pass, z);
        quad32::store(self.ids, i, stride, pass, [self.id; 4]);
    }
}

/// The visibility pass: the forward path's LESS depth test, recording which triangle passed
/// last at each pixel instead of shading it. Walks in 4×2 blocks where they can run
/// ([`block`]: with AVX2), in quads otherwise: the same depths and ids either way.
///
/// With AVX2 the whole loop is compiled in it ([`visibility_avx2`]), so that each
/// triangle's occlusion test and block walk are inlined into it rather than called.
fn visibility<'a>(
    isa: Isa,
    batches: &'a [Batch],
    t: usize,
    rect: TileRect,
    target: &mut Target<'_>,
    ids: &mut [u32],
    drawn: &mut Vec<Drawn<'a>>,
) {
    #[cfg(target_arch = "x86_64")]
    if isa.avx2() {
        // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
        return unsafe { visibility_avx2(isa, batches, t, rect, target, ids, drawn) };
    }
    visibility_with(isa, batches, t, rect, target, ids, drawn);
}

/// [`visibility`] in AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
fn visibility_avx2<'a>(
    isa: Isa,
    batches: &'a [Batch],
    t: usize,
    rect: TileRect,
    target: &mut Target<'_>,
    ids: &mut [u32],
    drawn: &mut Vec<Drawn<'a>>,
) {
    visibility_with(isa, batches, t, rect, target, ids, drawn);
}

/// [`visibility`]'s loop, in the instruction set of its caller.
#[inline(always)]
fn visibility_with<'a>(
    isa: Isa,
    batches: &'a [Batch],
    t: usize,
    rect: TileRect,
    target: &mut Target<'_>,
    ids: &mut [u32],
    drawn: &mut Vec<Drawn<'a>>,
) {
    for b in batches {
        let list = &b.bins.lists[t];
        for (j, &i) in list.iter().enumerate() {
            prefetch(b, list, j);
            let tri = &b.tris[i as usize];
            let bounds = walk_bounds(tri, rect);
            if occlude::hidden(isa, tri, target, bounds) {
                continue;
            }
            // Below `NARROW`: the tile has fewer triangles (`render_tile`).
            let id = drawn.len() as u32;
            let vary = b.vary_of(i as usize);
            // The shading pass reads them after the whole visibility pass.
            prefetch_lines(vary);
            drawn.push((tri, vary));
            if !block::visible(isa, tri, rect, bounds, target, ids, id | NARROW) {
                walk(tri, rect, bounds, &mut Visible { target, ids, id });
            }
        }
    }
}

/// The shading pass: every visible pixel once, in batches of [`BATCH`] for
/// [`Shader::pixels`]. Each pixel brings its lane of the batch ([`Pixels`], filled by
/// [`gather::fill`]): every varying and, if the shader takes derivatives, the derivative
/// varyings at its row and column partners, each interpolated from its triangle exactly as the
/// forward path interpolates that lane of the quad.
fn shade_visible<S: Shader>(
    shader: &S,
    drawn: &[Drawn<'_>],
    rect: TileRect,
    target: &mut Target<'_>,
    ids: &[u32],
) -> u64 {
    // With AVX2 the scan is compiled in it: its bit counts and loops take `popcnt`, `tzcnt`
    // and `blsr`, where the baseline has a bit-twiddled count and `bsf`.
    #[cfg(target_arch = "x86_64")]
    if shader.isa().avx512() {
        // SAFETY: an `Isa` says AVX-512 only where the CPU has it (`math::simd`).
        return unsafe { shade_visible_avx512(shader, drawn, rect, target, ids) };
    }
    #[cfg(target_arch = "x86_64")]
    if shader.isa().avx2() {
        // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
        return unsafe { shade_visible_avx2(shader, drawn, rect, target, ids) };
    }
    shade_visible_with(shader, drawn, rect, target, ids)
}

/// [`shade_visible`] in AVX-512.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512dq,avx512vl,avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
fn shade_visible_avx512<S: Shader>(
    shader: &S,
    drawn: &[Drawn<'_>],
    rect: TileRect,
    target: &mut Target<'_>,
    ids: &[u32],
) -> u64 {
    shade_visible_with(shader, drawn, rect, target, ids)
}

/// [`shade_visible`] in AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
fn shade_visible_avx2<S: Shader>(
    shader: &S,
    drawn: &[Drawn<'_>],
    rect: TileRect,
    target: &mut Target<'_>,
    ids: &[u32],
) -> u64 {
    shade_visible_with(shader, drawn, rect, target, ids)
}

/// [`shade_visible`]'s scan and batches, in the instruction set of its caller.
///
/// The scan finds a row's visible pixels 32 at a time by a mask of their depths, and queues
/// them eight neighbours at a time ([`scan::Queue`]); each batch is the next [`BATCH`] of
/// them in that order, its lanes' sources looked up from their ids as it is shaded.
#[inline(always)]
fn shade_visible_with<S: Shader>(
    shader: &S,
    drawn: &[Drawn<'_>],
    rect: TileRect,
    target: &mut Target<'_>,
    ids: &[u32],
) -> u64 {
    // No triangle walked, no pixel written.
    if drawn.is_empty() {
        return 0;
    }
    let mut queue = scan::Queue::default();
    let mut batch = Batched {
        shader,
        // A tile's triangles come from batches of one shader, whose varyings are as long
        // (which `Sources::new` checks once a tile).
        src: gather::Sources::new(drawn),
        lanes: Pixels::new(),
        c: V3::splat(glam::Vec3::ZERO),
    };
    let (isa, mut shaded) = (shader.isa(), 0);
    for y in rect.y0..rect.y1 {
        let start = target.index(rect.x0, y);
        // The pixels of the row that some triangle reached (the others' ids were never
        // written), 32 at a time by a mask of their depths, each eight of them with one
        // queued together.
        let runs = target.depth[start..start + rect.width()].chunks(32);
        for (run, depth) in runs.enumerate() {
            let mask = !cleared(depth) & u32::MAX >> (32 - depth.len());
            shaded += u64::from(mask.count_ones());
            let mut rest = mask;
            while rest != 0 {
                let eight = rest.trailing_zeros() / 8 * 8;
                rest &= !(0xff << eight);
                let k = 32 * run + eight as usize;
                queue.push(isa, ids, start + k, mask >> eight & 0xff, rect.x0 + k as i32, y);
                if queue.full() {
                    batch.flush(&queue, BATCH, target.color);
                    queue.rest();
                }
            }
        }
    }
    if !queue.is_empty() {
        batch.flush(&queue, queue.len(), target.color);
    }
    shaded
}

/// What the shading pass keeps from batch to batch: the shader, the lanes and the colours
/// they give.
struct Batched<'s, 'a, S> {
    shader: &'s S,
    src: gather::Sources<'a, BATCH>,
    lanes: Pixels<BATCH>,
    c: V3<BATCH>,
}

impl<S: Shader> Batched<'_, '_, S> {
    /// Shades the queue's first `n` pixels and writes their colours. Every slot of the
    /// queue's first batch holds an id of this tile's (`scan::Queue`), so the lanes from `n`
    /// on are as sound as the others, and unread.
    ///
    /// A function and not a closure: a closure is compiled without its caller's target
    /// features unless it is inlined, and this one was not (its copies took SSE's moves).
    #[inline(always)]
    fn flush(&mut self, queue: &scan::Queue, n: usize, color: &mut [glam::Vec3]) {
        self.src.set_all(queue.batch_id());
        let (x, y) = queue.batch_xy();
        (self.lanes.x, self.lanes.y) = (*x, *y);
        gather::fill::<S, BATCH>(self.shader.isa(), &self.src, n, &mut self.lanes);
        self.shader.pixels(&self.lanes, u32::MAX >> (32 - n), &mut self.c);
        super::target::write_colors(self.shader.isa(), &self.c, queue.batch_at(), n, color);
    }
}

/// How far down a tile's list [`prefetch`] reaches: a walk takes a few hundred cycles, a
/// triangle from memory about as long.
const AHEAD: usize = 4;

/// Starts loading the triangle [`AHEAD`] entries after entry `j` of a tile's `list`, so that
/// it is in the cache when its turn comes. A tile's triangles are scattered through the batch
/// (4.6 MB of them on the bench scene, against a 1 MB L2), and in the visibility pass the
/// first read of each, its bounding box, was the slowest instruction (perf: a fifth of the
/// pass's samples). The forward path measured no faster for it, and does without.
#[inline(always)]
fn prefetch(b: &Batch, list: &[u32], j: usize) {
    if let Some(tri) = list.get(j + AHEAD).and_then(|&i| b.tris.get(i as usize)) {
        prefetch_lines(core::slice::from_ref(tri));
    }
}

/// Starts loading every cache line of `v`. A hint only: nothing is read, nothing can fault,
/// and no bit of the image depends on it.
#[inline(always)]
fn prefetch_lines<T>(v: &[T]) {
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        let (first, bytes) = (v.as_ptr().cast::<i8>(), core::mem::size_of_val(v));
        // A function, not a closure, which LLVM may leave out of line.
        #[inline(always)]
        fn hint(first: *const i8, at: usize) {
            // SAFETY: a prefetch reads nothing and cannot fault, whatever the address.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(first.wrapping_add(at)) }
        }
        let Some(last) = bytes.checked_sub(1) else {
            return;
        };
        // Every line the slice spans, from its first byte's to its last byte's: bytes at most
        // 64 apart, so that no line between them is missed (and some are hinted twice). Up to
        // 256 bytes (a triangle is 96, the fabric's varyings 144) without a loop: the loop
        // over the lines, its count known only from the slice's place in its line, took some
        // 17–22 instructions a slice.
        if bytes <= 128 {
            hint(first, 0);
            hint(first, last.min(64));
            hint(first, last);
        } else if bytes <= 256 {
            hint(first, 0);
            hint(first, 64);
            hint(first, 128);
            hint(first, last.min(192));
            hint(first, last);
        } else {
            for at in (0..bytes).step_by(64) {
                hint(first, at);
            }
            hint(first, last);
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = v;
}

/// The part of a triangle's bounding box inside `rect` that its walk covers (inclusive), `x0`
/// and `y0` made even so that quads and blocks are aligned alike everywhere (tile origins,
/// multiples of an even tile size, never split one): what [`walk`], `block::visible` and
/// [`occlude::hidden`] take.
#[inline(always)]
fn walk_bounds(tri: &Triangle, rect: TileRect) -> [i32; 4] {
    [
        tri.x0.max(rect.x0) & !1,
        tri.y0.max(rect.y0) & !1,
        tri.x1.min(rect.x1 - 1),
        tri.y1.min(rect.y1 - 1),
    ]
}

/// Walks the part of a triangle's bounding box inside `rect` in 2×2 quads (`bounds`, from
/// [`walk_bounds`]), handing `sink` the top-left pixel, the edge values and the coverage
/// mask of each quad that covers a pixel.
///
/// The lanes are stepped in SSE2 registers (`step`): four `i32` lanes per edge where the
/// walk's values fit, which is most walks, two `i64` lanes otherwise.
#[inline]
fn walk(tri: &Triangle, rect: TileRect, [x0, y0, x1, y1]: [i32; 4], sink: &mut impl Quads) {
    // The lanes the walk reaches: up to one past the last quad's left column and top row.
    // Most walks' lanes fit in `i32`, all four of an edge in one register.
    if step::fits_i32(tri, [x0, y0, (x1 & !1) + 1, (y1 & !1) + 1]) {
        walk_with(&Stepper32::new(tri), tri, rect, [x0, y0, x1, y1], sink);
    } else {
        walk_with(&Stepper::new(tri), tri, rect, [x0, y0, x1, y1], sink);
    }
}

/// [`walk`] over the quads from `(x0, y0)` to `(x1, y1)` (inclusive) with `step`.
#[inline(always)]
fn walk_with(step: &impl Step, tri: &Triangle, rect: TileRect, [x0, y0, x1, y1]: [i32; 4], sink: &mut impl Quads) {
    let mut row = step.at(tri, x0, y0);
    let mut qy = y0;
    while qy <= y1 {
        // Lanes past the tile's right or bottom edge belong to no one (odd frame sizes).
        let rows = if qy + 1 >= rect.y1 { 0b0011 } else { 0b1111 };
        let mut e = row;
        let mut qx = x0;
        while qx <= x1 {
            let mut mask = step.mask(&e) & rows;
            if qx + 1 >= rect.x1 {
                mask &= 0b0101;
            }
            if mask != 0 {
                sink.quad(tri, qx, qy, &step.floats(&e), mask);
            }
            e = step.right(&e);
            qx += 2;
        }
        row = step.down(&row);
        qy += 2;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A worker's table keeps its allocation through [`recycle`], so that deferred tiles
    /// allocate nothing once the table has grown.
    #[test]
    fn recycled_tables_keep_their_allocation() {
        let tri = Triangle::for_test([[0, 0], [256, 0], [0, 256]]);
        let vary = [0.5f32; 6];
        let mut table: Vec<Drawn<'_>> = Vec::with_capacity(100);
        table.extend(core::iter::repeat_n((&tri, &vary[..]), 40));
        let (at, capacity) = (table.as_ptr().cast::<u8>(), table.capacity());
        let kept: Vec<Drawn<'static>> = recycle(table);
        assert!(kept.is_empty());
        assert_eq!((kept.as_ptr().cast::<u8>(), kept.capacity()), (at, capacity));
    }
}
