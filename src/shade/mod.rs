//! The shading modes, each a [`Shader`](crate::raster::Shader): the four columns of the paper's
//! Table 1 (`gouraud`, `phong`; `aniso` and `fabric` come with the fabric model) and the debug
//! views that show what the pipeline hands a shader.

pub mod blinn_phong;
pub mod debug;
pub mod fabric;

use crate::math::lanes::{V3, each};
use crate::math::simd::Isa;
use crate::mesh::Vertex;
use crate::raster::ClipVertex;
use crate::scene::{Light, Scene};
use glam::{Mat4, Vec3};
use serde::{Deserialize, Serialize};

/// What `--mode` and the scene's `mode` select.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Blinn–Phong at the vertices, colour interpolated (Table 1: "Gouraud shading").
    Gouraud,
    /// Blinn–Phong per pixel from the interpolated normal (Table 1: "Per-pixel lighting").
    Phong,
    /// Alternating anisotropy, eqs. 1–2: weave lookup and AS BRDF (Table 1: "Alternating anisotropy").
    Aniso,
    /// The full method: + deformed MDF (eqs. 3–4), AO (Fig. 6), thread noise (Table 1: "Proposed method").
    Fabric,
    /// Debug: the shading normal (after the two-sided flip) as `N · ½ + ½`.
    Normals,
    /// Debug: a checker over the texture coordinates.
    Uv,
    /// Debug: the MikkTSpace tangent as `T · ½ + ½`.
    Tangents,
    /// Debug: eye-space depth, logarithmic between near (white) and far (black).
    Depth,
    /// Debug: front faces blue, back faces red.
    Facing,
    /// Debug: how many fragments each pixel received (no depth test).
    Overdraw,
    /// Debug: warp (amber) / weft (blue) / gap (black), shaded per thread index.
    Yarn,
    /// Debug: σ^u as red, σ^v as green, blue where the warp shows.
    Sigma,
    /// Debug: the MDF deformation of eq. 3, Δx as red, Δy as green.
    Deform,
    /// Debug: the approximate ambient occlusion of Fig. 6.
    Ao,
}

impl Mode {
    pub const ALL: [Mode; 14] = [
        Mode::Gouraud,
        Mode::Phong,
        Mode::Aniso,
        Mode::Fabric,
        Mode::Normals,
        Mode::Uv,
        Mode::Tangents,
        Mode::Depth,
        Mode::Facing,
        Mode::Overdraw,
        Mode::Yarn,
        Mode::Sigma,
        Mode::Deform,
        Mode::Ao,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Mode::Gouraud => "gouraud",
            Mode::Phong => "phong",
            Mode::Aniso => "aniso",
            Mode::Fabric => "fabric",
            Mode::Normals => "normals",
            Mode::Uv => "uv",
            Mode::Tangents => "tangents",
            Mode::Depth => "depth",
            Mode::Facing => "facing",
            Mode::Overdraw => "overdraw",
            Mode::Yarn => "yarn",
            Mode::Sigma => "sigma",
            Mode::Deform => "deform",
            Mode::Ao => "ao",
        }
    }

    /// Whether the mode reads texture coordinates (and so refuses a mesh without them).
    pub fn needs_uv(self) -> bool {
        matches!(
            self,
            Mode::Uv | Mode::Tangents | Mode::Aniso | Mode::Fabric | Mode::Yarn | Mode::Sigma | Mode::Deform | Mode::Ao
        )
    }
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A light reduced to what a shader loop needs.
#[derive(Clone, Copy, Debug)]
pub struct LightU {
    /// Unit direction towards a directional light, or a point light's position.
    pub v: Vec3,
    /// Colour × intensity.
    pub radiance: Vec3,
    pub point: bool,
}

/// The uniforms shared by every mode: transform, eye and lights.
#[derive(Clone, Debug)]
pub struct Uniforms {
    pub view_proj: Mat4,
    pub eye: Vec3,
    pub near: f32,
    pub far: f32,
    pub ambient: Vec3,
    pub background: Vec3,
    pub lights: Vec<LightU>,
    /// The instruction set the shaders' lanes run in ([`crate::math::simd`]): this CPU's best
    /// unless the caller picks one. It never changes the image.
    pub isa: Isa,
}

impl Uniforms {
    pub fn new(scene: &Scene) -> Self {
        let cam = scene.camera();
        let lights = scene
            .lights
            .iter()
            .map(|l| match *l {
                Light::Directional {
                    direction,
                    color,
                    intensity,
                } => LightU {
                    v: -Vec3::from(direction).normalize(),
                    radiance: Vec3::from(color) * intensity,
                    point: false,
                },
                Light::Point {
                    position,
                    color,
                    intensity,
                } => LightU {
                    v: position.into(),
                    radiance: Vec3::from(color) * intensity,
                    point: true,
                },
            })
            .collect();
        Uniforms {
            view_proj: cam.view_projection(scene.width as f32 / scene.height as f32),
            eye: cam.eye,
            near: cam.near,
            far: cam.far,
            ambient: scene.ambient.into(),
            background: scene.background.into(),
            lights,
            isa: Isa::detect(),
        }
    }

    /// The vertex in clip space, no varyings yet.
    #[inline]
    pub fn clip(&self, v: &Vertex) -> ClipVertex {
        ClipVertex::new(self.view_proj * v.position.extend(1.0))
    }

    /// Unit direction towards light `l` from `p`, and the irradiance it delivers there (on a
    /// surface facing it).
    #[inline]
    pub fn incident(&self, l: &LightU, p: Vec3) -> (Vec3, Vec3) {
        if l.point {
            let d = l.v - p;
            let r2 = d.dot(d).max(1e-12);
            (d / r2.sqrt(), l.radiance / r2)
        } else {
            (l.v, l.radiance)
        }
    }

    /// [`Uniforms::incident`] at `N` points in lanes, each lane equal to it bit for bit.
    #[inline(always)]
    pub fn incident_lanes<const N: usize>(&self, l: &LightU, p: V3<N>) -> (V3<N>, V3<N>) {
        if l.point {
            let d = V3::splat(l.v) - p;
            let dd = d.dot(d);
            let r2: [f32; N] = each(|i| dd[i].max(1e-12));
            (d.div_each(each(|i| r2[i].sqrt())), V3::splat(l.radiance).div_each(r2))
        } else {
            (V3::splat(l.v), V3::splat(l.radiance))
        }
    }
}

/// The normal a two-sided surface is shaded with: flipped to the side being seen.
#[inline]
pub fn facing_normal(n: Vec3, front: bool) -> Vec3 {
    let n = n.normalize_or_zero();
    if front { n } else { -n }
}

/// Where a shader's batch gets its inputs `T` from: a deferred batch's lanes ([`Pixels`]) or a
/// batch of fragments, gathered inside each instruction set's copy of the batch. A trait with
/// an `#[inline(always)]` method, not a closure: a closure called from three copies (baseline,
/// AVX2, AVX-512) may be compiled once, out of line and without their features, its result
/// copied back. The fabric's was (its AVX2 frame +7.4 M instructions).
///
/// [`Pixels`]: crate::raster::Pixels
pub(crate) trait Gather<T>: Copy {
    fn gather(self) -> T;
}
