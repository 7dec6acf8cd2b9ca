//! Homogeneous clipping (Sutherland–Hodgman) against the near and far planes, and against a
//! guard band in x and y.
//!
//! A triangle through the near plane is cut and its varyings re-interpolated, never dropped.
//! Inside the guard band x and y need no clipping: the pixel loops are scissored to the
//! viewport. The guard band exists only to keep snapped coordinates small enough that the i64
//! edge functions cannot overflow (see [`setup`](super::setup)).
//!
//! Watertightness across clipped shared edges: an intersection is always computed from the
//! inside vertex towards the outside one, so the two triangles that share an edge compute the
//! same point with the same operations, whatever their winding.

use super::vertex::ClipVertex;
use glam::Vec4;

/// A clip plane: a point is inside when `dot(plane, pos) ≥ 0`.
pub type Plane = Vec4;

/// Most vertices a triangle clipped by [`MAX_PLANES`] planes can have.
pub const MAX_POLY: usize = 3 + MAX_PLANES;
pub const MAX_PLANES: usize = 6;

/// The clip volume of a frame: near (`z ≥ 0`), far (`z ≤ w`) and the four guard-band planes
/// `|x| ≤ g_x·w`, `|y| ≤ g_y·w`.
#[derive(Clone, Copy, Debug)]
pub struct ClipVolume {
    pub planes: [Plane; MAX_PLANES],
}

impl ClipVolume {
    /// `guard_x`, `guard_y`: the guard band's half-extent in NDC units (> 1).
    pub fn new(guard_x: f32, guard_y: f32) -> Self {
        ClipVolume {
            planes: [
                Vec4::new(0.0, 0.0, 1.0, 0.0),
                Vec4::new(0.0, 0.0, -1.0, 1.0),
                Vec4::new(1.0, 0.0, 0.0, guard_x),
                Vec4::new(-1.0, 0.0, 0.0, guard_x),
                Vec4::new(0.0, 1.0, 0.0, guard_y),
                Vec4::new(0.0, -1.0, 0.0, guard_y),
            ],
        }
    }

    /// Bit `k` set: the point is outside plane `k` (six planes: the code fits a byte).
    #[inline]
    pub fn outcode(&self, p: Vec4) -> u8 {
        self.outcodes([p.x], [p.y], [p.z], [p.w])[0]
    }

    /// [`ClipVolume::outcode`] of `N` points in lanes (`x[i]`, `y[i]`, `z[i]`, `w[i]`), with
    /// no branch per plane: what setup runs over a frame's vertices, eight at a time.
    #[inline(always)]
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(d >= 0)` is meant: NaN is outside
    pub fn outcodes<const N: usize>(&self, x: [f32; N], y: [f32; N], z: [f32; N], w: [f32; N]) -> [u8; N] {
        let mut code = [0; N];
        for (k, pl) in self.planes.iter().enumerate() {
            for i in 0..N {
                // `Vec4::dot` as glam's scalar math computes it, in its order. `!(d >= 0)`
                // also classifies NaN as outside, so it can never reach setup.
                let d = (pl.x * x[i]) + (pl.y * y[i]) + (pl.z * z[i]) + (pl.w * w[i]);
                code[i] |= u8::from(!(d >= 0.0)) << k;
            }
        }
        code
    }
}

/// The result of clipping one triangle: a convex polygon of `len` vertices (0 if culled).
pub struct Polygon {
    pub verts: [ClipVertex; MAX_POLY],
    pub len: usize,
}

/// What clipping did to a triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Clipped {
    /// Entirely inside: draw it as it is.
    Inside,
    /// Entirely outside one plane: nothing to draw.
    Outside,
    /// Cut: draw the polygon (which may still be empty).
    Cut,
}

/// Classifies a triangle by the outcodes of its vertices.
#[inline]
pub fn classify(codes: [u8; 3]) -> Clipped {
    if codes[0] | codes[1] | codes[2] == 0 {
        Clipped::Inside
    } else if codes[0] & codes[1] & codes[2] != 0 {
        Clipped::Outside
    } else {
        Clipped::Cut
    }
}

/// Clips a triangle against every plane it crosses. `nvary` varyings are interpolated.
pub fn clip_triangle(vol: &ClipVolume, tri: [&ClipVertex; 3], crossed: u8, nvary: usize) -> Polygon {
    let mut a = Polygon {
        verts: [*tri[0]; MAX_POLY],
        len: 3,
    };
    a.verts[1] = *tri[1];
    a.verts[2] = *tri[2];
    let mut b = Polygon { verts: a.verts, len: 0 };
    for (k, plane) in vol.planes.iter().enumerate() {
        if crossed & (1 << k) == 0 {
            continue;
        }
        clip_polygon(&a, &mut b, *plane, nvary);
        std::mem::swap(&mut a, &mut b);
        if a.len < 3 {
            a.len = 0;
            break;
        }
    }
    a
}

/// One Sutherland–Hodgman pass of `src` against `plane` into `dst`.
fn clip_polygon(src: &Polygon, dst: &mut Polygon, plane: Plane, nvary: usize) {
    dst.len = 0;
    for i in 0..src.len {
        let cur = &src.verts[i];
        let next = &src.verts[(i + 1) % src.len];
        let dc = plane.dot(cur.pos);
        let dn = plane.dot(next.pos);
        let cur_in = dc >= 0.0;
        let next_in = dn >= 0.0;
        if cur_in {
            push(dst, *cur);
        }
        if cur_in != next_in {
            // From the inside vertex to the outside one, whichever comes first in this polygon.
            let (inside, outside, di, d_o) = if cur_in {
                (cur, next, dc, dn)
            } else {
                (next, cur, dn, dc)
            };
            push(dst, intersect(inside, outside, di, d_o, nvary));
        }
    }
}

#[inline]
fn push(dst: &mut Polygon, v: ClipVertex) {
    // A convex polygon gains at most one vertex per plane; MAX_POLY covers all planes.
    dst.verts[dst.len] = v;
    dst.len += 1;
}

/// The point where the segment from `a` (inside, distance `da ≥ 0`) to `b` (outside, `db < 0`)
/// meets the plane, with its varyings interpolated linearly in clip space.
#[inline]
fn intersect(a: &ClipVertex, b: &ClipVertex, da: f32, db: f32, nvary: usize) -> ClipVertex {
    let t = da / (da - db);
    let mut out = ClipVertex::new(a.pos + (b.pos - a.pos) * t);
    for k in 0..nvary {
        out.vary[k] = a.vary[k] + (b.vary[k] - a.vary[k]) * t;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32, z: f32, w: f32, a: f32) -> ClipVertex {
        let mut c = ClipVertex::new(Vec4::new(x, y, z, w));
        c.vary[0] = a;
        c
    }

    #[test]
    fn near_plane_cut_keeps_visible_part_and_interpolates() {
        let vol = ClipVolume::new(100.0, 100.0);
        // One vertex behind the near plane (z < 0).
        let (p, q, r) = (
            v(0.0, 0.0, 0.5, 1.0, 0.0),
            v(1.0, 0.0, 0.5, 1.0, 1.0),
            v(0.0, 1.0, -0.5, 1.0, 2.0),
        );
        let codes = [vol.outcode(p.pos), vol.outcode(q.pos), vol.outcode(r.pos)];
        assert_eq!(classify(codes), Clipped::Cut);
        let poly = clip_triangle(&vol, [&p, &q, &r], codes[0] | codes[1] | codes[2], 1);
        assert_eq!(poly.len, 4);
        for vert in &poly.verts[..poly.len] {
            assert!(vert.pos.z >= 0.0);
        }
        // The cut on edge p→r is halfway: z goes 0.5 → −0.5, so the varying is 1.0 there.
        assert!(
            poly.verts[..poly.len]
                .iter()
                .any(|v| v.pos.z == 0.0 && v.vary[0] == 1.0)
        );
    }

    #[test]
    fn shared_edge_cut_is_the_same_point_from_both_sides() {
        let vol = ClipVolume::new(100.0, 100.0);
        let a = v(0.3, 0.1, 0.7, 1.3, 0.25);
        let b = v(-0.2, 0.9, -0.4, 0.6, 0.75);
        let c1 = v(1.0, -1.0, 0.5, 1.0, 0.0);
        let c2 = v(-1.0, -1.0, 0.5, 1.0, 0.0);
        let codes = |x: &ClipVertex, y: &ClipVertex, z: &ClipVertex| {
            vol.outcode(x.pos) | vol.outcode(y.pos) | vol.outcode(z.pos)
        };
        let p1 = clip_triangle(&vol, [&a, &b, &c1], codes(&a, &b, &c1), 1);
        let p2 = clip_triangle(&vol, [&b, &a, &c2], codes(&b, &a, &c2), 1);
        let on_plane = |p: &Polygon| {
            p.verts[..p.len]
                .iter()
                .filter(|v| v.pos.z == 0.0)
                .map(|v| (v.pos, v.vary[0]))
                .collect::<Vec<_>>()
        };
        let (s1, s2) = (on_plane(&p1), on_plane(&p2));
        assert!(s1.iter().any(|x| s2.contains(x)), "{s1:?} vs {s2:?}");
    }

    #[test]
    fn nan_is_outside() {
        let vol = ClipVolume::new(2.0, 2.0);
        assert_ne!(vol.outcode(Vec4::new(f32::NAN, 0.0, 0.5, 1.0)), 0);
    }
}
