//! Properties of the rasterizer itself, with test shaders whose vertices are given directly in
//! pixel coordinates (on the 1/256 sub-pixel grid, in power-of-two frames, so that the float
//! path snaps them exactly and the tests can compute the expected coverage in integers).

use glam::{Vec3, Vec4};
use proptest::prelude::*;
use woven::math::simd::Isa;
use woven::raster::{self, Blend, ClipVertex, Color, Cull, Encoding, Fragment, RasterConfig, Shader};

/// A vertex at pixel position (x, y) with one varying.
#[derive(Clone, Copy)]
struct Px {
    x: f32,
    y: f32,
    id: f32,
}

fn px(x: f32, y: f32) -> Px {
    pid(x, y, 0.0)
}

/// A vertex carrying a triangle id as its varying.
fn pid(x: f32, y: f32, id: f32) -> Px {
    Px { x, y, id }
}

/// Counts fragments per pixel (additive, no depth test); the red byte is the count.
struct Count {
    w: f32,
    h: f32,
}

impl Shader for Count {
    type Vertex = Px;
    const VARYINGS: usize = 1;
    const DEPTH_TEST: bool = false;
    const BLEND: Blend = Blend::Add;
    const ENCODING: Encoding = Encoding::Direct;
    fn vertex(&self, v: &Px) -> ClipVertex {
        let mut c = ClipVertex::new(Vec4::new(2.0 * v.x / self.w - 1.0, 1.0 - 2.0 * v.y / self.h, 0.5, 1.0));
        c.vary[0] = v.id;
        c
    }
    fn fragment(&self, _f: &Fragment<'_>) -> Vec3 {
        Vec3::new(1.0 / 255.0, 0.0, 0.0)
    }
    fn clear_color(&self) -> Vec3 {
        Vec3::ZERO
    }
}

/// Writes the triangle's `id` varying (constant per triangle) as the red byte.
struct Id(Count);

impl Shader for Id {
    type Vertex = Px;
    const VARYINGS: usize = 1;
    const DEPTH_TEST: bool = false;
    const ENCODING: Encoding = Encoding::Direct;
    fn vertex(&self, v: &Px) -> ClipVertex {
        self.0.vertex(v)
    }
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        Vec3::new(f.get(0) / 255.0, 0.0, 0.0)
    }
    fn clear_color(&self) -> Vec3 {
        Vec3::ZERO
    }
}

/// Depth-tested ids: the vertex's id is its depth too (nearer for larger ids), and the red
/// byte. `DEFERRED` picks the tiles' deferred path (visibility pass, then shading).
struct Nearest<const DEFERRED: bool>(Count);

impl<const D: bool> Shader for Nearest<D> {
    type Vertex = Px;
    const VARYINGS: usize = 1;
    const DEFERRED: bool = D;
    const ENCODING: Encoding = Encoding::Direct;
    fn vertex(&self, v: &Px) -> ClipVertex {
        let mut c = self.0.vertex(v);
        c.pos.z = 0.9 - v.id / 16.0;
        c
    }
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        Vec3::new(f.get(0) / 255.0, 0.0, 0.0)
    }
    fn clear_color(&self) -> Vec3 {
        Vec3::ZERO
    }
}

/// [`Nearest`] drawn deferred in a chosen instruction set, with a depth that varies across
/// each triangle (a hash of the vertex), so that the visibility pass's interpolated depths
/// decide which triangle each pixel shows.
struct Sloped {
    count: Count,
    isa: Isa,
}

impl Shader for Sloped {
    type Vertex = Px;
    const VARYINGS: usize = 1;
    const DEFERRED: bool = true;
    const ENCODING: Encoding = Encoding::Direct;
    fn vertex(&self, v: &Px) -> ClipVertex {
        let mut c = self.count.vertex(v);
        c.pos.z = ((v.x * 0.123 + v.y * 0.077 + v.id * 0.31).fract() - 0.5) * 1.6;
        c
    }
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        Vec3::new(f.get(0) / 255.0, 0.0, 0.0)
    }
    fn clear_color(&self) -> Vec3 {
        Vec3::ZERO
    }
    fn isa(&self) -> Isa {
        self.isa
    }
}

/// Drawn forward with a colour the rasterizer knows ([`Shader::COLOR`]): three varyings that
/// vary across each triangle, in perspective (each vertex its own `w`), as they are
/// (`CONSTANT` false), or one constant colour. The resolve shows every bit of the float colour:
/// each channel's byte is the XOR of its bits' four bytes, which a flipped bit always changes.
struct Tinted<const CONSTANT: bool> {
    count: Count,
    isa: Isa,
}

impl<const CONSTANT: bool> Shader for Tinted<CONSTANT> {
    type Vertex = Px;
    const VARYINGS: usize = 3;
    const ENCODING: Encoding = Encoding::Direct;
    const COLOR: Color = if CONSTANT {
        Color::Constant(Vec3::new(0.3, 0.6, 0.9))
    } else {
        Color::Varyings
    };
    fn vertex(&self, v: &Px) -> ClipVertex {
        let mut c = self.count.vertex(v);
        let h = (v.x * 0.123 + v.y * 0.077 + v.id * 0.31).fract();
        c.pos.z = (h - 0.5) * 1.6;
        c.pos *= 0.5 + 3.0 * (v.x * 0.031 + v.id * 0.17).fract();
        c.vary[..3].copy_from_slice(&[v.id / 80.0, h, (v.y * 0.013).fract()]);
        c
    }
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        if CONSTANT { Vec3::new(0.3, 0.6, 0.9) } else { f.vec3(0) }
    }
    fn resolve(&self, c: Vec3) -> Vec3 {
        let fold = |v: f32| {
            let b = v.to_bits();
            (b ^ b >> 8 ^ b >> 16 ^ b >> 24) as u8 as f32 / 255.0
        };
        Vec3::new(fold(c.x), fold(c.y), fold(c.z))
    }
    fn clear_color(&self) -> Vec3 {
        Vec3::ZERO
    }
    fn isa(&self) -> Isa {
        self.isa
    }
}

fn cfg(w: u32, h: u32, tile: u32) -> RasterConfig {
    RasterConfig {
        width: w,
        height: h,
        tile,
        cull: Cull::None,
    }
}

/// Coverage counts from the tiled rasterizer, checked against the naive one.
fn counts(verts: &[Px], tris: &[[u32; 3]], w: u32, h: u32, tile: u32) -> Vec<u8> {
    let s = Count {
        w: w as f32,
        h: h as f32,
    };
    let (img, _) = raster::draw(&s, verts, tris, &cfg(w, h, tile));
    let (naive, _) = raster::naive::draw(&s, verts, tris, &cfg(w, h, tile));
    assert_eq!(img, naive, "tiled and naive coverage differ");
    img.pixels().map(|p| p.0[0]).collect()
}

fn snap(v: f32) -> f32 {
    (v * 256.0).round() / 256.0
}

/// Signed area test in 1/256 px integers: is the pixel centre strictly inside the convex
/// polygon `poly` (counter-clockwise on screen, y down), strictly outside, or on its boundary?
fn classify(poly: &[(i64, i64)], x: u32, y: u32) -> std::cmp::Ordering {
    let (cx, cy) = (x as i64 * 256 + 128, y as i64 * 256 + 128);
    let mut min = i64::MAX;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let e = (b.0 - a.0) * (cy - a.1) - (b.1 - a.1) * (cx - a.0);
        min = min.min(e.signum());
    }
    0.cmp(&min).reverse()
}

fn fixed(p: &Px) -> (i64, i64) {
    ((p.x * 256.0) as i64, (p.y * 256.0) as i64)
}

/// Pixels strictly inside must be covered once, strictly outside never, on the rim at most once.
fn assert_exactly_once(c: &[u8], w: u32, h: u32, outline: &[(i64, i64)]) {
    for y in 0..h {
        for x in 0..w {
            let n = c[(y * w + x) as usize];
            match classify(outline, x, y) {
                std::cmp::Ordering::Greater => assert_eq!(n, 1, "pixel ({x}, {y}) inside drawn {n} times"),
                std::cmp::Ordering::Less => assert_eq!(n, 0, "pixel ({x}, {y}) outside drawn {n} times"),
                std::cmp::Ordering::Equal => assert!(n <= 1, "rim pixel ({x}, {y}) drawn {n} times"),
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// A jittered triangulated grid covers every pixel inside its outline exactly once.
    #[test]
    fn grid_is_watertight(
        // Half-pixel offsets put whole grid lines through pixel centres, where the fill rule decides.
        ox in prop_oneof![Just(0.5f32), 0.0f32..1.0], oy in prop_oneof![Just(0.5f32), 0.0f32..1.0],
        n in prop::sample::select(vec![2usize, 4, 5, 8, 10]),
        // Below 0.25 of a cell no triangle can fold over (each stays positively oriented).
        jitter in prop::collection::vec(prop_oneof![Just((0.0f32, 0.0f32)), (-0.2f32..0.2, -0.2f32..0.2)], 100),
        flip in any::<bool>(),
        tile in prop::sample::select(vec![8u32, 16, 64]),
    ) {
        let (w, h) = (64u32, 64u32);
        let cell = 50.0 / n as f32;
        let mut verts = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let inner = i > 0 && j > 0 && i < n && j < n;
                let (jx, jy) = if inner { jitter[(j * 11 + i) % 100] } else { (0.0, 0.0) };
                verts.push(px(snap(6.0 + ox + (i as f32 + jx) * cell), snap(6.0 + oy + (j as f32 + jy) * cell)));
            }
        }
        let at = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        let mut tris = Vec::new();
        for j in 0..n {
            for i in 0..n {
                // Alternate the diagonal, and sometimes the winding, so both orientations occur.
                let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                let pair = if (i + j) % 2 == 0 { [[a, b, c], [a, c, d]] } else { [[a, b, d], [b, c, d]] };
                for t in pair {
                    tris.push(if flip { [t[0], t[2], t[1]] } else { t });
                }
            }
        }
        let c = counts(&verts, &tris, w, h, tile);
        let outline = [fixed(&verts[at(0, 0) as usize]), fixed(&verts[at(n, 0) as usize]), fixed(&verts[at(n, n) as usize]), fixed(&verts[at(0, n) as usize])];
        assert_exactly_once(&c, w, h, &outline);
    }

    /// A fan of many thin triangles around one vertex covers its convex outline exactly once.
    #[test]
    fn fan_is_watertight(
        cx in 20.0f32..44.0, cy in 20.0f32..44.0,
        spokes in 8usize..200,
        phase in 0.0f32..6.3,
        tile in prop::sample::select(vec![8u32, 32, 128]),
    ) {
        let (w, h) = (64u32, 64u32);
        let mut verts = vec![px(snap(cx), snap(cy))];
        for k in 0..spokes {
            let a = phase + k as f32 * std::f32::consts::TAU / spokes as f32;
            verts.push(px(snap(32.0 + 28.0 * a.cos()), snap(32.0 + 28.0 * a.sin())));
        }
        let tris: Vec<[u32; 3]> = (0..spokes as u32).map(|k| [0, 1 + k, 1 + (k + 1) % spokes as u32]).collect();
        let c = counts(&verts, &tris, w, h, tile);
        let mut outline: Vec<(i64, i64)> = verts[1..].iter().map(fixed).collect();
        // Rounding can make the snapped rim non-convex at a vertex: fall back to checking only
        // that nothing is drawn twice.
        let convex = (0..outline.len()).all(|i| {
            let (a, b, c) = (outline[i], outline[(i + 1) % outline.len()], outline[(i + 2) % outline.len()]);
            (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0) > 0
        });
        if convex {
            assert_exactly_once(&c, w, h, &outline);
        } else {
            outline.clear();
            prop_assert!(c.iter().all(|&n| n <= 1));
        }
    }
}

#[test]
fn shared_horizontal_edge_through_pixel_centres_belongs_to_the_lower_triangle() {
    // Edge y = 8.5 passes exactly through the centres of row 8. The upper quad has id 1, the
    // lower id 2 (with its own copies of the two shared vertices, so the ids do not blend).
    let v = [
        pid(2.0, 2.0, 1.0),
        pid(14.0, 2.0, 1.0),
        pid(14.0, 8.5, 1.0),
        pid(2.0, 8.5, 1.0),
        pid(2.0, 14.0, 2.0),
        pid(14.0, 14.0, 2.0),
        pid(14.0, 8.5, 2.0),
        pid(2.0, 8.5, 2.0),
    ];
    let tris = [[0, 3, 2], [0, 2, 1], [7, 4, 5], [7, 5, 6]];
    let c = counts(&v, &tris, 16, 16, 8);
    let s = Id(Count { w: 16.0, h: 16.0 });
    let (img, _) = raster::draw(&s, &v, &tris, &cfg(16, 16, 8));
    for x in 2..14 {
        assert_eq!(c[8 * 16 + x], 1, "edge pixel ({x}, 8) drawn {} times", c[8 * 16 + x]);
        // The shared edge is the top edge of the lower triangle: its pixels are the lower's.
        assert_eq!(img.get_pixel(x as u32, 8).0[0], 2);
        assert_eq!(img.get_pixel(x as u32, 7).0[0], 1);
    }
}

#[test]
fn shared_vertical_edge_through_pixel_centres_belongs_to_the_right_triangle() {
    // Edge x = 8.5 passes through the centres of column 8; it is the left edge of the right quad.
    let v = [
        pid(2.0, 2.0, 1.0),
        pid(8.5, 2.0, 1.0),
        pid(8.5, 14.0, 1.0),
        pid(2.0, 14.0, 1.0),
        pid(8.5, 2.0, 2.0),
        pid(14.0, 2.0, 2.0),
        pid(14.0, 14.0, 2.0),
        pid(8.5, 14.0, 2.0),
    ];
    let tris = [[0, 3, 2], [0, 2, 1], [4, 7, 6], [4, 6, 5]];
    let c = counts(&v, &tris, 16, 16, 8);
    let (img, _) = raster::draw(&Id(Count { w: 16.0, h: 16.0 }), &v, &tris, &cfg(16, 16, 8));
    for y in 2..14u32 {
        assert_eq!(c[(y * 16 + 8) as usize], 1);
        assert_eq!(img.get_pixel(8, y).0[0], 2, "pixel (8, {y})");
        assert_eq!(img.get_pixel(7, y).0[0], 1);
    }
}

#[test]
fn a_lone_triangle_keeps_its_top_left_pixels_and_drops_its_bottom_right_ones() {
    // Right triangle with legs on pixel-centre lines: top edge y = 2.5, left edge x = 2.5,
    // hypotenuse from (10.5, 2.5) to (2.5, 10.5).
    let v = [px(2.5, 2.5), px(10.5, 2.5), px(2.5, 10.5)];
    let c = counts(&v, &[[0, 2, 1]], 16, 16, 8);
    assert_eq!(c[2 * 16 + 2], 1, "top-left corner pixel is on a top and a left edge");
    assert_eq!(c[2 * 16 + 9], 1, "on the top edge");
    assert_eq!(c[9 * 16 + 2], 1, "on the left edge");
    assert_eq!(c[2 * 16 + 10], 0, "on the hypotenuse (bottom-right): not drawn");
    assert_eq!(c[6 * 16 + 6], 0, "on the hypotenuse (bottom-right): not drawn");
    assert_eq!(c[5 * 16 + 6], 1, "just inside the hypotenuse");
}

#[test]
fn odd_frame_sizes_and_every_tile_size_agree_with_the_oracle() {
    let v = [px(-3.0, 1.0), px(40.7, 5.3), px(12.1, 36.9), px(36.9, 36.9)];
    let tris = [[0, 2, 1], [1, 2, 3]];
    let reference = counts(&v, &tris, 37, 35, 8);
    for tile in [10, 16, 34, 64] {
        assert_eq!(counts(&v, &tris, 37, 35, tile), reference, "tile {tile}");
    }
}

/// The depth-tested paths at an odd frame size, where quads hang over the right and bottom
/// edges of the frame: forward and deferred tiles, every tile size, equal to the oracle.
#[test]
fn odd_frame_sizes_keep_the_depth_test_of_the_oracle() {
    let (w, h) = (37, 35);
    // Three overlapping triangles, drawn far to near and then near to far, each reaching past
    // the frame's right and bottom edges.
    let mut v = Vec::new();
    for (id, dx) in [1.0, 3.0, 2.0, 5.0, 4.0].into_iter().zip([0.0, 6.0, 3.0, -5.0, 9.0]) {
        v.extend([
            pid(dx - 2.0, 3.0, id),
            pid(dx + 60.0, 8.0, id),
            pid(dx + 20.0, 60.0, id),
        ]);
    }
    let tris: Vec<[u32; 3]> = (0..5).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    let count = || Count {
        w: w as f32,
        h: h as f32,
    };
    let (reference, _) = raster::naive::draw(&Nearest::<false>(count()), &v, &tris, &cfg(w, h, 8));
    let seen: std::collections::BTreeSet<u8> = reference.pixels().map(|p| p.0[0]).collect();
    assert_eq!(
        seen,
        [0, 1, 2, 3, 4, 5].into(),
        "every id shows somewhere, and the background"
    );
    let corner = |img: &image::RgbImage| img.get_pixel(w - 1, h - 1).0[0];
    assert_ne!(corner(&reference), 0, "the frame's last pixel is covered");
    for tile in [8, 10, 16, 34, 64] {
        let (forward, _) = raster::draw(&Nearest::<false>(count()), &v, &tris, &cfg(w, h, tile));
        let (deferred, _) = raster::draw(&Nearest::<true>(count()), &v, &tris, &cfg(w, h, tile));
        assert_eq!(forward, reference, "forward, tile {tile}");
        assert_eq!(deferred, reference, "deferred, tile {tile}");
    }
}

/// 80 triangles around random points of a `w` × `h` frame (xorshift from `seed`), their
/// vertices up to 3, 12, 40 or 3000 pixels away in turn, each carrying its number (1..=80) as
/// its id.
fn scattered(w: u32, h: u32, mut seed: u32) -> (Vec<Px>, Vec<[u32; 3]>) {
    let mut next = |range: f32| {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        (seed as f32 / u32::MAX as f32) * range
    };
    let mut v = Vec::new();
    for t in 0..80 {
        let id = (t + 1) as f32;
        let reach = [3.0, 12.0, 40.0, 3000.0][t % 4];
        let (cx, cy) = (next(w as f32), next(h as f32));
        for _ in 0..3 {
            v.push(pid(
                snap(cx + next(2.0 * reach) - reach),
                snap(cy + next(2.0 * reach) - reach),
                id,
            ));
        }
    }
    (v, (0..80).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect())
}

/// Overlapping triangles of every size at random depths, some reaching far past the frame
/// (walks whose edge values need `i64`): the visibility pass in AVX2 4×2 blocks, where the CPU
/// has AVX2, and in quads give the oracle's image, at an odd frame size and every tile size.
#[test]
fn visibility_blocks_and_quads_agree_with_the_oracle() {
    let (w, h) = (53, 45);
    let (v, tris) = scattered(w, h, 0x2545_f491);
    let shader = |isa| Sloped {
        count: Count {
            w: w as f32,
            h: h as f32,
        },
        isa,
    };
    let (reference, _) = raster::naive::draw(&shader(Isa::BASELINE), &v, &tris, &cfg(w, h, 8));
    let shown: std::collections::BTreeSet<u8> = reference.pixels().map(|p| p.0[0]).collect();
    assert!(shown.len() > 30, "{} ids show", shown.len());
    for isa in [Isa::BASELINE, Isa::detect()] {
        for tile in [8, 10, 16, 34, 64] {
            let (img, _) = raster::draw(&shader(isa), &v, &tris, &cfg(w, h, tile));
            assert!(img == reference, "{}, tile {tile}", isa.name());
        }
    }
}

/// The same triangles as [`visibility_blocks_and_quads_agree_with_the_oracle`], drawn
/// forward with colours the rasterizer writes itself: in AVX2 4×2 blocks where the CPU has
/// AVX2 (interpolated in eight lanes, stored with masks), in quads through the shader
/// otherwise, and one fragment at a time by the oracle, every bit of every colour the same.
#[test]
fn forward_colour_blocks_and_quads_agree_with_the_oracle() {
    let (w, h) = (53, 45);
    let (v, tris) = scattered(w, h, 0x9e37_79b9);
    let count = || Count {
        w: w as f32,
        h: h as f32,
    };
    let varyings = |isa| Tinted::<false> { count: count(), isa };
    let constant = |isa| Tinted::<true> { count: count(), isa };
    let reference = raster::naive::draw(&varyings(Isa::BASELINE), &v, &tris, &cfg(w, h, 8)).0;
    let plain = raster::naive::draw(&constant(Isa::BASELINE), &v, &tris, &cfg(w, h, 8)).0;
    let shown: std::collections::BTreeSet<[u8; 3]> = reference.pixels().map(|p| p.0).collect();
    assert!(shown.len() > 500, "{} colours show", shown.len());
    let covered = plain.pixels().filter(|p| p.0 != [0; 3]).count();
    assert!(covered > (w * h / 2) as usize, "{covered} pixels covered");
    for isa in [Isa::BASELINE, Isa::detect()] {
        for tile in [8, 10, 16, 34, 64] {
            let (img, _) = raster::draw(&varyings(isa), &v, &tris, &cfg(w, h, tile));
            assert!(img == reference, "varyings, {}, tile {tile}", isa.name());
            let (img, _) = raster::draw(&constant(isa), &v, &tris, &cfg(w, h, tile));
            assert!(img == plain, "constant, {}, tile {tile}", isa.name());
        }
    }
}

#[test]
fn facing_and_culling() {
    // Counter-clockwise on screen with y down is clockwise in NDC: a back face.
    let cw_ndc = [px(2.0, 2.0), px(2.0, 12.0), px(12.0, 2.0)];
    let s = Count { w: 16.0, h: 16.0 };
    let drawn = |cull, tri: [u32; 3]| {
        raster::draw(&s, &cw_ndc, &[tri], &RasterConfig { cull, ..cfg(16, 16, 8) })
            .1
            .triangles_drawn
    };
    // [0, 1, 2] goes down then right on screen: counter-clockwise in NDC (y up): front.
    assert_eq!(drawn(Cull::Back, [0, 1, 2]), 1);
    assert_eq!(drawn(Cull::Front, [0, 1, 2]), 0);
    assert_eq!(drawn(Cull::Back, [0, 2, 1]), 0);
    assert_eq!(drawn(Cull::Front, [0, 2, 1]), 1);
    assert_eq!(drawn(Cull::None, [0, 2, 1]), 1);
}

#[test]
fn a_reused_pipeline_draws_what_a_fresh_one_draws() {
    // Alternate frame sizes, tile sizes and meshes through one Pipeline: its kept buffers
    // (clip vertices, triangle chunks, tile lists, tile buffers, the recycled image) must never
    // leak into the next frame.
    let big: Vec<Px> = (0..40)
        .map(|k| px(snap(3.0 + (k * 7 % 50) as f32), snap(2.0 + (k * 13 % 45) as f32)))
        .collect();
    let big_tris: Vec<[u32; 3]> = (0..38u32).map(|k| [k, k + 1, k + 2]).collect();
    let small = [px(1.0, 1.0), px(30.5, 4.0), px(9.0, 28.25)];
    let mut p = raster::Pipeline::default();
    for round in 0..3 {
        for (verts, tris, w, h, tile) in [
            (&big[..], &big_tris[..], 64u32, 48u32, 16u32),
            (&small[..], &[[0, 1, 2]][..], 32, 32, 8),
        ] {
            let s = Count {
                w: w as f32,
                h: h as f32,
            };
            let (fresh, fs) = raster::draw(&s, verts, tris, &cfg(w, h, tile));
            for again in 0..2 {
                let (reused, rs) = p.draw(&s, verts, tris, &cfg(w, h, tile));
                assert_eq!(fresh, reused, "round {round}, {w}x{h}, frame {again}");
                assert_eq!(fs, rs);
                p.recycle(reused);
            }
        }
    }
}
