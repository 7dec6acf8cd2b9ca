//! Colour and depth buffers, and the resolve from linear f32 to 8-bit pixels.

use super::{Encoding, Shader};
use crate::color;
use glam::Vec3;

/// The depth buffer's initial value. Clipping already keeps `z/w ≤ 1`, so clearing to +∞ (and
/// not to 1) lets a surface exactly on the far plane pass the LESS test.
pub const DEPTH_CLEAR: f32 = f32::INFINITY;

/// The triangle id of a pixel no triangle covers (see [`Buffers::ids`]).
pub const NO_TRIANGLE: u32 = u32::MAX;

/// Colour and depth of a window of the frame (a tile, or the whole frame for the oracle).
pub struct Buffers {
    pub color: Vec<Vec3>,
    pub depth: Vec<f32>,
    /// The visible triangle of each pixel (deferred tiles only; see `tile`).
    pub ids: Vec<u32>,
}

impl Buffers {
    pub fn new(pixels: usize, clear: Vec3) -> Self {
        Buffers {
            color: vec![clear; pixels],
            depth: vec![DEPTH_CLEAR; pixels],
            ids: Vec::new(),
        }
    }

    /// Clears the first `pixels` entries for a new window, growing the buffers if needed; the
    /// tiled path keeps one `Buffers` per worker and reuses it for every tile it draws. With
    /// `color` false the colours are left as they are (the caller resolves unwritten pixels
    /// from the depth, see [`resolve_row`]); with `ids` the triangle ids are cleared too.
    pub fn reset(&mut self, pixels: usize, clear: Vec3, color: bool, ids: bool) {
        if self.color.len() < pixels {
            self.color.resize(pixels, clear);
            self.depth.resize(pixels, DEPTH_CLEAR);
        }
        if color {
            self.color[..pixels].fill(clear);
        }
        self.depth[..pixels].fill(DEPTH_CLEAR);
        if ids {
            self.ids.clear();
            self.ids.resize(pixels, NO_TRIANGLE);
        }
    }
}

/// The 8-bit value of one pixel's accumulated colour under shader `S`.
#[inline]
pub fn resolve_pixel<S: Shader>(shader: &S, c: Vec3) -> [u8; 3] {
    let v = shader.resolve(c);
    match S::ENCODING {
        Encoding::Srgb => color::encode_rgb([v.x, v.y, v.z]),
        Encoding::Direct => [
            color::encode_direct(v.x),
            color::encode_direct(v.y),
            color::encode_direct(v.z),
        ],
    }
}

/// Resolves a row of pixels into `dst` (3 bytes each). Neighbouring pixels are often equal (the
/// background, flat debug colours), so the last encoded value is remembered: a cache of a pure
/// function keyed on the exact bits, so the bytes are those of [`resolve_pixel`].
///
/// With `unwritten = Some((depth, clear))` a pixel whose depth is still [`DEPTH_CLEAR`] is the
/// clear colour whatever its colour entry holds: with a LESS test every written pixel has a
/// finite depth (z/w ≤ 1 after clipping), so the colour buffer need not be cleared. Such
/// pixels get the clear colour's bytes, encoded once per row, and leave the cache to the
/// surface.
#[inline]
pub fn resolve_row<S: Shader>(shader: &S, src: &[Vec3], unwritten: Option<(&[f32], Vec3)>, dst: &mut [u8]) {
    let background = unwritten.map(|(depth, clear)| (depth, resolve_pixel(shader, clear)));
    let mut last_key = None;
    let mut last = [0u8; 3];
    for (i, out) in dst.chunks_exact_mut(3).enumerate() {
        if let Some((depth, bytes)) = background
            && depth[i] == DEPTH_CLEAR
        {
            out.copy_from_slice(&bytes);
            continue;
        }
        let c = src[i];
        let key = c.to_array().map(f32::to_bits);
        if last_key != Some(key) {
            last = resolve_pixel(shader, c);
            last_key = Some(key);
        }
        out.copy_from_slice(&last);
    }
}
