//! From a scene, a mesh and a mode to pixels: builds the mode's shader (the one `match` on the
//! mode per frame; everything below it is monomorphised) and runs the tiled pipeline or the
//! naive oracle in a thread pool of the requested size.

use crate::fabric::model::Model;
use crate::math::simd::Simd;
use crate::mesh::Mesh;
use crate::raster::{self, RasterConfig, Shader, Stats};
use crate::scene::Scene;
use crate::shade::blinn_phong::{Gouraud, Phong};
use crate::shade::debug::{Depth, Facing, Normals, Overdraw, Tangents, Uv};
use crate::shade::fabric::{self as fab, FabricShader};
use crate::shade::{Mode, Uniforms};
use crate::{Error, Result};
use std::time::Instant;

/// How to run a frame. None of these change the image.
#[derive(Clone, Copy, Debug)]
pub struct RenderOptions {
    /// Worker threads; 0 = one per core.
    pub threads: usize,
    /// Tile side in pixels.
    pub tile: u32,
    /// Use the naive reference rasterizer instead of the tiled one.
    pub naive: bool,
    /// The instruction set of the SIMD paths (shading lanes, visibility pass, sRGB encoder).
    pub simd: Simd,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            threads: 0,
            tile: crate::raster::DEFAULT_TILE,
            naive: false,
            simd: Simd::Auto,
        }
    }
}

/// A finished frame.
pub struct Rendered {
    pub image: image::RgbImage,
    pub stats: Stats,
    /// Wall time from the vertex stage to the finished 8-bit image.
    pub seconds: f64,
}

/// Most threads accepted by `--threads`.
pub const MAX_THREADS: usize = 256;

/// Renders `scene` (its mode, size and camera) with `mesh`.
pub fn render(scene: &Scene, mesh: &Mesh, opts: &RenderOptions) -> Result<Rendered> {
    let cfg = RasterConfig {
        width: scene.width,
        height: scene.height,
        tile: opts.tile,
        cull: scene.cull,
    };
    cfg.validate().map_err(|m| Error::invalid("render", m))?;
    if opts.threads > MAX_THREADS {
        return Err(Error::invalid(
            "--threads",
            format!("{} is more than {MAX_THREADS}", opts.threads),
        ));
    }
    if scene.mode.needs_uv() && !mesh.has_uv {
        return Err(Error::input(
            &mesh.name,
            format!("has no texture coordinates (vt), which mode `{}` needs", scene.mode),
        ));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| Error::invalid("--threads", e))?;
    let mut u = Uniforms::new(scene);
    u.isa = opts.simd.resolve().map_err(|m| Error::invalid("--simd", m))?;
    let m = (&scene.material).into();
    let model = Model::new(&scene.fabric);
    Ok(pool.install(|| match scene.mode {
        Mode::Gouraud => run(&Gouraud { u, m }, mesh, &cfg, opts),
        Mode::Phong => run(&Phong { u, m }, mesh, &cfg, opts),
        Mode::Aniso => run(&FabricShader::<{ fab::ANISO }> { u, model }, mesh, &cfg, opts),
        Mode::Fabric => run(&FabricShader::<{ fab::FULL }> { u, model }, mesh, &cfg, opts),
        Mode::Normals => run(&Normals { u }, mesh, &cfg, opts),
        Mode::Uv => run(&Uv { u }, mesh, &cfg, opts),
        Mode::Tangents => run(&Tangents { u }, mesh, &cfg, opts),
        Mode::Depth => run(&Depth { u }, mesh, &cfg, opts),
        Mode::Facing => run(&Facing { u }, mesh, &cfg, opts),
        Mode::Overdraw => run(&Overdraw { u }, mesh, &cfg, opts),
        Mode::Yarn => run(&FabricShader::<{ fab::YARN }> { u, model }, mesh, &cfg, opts),
        Mode::Sigma => run(&FabricShader::<{ fab::SIGMA }> { u, model }, mesh, &cfg, opts),
        Mode::Deform => run(&FabricShader::<{ fab::DEFORM }> { u, model }, mesh, &cfg, opts),
        Mode::Ao => run(&FabricShader::<{ fab::AO }> { u, model }, mesh, &cfg, opts),
    }))
}

/// Draws with any shader over mesh vertices (also the entry point for tests' own shaders).
pub fn run<S: Shader<Vertex = crate::mesh::Vertex>>(
    shader: &S,
    mesh: &Mesh,
    cfg: &RasterConfig,
    opts: &RenderOptions,
) -> Rendered {
    run_with(&mut raster::Pipeline::default(), shader, mesh, cfg, opts)
}

/// [`run`] with a [`raster::Pipeline`] that keeps its buffers from frame to frame.
pub fn run_with<S: Shader<Vertex = crate::mesh::Vertex>>(
    pipeline: &mut raster::Pipeline,
    shader: &S,
    mesh: &Mesh,
    cfg: &RasterConfig,
    opts: &RenderOptions,
) -> Rendered {
    let start = Instant::now();
    let (image, stats) = if opts.naive {
        raster::naive::draw(shader, &mesh.vertices, &mesh.triangles, cfg)
    } else {
        pipeline.draw(shader, &mesh.vertices, &mesh.triangles, cfg)
    };
    Rendered {
        image,
        stats,
        seconds: start.elapsed().as_secs_f64(),
    }
}
