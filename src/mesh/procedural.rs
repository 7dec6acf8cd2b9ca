//! Built-in meshes, generated from parametric surfaces `P(u, v)` over the unit square, so that
//! `woven render` works with no files at all. The UVs are the parameters, hence `dP/du` is the
//! weft direction of a fabric laid on them, and triangles are wound so that `P_u × P_v` is the
//! front normal.

use super::Mesh;
use crate::math::{cos, sin};
use core::f32::consts::{PI, TAU};
use glam::{Vec2, Vec3};

/// The mesh called `builtin:NAME`, if there is one.
pub fn builtin(name: &str) -> Option<Mesh> {
    match name {
        "cloth" => Some(cloth(128, 128)),
        "sphere" => Some(sphere(96, 48)),
        "plane" => Some(plane(16)),
        _ => None,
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
    Mesh::new("builtin:cloth", pos, None, Some(uv), tris).expect("the built-in cloth is a valid mesh")
}

/// A unit UV sphere; u runs around the equator, v from the south pole (0) to the north (1).
pub fn sphere(segments: u32, rings: u32) -> Mesh {
    let point = |u: f32, v: f32| {
        let (theta, phi) = (PI * (1.0 - v), TAU * u);
        Vec3::new(sin(theta) * sin(phi), cos(theta), sin(theta) * cos(phi))
    };
    let (pos, uv, tris) = grid(segments, rings, point);
    // On a sphere the exact normal is the position; it also keeps the seam invisible.
    let normals = pos.iter().map(|p| p.normalize()).collect();
    Mesh::new("builtin:sphere", pos, Some(normals), Some(uv), tris).expect("the built-in sphere is a valid mesh")
}

/// A flat 2 × 2 square in the xz plane facing +y, `n × n` cells.
pub fn plane(n: u32) -> Mesh {
    let (pos, uv, tris) = grid(n, n, |u, v| Vec3::new(2.0 * u - 1.0, 0.0, 1.0 - 2.0 * v));
    Mesh::new("builtin:plane", pos, None, Some(uv), tris).expect("the built-in plane is a valid mesh")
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
            faces_along_normals(&builtin(name).unwrap());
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
