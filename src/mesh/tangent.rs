//! Tangent frames from UVs with MikkTSpace (`bevy_mikktspace`), the convention shared by
//! Blender, Substance and the game engines, so that a port of woven gets the same frames.
//!
//! The math backend is `libm` rather than std so that tangents, like everything on the golden
//! path, are the same bits on every platform.

use super::Mesh;
use bevy_mikktspace::{Geometry, Ops, TangentSpace};
use glam::Vec4;

struct LibmOps;

impl Ops for LibmOps {
    fn sqrt(x: f32) -> f32 {
        libm::sqrtf(x)
    }
    fn acos(x: f32) -> f32 {
        libm::acos(x as f64) as f32
    }
}

struct Faces<'a> {
    mesh: &'a Mesh,
    out: Vec<Option<Vec4>>,
}

impl Geometry<LibmOps> for Faces<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.triangles.len()
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.vertex(face, vert).position.to_array()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.vertex(face, vert).normal.to_array()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.vertex(face, vert).uv.to_array()
    }
    fn set_tangent(&mut self, ts: Option<TangentSpace>, face: usize, vert: usize) {
        // MikkTSpace works per face corner; corners of one indexed vertex get the same frame
        // unless the vertex sits on a UV or normal discontinuity, which an indexed mesh has
        // already split. The first corner's frame is kept.
        let i = self.mesh.triangles[face][vert] as usize;
        if self.out[i].is_none() {
            self.out[i] = ts.map(|t| Vec4::from_array(t.tangent_encoded()));
        }
    }
}

impl Faces<'_> {
    fn vertex(&self, face: usize, vert: usize) -> &super::Vertex {
        &self.mesh.vertices[self.mesh.triangles[face][vert] as usize]
    }
}

/// Replaces the tangents of a mesh that has UVs by MikkTSpace's.
pub fn generate(mesh: &mut Mesh) {
    let mut faces = Faces {
        mesh,
        out: vec![None; mesh.vertices.len()],
    };
    // The crate's error type has no variants: generation cannot fail.
    let _ = bevy_mikktspace::generate_tangents(&mut faces);
    let out = faces.out;
    for (v, t) in mesh.vertices.iter_mut().zip(out) {
        if let Some(t) = t
            && t.truncate().is_finite()
            && t.truncate().length_squared() > 0.0
        {
            v.tangent = t;
        }
    }
}
