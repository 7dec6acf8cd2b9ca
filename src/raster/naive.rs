//! The naive reference rasterizer: the version to read first, and the oracle the tiled one is
//! tested against.
//!
//! One frame-sized colour and depth buffer; for each triangle in submission order, every 2×2
//! quad of its bounding box, each lane's three edge functions evaluated from scratch. No tiles,
//! no bins, no threads, no incremental stepping. It shares the vertex stage, clipping, setup and
//! [`shade_quad`](super::fragment::shade_quad) with the tiled pipeline, so the two must agree bit
//! for bit; a difference means the tiled traversal (binning, tile clipping, stepping) is wrong.

use super::fragment::{self, LANE_DX, LANE_DY};
use super::target::{Buffers, resolve_pixel};
use super::{RasterConfig, Shader, Stats, setup, vertex};

/// Draws `triangles` exactly as [`super::draw`] does, the slow and obvious way.
pub fn draw<S: Shader>(
    shader: &S,
    vertices: &[S::Vertex],
    triangles: &[[u32; 3]],
    cfg: &RasterConfig,
) -> (image::RgbImage, Stats) {
    let clip = vertex::run(shader, vertices);
    let (batch, mut stats) = setup::run::<S>(&clip, triangles, cfg);
    let (w, h) = (cfg.width as i32, cfg.height as i32);
    let mut buf = Buffers::new(cfg.width as usize, cfg.height as usize, shader.clear_color());
    let (mut target, _) = buf.target(0, 0);
    for (i, tri) in batch.tris.iter().enumerate() {
        for qy in (tri.y0 & !1..=tri.y1).step_by(2) {
            for qx in (tri.x0 & !1..=tri.x1).step_by(2) {
                let e = fragment::edges_at(tri, qx, qy);
                let mut mask = fragment::coverage(tri, &e);
                for l in 0..4 {
                    if qx + LANE_DX[l] >= w || qy + LANE_DY[l] >= h {
                        mask &= !(1 << l);
                    }
                }
                if mask != 0 {
                    let e = fragment::lane_floats(&e);
                    stats.pixels_shaded +=
                        fragment::shade_quad(shader, tri, batch.vary_of(i), (qx, qy), &e, mask, &mut target);
                }
            }
        }
    }
    let mut img = image::RgbImage::new(cfg.width, cfg.height);
    for (y, row) in img.rows_mut().enumerate() {
        for (x, px) in row.enumerate() {
            px.0 = resolve_pixel(shader, buf.color[y * buf.stride + x]);
        }
    }
    (img, stats)
}
