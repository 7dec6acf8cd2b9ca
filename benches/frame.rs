//! Criterion benches of whole frames and of the stages before shading, so that a change to the
//! rasterizer shows its cost. `cargo bench` runs them; `woven bench` (the Table 1 reproduction)
//! is the product-level benchmark.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use woven::mesh::Mesh;
use woven::raster::{self, RasterConfig};
use woven::render::{RenderOptions, render};
use woven::scene::Scene;
use woven::shade::blinn_phong::Phong;
use woven::shade::{Mode, Uniforms};

fn scene() -> (Scene, Mesh) {
    let s = Scene::default();
    let mesh = Mesh::load(&s.mesh, Path::new(".")).unwrap();
    (s, mesh)
}

fn frames(c: &mut Criterion) {
    let (mut s, mesh) = scene();
    let mut g = c.benchmark_group("frame_1280x720");
    g.sample_size(30);
    for mode in [Mode::Gouraud, Mode::Phong, Mode::Normals, Mode::Overdraw] {
        s.mode = mode;
        g.bench_function(mode.name(), |b| {
            b.iter(|| black_box(render(&s, &mesh, &RenderOptions::default()).unwrap().stats))
        });
    }
    g.finish();
}

fn front_end(c: &mut Criterion) {
    let (s, mesh) = scene();
    let shader = Phong {
        u: Uniforms::new(&s),
        m: (&s.material).into(),
    };
    let cfg = RasterConfig {
        width: s.width,
        height: s.height,
        tile: 64,
        cull: s.cull,
    };
    let clip = raster::vertex::run(&shader, &mesh.vertices);
    let (tris, _) = raster::setup::run::<Phong>(&clip, &mesh.triangles, &cfg);
    let mut g = c.benchmark_group("front_end");
    g.bench_function("vertex", |b| {
        b.iter(|| black_box(raster::vertex::run(&shader, &mesh.vertices).len()))
    });
    g.bench_function("clip_setup", |b| {
        b.iter(|| black_box(raster::setup::run::<Phong>(&clip, &mesh.triangles, &cfg).0.len()))
    });
    g.bench_function("bin", |b| {
        b.iter(|| black_box(raster::bin::bin(&tris, &cfg).lists.len()))
    });
    g.finish();
}

criterion_group!(benches, frames, front_end);
criterion_main!(benches);
