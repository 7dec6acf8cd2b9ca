//! The fabric modes: `aniso` (Table 1, "alternating anisotropy") and `fabric` (the proposed
//! method), and the debug views of the model (`yarn`, `sigma`, `deform`, `ao`). All of them
//! build the tangent frame from the mesh's MikkTSpace tangents and hand the fabric model
//! (`crate::fabric`) tangent-space directions and UVs; the model knows nothing of pixels.
//!
//! Which of them a shader is, is the const parameter `LOOK`: a compile-time constant, so each
//! look gets its own monomorphised fragment function, with no per-pixel dispatch.

use super::{Uniforms, facing_normal};
use crate::fabric::model::{Model, Point};
use crate::fabric::{Yarn, filter, noise};
use crate::mesh::Vertex;
use crate::raster::{ClipVertex, Encoding, Fragment, Shader};
use glam::Vec3;

pub const ANISO: u8 = 0;
pub const FULL: u8 = 1;
pub const YARN: u8 = 2;
pub const SIGMA: u8 = 3;
pub const DEFORM: u8 = 4;
pub const AO: u8 = 5;

/// Varying slots: world position, normal, tangent (xyz + handedness), UV.
const P: usize = 0;
const N: usize = 3;
const T: usize = 6;
const UV: usize = 10;

pub struct FabricShader<const LOOK: u8> {
    pub u: Uniforms,
    pub model: Model,
}

/// The tangent frame at a fragment: T along u (the weft), B along v (the warp), N the shading
/// normal. On a back face N is flipped towards the viewer, while T and B keep their directions
/// on the cloth, so the weave does not mirror when the cloth turns over.
struct Frame {
    t: Vec3,
    b: Vec3,
    n: Vec3,
}

impl Frame {
    #[inline]
    fn at(f: &Fragment<'_>) -> Frame {
        let geo = f.vec3(N).normalize_or_zero();
        let n = facing_normal(geo, f.front);
        let t4 = f.vec4(T);
        let t = (t4.truncate() - geo * geo.dot(t4.truncate())).normalize_or_zero();
        let b = geo.cross(t) * if t4.w < 0.0 { -1.0 } else { 1.0 };
        Frame { t, b, n }
    }

    #[inline]
    fn local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.t), v.dot(self.b), v.dot(self.n))
    }
}

impl<const LOOK: u8> FabricShader<LOOK> {
    const FULL_MODEL: bool = LOOK != ANISO;

    #[inline]
    fn point(&self, f: &Fragment<'_>) -> Point {
        let (u, v) = (f.get(UV), f.get(UV + 1));
        let g = &self.model.grid;
        let cells = filter::cells_per_pixel(f.ddx(UV), f.ddx(UV + 1), f.ddy(UV), f.ddy(UV + 1), g.ends, g.picks);
        self.model.point(u, v, cells, Self::FULL_MODEL)
    }

    #[inline]
    fn lit(&self, f: &Fragment<'_>, pt: &Point) -> Vec3 {
        let frame = Frame::at(f);
        let pos = f.vec3(P);
        let k2 = frame.local((self.u.eye - pos).normalize_or_zero());
        let mut c = self.u.ambient * self.model.ambient_reflectance(pt);
        for l in &self.u.lights {
            let (dir, e) = self.u.incident(l, pos);
            let k1 = frame.local(dir);
            if k1.z > 0.0 {
                c += self.model.brdf(pt, k1, k2) * (e * k1.z);
            }
        }
        c
    }
}

/// The `yarn` view's colours: warp amber, weft blue, gap black, each thread's shade varying
/// with its index so single threads can be followed.
pub const WARP_VIEW: Vec3 = Vec3::new(0.95, 0.6, 0.15);
pub const WEFT_VIEW: Vec3 = Vec3::new(0.2, 0.55, 0.95);

impl<const LOOK: u8> Shader for FabricShader<LOOK> {
    type Vertex = Vertex;
    const VARYINGS: usize = 12;
    const DERIVATIVES: core::ops::Range<usize> = UV..UV + 2;
    const DEFERRED: bool = true;
    const ENCODING: Encoding = if LOOK == ANISO || LOOK == FULL {
        Encoding::Srgb
    } else {
        Encoding::Direct
    };

    fn vertex(&self, v: &Vertex) -> ClipVertex {
        let mut out = self.u.clip(v);
        out.vary[P..P + 3].copy_from_slice(&v.position.to_array());
        out.vary[N..N + 3].copy_from_slice(&v.normal.to_array());
        out.vary[T..T + 4].copy_from_slice(&v.tangent.to_array());
        out.vary[UV..UV + 2].copy_from_slice(&v.uv.to_array());
        out
    }

    #[inline]
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        let pt = self.point(f);
        let s = &pt.sample;
        match LOOK {
            ANISO | FULL => self.lit(f, &pt),
            YARN => {
                let tint = |warp, i| 0.6 + 0.4 * noise::uniform(warp, i, 0, 0);
                match s.yarn {
                    Yarn::Warp => WARP_VIEW * tint(true, s.end),
                    Yarn::Weft => WEFT_VIEW * tint(false, s.pick),
                    Yarn::Gap => Vec3::ZERO,
                }
            }
            SIGMA => match s.yarn {
                Yarn::Gap => Vec3::splat(0.1),
                yarn => Vec3::new(
                    0.5 + 0.5 * s.sigma_u.clamp(-1.0, 1.0),
                    0.5 + 0.5 * s.sigma_v.clamp(-1.0, 1.0),
                    if yarn == Yarn::Warp { 1.0 } else { 0.0 },
                ),
            },
            DEFORM => Vec3::new(0.5 + 0.5 * pt.d.0, 0.5 + 0.5 * pt.d.1, 0.5),
            _ => Vec3::splat(pt.ao),
        }
    }

    fn clear_color(&self) -> Vec3 {
        if Self::ENCODING == Encoding::Srgb {
            self.u.background
        } else {
            Vec3::splat(0.08)
        }
    }
}
