//! Colour and depth buffers, and the resolve from linear f32 to 8-bit pixels.

use super::{Encoding, Shader};
use crate::color;
use glam::Vec3;

/// The depth buffer's initial value. Clipping already keeps `z/w ≤ 1`, so clearing to +∞ (and
/// not to 1) lets a surface exactly on the far plane pass the LESS test.
pub const DEPTH_CLEAR: f32 = f32::INFINITY;

/// Colour and depth of a window of the frame (a tile, or the whole frame for the oracle).
pub struct Buffers {
    pub color: Vec<Vec3>,
    pub depth: Vec<f32>,
}

impl Buffers {
    pub fn new(pixels: usize, clear: Vec3) -> Self {
        Buffers {
            color: vec![clear; pixels],
            depth: vec![DEPTH_CLEAR; pixels],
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
