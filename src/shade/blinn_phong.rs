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
    shade_lanes(u, m, [p], [n], [v], [true])[0]
}

/// [`shade`] for the `active` ones of `N` points at once: the same expressions lane by lane,
/// with the one costly call, `pow`, made once for all lanes ([`math::pow::pow_lanes`], SIMD).
/// Each lane equals the one-lane result bit for bit; inactive lanes return the ambient term.
#[inline]
pub fn shade_lanes<const N: usize>(
    u: &Uniforms,
    m: &BlinnPhong,
    p: [Vec3; N],
    n: [Vec3; N],
    v: [Vec3; N],
    active: [bool; N],
) -> [Vec3; N] {
    let mut c = [u.ambient * m.albedo; N];
    for l in &u.lights {
        let mut ndl = [0.0; N];
        let mut e = [Vec3::ZERO; N];
        // Unlit lanes raise ½ to the shininess: a dummy on pow's fast path, never used.
        let mut ndh = [0.5; N];
        for i in 0..N {
            if !active[i] {
                continue;
            }
            let (ldir, radiance) = u.incident(l, p[i]);
            (ndl[i], e[i]) = (n[i].dot(ldir), radiance);
            if ndl[i] > 0.0 {
                let h = (ldir + v[i]).normalize_or_zero();
                ndh[i] = n[i].dot(h).max(0.0);
            }
        }
        let lit = ndl.map(|d| d > 0.0);
        if !lit.contains(&true) {
            continue;
        }
        let spec = math::pow::pow_lanes(ndh, [m.shininess; N]);
        for i in 0..N {
            if lit[i] {
                c[i] += e[i] * (m.albedo * ndl[i] + m.specular * spec[i]);
            }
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
    const DEFERRED: bool = true;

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

    /// All the fragments in one [`shade_lanes`] call.
    #[inline]
    fn fragments<const N: usize>(&self, f: &[Fragment<'_>; N], mask: u32) -> [Vec3; N] {
        let p = f.each_ref().map(|f| f.vec3(0));
        let n = f.each_ref().map(|f| facing_normal(f.vec3(3), f.front));
        let v = p.map(|p| (self.u.eye - p).normalize_or_zero());
        shade_lanes(
            &self.u,
            &self.m,
            p,
            n,
            v,
            core::array::from_fn(|l| mask & (1 << l) != 0),
        )
    }

    fn clear_color(&self) -> Vec3 {
        self.u.background
    }
}
