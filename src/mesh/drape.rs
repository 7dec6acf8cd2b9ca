//! A square cloth dropped over a sphere or a table edge: a position-based dynamics simulation
//! (Müller et al. 2007) with stretch, shear and bending constraints, collision with the solid
//! and the ground, a fixed number of fixed time steps and no randomness.
//!
//! Determinism: only `+ − × ÷ sqrt` in f32 after setup, constraints projected in one fixed
//! order (Gauss–Seidel), no threads. The same inputs give the same bits on every platform, so
//! `woven mesh drape` reproduces `meshes/drape.obj` byte for byte.
//!
//! The UVs are the rest-state coordinates of the particles, so the weave stays on the cloth as
//! it folds.

use glam::{Vec2, Vec3};

/// What the cloth falls onto.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Support {
    /// A unit sphere at the origin, the cloth centred above it.
    Sphere,
    /// A table whose top is y = 0 for x ≤ 0, |z| ≤ 0.8: the cloth hangs over its front edge
    /// (x = 0) and its two sides, and folds at the corners.
    Table,
}

/// The simulation's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Particles per side.
    pub res: u32,
    /// Side of the square cloth at rest.
    pub size: f32,
    pub support: Support,
    /// Fixed time steps, each `dt` long, split into `substeps` with `iterations` constraint
    /// passes each.
    pub steps: u32,
    pub dt: f32,
    pub substeps: u32,
    pub iterations: u32,
    /// Stiffness (0..1 per pass) of the stretch, shear and bending constraints.
    pub stretch: f32,
    pub shear: f32,
    pub bend: f32,
}

impl Settings {
    pub fn new(res: u32, support: Support) -> Settings {
        Settings {
            res,
            size: 3.0,
            support,
            steps: 360,
            dt: 1.0 / 120.0,
            substeps: 10,
            iterations: 1,
            stretch: 1.0,
            shear: 0.6,
            bend: 0.08,
        }
    }
}

const GRAVITY: f32 = -9.81;
const SPHERE_RADIUS: f32 = 1.0;
const GROUND: f32 = -1.0;
const TABLE_HALF_DEPTH: f32 = 0.8;
const TABLE_ROUND: f32 = 0.06;
/// Particles keep this far from a surface, so rendering shows no z-fighting.
const SKIN: f32 = 0.012;
/// Fraction of the tangential motion kept on contact (1 = frictionless).
const SLIDE: f32 = 0.35;
/// Velocity kept per substep (air drag).
const DAMPING: f32 = 0.9995;

#[derive(Clone, Copy)]
struct Link {
    a: u32,
    b: u32,
    rest: f32,
    stiffness: f32,
}

/// The result: positions, rest-state UVs and the triangles of the grid.
pub struct Cloth {
    pub positions: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub triangles: Vec<[u32; 3]>,
    /// Every stretch link as (a, b, rest length), for the strain test.
    pub edges: Vec<(u32, u32, f32)>,
}

/// Runs the simulation; `progress(step, steps)` is called once per step.
pub fn simulate(s: &Settings, mut progress: impl FnMut(u32, u32)) -> Cloth {
    let n = s.res.max(2);
    let idx = |i: u32, j: u32| j * n + i;
    // At rest: a flat square facing +y; u along +x, v along −z so that P_u × P_v = +y.
    let (x0, height) = match s.support {
        Support::Sphere => (-0.5 * s.size, SPHERE_RADIUS + 0.15),
        Support::Table => (-0.55 * s.size, 0.15),
    };
    let mut pos = Vec::with_capacity((n * n) as usize);
    let mut uvs = Vec::with_capacity(pos.capacity());
    for j in 0..n {
        for i in 0..n {
            let (u, v) = (i as f32 / (n - 1) as f32, j as f32 / (n - 1) as f32);
            pos.push(Vec3::new(x0 + u * s.size, height, 0.5 * s.size - v * s.size));
            uvs.push(Vec2::new(u, v));
        }
    }
    let mut links = Vec::new();
    let link = |links: &mut Vec<Link>, a: u32, b: u32, k: f32, pos: &[Vec3]| {
        links.push(Link {
            a,
            b,
            rest: (pos[a as usize] - pos[b as usize]).length(),
            stiffness: k,
        })
    };
    // Links between particles `step` apart along each grid axis: structural (1) and bending (2).
    let axis_links = |links: &mut Vec<Link>, step: u32, k: f32, pos: &[Vec3]| {
        for j in 0..n {
            for i in 0..n {
                if i + step < n {
                    link(links, idx(i, j), idx(i + step, j), k, pos);
                }
                if j + step < n {
                    link(links, idx(i, j), idx(i, j + step), k, pos);
                }
            }
        }
    };
    axis_links(&mut links, 1, s.stretch, &pos);
    let stretch_links = links.len();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            link(&mut links, idx(i, j), idx(i + 1, j + 1), s.shear, &pos);
            link(&mut links, idx(i + 1, j), idx(i, j + 1), s.shear, &pos);
        }
    }
    axis_links(&mut links, 2, s.bend, &pos);
    // A tiny deterministic tilt breaks the perfect symmetry so the folds choose a side.
    for (k, p) in pos.iter_mut().enumerate() {
        let (i, j) = (k as u32 % n, k as u32 / n);
        p.y += 0.002 * (i as f32 / n as f32) + 0.001 * (j as f32 / n as f32);
    }
    let mut prev = pos.clone();
    // Many small substeps with few constraint passes converge far better than one step with
    // many passes (Macklin et al. 2019, "Small steps in physics simulation").
    let h = s.dt / s.substeps as f32;
    let fall = Vec3::new(0.0, GRAVITY * h * h, 0.0);
    for step in 0..s.steps {
        for _ in 0..s.substeps {
            substep(s, &links, &mut pos, &mut prev, fall);
        }
        progress(step + 1, s.steps);
    }
    let mut triangles = Vec::with_capacity((2 * (n - 1) * (n - 1)) as usize);
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            // Split each cell along alternating diagonals, so folds have no preferred direction.
            let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
            if (i + j) % 2 == 0 {
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
            } else {
                triangles.push([a, b, d]);
                triangles.push([b, c, d]);
            }
        }
    }
    let edges = links[..stretch_links].iter().map(|l| (l.a, l.b, l.rest)).collect();
    Cloth {
        positions: pos,
        uvs,
        triangles,
        edges,
    }
}

/// One substep: Verlet prediction `x* = x + damping·(x − x_prev) + g·h²`, the constraint passes
/// in their fixed order with collisions after each, then friction on the particles in contact.
fn substep(s: &Settings, links: &[Link], pos: &mut [Vec3], prev: &mut [Vec3], fall: Vec3) {
    for (p, q) in pos.iter_mut().zip(prev.iter_mut()) {
        let v = (*p - *q) * DAMPING;
        *q = *p;
        *p += v + fall;
    }
    for _ in 0..s.iterations {
        for l in links {
            let (a, b) = (l.a as usize, l.b as usize);
            let d = pos[b] - pos[a];
            let len = d.length();
            if len > 1e-9 {
                let corr = d * (0.5 * l.stiffness * (len - l.rest) / len);
                pos[a] += corr;
                pos[b] -= corr;
            }
        }
        for p in pos.iter_mut() {
            collide(s.support, p);
        }
    }
    for (p, q) in pos.iter_mut().zip(prev.iter()) {
        if let Some(n) = collide(s.support, p) {
            friction(p, *q, n);
        }
    }
}

/// Pushes a particle out of the solid and above the ground. Returns the contact normal when it
/// touches (or is within the skin of) a surface.
#[inline]
fn collide(support: Support, p: &mut Vec3) -> Option<Vec3> {
    let mut normal = None;
    match support {
        Support::Sphere => {
            let r = SPHERE_RADIUS + SKIN;
            let len = p.length();
            if len <= r && len > 1e-9 {
                *p *= r / len;
                normal = Some(*p / r);
            }
        }
        Support::Table => {
            // The table is a box with rounded edges (radius TABLE_ROUND), from its top y = 0
            // down to the ground, x from far behind to its front edge at 0, |z| ≤ 0.8. Its
            // signed distance (rounded-box SDF) says how far to push and which way.
            let c = Vec3::new(-5.0, 0.5 * GROUND, 0.0);
            let b = Vec3::new(5.0, -0.5 * GROUND, TABLE_HALF_DEPTH) - Vec3::splat(TABLE_ROUND);
            let rel = *p - c;
            let q = rel.abs() - b;
            let outside = q.max(Vec3::ZERO);
            let dist = outside.length() + q.max_element().min(0.0) - TABLE_ROUND;
            if dist < SKIN {
                let n = if outside.length_squared() > 0.0 {
                    (outside * rel.signum()).normalize()
                } else if q.x >= q.y && q.x >= q.z {
                    Vec3::new(rel.x.signum(), 0.0, 0.0)
                } else if q.y >= q.z {
                    Vec3::new(0.0, rel.y.signum(), 0.0)
                } else {
                    Vec3::new(0.0, 0.0, rel.z.signum())
                };
                *p += n * (SKIN - dist);
                normal = Some(n);
            }
        }
    }
    if p.y <= GROUND + SKIN {
        p.y = GROUND + SKIN;
        normal = Some(Vec3::Y);
    }
    normal
}

/// Friction, once per step: of the motion along a contact surface only `SLIDE` is kept.
#[inline]
fn friction(p: &mut Vec3, prev: Vec3, n: Vec3) {
    let moved = *p - prev;
    let along = moved - n * n.dot(moved);
    *p -= along * (1.0 - SLIDE);
}
