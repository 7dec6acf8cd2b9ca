//! woven: the reference implementation of Young-Min Kang's procedural woven-fabric shading
//! ("Realtime Rendering of Realistic Fabric with Alternation of Deformed Anisotropy") on a
//! deterministic, tile-based CPU rasterizer.
//!
//! The crate is split the way the pipeline is:
//!
//! * [`mesh`]: triangle meshes (procedural, OBJ) with normals and MikkTSpace tangents;
//! * [`scene`] and [`camera`]: the TOML scene format and the view/projection matrices;
//! * [`raster`]: the rasterizer, which knows vertices, varyings and pixels, nothing about fabric;
//! * [`fabric`]: the paper's model as pure math (weave, MDF, deformation, BRDF, noise);
//! * [`shade`]: the shading modes (Table 1 of the paper and the debug views) as [`raster::Shader`]s;
//! * [`color`]: linear light → sRGB 8-bit, with the quantisation written down;
//! * [`golden`]: golden images, exact comparison and difference images;
//! * [`render`]: the glue that turns a scene and a mode into pixels.

pub mod bench;
pub mod camera;
pub mod chart;
pub mod color;
pub mod error;
pub mod fabric;
pub mod figures;
pub mod golden;
pub mod math;
pub mod mesh;
pub mod output;
pub mod plot;
pub mod raster;
pub mod render;
pub mod scene;
pub mod shade;

pub use error::{Error, Result};
