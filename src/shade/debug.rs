//! Debug views: what the pipeline hands a shader, made visible. Their colours are display
//! values ([`Encoding::Direct`]), so a byte in the PNG reads back as the value it shows
//! (e.g. a normal component `n = byte/255 · 2 − 1`).

use super::{Uniforms, facing_normal};
use crate::math;
use crate::mesh::Vertex;
use crate::raster::{Blend, ClipVertex, Encoding, Fragment, Shader};
use glam::Vec3;

/// The background of the debug views: a neutral dark grey, distinct from every view's colours.
const DEBUG_BACKGROUND: Vec3 = Vec3::new(0.08, 0.08, 0.08);

#[inline]
fn as_display(v: Vec3) -> Vec3 {
    v * 0.5 + Vec3::splat(0.5)
}

/// `N · ½ + ½` of the shading normal (flipped towards the viewer on back faces), world space.
pub struct Normals {
    pub u: Uniforms,
}

impl Shader for Normals {
    type Vertex = Vertex;
    const VARYINGS: usize = 3;
    const ENCODING: Encoding = Encoding::Direct;

    fn vertex(&self, v: &Vertex) -> ClipVertex {
        let mut out = self.u.clip(v);
        out.vary[..3].copy_from_slice(&v.normal.to_array());
        out
    }
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        as_display(facing_normal(f.vec3(0), f.front))
    }
    fn clear_color(&self) -> Vec3 {
        DEBUG_BACKGROUND
    }
}

/// An 8 × 8 checker over UV ∈ [0, 1]², red growing with u and green with v, so that both the
/// perspective correctness (straight checker lines) and the orientation of the UVs show.
pub struct Uv {
    pub u: Uniforms,
}

/// The colour of the `uv` view at `(u, v)`; public so tests can compare against it.
pub fn uv_checker(u: f32, v: f32) -> Vec3 {
    let cells = 8.0;
    let odd = ((u * cells).floor() + (v * cells).floor()) as i64 & 1 == 1;
    let base = Vec3::new(0.15 + 0.85 * u.clamp(0.0, 1.0), 0.15 + 0.85 * v.clamp(0.0, 1.0), 0.55);
    if odd { base * 0.35 } else { base }
}

impl Shader for Uv {
    type Vertex = Vertex;
    const VARYINGS: usize = 2;
    const ENCODING: Encoding = Encoding::Direct;

    fn vertex(&self, v: &Vertex) -> ClipVertex {
        let mut out = self.u.clip(v);
        out.vary[..2].copy_from_slice(&v.uv.to_array());
        out
    }
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        let t = f.vec2(0);
        uv_checker(t.x, t.y)
    }
    fn clear_color(&self) -> Vec3 {
        DEBUG_BACKGROUND
    }
}

/// `T · ½ + ½` of the MikkTSpace tangent (the weft direction of a fabric), world space.
/// Where the UVs are mirrored (handedness −1) the colour is darkened by half.
pub struct Tangents {
    pub u: Uniforms,
}

impl Shader for Tangents {
    type Vertex = Vertex;
    const VARYINGS: usize = 4;
    const ENCODING: Encoding = Encoding::Direct;

    fn vertex(&self, v: &Vertex) -> ClipVertex {
        let mut out = self.u.clip(v);
        out.vary[..4].copy_from_slice(&v.tangent.to_array());
        out
    }
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        let t = f.vec4(0);
        let c = as_display(t.truncate().normalize_or_zero());
        if t.w < 0.0 { c * 0.5 } else { c }
    }
    fn clear_color(&self) -> Vec3 {
        DEBUG_BACKGROUND
    }
}

/// Eye-space depth `d` (clip `w`), shown as `1 − t` with `t = ln(d/near) / ln(far/near)`: white at
/// the near plane, black at the far plane, equal steps for equal depth ratios, and a dark contour
/// every 1/64 of `t` so that shape reads even where the grey barely changes.
pub struct Depth {
    pub u: Uniforms,
}

impl Shader for Depth {
    type Vertex = Vertex;
    const VARYINGS: usize = 1;
    const ENCODING: Encoding = Encoding::Direct;

    fn vertex(&self, v: &Vertex) -> ClipVertex {
        let mut out = self.u.clip(v);
        out.vary[0] = out.pos.w;
        out
    }
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        let t = (math::ln(f.get(0) / self.u.near) / math::ln(self.u.far / self.u.near)).clamp(0.0, 1.0);
        let band = t * 64.0 - (t * 64.0).floor();
        let contour = if band < 0.12 { 0.6 } else { 1.0 };
        Vec3::splat((1.0 - t) * contour)
    }
    fn clear_color(&self) -> Vec3 {
        DEBUG_BACKGROUND
    }
}

/// Front faces blue, back faces red, shaded by `|N·V|` so the shape still reads.
pub struct Facing {
    pub u: Uniforms,
}

pub const FRONT_COLOR: Vec3 = Vec3::new(0.25, 0.5, 1.0);
pub const BACK_COLOR: Vec3 = Vec3::new(1.0, 0.35, 0.2);

impl Shader for Facing {
    type Vertex = Vertex;
    const VARYINGS: usize = 6;
    const ENCODING: Encoding = Encoding::Direct;

    fn vertex(&self, v: &Vertex) -> ClipVertex {
        let mut out = self.u.clip(v);
        out.vary[..3].copy_from_slice(&v.position.to_array());
        out.vary[3..6].copy_from_slice(&v.normal.to_array());
        out
    }
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        let n = f.vec3(3).normalize_or_zero();
        let v = (self.u.eye - f.vec3(0)).normalize_or_zero();
        let k = 0.3 + 0.7 * n.dot(v).abs();
        if f.front { FRONT_COLOR * k } else { BACK_COLOR * k }
    }
    fn clear_color(&self) -> Vec3 {
        DEBUG_BACKGROUND
    }
}

/// Counts the fragments each pixel receives, without a depth test, and shows the count with a
/// discrete palette ([`OVERDRAW_PALETTE`]): a watertight mesh seen edge-free shows one colour.
pub struct Overdraw {
    pub u: Uniforms,
}

/// Colours for 0, 1, 2, 3, 4 and ≥ 5 fragments.
pub const OVERDRAW_PALETTE: [Vec3; 6] = [
    DEBUG_BACKGROUND,
    Vec3::new(0.15, 0.35, 0.85),
    Vec3::new(0.2, 0.75, 0.3),
    Vec3::new(0.95, 0.85, 0.2),
    Vec3::new(0.95, 0.5, 0.1),
    Vec3::new(0.9, 0.1, 0.1),
];

/// The palette index of a count (what the `overdraw` view shows for `n` fragments).
pub fn overdraw_color(n: f32) -> Vec3 {
    OVERDRAW_PALETTE[(n.max(0.0) as usize).min(OVERDRAW_PALETTE.len() - 1)]
}

impl Shader for Overdraw {
    type Vertex = Vertex;
    const VARYINGS: usize = 0;
    const DEPTH_TEST: bool = false;
    const BLEND: Blend = Blend::Add;
    const ENCODING: Encoding = Encoding::Direct;

    fn vertex(&self, v: &Vertex) -> ClipVertex {
        self.u.clip(v)
    }
    fn fragment(&self, _f: &Fragment<'_>) -> Vec3 {
        Vec3::X
    }
    fn clear_color(&self) -> Vec3 {
        Vec3::ZERO
    }
    fn resolve(&self, c: Vec3) -> Vec3 {
        overdraw_color(c.x)
    }
}
