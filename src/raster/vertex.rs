//! The vertex stage: every vertex through [`Shader::vertex`] once (the whole mesh is the vertex
//! cache). Each output depends on its vertex alone, so running it in parallel cannot change a bit.

use super::{MAX_VARYINGS, Shader};
use glam::Vec4;
use rayon::prelude::*;

/// A vertex in homogeneous clip space with its varyings. Depth convention: visible points have
/// `0 ≤ z ≤ w` (a right-handed projection onto [0, 1]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex {
    pub pos: Vec4,
    pub vary: [f32; MAX_VARYINGS],
}

impl ClipVertex {
    pub fn new(pos: Vec4) -> Self {
        ClipVertex {
            pos,
            vary: [0.0; MAX_VARYINGS],
        }
    }
}

/// Runs the vertex shader over all vertices.
pub fn run<S: Shader>(shader: &S, vertices: &[S::Vertex]) -> Vec<ClipVertex> {
    let mut out = Vec::new();
    run_into(shader, vertices, &mut out);
    out
}

/// Vertices per [`Shader::vertices`] call: 16, so that Gouraud's lights run in 16 lanes
/// (LLVM compiles its `pow` over 8 lanes into more instructions than over 16).
pub const BATCH: usize = 16;

/// [`run`] into a buffer kept from frame to frame (the order is the vertices' order).
pub fn run_into<S: Shader>(shader: &S, vertices: &[S::Vertex], out: &mut Vec<ClipVertex>) {
    // Every element is written below, so what a kept buffer held is not cleared first (that
    // was a 3 MB single-threaded fill per frame of the bench scene): only a longer mesh than
    // the last frame's extends it.
    out.resize(vertices.len(), ClipVertex::new(Vec4::ZERO));
    out.par_chunks_mut(BATCH)
        .zip(vertices.par_chunks(BATCH))
        .with_min_len(128)
        .for_each(|(o, v)| {
            match (
                <&[S::Vertex; BATCH]>::try_from(v),
                <&mut [ClipVertex; BATCH]>::try_from(&mut *o),
            ) {
                (Ok(batch), Ok(out)) => shader.vertices(batch, out),
                _ => {
                    for (o, v) in o.iter_mut().zip(v) {
                        *o = shader.vertex(v);
                    }
                }
            }
        });
}
