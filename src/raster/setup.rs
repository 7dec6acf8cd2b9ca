//! Triangle setup in fixed point: snap to 1/256 pixel, integer edge functions with the top-left
//! fill rule, facing, culling and a pixel bounding box.
//!
//! Screen space has x to the right and y down, pixel `(x, y)` has its centre at
//! `(x + ½, y + ½)`. A snapped vertex is `round(256 · screen)`, an i64. For the edge `a → b` and
//! a point `p` (all in 1/256 px),
//!
//! ```text
//! E(p) = (a.y − b.y)·p.x + (b.x − a.x)·p.y + (a.x·b.y − a.y·b.x)     (= orient2d(a, b, p))
//! ```
//!
//! is exact in i64, so two triangles sharing an edge agree on which side of it every pixel centre
//! lies: rasterization is watertight by construction. After setup the vertices are ordered so
//! that the area `E_ab(c)` is positive, inside means `E ≥ 0` on all three edges, and a pixel
//! centre exactly on an edge belongs to the triangle only if the edge is a *top* edge (horizontal,
//! with the triangle below it) or a *left* edge. For a shared edge exactly one of its two
//! triangles sees it as top-left, so its pixels are drawn exactly once.
//!
//! Range: the guard band keeps |screen coordinate| ≤ 2^19 px, so snapped coordinates fit in 28
//! bits, edge coefficients in 29, the constant term in 58: no i64 overflow is possible.

use super::bin::{self as bins, Bins};
use super::clip::{self, ClipVolume, Clipped};
use super::vertex::ClipVertex;
use super::{Cull, MAX_VARYINGS, RasterConfig, Shader, Stats};
use rayon::prelude::*;

/// Half-extent of the guard band in pixels (see the module docs for why it bounds overflow).
pub const GUARD_BAND_PX: f32 = (1u32 << 19) as f32;

const SUB: f32 = (1u32 << super::SUBPIXEL_BITS) as f32;
const HALF: i64 = 1 << (super::SUBPIXEL_BITS - 1);

/// One edge function, pre-scaled so that it is evaluated at pixel centres with integer pixel
/// coordinates: `E(x, y) = a·x + b·y + c`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    pub a: i64,
    pub b: i64,
    pub c: i64,
    /// 0 for a top-left edge, −1 otherwise: inside ⇔ `E + bias ≥ 0`.
    pub bias: i64,
}

impl Edge {
    /// The edge `p → q` (snapped 1/256-px coordinates).
    fn new(p: [i64; 2], q: [i64; 2]) -> Edge {
        let a = p[1] - q[1];
        let b = q[0] - p[0];
        let c = p[0] * q[1] - p[1] * q[0];
        let top_left = a > 0 || (a == 0 && b > 0);
        let s = 1i64 << super::SUBPIXEL_BITS;
        Edge {
            a: a * s,
            b: b * s,
            c: c + HALF * a + HALF * b,
            bias: if top_left { 0 } else { -1 },
        }
    }

    /// The edge function at the centre of pixel `(x, y)`.
    #[inline(always)]
    pub fn at(&self, x: i32, y: i32) -> i64 {
        self.a * x as i64 + self.b * y as i64 + self.c
    }
}

/// A triangle ready to rasterize.
#[derive(Clone, Copy, Debug)]
pub struct Triangle {
    /// `edges[i]` is the edge opposite vertex `i`, so `edges[i](p) / area` is the barycentric
    /// weight of vertex `i` at `p` (in screen space).
    pub edges: [Edge; 3],
    /// Inclusive pixel bounding box, clipped to the viewport; never empty.
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
    /// Screen-space depth `z/w` of each vertex, in [0, 1].
    pub z: [f32; 3],
    /// `1/w` of each vertex, for perspective-correct interpolation.
    pub inv_w: [f32; 3],
    /// `1 / area` (area in 1/256-px units squared, as f32).
    pub inv_area: f32,
    /// Whether the triangle faces the viewer (counter-clockwise in NDC, as in OpenGL).
    pub front: bool,
    pub vary: [[f32; MAX_VARYINGS]; 3],
}

/// Clips and sets up every triangle into one list, in submission order (the naive oracle's
/// input). Chunks run in parallel and are concatenated in order, so the list is the same for
/// any thread count.
pub fn run<S: Shader>(clip: &[ClipVertex], triangles: &[[u32; 3]], cfg: &RasterConfig) -> (Vec<Triangle>, Stats) {
    let mut batches = Vec::new();
    let stats = run_binned::<S>(clip, triangles, cfg, &mut batches, false);
    let mut tris = Vec::new();
    for b in &batches {
        tris.extend_from_slice(&b.tris);
    }
    (tris, stats)
}

/// Triangles per parallel setup chunk.
const CHUNK: usize = 2048;

/// The set-up triangles of one chunk of the input, and (in the tiled pipeline) their bins.
#[derive(Default)]
pub struct Batch {
    pub tris: Vec<Triangle>,
    pub bins: Bins,
}

/// Clips, sets up and (with `bin`) bins every triangle, one [`Batch`] per chunk of `CHUNK`
/// input triangles, in parallel. The batches are kept from frame to frame, so that a steady
/// stream of frames allocates nothing here, and nothing is concatenated: the tiles read the
/// batches in order.
pub fn run_binned<S: Shader>(
    clip: &[ClipVertex],
    triangles: &[[u32; 3]],
    cfg: &RasterConfig,
    batches: &mut Vec<Batch>,
    bin: bool,
) -> Stats {
    let vol = clip_volume(cfg);
    batches.resize_with(triangles.len().div_ceil(CHUNK), Batch::default);
    triangles
        .par_chunks(CHUNK)
        .zip(batches.par_iter_mut())
        .map(|(chunk, out)| {
            out.tris.clear();
            let mut stats = Stats::default();
            for t in chunk {
                let v = [&clip[t[0] as usize], &clip[t[1] as usize], &clip[t[2] as usize]];
                stats.triangles_in += 1;
                clip_and_setup(&vol, v, S::VARYINGS, cfg, &mut out.tris, &mut stats);
            }
            if bin {
                bins::bin_into(&out.tris, cfg, &mut out.bins);
            }
            stats
        })
        .reduce(Stats::default, |mut a, b| {
            a += b;
            a
        })
}

/// The clip volume of a frame: near, far, and a guard band of [`GUARD_BAND_PX`].
pub fn clip_volume(cfg: &RasterConfig) -> ClipVolume {
    let gx = GUARD_BAND_PX / (cfg.width as f32 * 0.5) - 1.0;
    let gy = GUARD_BAND_PX / (cfg.height as f32 * 0.5) - 1.0;
    ClipVolume::new(gx, gy)
}

/// Clips one triangle and appends the set-up pieces to `out`.
pub fn clip_and_setup(
    vol: &ClipVolume,
    v: [&ClipVertex; 3],
    nvary: usize,
    cfg: &RasterConfig,
    out: &mut Vec<Triangle>,
    stats: &mut Stats,
) {
    let codes = [vol.outcode(v[0].pos), vol.outcode(v[1].pos), vol.outcode(v[2].pos)];
    match clip::classify(codes) {
        Clipped::Inside => {
            if let Some(t) = setup(v, cfg) {
                out.push(t);
                stats.triangles_drawn += 1;
            }
        }
        Clipped::Outside => {}
        Clipped::Cut => {
            stats.triangles_clipped += 1;
            let poly = clip::clip_triangle(vol, v, codes[0] | codes[1] | codes[2], nvary);
            for i in 1..poly.len.saturating_sub(1) {
                let piece = [&poly.verts[0], &poly.verts[i], &poly.verts[i + 1]];
                if let Some(t) = setup(piece, cfg) {
                    out.push(t);
                    stats.triangles_drawn += 1;
                }
            }
        }
    }
}

/// `x.round() as i64` (half away from zero) without the libm call `f32::round` is on
/// baseline x86-64: below 2^23 the fraction `x − trunc(x)` is exact (Sterbenz), above it every
/// float is an integer already. The guard band keeps snapped coordinates below 2^28.
#[inline(always)]
fn round_to_i64(x: f32) -> i64 {
    let i = x as i64;
    if x.abs() >= 8_388_608.0 {
        return i;
    }
    let frac = x - i as f32;
    i + (frac >= 0.5) as i64 - (frac <= -0.5) as i64
}

/// Snaps a clip-space vertex: (fixed-point x, y), z/w, 1/w.
#[inline]
fn snap(v: &ClipVertex, half_w: f32, half_h: f32) -> ([i64; 2], f32, f32) {
    let inv_w = 1.0 / v.pos.w;
    let sx = v.pos.x * inv_w * half_w + half_w;
    let sy = half_h - v.pos.y * inv_w * half_h;
    let p = [round_to_i64(sx * SUB), round_to_i64(sy * SUB)];
    (p, v.pos.z * inv_w, inv_w)
}

/// Sets up one triangle that lies inside the clip volume. `None` if it has zero area, is culled,
/// or covers no pixel centre of the viewport.
pub fn setup(v: [&ClipVertex; 3], cfg: &RasterConfig) -> Option<Triangle> {
    let (half_w, half_h) = (cfg.width as f32 * 0.5, cfg.height as f32 * 0.5);
    let s = [
        snap(v[0], half_w, half_h),
        snap(v[1], half_w, half_h),
        snap(v[2], half_w, half_h),
    ];
    let (p0, p1, p2) = (s[0].0, s[1].0, s[2].0);
    let area = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
    if area == 0 {
        return None;
    }
    // y points down on screen, so counter-clockwise in NDC is a negative screen area.
    let front = area < 0;
    match cfg.cull {
        Cull::Back if !front => return None,
        Cull::Front if front => return None,
        _ => {}
    }
    // Order the vertices so that the area is positive.
    let order = if area > 0 { [0, 1, 2] } else { [0, 2, 1] };
    let p = order.map(|i| s[i].0);
    let lo_x = p[0][0].min(p[1][0]).min(p[2][0]);
    let hi_x = p[0][0].max(p[1][0]).max(p[2][0]);
    let lo_y = p[0][1].min(p[1][1]).min(p[2][1]);
    let hi_y = p[0][1].max(p[1][1]).max(p[2][1]);
    // Pixels whose centres 256·x + 128 lie inside [lo, hi].
    let first = |lo: i64| -((HALF - lo).div_euclid(1 << super::SUBPIXEL_BITS));
    let last = |hi: i64| (hi - HALF).div_euclid(1 << super::SUBPIXEL_BITS);
    let x0 = first(lo_x).max(0);
    let y0 = first(lo_y).max(0);
    let x1 = last(hi_x).min(cfg.width as i64 - 1);
    let y1 = last(hi_y).min(cfg.height as i64 - 1);
    if x0 > x1 || y0 > y1 {
        return None;
    }
    Some(Triangle {
        edges: [Edge::new(p[1], p[2]), Edge::new(p[2], p[0]), Edge::new(p[0], p[1])],
        x0: x0 as i32,
        y0: y0 as i32,
        x1: x1 as i32,
        y1: y1 as i32,
        z: order.map(|i| s[i].1),
        inv_w: order.map(|i| s[i].2),
        inv_area: 1.0 / area.abs() as f32,
        front,
        vary: order.map(|i| v[i].vary),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_to_i64_is_std_round() {
        let mut rng = crate::math::xorshift::XorShift32(0x2545_f491);
        for _ in 0..1_000_000 {
            let s = rng.bits();
            // Finite floats within the guard band's range, and every one near a half.
            let x = f32::from_bits(s);
            if x.is_finite() && x.abs() < 2.0e9 {
                assert_eq!(round_to_i64(x), x.round() as i64, "{x:e}");
            }
            let h = (s % 100_000) as f32 - 50_000.5;
            for y in [h, f32::from_bits(h.to_bits() + 1), f32::from_bits(h.to_bits() - 1)] {
                assert_eq!(round_to_i64(y), y.round() as i64, "{y:e}");
            }
        }
    }

    #[test]
    fn top_left_classification() {
        // Positive-area triangle (0,0) → (1,0) → (0,1) in y-down screen space: v0→v1 is its top
        // edge, v2→v0 its left edge, v1→v2 its bottom-right edge.
        let (a, b, c) = ([0, 0], [256, 0], [0, 256]);
        assert_eq!(Edge::new(a, b).bias, 0);
        assert_eq!(Edge::new(c, a).bias, 0);
        assert_eq!(Edge::new(b, c).bias, -1);
        // Reversed edges (as the neighbouring triangle sees them) flip the rule.
        assert_eq!(Edge::new(b, a).bias, -1);
        assert_eq!(Edge::new(a, c).bias, -1);
        assert_eq!(Edge::new(c, b).bias, 0);
    }

    #[test]
    fn edge_at_pixel_centre_matches_orient2d() {
        let (p, q) = ([300, 700], [2000, -50]);
        let e = Edge::new(p, q);
        for (x, y) in [(0, 0), (3, 9), (-4, 2), (17, 1)] {
            let c = [x as i64 * 256 + 128, y as i64 * 256 + 128];
            let orient = (q[0] - p[0]) * (c[1] - p[1]) - (q[1] - p[1]) * (c[0] - p[0]);
            assert_eq!(e.at(x, y), orient);
        }
    }
}
