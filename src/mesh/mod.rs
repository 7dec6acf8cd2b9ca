//! Triangle meshes: positions, normals, texture coordinates and tangent frames.
//!
//! A [`Mesh`] is always valid once built: finite positions, indices in range, at least one
//! triangle, unit normals, and (when it has UVs) MikkTSpace tangents whose `w` is the handedness
//! sign (`bitangent = w · N × T`, so mirrored UVs flip the bitangent).

pub mod drape;
pub mod obj;
pub mod procedural;
pub mod tangent;
pub mod write;

use crate::{Error, Result};
use glam::{Vec2, Vec3, Vec4};
use std::path::Path;

/// One vertex as the shaders read it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex {
    pub position: Vec3,
    pub normal: Vec3,
    /// Texture coordinates; (0, 0) on a mesh without UVs.
    pub uv: Vec2,
    /// Tangent `dP/du` (xyz) and handedness sign (w).
    pub tangent: Vec4,
}

/// A validated indexed triangle mesh.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// Where it came from (file path or `builtin:…`), for messages.
    pub name: String,
    pub vertices: Vec<Vertex>,
    /// Counter-clockwise (seen from the front) vertex indices.
    pub triangles: Vec<[u32; 3]>,
    pub has_uv: bool,
    /// Triangles dropped because they have no area (a repeated index or collinear corners).
    pub degenerate: usize,
    /// Things worth saying that did not stop the load (a missing material library, say).
    pub warnings: Vec<String>,
}

/// The meshes built into the binary, usable as `builtin:NAME` wherever a mesh path goes.
pub const BUILTINS: [&str; 8] = [
    "drape", "curtain", "cloth", "swatch", "sphere", "cylinder", "pillow", "plane",
];

impl Mesh {
    /// Builds and validates a mesh. Missing normals are computed (area-weighted); tangents are
    /// generated from the UVs when there are any.
    pub fn new(
        name: impl Into<String>,
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<Mesh> {
        let name = name.into();
        let n = positions.len();
        if n > u32::MAX as usize {
            return Err(Error::input(
                &name,
                format!("{n} vertices is more than the 2^32 an index can address"),
            ));
        }
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(Error::input(
                &name,
                format!("vertex {} has a non-finite position {}", i + 1, positions[i]),
            ));
        }
        if let Some(nrm) = &normals
            && nrm.len() != n
        {
            return Err(Error::input(&name, format!("{} normals for {n} vertices", nrm.len())));
        }
        if let Some(uv) = &uvs {
            if uv.len() != n {
                return Err(Error::input(
                    &name,
                    format!("{} texture coordinates for {n} vertices", uv.len()),
                ));
            }
            if let Some(i) = uv.iter().position(|t| !t.is_finite()) {
                return Err(Error::input(
                    &name,
                    format!("vertex {} has non-finite texture coordinates", i + 1),
                ));
            }
        }
        let mut kept = Vec::with_capacity(triangles.len());
        let mut degenerate = 0;
        for (f, t) in triangles.iter().enumerate() {
            if let Some(&bad) = t.iter().find(|&&i| i as usize >= n) {
                return Err(Error::input(
                    &name,
                    format!("face {} uses vertex {} but there are only {n}", f + 1, bad as u64 + 1),
                ));
            }
            let [a, b, c] = t.map(|i| positions[i as usize]);
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || (b - a).cross(c - a) == Vec3::ZERO {
                degenerate += 1;
            } else {
                kept.push(*t);
            }
        }
        if kept.is_empty() {
            return Err(Error::input(&name, "has no faces with a non-zero area"));
        }
        let normals = match normals {
            Some(nrm) => nrm
                .into_iter()
                .zip(area_weighted_normals(&positions, &kept))
                // A zero or non-finite normal in the file falls back to the computed one.
                .map(|(given, computed)| {
                    let u = given.normalize_or_zero();
                    if u == Vec3::ZERO { computed } else { u }
                })
                .collect(),
            None => area_weighted_normals(&positions, &kept),
        };
        let has_uv = uvs.is_some();
        let uvs = uvs.unwrap_or_else(|| vec![Vec2::ZERO; n]);
        let mut mesh = Mesh {
            name,
            vertices: (0..n)
                .map(|i| Vertex {
                    position: positions[i],
                    normal: normals[i],
                    uv: uvs[i],
                    tangent: fallback_tangent(normals[i]),
                })
                .collect(),
            triangles: kept,
            has_uv,
            degenerate,
            warnings: Vec::new(),
        };
        if has_uv {
            tangent::generate(&mut mesh);
        }
        Ok(mesh)
    }

    /// Several meshes as one: vertices and triangles appended in order.
    pub fn concat(meshes: Vec<Mesh>) -> Mesh {
        let mut it = meshes.into_iter();
        let mut out = it.next().expect("at least one mesh");
        for m in it {
            let base = out.vertices.len() as u32;
            out.name = format!("{} + {}", out.name, m.name);
            out.vertices.extend(m.vertices);
            out.triangles
                .extend(m.triangles.into_iter().map(|t| t.map(|i| i + base)));
            out.has_uv &= m.has_uv;
            out.degenerate += m.degenerate;
            out.warnings.extend(m.warnings);
        }
        out
    }

    /// Midpoint subdivision: every triangle into four, new vertices halfway along each edge
    /// (attributes averaged), the surface unchanged. `woven bench --sweep triangles` uses it to
    /// grow a mesh ×4 at a time.
    pub fn subdivide(&self) -> Mesh {
        let mut vertices = self.vertices.clone();
        let mut mid = std::collections::HashMap::new();
        let mut midpoint = |a: u32, b: u32, vertices: &mut Vec<Vertex>| -> u32 {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let (p, q) = (vertices[a as usize], vertices[b as usize]);
                vertices.push(Vertex {
                    position: (p.position + q.position) * 0.5,
                    normal: (p.normal + q.normal).normalize_or_zero(),
                    uv: (p.uv + q.uv) * 0.5,
                    tangent: ((p.tangent.truncate() + q.tangent.truncate()).normalize_or_zero()).extend(p.tangent.w),
                });
                vertices.len() as u32 - 1
            })
        };
        let mut triangles = Vec::with_capacity(self.triangles.len() * 4);
        for &[a, b, c] in &self.triangles {
            let (ab, bc, ca) = (
                midpoint(a, b, &mut vertices),
                midpoint(b, c, &mut vertices),
                midpoint(c, a, &mut vertices),
            );
            triangles.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
        }
        Mesh {
            name: format!("{} (subdivided)", self.name),
            vertices,
            triangles,
            has_uv: self.has_uv,
            degenerate: 0,
            warnings: Vec::new(),
        }
    }

    /// Loads `builtin:NAME`, `builtin:NAME@RES` (a generator at another resolution) or an OBJ
    /// file (relative paths against `base`).
    pub fn load(source: &str, base: &Path) -> Result<Mesh> {
        if let Some(spec) = source.strip_prefix("builtin:")
            && let Some((name, res)) = spec.split_once('@')
        {
            let what = format!("mesh `{source}`");
            let kind = <procedural::Kind as clap::ValueEnum>::from_str(name, false).map_err(|_| {
                Error::invalid(
                    &what,
                    "only generators take a resolution (swatch, sphere, cylinder, curtain, pillow, drape)",
                )
            })?;
            let res: u32 = res
                .parse()
                .ok()
                .filter(|r| (2..=1024).contains(r))
                .ok_or_else(|| Error::invalid(&what, "the resolution after @ must be in 2..=1024"))?;
            let mut m = procedural::generate(kind, res, drape::Support::Sphere, |_, _| {});
            m.name = source.to_string();
            return Ok(m);
        }
        if let Some(name) = source.strip_prefix("builtin:") {
            return procedural::builtin(name).ok_or_else(|| {
                Error::invalid(
                    format!("mesh `{source}`"),
                    format!("unknown built-in mesh (known: {})", BUILTINS.join(", ")),
                )
            });
        }
        let path = base.join(source);
        obj::load(&path)
    }
}

/// Vertex normals as the normalised sum of adjacent face normals weighted by face area (the
/// unnormalised cross product is exactly twice the area). A vertex no face touches gets +z.
pub fn area_weighted_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut acc = vec![Vec3::ZERO; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let n = (b - a).cross(c - a);
        for &i in t {
            acc[i as usize] += n;
        }
    }
    acc.into_iter()
        .map(|n| {
            let u = n.normalize_or_zero();
            if u == Vec3::ZERO { Vec3::Z } else { u }
        })
        .collect()
}

/// Some unit vector perpendicular to `n`, for vertices that have no UV-derived tangent.
pub fn fallback_tangent(n: Vec3) -> Vec4 {
    let helper = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    let t = (helper - n * n.dot(helper)).normalize_or_zero();
    t.extend(1.0)
}
