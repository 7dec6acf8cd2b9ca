//! The tiled rasterizer: tiles run in parallel, each owned by one task that replays its bin in
//! submission order over tile-local colour and depth buffers, walking each triangle's bounding
//! box in 2×2 quads with incrementally stepped integer edge functions.
//!
//! Every pixel is written by one task only, and no float is reduced across tasks, so the image
//! is the same for any thread count and any (even) tile size.

use super::bin::{Grid, TileRect};
use super::fragment::{self, Target};
use super::setup::{Batch, Triangle};
use super::target::{Buffers, resolve_row};
use super::{RasterConfig, Shader};
use rayon::prelude::*;
use std::sync::Mutex;

/// One tile-sized colour and depth buffer per worker thread, kept by the caller from frame to
/// frame: a tile is drawn into its worker's buffer and resolved straight into the image, so a
/// frame allocates nothing per tile.
#[derive(Default)]
pub struct Scratch {
    workers: Vec<Mutex<Buffers>>,
}

impl Scratch {
    fn prepare(&mut self, threads: usize) {
        self.workers
            .resize_with(threads.max(1), || Mutex::new(Buffers::new(0, glam::Vec3::ZERO)));
    }

    fn worker(&self) -> std::sync::MutexGuard<'_, Buffers> {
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
) -> (image::RgbImage, u64) {
    let grid = Grid::new(cfg);
    scratch.prepare(rayon::current_num_threads());
    let scratch = &*scratch;
    let mut img = image::RgbImage::new(cfg.width, cfg.height);
    let canvas = {
        let bytes: &mut [u8] = &mut img;
        Canvas {
            bytes: bytes.as_mut_ptr(),
            len: bytes.len(),
            stride: cfg.width as usize * 3,
        }
    };
    let canvas = &canvas;
    let shaded = (0..grid.tiles())
        .into_par_iter()
        .map(|t| {
            let rect = grid.rect(t);
            let mut buf = scratch.worker();
            let shaded = render_tile(shader, batches, t, rect, &mut buf);
            for y in 0..rect.height() {
                let src = &buf.color[y * rect.width()..(y + 1) * rect.width()];
                // SAFETY: task `t` is the only one that draws tile `t`.
                resolve_row(shader, src, unsafe { canvas.row(rect, y) });
            }
            shaded
        })
        .sum();
    (img, shaded)
}

/// Draws tile `t`'s triangles into `buf` (row-major within the tile): the batches in order,
/// each batch's list in order, which is submission order.
fn render_tile<S: Shader>(shader: &S, batches: &[Batch], t: usize, rect: TileRect, buf: &mut Buffers) -> u64 {
    buf.reset(rect.width() * rect.height(), shader.clear_color());
    let mut target = Target {
        color: &mut buf.color,
        depth: &mut buf.depth,
        x0: rect.x0,
        y0: rect.y0,
        stride: rect.width(),
    };
    let mut shaded = 0;
    for b in batches {
        for &i in &b.bins.lists[t] {
            shaded += raster_triangle(shader, &b.tris[i as usize], rect, &mut target);
        }
    }
    shaded
}

/// Walks the part of a triangle's bounding box inside `rect` in 2×2 quads.
#[inline]
fn raster_triangle<S: Shader>(shader: &S, tri: &Triangle, rect: TileRect, target: &mut Target<'_>) -> u64 {
    // Quads are aligned to even pixel coordinates everywhere, so tile origins (multiples of an
    // even tile size) never split one.
    let x0 = tri.x0.max(rect.x0) & !1;
    let y0 = tri.y0.max(rect.y0) & !1;
    let x1 = tri.x1.min(rect.x1 - 1);
    let y1 = tri.y1.min(rect.y1 - 1);
    let [e0, e1, e2] = tri.edges;
    let mut row = [e0.at(x0, y0), e1.at(x0, y0), e2.at(x0, y0)];
    let mut shaded = 0;
    let mut qy = y0;
    while qy <= y1 {
        let mut e = row;
        let mut qx = x0;
        while qx <= x1 {
            let lanes = [
                [e[0], e[0] + e0.a, e[0] + e0.b, e[0] + e0.a + e0.b],
                [e[1], e[1] + e1.a, e[1] + e1.b, e[1] + e1.a + e1.b],
                [e[2], e[2] + e2.a, e[2] + e2.b, e[2] + e2.a + e2.b],
            ];
            let mut mask = fragment::coverage(tri, &lanes);
            // Lanes past the tile's right or bottom edge belong to no one (odd frame sizes).
            if qx + 1 >= rect.x1 {
                mask &= 0b0101;
            }
            if qy + 1 >= rect.y1 {
                mask &= 0b0011;
            }
            if mask != 0 {
                shaded += fragment::shade_quad(shader, tri, qx, qy, &lanes, mask, target);
            }
            e = [e[0] + 2 * e0.a, e[1] + 2 * e1.a, e[2] + 2 * e2.a];
            qx += 2;
        }
        row = [row[0] + 2 * e0.b, row[1] + 2 * e1.b, row[2] + 2 * e2.b];
        qy += 2;
    }
    shaded
}
