//! Built-in meshes, generated from parametric surfaces `P(u, v)` over the unit square, so that
//! `woven render` works with no files at all. The UVs are the parameters, hence `dP/du` is the
//! weft direction of a fabric laid on them, and triangles are wound so that `P_u × P_v` is the
//! front normal.

use super::Mesh;
use crate::math::{cos, sin};
use core::f32::consts::{PI, TAU};
use glam::{Vec2, Vec3};

/// What `woven mesh` generates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Kind {
    /// A flat square facing +z, UV 0..1.
    Swatch,
    /// A UV sphere of radius 1.
    Sphere,
    /// An open tube along y (a sleeve), u around it, v along it.
    Cylinder,
    /// A hanging cloth with folds that deepen towards the hem.
    Curtain,
    /// An inflated square: two puffed faces sewn together at the rim.
    Pillow,
    /// A square cloth dropped over a sphere or a table edge by a cloth simulation.
    Drape,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Swatch => "swatch",
            Kind::Sphere => "sphere",
            Kind::Cylinder => "cylinder",
            Kind::Curtain => "curtain",
            Kind::Pillow => "pillow",
            Kind::Drape => "drape",
        }
    }

    /// The resolution of the built-in mesh and of the file in `meshes/`.
    pub fn default_res(self) -> u32 {
        match self {
            Kind::Swatch => 64,
            Kind::Sphere => 48,
            Kind::Cylinder => 48,
            Kind::Curtain => 128,
            Kind::Pillow => 48,
            Kind::Drape => 128,
        }
    }

    /// Whether the OBJ should carry normals: surfaces with a UV seam need them, elsewhere the
    /// loader's area-weighted normals are the same and the file is smaller.
    pub fn writes_normals(self) -> bool {
        matches!(self, Kind::Sphere | Kind::Cylinder | Kind::Pillow)
    }
}

/// The built-in drape: `meshes/drape.obj`, embedded because simulating it takes seconds.
const DRAPE_OBJ: &str = include_str!("../../meshes/drape.obj");

/// The mesh called `builtin:NAME`, if there is one.
pub fn builtin(name: &str) -> Option<Mesh> {
    let kind = match name {
        "plane" => return Some(plane(16)),
        "drape" => {
            let m = super::obj::parse(std::path::Path::new("builtin:drape"), DRAPE_OBJ.as_bytes());
            return Some(m.expect("the embedded drape is a valid OBJ"));
        }
        "cloth" | "curtain" => Kind::Curtain,
        "swatch" => Kind::Swatch,
        "sphere" => Kind::Sphere,
        "cylinder" => Kind::Cylinder,
        "pillow" => Kind::Pillow,
        _ => return None,
    };
    let mut m = generate(kind, kind.default_res(), super::drape::Support::Sphere, |_, _| {});
    m.name = format!("builtin:{name}");
    Some(m)
}

/// Generates a mesh; `progress(done, total)` reports the drape simulation's steps.
pub fn generate(kind: Kind, res: u32, support: super::drape::Support, progress: impl FnMut(u32, u32)) -> Mesh {
    let r = res.max(2);
    match kind {
        Kind::Swatch => swatch(r),
        Kind::Sphere => sphere(2 * r, r),
        Kind::Cylinder => cylinder(2 * r, r),
        Kind::Curtain => cloth(r, r),
        Kind::Pillow => pillow(r),
        Kind::Drape => {
            let c = super::drape::simulate(&super::drape::Settings::new(r, support), progress);
            Mesh::new("drape", c.positions, None, Some(c.uvs), c.triangles).expect("the drape is a valid mesh")
        }
    }
}

/// A `(nu+1) × (nv+1)` vertex grid of `f(u, v)` with two triangles per cell.
fn grid(nu: u32, nv: u32, f: impl Fn(f32, f32) -> Vec3) -> (Vec<Vec3>, Vec<Vec2>, Vec<[u32; 3]>) {
    let mut pos = Vec::with_capacity(((nu + 1) * (nv + 1)) as usize);
    let mut uv = Vec::with_capacity(pos.capacity());
    for j in 0..=nv {
        for i in 0..=nu {
            let (u, v) = (i as f32 / nu as f32, j as f32 / nv as f32);
            pos.push(f(u, v));
            uv.push(Vec2::new(u, v));
        }
    }
    let at = |i: u32, j: u32| j * (nu + 1) + i;
    let mut tris = Vec::with_capacity((2 * nu * nv) as usize);
    for j in 0..nv {
        for i in 0..nu {
            tris.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            tris.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    (pos, uv, tris)
}

/// A hanging cloth, 2 × 2 units in the xy plane facing +z, pinned along its top edge (v = 1),
/// with folds that deepen and gather towards the hem and a hem that swings towards the viewer.
pub fn cloth(nu: u32, nv: u32) -> Mesh {
    let (pos, uv, tris) = grid(nu, nv, |u, v| {
        let hang = 1.0 - v;
        let amp = 0.03 + 0.14 * hang;
        let x = (u - 0.5) * 2.0 * (1.0 - 0.12 * hang);
        let z = amp * sin(TAU * 3.5 * u + 1.3 * hang) + 0.15 * hang * hang;
        Vec3::new(x, 2.0 * v - 1.0, z)
    });
    Mesh::new("curtain", pos, None, Some(uv), tris).expect("the curtain is a valid mesh")
}

/// A unit UV sphere; u runs around the equator, v from the south pole (0) to the north (1).
pub fn sphere(segments: u32, rings: u32) -> Mesh {
    let point = |u: f32, v: f32| {
        let (theta, phi) = (PI * (1.0 - v), TAU * u);
        Vec3::new(sin(theta) * sin(phi), cos(theta), sin(theta) * cos(phi))
    };
    let (pos, uv, mut tris) = grid(segments, rings, point);
    // The first and last rows of cells have two corners at a pole: keep only their one real
    // triangle each (drop those with two corners in a pole row).
    let row = |k: u32| k / (segments + 1);
    tris.retain(|t| {
        let r = t.map(row);
        let twice = |a: usize, b: usize| r[a] == r[b] && (r[a] == 0 || r[a] == rings);
        !(twice(0, 1) || twice(1, 2) || twice(0, 2))
    });
    // On a sphere the exact normal is the position; it also keeps the seam invisible.
    let normals = pos.iter().map(|p| p.normalize()).collect();
    Mesh::new("sphere", pos, Some(normals), Some(uv), tris).expect("the sphere is a valid mesh")
}

/// A flat 2 × 2 square in the xy plane facing +z, `n × n` cells (u along +x, v along +y).
pub fn swatch(n: u32) -> Mesh {
    let (pos, uv, tris) = grid(n, n, |u, v| Vec3::new(2.0 * u - 1.0, 2.0 * v - 1.0, 0.0));
    Mesh::new("swatch", pos, None, Some(uv), tris).expect("the swatch is a valid mesh")
}

/// An open tube of radius 0.5 and length 2 along y, facing outwards; u runs around it.
pub fn cylinder(segments: u32, rings: u32) -> Mesh {
    let point = |u: f32, v: f32| {
        let phi = TAU * u;
        Vec3::new(0.5 * sin(phi), 2.0 * v - 1.0, 0.5 * cos(phi))
    };
    let (pos, uv, tris) = grid(segments, rings, point);
    let normals = pos.iter().map(|p| Vec3::new(p.x, 0.0, p.z).normalize()).collect();
    Mesh::new("cylinder", pos, Some(normals), Some(uv), tris).expect("the cylinder is a valid mesh")
}

/// An inflated square cushion: two faces of a 2 × 2 square puffed to ±0.35 by
/// `(1 − x²)^0.6 (1 − y²)^0.6`, each with its own UVs, sewn at the rim (the rim vertices are
/// shared in position, duplicated so each face keeps its normals).
pub fn pillow(n: u32) -> Mesh {
    let puff = |x: f32, y: f32| {
        0.35 * crate::math::pow((1.0 - x * x).max(0.0), 0.6) * crate::math::pow((1.0 - y * y).max(0.0), 0.6)
    };
    let (mut pos, mut uv, mut tris) = grid(n, n, |u, v| {
        let (x, y) = (2.0 * u - 1.0, 2.0 * v - 1.0);
        Vec3::new(x, y, puff(x, y))
    });
    // The back face: mirrored in x so that it, too, faces outwards (P_u × P_v = −z).
    let (back_pos, back_uv, back_tris) = grid(n, n, |u, v| {
        let (x, y) = (1.0 - 2.0 * u, 2.0 * v - 1.0);
        Vec3::new(x, y, -puff(x, y))
    });
    let base = pos.len() as u32;
    pos.extend(back_pos);
    uv.extend(back_uv);
    tris.extend(back_tris.into_iter().map(|t| t.map(|i| i + base)));
    Mesh::new("pillow", pos, None, Some(uv), tris).expect("the pillow is a valid mesh")
}

/// A flat 2 × 2 square in the xz plane facing +y, `n × n` cells.
pub fn plane(n: u32) -> Mesh {
    let (pos, uv, tris) = grid(n, n, |u, v| Vec3::new(2.0 * u - 1.0, 0.0, 1.0 - 2.0 * v));
    Mesh::new("plane", pos, None, Some(uv), tris).expect("the plane is a valid mesh")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn faces_along_normals(m: &Mesh) {
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| m.vertices[i as usize]);
            let n = (b.position - a.position).cross(c.position - a.position);
            if n.length() < 1e-9 {
                continue; // pole triangles of the sphere
            }
            let avg = a.normal + b.normal + c.normal;
            assert!(
                n.dot(avg) > 0.0,
                "{}: triangle {t:?} is wound against its normals",
                m.name
            );
        }
    }

    #[test]
    fn builtins_are_wound_front_facing() {
        for name in super::super::BUILTINS {
            if name != "drape" {
                faces_along_normals(&builtin(name).unwrap());
            }
        }
    }

    #[test]
    fn tangents_follow_u() {
        let m = plane(4);
        for v in &m.vertices {
            assert!((v.tangent.truncate() - Vec3::X).length() < 1e-5, "{:?}", v.tangent);
            assert!(v.tangent.w.abs() == 1.0);
        }
    }
}
