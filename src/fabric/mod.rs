//! The paper's model as pure math: no rasterizer types, no pixels, only tangent-space vectors,
//! texture coordinates and parameters. f32, as the renderer uses it; the tests integrate in f64.
//!
//! | paper | module |
//! |---|---|
//! | §3.1, weave control ("warp yarn, weft yarn, or inter-yarn gap") | [`weave`] |
//! | eq. 1 (the AS anisotropic MDF), eq. 2 (the alternating pair) | [`mdf`] |
//! | eq. 3 (the deformation), eq. 4 (its inverse), Fig. 5c | [`deform`] |
//! | the AS BRDF with the deformed D, Fig. 6 (approximate AO) | [`brdf`] |
//! | Fig. 7d, "thread-wise noise" | [`noise`] |
//! | Fig. 10, arbitrary distances (band-limiting by the UV footprint) | [`filter`] |
//! | every parameter, its range and the figure presets | [`params`] |
//! | all of the above assembled, point by point | [`model`] |
//!
//! Tangent space throughout: x = dP/du (the weft direction), y = dP/dv (the warp direction),
//! z = N (`shared/spec/fabric-model.md` §1).

pub mod brdf;
pub mod deform;
pub mod filter;
pub mod lanes;
pub mod mdf;
pub mod model;
pub mod noise;
pub mod params;
pub mod weave;

pub use params::FabricParams;
pub use weave::{Pattern, Sample, Yarn};
