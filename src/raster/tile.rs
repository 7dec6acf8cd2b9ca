//! The tiled rasterizer: tiles run in parallel, each owned by one task that replays its bin in
//! submission order over tile-local colour and depth buffers, walking each triangle's bounding
//! box in 2×2 quads with incrementally stepped integer edge functions.
//!
//! Every pixel is written by one task only, and no float is reduced across tasks, so the image
//! is the same for any thread count and any (even) tile size.

use super::bin::{Bins, TileRect};
use super::fragment::{self, Target};
use super::setup::Triangle;
use super::target::{Buffers, resolve_pixel};
use super::{RasterConfig, Shader};
use rayon::prelude::*;

/// Renders all tiles and assembles the 8-bit image. Returns it with the shaded-pixel count.
pub fn render<S: Shader>(shader: &S, tris: &[Triangle], bins: &Bins, cfg: &RasterConfig) -> (image::RgbImage, u64) {
    let tiles: Vec<(Vec<u8>, u64)> = (0..bins.lists.len())
        .into_par_iter()
        .map(|t| render_tile(shader, tris, &bins.lists[t], bins.rect(t)))
        .collect();
    let mut img = image::RgbImage::new(cfg.width, cfg.height);
    let stride = cfg.width as usize * 3;
    let mut shaded = 0;
    for (t, (rgb, n)) in tiles.iter().enumerate() {
        shaded += n;
        let r = bins.rect(t);
        let row = r.width() * 3;
        let dst: &mut [u8] = &mut img;
        for y in 0..r.height() {
            let at = (r.y0 as usize + y) * stride + r.x0 as usize * 3;
            dst[at..at + row].copy_from_slice(&rgb[y * row..(y + 1) * row]);
        }
    }
    (img, shaded)
}

/// Draws one tile's triangles and resolves it to 8-bit RGB (row-major within the tile).
fn render_tile<S: Shader>(shader: &S, tris: &[Triangle], list: &[u32], rect: TileRect) -> (Vec<u8>, u64) {
    let mut buf = Buffers::new(rect.width() * rect.height(), shader.clear_color());
    let mut target = Target {
        color: &mut buf.color,
        depth: &mut buf.depth,
        x0: rect.x0,
        y0: rect.y0,
        stride: rect.width(),
    };
    let mut shaded = 0;
    for &i in list {
        shaded += raster_triangle(shader, &tris[i as usize], rect, &mut target);
    }
    let rgb = buf.color.iter().flat_map(|&c| resolve_pixel(shader, c)).collect();
    (rgb, shaded)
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
