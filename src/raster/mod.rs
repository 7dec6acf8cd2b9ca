//! A sort-middle, tile-based triangle rasterizer that is exact before it is fast.
//!
//! ```text
//! vertices → vertex stage (Shader::vertex)      vertex.rs
//!          → homogeneous clipping               clip.rs
//!          → fixed-point triangle setup         setup.rs  } fused, one chunk of triangles
//!          → binning into tiles                 bin.rs    } per task, in parallel
//!          → tiles in parallel, 2×2 quads       tile.rs   (naive.rs: the oracle, one bbox loop)
//!            (hidden triangles skipped:          occlude.rs)
//!            (deferred: visibility in 4×2 blocks  block.rs,
//!             visible pixels gathered into lanes gather.rs)
//!          → depth test, interpolation, shade   fragment.rs
//!          → resolve to 8-bit                   target.rs
//! ```
//!
//! The rasterizer knows vertices, varyings and pixels. It knows nothing about meshes, lights or
//! fabric: a [`Shader`] brings all of that, and the shading mode is a type parameter, so every
//! mode gets its own monomorphised inner loop.
//!
//! Promises (see `shared/spec/rasterizer.md`): the same bits for any thread count and tile size
//! (each pixel is written by one task, triangles reach it in submission order); watertight edges
//! (integer edge functions with the top-left rule); and the naive oracle in [`naive`] gives the
//! same image bit for bit.

// Lane loops index several parallel per-lane arrays at once; an index reads clearer there.
#![allow(clippy::needless_range_loop)]

pub mod bin;
pub mod block;
pub mod clip;
pub mod fragment;
pub mod gather;
pub mod naive;
pub mod occlude;
pub mod quad32;
pub mod scan;
pub mod setup;
pub mod step;
pub mod target;
pub mod tile;
pub mod vertex;

pub use fragment::{Fragment, Pixels};
pub use vertex::ClipVertex;

use crate::math::lanes::V3;
use glam::Vec3;

/// Most per-vertex outputs a shader may interpolate. Fixed so that vertices, quads and clipped
/// polygons live on the stack; each shader declares how many it uses in [`Shader::VARYINGS`].
pub const MAX_VARYINGS: usize = 16;

/// Sub-pixel precision of the snapped vertex positions (1/256 pixel).
pub const SUBPIXEL_BITS: u32 = 8;

/// How a fragment's colour combines with the pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Blend {
    /// The fragment replaces the pixel.
    Replace,
    /// The fragment is added to the pixel (the `overdraw` view counts fragments this way).
    Add,
}

/// What a fragment's colour is, as far as the rasterizer may know it ([`Shader::COLOR`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Color {
    /// Whatever the shader computes.
    Shaded,
    /// Varyings 0, 1 and 2, as interpolated (Gouraud: the lit colour of the vertices).
    Varyings,
    /// The same colour at every fragment.
    Constant(Vec3),
}

/// How the resolved linear value becomes 8 bits (see [`crate::color`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Linear light, sRGB-encoded: what lit images use.
    Srgb,
    /// The value is already a display value (debug views): clamp, scale by 255, round half up.
    Direct,
}

/// A shading mode: what a vertex outputs and how a fragment turns interpolated varyings into
/// colour. Implementations are plain structs holding their uniforms.
pub trait Shader: Sync {
    /// The vertex type this shader reads.
    type Vertex: Sync;
    /// How many of the [`MAX_VARYINGS`] slots the vertex stage fills and the rasterizer
    /// interpolates (perspective-correct).
    const VARYINGS: usize;
    /// Whether the varyings come as two sets, the first half for the triangle's front and the
    /// second for its back, of which setup keeps only the side the triangle shows, moved into
    /// the first half: OpenGL's two-sided colour (`GL_VERTEX_PROGRAM_TWO_SIDE`, `gl_FrontColor`
    /// and `gl_BackColor`), for a vertex stage that lights both sides of a vertex because it
    /// cannot know which one its triangles will show. The tiles then interpolate half as many
    /// ([`Shader::INTERPOLATED`]), each the same number as before: every varying is
    /// interpolated on its own.
    const TWO_SIDED: bool = false;
    /// How many varyings a set-up triangle carries and the tiles interpolate: all of
    /// [`Shader::VARYINGS`], or the shown side's half of them ([`Shader::TWO_SIDED`]).
    /// Follows from those two; not for a shader to set.
    const INTERPOLATED: usize = if Self::TWO_SIDED {
        Self::VARYINGS / 2
    } else {
        Self::VARYINGS
    };
    /// The varyings whose screen-space derivatives the fragment function takes
    /// ([`Fragment::ddx`], [`Fragment::ddy`]). A quad's covered lanes get every varying; its
    /// helper lanes (uncovered, or failing the depth test) are only there for derivatives, so
    /// they get only these: what a GPU compiler would find by looking for `dFdx`.
    const DERIVATIVES: core::ops::Range<usize> = 0..0;
    /// Whether fragments are depth-tested (LESS) and write depth.
    const DEPTH_TEST: bool = true;
    /// Whether to shade each visible pixel once, after a visibility pass over the tile
    /// (`tile::deferred`), instead of shading every fragment that passes the depth test as it
    /// comes. The image is the same either way; deferring pays when a fragment costs more than
    /// finding and re-interpolating it (per-pixel lighting, the fabric), not for Gouraud.
    const DEFERRED: bool = false;
    /// What [`Shader::fragment`] returns, where the rasterizer can write it without calling
    /// the shader: then forward tiles with a depth test write it from their own interpolation
    /// eight pixels at a time ([`block::colors`]), where the CPU has AVX2 and the walk fits in
    /// `i32`, instead of handing quads to [`Shader::fragments`]. It must be exactly what
    /// `fragment` returns (the tests hold the blocks to the quads and to the naive oracle).
    const COLOR: Color = Color::Shaded;
    const BLEND: Blend = Blend::Replace;
    const ENCODING: Encoding = Encoding::Srgb;

    /// Clip-space position and varyings of one vertex.
    fn vertex(&self, v: &Self::Vertex) -> ClipVertex;
    /// [`Shader::vertex`] of a batch of [`vertex::BATCH`] vertices into `out`, in place: what
    /// the vertex stage calls for all but the last few. A shader may override it to work in
    /// SIMD lanes; each output must then equal [`Shader::vertex`] bit for bit.
    #[inline]
    fn vertices(&self, v: &[Self::Vertex; vertex::BATCH], out: &mut [ClipVertex; vertex::BATCH]) {
        for (o, v) in out.iter_mut().zip(v) {
            *o = self.vertex(v);
        }
    }
    /// Colour of one covered pixel. Called only for pixels that pass the depth test.
    fn fragment(&self, f: &Fragment<'_>) -> Vec3;
    /// Colours of the fragments `f[i]` with bit `i` set in `mask` (the others are ignored):
    /// what forward tiles and the oracle call with the four lanes of a quad (deferred tiles
    /// call [`Shader::pixels`]). A shader may override it to evaluate them together (in SIMD
    /// lanes); each must then equal [`Shader::fragment`] bit for bit.
    #[inline]
    fn fragments<const N: usize>(&self, f: &[Fragment<'_>; N], mask: u32) -> [Vec3; N] {
        core::array::from_fn(|l| {
            if mask & (1 << l) != 0 {
                self.fragment(&f[l])
            } else {
                Vec3::ZERO
            }
        })
    }
    /// Colours of a deferred tile's batch of visible pixels in lanes ([`Pixels`]; bit `i` of
    /// `mask` set for the pixels to shade), as lanes of their own: what the deferred tiles
    /// call, which read the lanes of `mask` only. The default shades each pixel as its quad
    /// through [`Shader::fragments`]; a shader with SIMD lanes may read the lanes directly
    /// instead, each lane equal to [`Shader::fragment`] bit for bit.
    ///
    /// In lanes, not as a `Vec3` a pixel, because a shader's lanes are its colours as they
    /// are: the tile writes them into its colour buffer eight at a time
    /// ([`target::write_colors`]), where a `[Vec3; N]` was built lane by lane and copied out a
    /// pixel at a time. Into `out`, the tile's, not returned: a shader's lanes are summed
    /// into its colours by calls of their own, and returned, they were copied out of the
    /// shader's frame once a batch (a `memcpy` of 384 bytes, 0.6 M instructions a frame).
    fn pixels<const N: usize>(&self, p: &Pixels<N>, mask: u32, out: &mut V3<N>) {
        *out = V3::from_vecs(fragment::pixels_as_fragments(self, p, mask));
    }
    /// The colour buffer's initial value.
    fn clear_color(&self) -> Vec3;
    /// The instruction set the rasterizer may use for this shader's frames besides the
    /// baseline (today the 4×2 blocks of the visibility pass and of the forward colours,
    /// [`block`], and the sRGB resolve, [`crate::color::encode_slice`]): the one the shader
    /// was made for, so that `--simd baseline` runs the baseline end to end.
    #[inline]
    fn isa(&self) -> crate::math::simd::Isa {
        crate::math::simd::Isa::BASELINE
    }
    /// Maps the accumulated colour to the value that is encoded (default: unchanged).
    #[inline]
    fn resolve(&self, c: Vec3) -> Vec3 {
        c
    }
}

/// Which faces are dropped before rasterization. Cloth is two-sided, so the default keeps both.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Cull {
    #[default]
    None,
    Back,
    Front,
}

/// The frame being drawn: its size, its tiles and its face culling.
#[derive(Clone, Copy, Debug)]
pub struct RasterConfig {
    pub width: u32,
    pub height: u32,
    /// Tile side in pixels (even, so that 2×2 quads never straddle two tiles).
    pub tile: u32,
    pub cull: Cull,
}

/// Largest accepted image side.
pub const MAX_SIDE: u32 = 16384;
/// Accepted tile sides.
pub const TILE_RANGE: std::ops::RangeInclusive<u32> = 8..=4096;

/// The tile side that `render`, `bench` and the library's defaults use. The image does not
/// depend on it; the frame's cost does. 96 pixels, not 64: fewer triangles cross a tile's edge,
/// so fewer walks, occlusion tests and bin entries are repeated in two tiles (a Gouraud frame
/// of the bench scene 2.5 M instructions fewer, aniso's 1.2 M), and a 96×96 tile's buffers,
/// about 190 KiB a worker, still fit a 512 KiB L2. Twenty-fifth pass, on a Zen 3, three sets
/// of paired sittings at 1 thread: Gouraud 3.9–7.5% faster, the deferred modes 0–3%; tiles of
/// 48 were slower, of 80 and 128 no better.
pub const DEFAULT_TILE: u32 = 96;

impl RasterConfig {
    /// Checks the invariants the rasterizer relies on; the message names the offending value.
    pub fn validate(&self) -> Result<(), String> {
        if self.width == 0 || self.height == 0 || self.width > MAX_SIDE || self.height > MAX_SIDE {
            return Err(format!(
                "resolution {}x{} is out of range (each side 1..={MAX_SIDE})",
                self.width, self.height
            ));
        }
        if !TILE_RANGE.contains(&self.tile) || self.tile % 2 != 0 {
            return Err(format!(
                "tile size {} is out of range (an even number in {}..={})",
                self.tile,
                TILE_RANGE.start(),
                TILE_RANGE.end()
            ));
        }
        Ok(())
    }
}

/// Counters of one frame. Integer sums over tiles, so they are the same for any thread count.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Triangles submitted.
    pub triangles_in: u64,
    /// Triangles that crossed a clip plane and were cut.
    pub triangles_clipped: u64,
    /// Triangles set up for rasterization (after clipping, culling, dropping zero-area and
    /// off-screen ones); a clipped triangle may yield several.
    pub triangles_drawn: u64,
    /// Fragment shader invocations (covered pixels that passed the depth test).
    pub pixels_shaded: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.triangles_in += o.triangles_in;
        self.triangles_clipped += o.triangles_clipped;
        self.triangles_drawn += o.triangles_drawn;
        self.pixels_shaded += o.pixels_shaded;
    }
}

/// Draws `triangles` (indices into `vertices`) with the tiled pipeline, in the current rayon
/// thread pool. The caller picks the pool (`ThreadPool::install`) and so the thread count; the
/// result does not depend on it.
///
/// Indices must be in range (meshes are validated when they are built).
pub fn draw<S: Shader>(
    shader: &S,
    vertices: &[S::Vertex],
    triangles: &[[u32; 3]],
    cfg: &RasterConfig,
) -> (image::RgbImage, Stats) {
    Pipeline::default().draw(shader, vertices, triangles, cfg)
}

/// Wall time of each stage of the last frame a [`Pipeline`] drew.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    pub vertex: std::time::Duration,
    /// Clipping, setup and binning: one fused stage, chunk by chunk in parallel.
    pub setup_bin: std::time::Duration,
    /// Coverage, depth, interpolation, shading and the 8-bit resolve, tile by tile.
    pub tiles: std::time::Duration,
}

/// The tiled pipeline with its buffers (clip-space vertices, set-up triangles, tile lists)
/// kept from one frame to the next, so that a stream of frames (`woven bench`) does not
/// allocate and fault in megabytes of fresh pages every frame. The image is the same as
/// [`draw`]'s, which is a `Pipeline` used once.
#[derive(Default)]
pub struct Pipeline {
    clip: Vec<ClipVertex>,
    /// Each clip-space vertex's outcode and snap (`setup::Vertices`).
    verts: setup::Vertices,
    batches: Vec<setup::Batch>,
    scratch: tile::Scratch,
    /// An image handed back by [`Pipeline::recycle`], drawn into by the next frame.
    spare: Option<image::RgbImage>,
    /// How long each stage of the last frame took.
    pub times: StageTimes,
}

impl Pipeline {
    /// Hands back a frame the caller is done with, so that the next frame of the same size
    /// writes into it instead of allocating (and faulting in) a new image.
    pub fn recycle(&mut self, image: image::RgbImage) {
        self.spare = Some(image);
    }

    /// Draws a frame, in the current rayon thread pool.
    pub fn draw<S: Shader>(
        &mut self,
        shader: &S,
        vertices: &[S::Vertex],
        triangles: &[[u32; 3]],
        cfg: &RasterConfig,
    ) -> (image::RgbImage, Stats) {
        let t0 = std::time::Instant::now();
        vertex::run_into(shader, vertices, &mut self.clip);
        let t1 = std::time::Instant::now();
        let mut stats = setup::run_binned::<S>(
            &self.clip,
            triangles,
            cfg,
            &mut self.batches,
            &mut self.verts,
            true,
            shader.isa(),
        );
        let t2 = std::time::Instant::now();
        let (img, shaded) = tile::render(shader, &self.batches, cfg, &mut self.scratch, self.spare.take());
        let t3 = std::time::Instant::now();
        self.times = StageTimes {
            vertex: t1 - t0,
            setup_bin: t2 - t1,
            tiles: t3 - t2,
        };
        stats.pixels_shaded = shaded;
        (img, stats)
    }
}
