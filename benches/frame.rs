//! Criterion benches: whole frames per mode (in `auto`'s instruction set, in the baseline
//! one, and the fabric modes in AVX2 where `auto` is AVX-512), each mode's shading kernel
//! over a fixed batch of fragments (and of pixels in lanes, as the deferred tiles hand them
//! over), the shading pass's gather of a frame's visible pixels into those lanes, the
//! raster-only frame, and the stages before shading (vertex, clip + setup, binning) and the
//! sRGB encoder, so that any change shows its cost.
//! `woven bench` is the product-level benchmark (Table 1); these are for looking at one piece.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use woven::bench::Unshaded;
use woven::fabric::model::Model;
use woven::math::lanes::V3;
use woven::math::simd::{Isa, Simd};
use woven::mesh::Mesh;
use woven::raster::fragment::Quad;
use woven::raster::tile::BATCH;
use woven::raster::{self, ClipVertex, Fragment, MAX_VARYINGS, Pixels, RasterConfig, Shader};
use woven::render::{RenderOptions, run, run_with};
use woven::scene::Scene;
use woven::shade::Uniforms;
use woven::shade::blinn_phong::{Gouraud, Phong};
use woven::shade::fabric::{ANISO, FULL, FabricShader};

const BENCH_SCENE: &str = include_str!("../meshes/bench.toml");

fn scene() -> (Scene, Mesh, RasterConfig) {
    let s = Scene::parse(BENCH_SCENE, std::path::Path::new("meshes/bench.toml")).unwrap();
    let mesh = s.load_mesh().unwrap();
    let cfg = RasterConfig {
        width: s.width,
        height: s.height,
        tile: woven::raster::DEFAULT_TILE,
        cull: s.cull,
    };
    (s, mesh, cfg)
}

fn frame<S: Shader<Vertex = woven::mesh::Vertex>>(
    c: &mut Criterion,
    name: &str,
    shader: &S,
    mesh: &Mesh,
    cfg: &RasterConfig,
) {
    let opts = RenderOptions::default();
    // One pipeline for every iteration, its image handed back, as `woven bench` keeps its
    // own: a new one per frame made the first frame's growth of every list and buffer
    // (`realloc`, `memmove`: 6–10 M instructions of a frame) part of each.
    let mut pipeline = raster::Pipeline::default();
    c.bench_function(name, |b| {
        b.iter(|| {
            let r = run_with(&mut pipeline, shader, mesh, cfg, &opts);
            let shaded = r.stats.pixels_shaded;
            pipeline.recycle(r.image);
            black_box(shaded)
        })
    });
}

fn frames(c: &mut Criterion) {
    let (s, mesh, cfg) = scene();
    let u = Uniforms::new(&s);
    let m = (&s.material).into();
    let model = Model::new(&s.fabric);
    frame(c, "frame/gouraud", &Gouraud { u: u.clone(), m }, &mesh, &cfg);
    frame(c, "frame/phong", &Phong { u: u.clone(), m }, &mesh, &cfg);
    frame(
        c,
        "frame/aniso",
        &FabricShader::<ANISO> {
            u: u.clone(),
            model: model.clone(),
        },
        &mesh,
        &cfg,
    );
    frame(
        c,
        "frame/fabric",
        &FabricShader::<FULL> { u: u.clone(), model },
        &mesh,
        &cfg,
    );
    frame(c, "frame/raster-only", &Unshaded { u: u.clone() }, &mesh, &cfg);
    // Where `auto` is the AVX-512 set (`math::simd`), the fabric modes again in AVX2: what the
    // AVX-512 copies gain, frame for frame.
    if u.isa.avx512() {
        let avx2 = Uniforms {
            isa: Simd::Avx2.resolve().unwrap(),
            ..u.clone()
        };
        let model = Model::new(&s.fabric);
        frame(
            c,
            "frame-avx2/aniso",
            &FabricShader::<ANISO> {
                u: avx2.clone(),
                model: model.clone(),
            },
            &mesh,
            &cfg,
        );
        frame(
            c,
            "frame-avx2/fabric",
            &FabricShader::<FULL> { u: avx2, model },
            &mesh,
            &cfg,
        );
    }
    // The same frames in the baseline instruction set: what the AVX2 paths (the shading
    // lanes, the visibility pass's 4×2 blocks, the sRGB encoder) gain, frame for frame.
    let base = Uniforms {
        isa: Isa::BASELINE,
        ..u
    };
    frame(
        c,
        "frame-baseline/gouraud",
        &Gouraud { u: base.clone(), m },
        &mesh,
        &cfg,
    );
    frame(c, "frame-baseline/phong", &Phong { u: base.clone(), m }, &mesh, &cfg);
    let model = Model::new(&s.fabric);
    frame(
        c,
        "frame-baseline/aniso",
        &FabricShader::<ANISO> {
            u: base.clone(),
            model: model.clone(),
        },
        &mesh,
        &cfg,
    );
    frame(
        c,
        "frame-baseline/fabric",
        &FabricShader::<FULL> { u: base, model },
        &mesh,
        &cfg,
    );
}

/// 4096 quads of varyings taken from real vertices of the mesh (interpolated halfway between
/// neighbours): the fragment kernel alone, no rasterization. `kernel16k/` shades them lane by
/// lane (`Shader::fragment`, the scalar reference), `quad16k/` four lanes at a time
/// (`Shader::fragments`, what the deferred tiles call: SIMD lanes for phong and the fabric).
fn kernel<S: Shader<Vertex = woven::mesh::Vertex>>(c: &mut Criterion, name: &str, shader: &S, mesh: &Mesh) {
    let outs: Vec<ClipVertex> = mesh
        .vertices
        .iter()
        .step_by(3)
        .take(4097)
        .map(|v| shader.vertex(v))
        .collect();
    let quads: Vec<Quad> = outs
        .windows(2)
        .map(|w| {
            let mut q = [[0.0; MAX_VARYINGS]; 4];
            for (l, lane) in q.iter_mut().enumerate() {
                let t = l as f32 / 4.0;
                for (k, v) in lane.iter_mut().enumerate() {
                    *v = w[0].vary[k] + (w[1].vary[k] - w[0].vary[k]) * t;
                }
            }
            Quad::from_lanes(q)
        })
        .collect();
    c.bench_function(&format!("kernel16k/{name}"), |b| {
        b.iter(|| {
            let mut acc = glam::Vec3::ZERO;
            for q in &quads {
                for l in 0..4 {
                    acc += shader.fragment(&Fragment::new(q, l, 0, 0, 0.5, true));
                }
            }
            black_box(acc)
        })
    });
    c.bench_function(&format!("quad16k/{name}"), |b| {
        b.iter(|| {
            let mut acc = glam::Vec3::ZERO;
            for q in &quads {
                let f: [Fragment<'_>; 4] = core::array::from_fn(|l| Fragment::new(q, l, 0, 0, 0.5, true));
                for c in shader.fragments(&f, 0b1111) {
                    acc += c;
                }
            }
            black_box(acc)
        })
    });
    // The deferred tiles' batches as they now come, in lanes (`Shader::pixels`): the same
    // pixels as `batch16k`, each with its quad partners' values.
    let batches: Vec<Pixels<BATCH>> = quads
        .chunks_exact(BATCH / 4)
        .map(|q| {
            let mut p = Pixels::new();
            for i in 0..BATCH {
                let l = i % 4;
                p.set_lane(i, &q[i / 4], l, ((l & 1) as i32, (l >> 1) as i32), 0.5, true);
            }
            p
        })
        .collect();
    c.bench_function(&format!("pixels16k/{name}"), |b| {
        b.iter(|| {
            let mut acc = glam::Vec3::ZERO;
            let mut c = V3::splat(glam::Vec3::ZERO);
            for p in &batches {
                shader.pixels(p, u32::MAX >> (32 - BATCH), &mut c);
                for i in 0..BATCH {
                    acc += c.lane(i);
                }
            }
            black_box(acc)
        })
    });
    // The deferred tiles' batches: `tile::BATCH` fragments of a quarter as many quads per call.
    c.bench_function(&format!("batch16k/{name}"), |b| {
        b.iter(|| {
            let mut acc = glam::Vec3::ZERO;
            for q in quads.chunks_exact(BATCH / 4) {
                let f: [Fragment<'_>; BATCH] =
                    core::array::from_fn(|k| Fragment::new(&q[k / 4], k % 4, 0, 0, 0.5, true));
                for c in shader.fragments(&f, u32::MAX >> (32 - BATCH)) {
                    acc += c;
                }
            }
            black_box(acc)
        })
    });
}

/// The kernels in each instruction set this machine has (`math::simd`): `…/baseline` and
/// `…/avx2`.
fn kernels(c: &mut Criterion) {
    let (s, mesh, _) = scene();
    for simd in Simd::available() {
        let mut u = Uniforms::new(&s);
        u.isa = simd.resolve().unwrap();
        let set = simd.name();
        let m = (&s.material).into();
        let model = Model::new(&s.fabric);
        kernel(c, &format!("gouraud/{set}"), &Gouraud { u: u.clone(), m }, &mesh);
        kernel(c, &format!("phong/{set}"), &Phong { u: u.clone(), m }, &mesh);
        kernel(
            c,
            &format!("aniso/{set}"),
            &FabricShader::<ANISO> {
                u: u.clone(),
                model: model.clone(),
            },
            &mesh,
        );
        kernel(c, &format!("fabric/{set}"), &FabricShader::<FULL> { u, model }, &mesh);
    }
}

/// The shading pass's gather ([`raster::gather`]) over the bench scene's visible pixels, in
/// each instruction set this machine has: `gather/{mode}/{set}`. Each pixel takes the last
/// triangle that covers it (a visibility buffer in submission order, without the depth test),
/// and the pixels go in row order, `tile::BATCH` at a time, as the deferred tiles hand them
/// over.
fn gathers(c: &mut Criterion) {
    let (s, mesh, cfg) = scene();
    let u = Uniforms::new(&s);
    let m = (&s.material).into();
    gather(c, "phong", &Phong { u: u.clone(), m }, &mesh, &cfg);
    let fabric = FabricShader::<FULL> {
        u,
        model: Model::new(&s.fabric),
    };
    gather(c, "fabric", &fabric, &mesh, &cfg);
}

fn gather<S: Shader<Vertex = woven::mesh::Vertex>>(
    c: &mut Criterion,
    name: &str,
    shader: &S,
    mesh: &Mesh,
    cfg: &RasterConfig,
) {
    use woven::raster::fragment::pixel_edges;
    let clip = raster::vertex::run(shader, &mesh.vertices);
    let (batch, _) = raster::setup::run::<S>(&clip, &mesh.triangles, cfg);
    let w = cfg.width as usize;
    let mut owner = vec![usize::MAX; w * cfg.height as usize];
    for (t, tri) in batch.tris.iter().enumerate() {
        for y in tri.y0..=tri.y1 {
            for x in tri.x0..=tri.x1 {
                let e = pixel_edges(tri, x, y);
                if (0..3).all(|j| e[j] + i64::from(tri.bias[j]) >= 0) {
                    owner[y as usize * w + x as usize] = t;
                }
            }
        }
    }
    // (triangle, x, y, narrow): the visibility pass's block walk certifies narrow pixels.
    let pixels: Vec<(usize, i32, i32, bool)> = (0..owner.len())
        .filter(|&i| owner[i] != usize::MAX)
        .map(|i| {
            let (t, x, y) = (owner[i], (i % w) as i32, (i / w) as i32);
            (t, x, y, raster::gather::is_narrow(&batch.tris[t], x, y))
        })
        .collect();
    let table: Vec<raster::gather::Source<'_>> = (0..batch.tris.len())
        .map(|t| (&batch.tris[t], batch.vary_of(t)))
        .collect();
    for simd in Simd::available() {
        let isa = simd.resolve().unwrap();
        c.bench_function(&format!("gather/{name}/{}", simd.name()), |b| {
            b.iter(|| {
                let mut p = Pixels::<BATCH>::new();
                let mut acc = 0.0;
                // Checks every entry once; the lanes past a short chunk keep the last one's.
                let mut src = raster::gather::Sources::<BATCH>::new(&table);
                for chunk in pixels.chunks(BATCH) {
                    for (i, &(t, x, y, narrow)) in chunk.iter().enumerate() {
                        (p.x[i], p.y[i]) = (x, y);
                        let flag = if narrow { raster::gather::NARROW } else { 0 };
                        src.set(i, t as u32 | flag);
                    }
                    raster::gather::fill::<S, BATCH>(isa, &src, chunk.len(), &mut p);
                    acc += p.vary[0][0] + p.depth[chunk.len() - 1];
                }
                black_box(acc)
            })
        });
    }
}

fn front_end(c: &mut Criterion) {
    let (s, mesh, cfg) = scene();
    let shader = Phong {
        u: Uniforms::new(&s),
        m: (&s.material).into(),
    };
    let clip = raster::vertex::run(&shader, &mesh.vertices);
    let (batch, _) = raster::setup::run::<Phong>(&clip, &mesh.triangles, &cfg);
    c.bench_function("stage/vertex", |b| {
        b.iter(|| black_box(raster::vertex::run(&shader, &mesh.vertices).len()))
    });
    // As a frame runs it: into the batches and snaps kept from the last frame, unbinned.
    // `setup::run`, the oracle's, allocates and concatenates its batch on every call.
    fn clip_setup<S: Shader<Vertex = woven::mesh::Vertex>>(
        c: &mut Criterion,
        name: &str,
        shader: &S,
        mesh: &Mesh,
        cfg: &RasterConfig,
    ) {
        let clip = raster::vertex::run(shader, &mesh.vertices);
        let (mut batches, mut verts) = (Vec::new(), raster::setup::Vertices::default());
        c.bench_function(&format!("stage/clip_setup/{name}"), |b| {
            b.iter(|| {
                let stats = raster::setup::run_binned::<S>(
                    &clip,
                    &mesh.triangles,
                    cfg,
                    &mut batches,
                    &mut verts,
                    false,
                    shader.isa(),
                );
                black_box(stats.triangles_drawn)
            })
        });
    }
    clip_setup(c, "phong", &shader, &mesh, &cfg);
    let gouraud = Gouraud {
        u: Uniforms::new(&s),
        m: (&s.material).into(),
    };
    clip_setup(c, "gouraud", &gouraud, &mesh, &cfg);
    c.bench_function("stage/bin", |b| {
        b.iter(|| black_box(raster::bin::bin(&batch.tris, &cfg).lists.len()))
    });
}

/// `pow` over 16k shading-like inputs (bases in [½, 1), exponents 1–128): libm's `powf`, the
/// same bits from `math::pow` (one lane) and from `pow_lanes` over 4 and 8 lanes; then over
/// 16 lanes, aniso's lobe exponent on bases with normal powers and on bases with subnormal ones.
fn pow(c: &mut Criterion) {
    use woven::math::pow::pow_lanes;
    // 16k values spread over `[lo, lo + width)` by the golden ratio's fractions.
    let spread = |lo: f32, width: f32| -> Vec<f32> {
        (0..16384)
            .map(|i| lo + (i as f32 * 0.618_034).fract() * width)
            .collect()
    };
    let x = spread(0.5, 0.5);
    let y: Vec<f32> = (0..16384)
        .map(|i| 1.0 + (i as f32 * 0.414_213_56).fract() * 127.0)
        .collect();
    c.bench_function("pow16k/libm", |b| {
        b.iter(|| x.iter().zip(&y).map(|(&x, &y)| libm::powf(x, y)).sum::<f32>())
    });
    c.bench_function("pow16k/lanes1", |b| {
        b.iter(|| x.iter().zip(&y).map(|(&x, &y)| woven::math::pow(x, y)).sum::<f32>())
    });
    fn lanes<const N: usize>(x: &[f32], y: &[f32]) -> f32 {
        x.chunks_exact(N)
            .zip(y.chunks_exact(N))
            .map(|(x, y)| {
                pow_lanes::<N>(x.try_into().unwrap(), y.try_into().unwrap())
                    .iter()
                    .sum::<f32>()
            })
            .sum()
    }
    c.bench_function("pow16k/lanes4", |b| b.iter(|| lanes::<4>(&x, &y)));
    c.bench_function("pow16k/lanes8", |b| b.iter(|| lanes::<8>(&x, &y)));
    // aniso's lobe: bases whose 100th power is normal, and bases whose 100th power is
    // subnormal or underflows from just below 2^−149, where libm's last step multiplies into
    // the subnormal range. A core that takes a microcode assist for such products (the Intel
    // Xeon of `docs/speed.md`'s twentieth pass) runs the second ~2.4× slower.
    let (normal, tiny) = (spread(0.45, 0.5), spread(0.30, 0.12));
    let hundred = vec![100.0f32; 16384];
    c.bench_function("pow16k/lanes16/normal", |b| b.iter(|| lanes::<16>(&normal, &hundred)));
    c.bench_function("pow16k/lanes16/subnormal", |b| b.iter(|| lanes::<16>(&tiny, &hundred)));
    // `pow` compiled in AVX2 over 16 lanes (how the shaders called it until the twenty-third
    // pass) and over 32 (their batch, how they call it now): two and four registers of each
    // value, so two and four independent chains a statement.
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
        fn arrays<const N: usize>(x: &[f32], y: &[f32], out: &mut [f32]) {
            for ((x, y), o) in x.chunks_exact(N).zip(y.chunks_exact(N)).zip(out.chunks_exact_mut(N)) {
                o.copy_from_slice(&woven::math::pow::pow_lanes_inline::<N>(
                    x.try_into().unwrap(),
                    y.try_into().unwrap(),
                ));
            }
        }
        let mut out = vec![0.0f32; 16384];
        // SAFETY (both): the CPU has AVX2, checked above.
        c.bench_function("pow16k/avx2/arrays16", |b| {
            b.iter(|| unsafe { arrays::<16>(&normal, &hundred, black_box(&mut out)) })
        });
        c.bench_function("pow16k/avx2/arrays32", |b| {
            b.iter(|| unsafe { arrays::<32>(&normal, &hundred, black_box(&mut out)) })
        });
    }
}

/// The sRGB encoder over the linear colours of the fabric frame of the bench scene (each
/// byte decoded back, so that the values fall where the frame's do, background included),
/// in every instruction set this machine has.
fn encode(c: &mut Criterion) {
    let (s, mesh, cfg) = scene();
    let shader = FabricShader::<FULL> {
        u: Uniforms::new(&s),
        model: Model::new(&s.fabric),
    };
    let image = run(&shader, &mesh, &cfg, &RenderOptions::default()).image;
    let linear: Vec<f32> = image
        .as_raw()
        .iter()
        .map(|&b| woven::color::decode_channel(b))
        .collect();
    let mut out = vec![0u8; linear.len()];
    for simd in Simd::available() {
        let isa = simd.resolve().unwrap();
        c.bench_function(&format!("encode/frame/{}", simd.name()), |b| {
            b.iter(|| {
                woven::color::encode_slice(isa, black_box(&linear), &mut out);
                black_box(out[out.len() / 2])
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = frames, kernels, gathers, front_end, pow, encode
}
criterion_main!(benches);
