//! End-to-end properties of rendering real scenes: clipping, perspective-correct interpolation,
//! two-sided shading, the default scene.

use glam::{Vec3, Vec4};
use std::path::Path;
use woven::mesh::{Mesh, Vertex};
use woven::raster::{ClipVertex, Encoding, Fragment, RasterConfig, Shader};
use woven::render::{RenderOptions, render, run};
use woven::scene::Scene;
use woven::shade::{Mode, Uniforms};

fn scene(text: &str) -> Scene {
    Scene::parse(text, Path::new("test.toml")).unwrap()
}

#[test]
fn triangles_through_the_near_plane_are_clipped_not_dropped() {
    // The plane runs below and behind the eye: every row under the horizon must be covered,
    // down to the bottom edge of the frame, which only the clipped triangles reach.
    let s = scene(
        "mesh = 'builtin:plane'\nmode = 'overdraw'\nwidth = 96\nheight = 64\n\
         [camera]\neye = [0.0, 0.05, 0.9]\ntarget = [0.0, 0.05, -1.0]\nfov_y = 90.0\nnear = 0.05\nfar = 10.0\n",
    );
    // Two triangles spanning the whole square: both cross the near plane, so dropping them
    // instead of clipping would leave the frame empty.
    let mesh = woven::mesh::procedural::plane(1);
    let r = render(&s, &mesh, &RenderOptions::default()).unwrap();
    assert_eq!(r.stats.triangles_clipped, 2);
    let one = woven::color::encode_direct(woven::shade::debug::OVERDRAW_PALETTE[1].x);
    for y in 40..64 {
        for x in 0..96 {
            assert_eq!(
                r.image.get_pixel(x, y).0[0],
                one,
                "pixel ({x}, {y}) not covered exactly once"
            );
        }
    }
}

/// Writes the interpolated UV as a display value (red = u, green = v).
struct UvOut(Uniforms);

impl Shader for UvOut {
    type Vertex = Vertex;
    const VARYINGS: usize = 2;
    const ENCODING: Encoding = Encoding::Direct;
    fn vertex(&self, v: &Vertex) -> ClipVertex {
        let mut c = self.0.clip(v);
        c.vary[..2].copy_from_slice(&v.uv.to_array());
        c
    }
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        Vec3::new(f.get(0), f.get(1), 0.0)
    }
    fn clear_color(&self) -> Vec3 {
        Vec3::ZERO
    }
}

#[test]
fn interpolation_is_perspective_correct() {
    // A 2 × 2 plane (y = 0, u = (x+1)/2, v = (1−z)/2) seen at a grazing angle: affine
    // interpolation would be off by tens of percent of the UV range here.
    let s = scene(
        "mesh = 'builtin:plane'\nwidth = 128\nheight = 96\n\
         [camera]\neye = [0.2, 0.35, 1.6]\ntarget = [0.0, 0.0, -0.6]\nfov_y = 60.0\nnear = 0.1\nfar = 10.0\n",
    );
    let mesh = woven::mesh::procedural::plane(2);
    let cfg = RasterConfig {
        width: s.width,
        height: s.height,
        tile: 64,
        cull: s.cull,
    };
    let u = Uniforms::new(&s);
    let inv = u.view_proj.inverse();
    let img = run(&UvOut(u.clone()), &mesh, &cfg, &RenderOptions::default()).image;
    let mut checked = 0;
    for y in (0..96).step_by(5) {
        for x in (0..128).step_by(5) {
            // The ray through the pixel centre, intersected with y = 0.
            let ndc = |z: f32| {
                let p = inv * Vec4::new((x as f32 + 0.5) / 64.0 - 1.0, 1.0 - (y as f32 + 0.5) / 48.0, z, 1.0);
                p.truncate() / p.w
            };
            let (a, b) = (ndc(0.0), ndc(1.0));
            let t = a.y / (a.y - b.y);
            if !(0.0..=1.0).contains(&t) {
                continue;
            }
            let hit = a + (b - a) * t;
            let (uu, vv) = ((hit.x + 1.0) / 2.0, (1.0 - hit.z) / 2.0);
            if !(0.01..0.99).contains(&uu) || !(0.01..0.99).contains(&vv) {
                continue;
            }
            let px = img.get_pixel(x, y).0;
            let want = [uu, vv].map(|c| (c * 255.0 + 0.5) as i32);
            assert!(
                (px[0] as i32 - want[0]).abs() <= 1 && (px[1] as i32 - want[1]).abs() <= 1,
                "pixel ({x}, {y}): uv bytes {px:?}, analytic {want:?}"
            );
            checked += 1;
        }
    }
    assert!(checked > 150, "only {checked} samples landed on the plane");
}

#[test]
fn back_faces_are_lit_with_the_flipped_normal() {
    // From behind, the cloth shows its back: with two-sided shading it is lit, not black, and
    // the facing view marks it red.
    let base = "mesh = 'builtin:cloth'\nmode = 'phong'\nwidth = 64\nheight = 48\nambient = [0.0, 0.0, 0.0]\n\
                [camera]\neye = [0.0, 0.0, -3.0]\ntarget = [0.0, 0.0, 0.0]\n\
                [[lights]]\nkind = 'directional'\ndirection = [0.0, 0.0, 1.0]\n";
    let mesh = Mesh::load("builtin:cloth", Path::new(".")).unwrap();
    let mut s = scene(base);
    let lit = render(&s, &mesh, &RenderOptions::default()).unwrap().image;
    assert!(
        lit.get_pixel(32, 24).0[0] > 60,
        "back face centre is {:?}",
        lit.get_pixel(32, 24).0
    );
    s.mode = Mode::Facing;
    let facing = render(&s, &mesh, &RenderOptions::default()).unwrap().image;
    let p = facing.get_pixel(32, 24).0;
    assert!(p[0] > p[2], "back face should be red, got {p:?}");
    s.cull = woven::raster::Cull::Back;
    let culled = render(&s, &mesh, &RenderOptions::default()).unwrap();
    assert!(
        culled.stats.pixels_shaded * 10 < 64 * 48,
        "culling back faces leaves (almost) nothing"
    );
}

#[test]
fn default_scene_renders_and_fills_a_good_part_of_the_frame() {
    let s = Scene {
        width: 320,
        height: 180,
        ..Default::default()
    };
    let mesh = s.load_mesh().unwrap();
    let r = render(&s, &mesh, &RenderOptions::default()).unwrap();
    let frac = r.stats.pixels_shaded as f64 / (320.0 * 180.0);
    assert!(frac > 0.2 && frac < 0.95, "cloth covers {frac:.2} of the frame");
    assert!(r.stats.triangles_in == mesh.triangles.len() as u64);
}

#[test]
fn modes_that_need_uvs_refuse_a_mesh_without_them() {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("tri.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let mesh = Mesh::load(obj.to_str().unwrap(), Path::new(".")).unwrap();
    assert!(!mesh.has_uv);
    let mut s = Scene {
        mode: Mode::Uv,
        ..Default::default()
    };
    let e = render(&s, &mesh, &RenderOptions::default()).err().unwrap().to_string();
    assert!(
        e.contains("tri.obj") && e.contains("texture coordinates") && e.contains("uv"),
        "{e}"
    );
    s.mode = Mode::Phong;
    assert!(render(&s, &mesh, &RenderOptions::default()).is_ok());
}

/// `meshes/bench-one-light.toml` is the bench scene with the issue-6 scene's one point light:
/// the bench scene's point light alone, and every other key the bench scene's, so that timing
/// the two compares one light with two and nothing else.
#[test]
fn the_one_light_bench_scene_is_the_bench_scene_with_its_point_light_alone() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes");
    let bench = Scene::load(&root.join("bench.toml")).unwrap();
    let one = Scene::load(&root.join("bench-one-light.toml")).unwrap();
    let points: Vec<_> = bench
        .lights
        .iter()
        .filter(|l| matches!(l, woven::scene::Light::Point { .. }))
        .cloned()
        .collect();
    assert_eq!(bench.lights.len(), 2, "the bench scene has two lights");
    assert_eq!(one.lights, points, "the one light is the bench scene's point light");
    assert_eq!(
        Scene {
            lights: bench.lights.clone(),
            ..one
        },
        bench,
        "all else is the bench scene"
    );
}
