//! Blinn–Phong, the baseline of the paper's Table 1: `gouraud` evaluates it at the vertices
//! and interpolates the colour, `phong` evaluates it per pixel from the interpolated normal.
//!
//! `c = ambient · albedo + Σ_lights E · (albedo · max(0, N·L) + specular · max(0, N·H)^shininess)`,
//! the fixed-function OpenGL model (no 1/π, no normalisation of the lobe), with the specular term
//! only where `N·L > 0`.

use super::{Uniforms, facing_normal};
use crate::math;
use crate::mesh::Vertex;
use crate::raster::{Fragment, Shader};
use crate::scene::Material;
use glam::Vec3;

/// Material constants in the form the loops want.
#[derive(Clone, Copy, Debug)]
pub struct BlinnPhong {
    pub albedo: Vec3,
    pub specular: Vec3,
    pub shininess: f32,
}

impl From<&Material> for BlinnPhong {
    fn from(m: &Material) -> Self {
        BlinnPhong {
            albedo: m.albedo.into(),
            specular: m.specular.into(),
            shininess: m.shininess,
        }
    }
}

/// Outgoing radiance towards `v` at `p` with unit normal `n`.
#[inline]
pub fn shade(u: &Uniforms, m: &BlinnPhong, p: Vec3, n: Vec3, v: Vec3) -> Vec3 {
    let mut c = u.ambient * m.albedo;
    for l in &u.lights {
        let (ldir, e) = u.incident(l, p);
        let ndl = n.dot(ldir);
        if ndl > 0.0 {
            let h = (ldir + v).normalize_or_zero();
            let ndh = n.dot(h).max(0.0);
            c += e * (m.albedo * ndl + m.specular * math::pow(ndh, m.shininess));
        }
    }
    c
}

/// Table 1, "Gouraud shading". Varyings: front colour (0..3), back colour (3..6): the vertex
/// does not know which side of its triangles will be seen, so it lights both.
pub struct Gouraud {
    pub u: Uniforms,
    pub m: BlinnPhong,
}

impl Shader for Gouraud {
    type Vertex = Vertex;
    const VARYINGS: usize = 6;

    fn vertex(&self, v: &Vertex) -> crate::raster::ClipVertex {
        let mut out = self.u.clip(v);
        let view = (self.u.eye - v.position).normalize_or_zero();
        let front = shade(&self.u, &self.m, v.position, v.normal, view);
        let back = shade(&self.u, &self.m, v.position, -v.normal, view);
        out.vary[..3].copy_from_slice(&front.to_array());
        out.vary[3..6].copy_from_slice(&back.to_array());
        out
    }

    #[inline]
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        if f.front { f.vec3(0) } else { f.vec3(3) }
    }

    fn clear_color(&self) -> Vec3 {
        self.u.background
    }
}

/// Table 1, "Per-pixel lighting". Varyings: world position (0..3), normal (3..6).
pub struct Phong {
    pub u: Uniforms,
    pub m: BlinnPhong,
}

impl Shader for Phong {
    type Vertex = Vertex;
    const VARYINGS: usize = 6;

    fn vertex(&self, v: &Vertex) -> crate::raster::ClipVertex {
        let mut out = self.u.clip(v);
        out.vary[..3].copy_from_slice(&v.position.to_array());
        out.vary[3..6].copy_from_slice(&v.normal.to_array());
        out
    }

    #[inline]
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        let p = f.vec3(0);
        let n = facing_normal(f.vec3(3), f.front);
        let v = (self.u.eye - p).normalize_or_zero();
        shade(&self.u, &self.m, p, n, v)
    }

    fn clear_color(&self) -> Vec3 {
        self.u.background
    }
}
