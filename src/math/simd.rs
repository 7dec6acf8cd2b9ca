//! Which instruction set the SIMD paths run in (`--simd`): the shading lanes and two pieces
//! of the rasterizer.
//!
//! The shaders' lanes are compiled twice: for the build's target (SSE2 on any x86-64) and, on
//! x86-64, for AVX2, which `auto` picks when the CPU has it. The copies are few and large, one
//! per batch of work, so that the choice is made once per batch and the build stays quick:
//! the lit fabric modes' batches of pixels and their terms per light ([`crate::shade::fabric`]),
//! and the model's points they call ([`crate::fabric::model::Model::points_in`]),
//! Phong's batches, Gouraud's batches of 16 vertices and their terms per light
//! ([`crate::shade::blinn_phong`]), and the sRGB encoding of a run of pixels
//! ([`crate::color::encode_slice`], whose table read is a gather in AVX2), and the
//! visibility pass's walk in 4×2 blocks ([`crate::raster::block`]), one call per triangle,
//! and the shading pass's gather of a batch of visible pixels into lanes
//! ([`crate::raster::gather`]), and the set-up of eight triangles at once
//! ([`crate::raster::setup`]); the rasterizer learns the set from
//! [`crate::raster::Shader::isa`]. AVX2 holds eight lanes
//! to SSE2's four, with the blends and the 32-bit integer lanes that the weave and the noise
//! want.
//!
//! The image is the same in each, bit for bit. Rust neither fuses nor reorders floating-point
//! operations: no `a·b + c` becomes an FMA unless the source says `mul_add`, which woven never
//! does, and the AVX2 copies do not enable FMA. So every `+ − × ÷` and square root rounds as
//! IEEE 754 prescribes, whatever register width carries it, and integer arithmetic and
//! conversions mean what the language says. `tests/golden.rs` renders every golden in each set
//! this machine has, and the fabric shader's lane tests run in each.
//!
//! Not here, measured on this project's Zen 4: AVX-512 (slower than AVX2 there, which splits
//! 512-bit operations in two; on an Intel Xeon with full-width units, the shading copies
//! compiled with it made phong 25% slower and left aniso and fabric within the noise), an
//! AVX2 copy of the rasterizer's whole tile stage (no faster; its integer edge steps and
//! scattered depth tests are not wider for it), and the forward tiles' walk in the visibility
//! pass's AVX2 blocks (slower: Gouraud +0.9 ms a frame).

/// The target features of every AVX2 copy: x86-64-v3 without FMA. `#[target_feature]` takes
/// only a literal, so each copy spells this out; a test holds them to it.
pub const AVX2_FEATURES: &str = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2";

/// An instruction set to ask for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Simd {
    /// AVX2 if this CPU has it, else baseline.
    #[default]
    Auto,
    /// AVX2 with BMI1/2, LZCNT and POPCNT: x86-64-v3 without FMA.
    Avx2,
    /// The build's own target: SSE2 on x86-64.
    Baseline,
}

impl Simd {
    /// The set this choice runs in on this CPU, or why it cannot run.
    pub fn resolve(self) -> Result<Isa, String> {
        match self {
            Simd::Auto if has_avx2() => Ok(Isa(Kind::Avx2)),
            Simd::Auto | Simd::Baseline => Ok(Isa::BASELINE),
            Simd::Avx2 if has_avx2() => Ok(Isa(Kind::Avx2)),
            Simd::Avx2 => Err("AVX2 (with BMI1, BMI2, LZCNT and POPCNT) is not available on this CPU".into()),
        }
    }

    /// Every set this CPU can run, baseline first: what the determinism tests go through.
    pub fn available() -> Vec<Simd> {
        [Simd::Baseline, Simd::Avx2]
            .into_iter()
            .filter(|s| s.resolve().is_ok())
            .collect()
    }

    /// The name `--simd` takes.
    pub fn name(self) -> &'static str {
        match self {
            Simd::Auto => "auto",
            Simd::Avx2 => "avx2",
            Simd::Baseline => "baseline",
        }
    }
}

/// An instruction set this CPU has, so that code compiled for it may run here. Only
/// [`Simd::resolve`] makes one that is not the baseline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Isa(Kind);

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Baseline,
    Avx2,
}

impl Isa {
    /// The build's own target, which runs anywhere the binary does.
    pub const BASELINE: Isa = Isa(Kind::Baseline);

    /// What `auto` resolves to here.
    pub fn detect() -> Isa {
        Simd::Auto.resolve().unwrap_or(Isa::BASELINE)
    }

    /// Whether this CPU has AVX2 (and its companions), as the AVX2 copies require.
    #[inline(always)]
    pub fn avx2(self) -> bool {
        self.0 == Kind::Avx2
    }

    /// The name `--simd` takes for it.
    pub fn name(self) -> &'static str {
        match self.0 {
            Kind::Baseline => "baseline",
            Kind::Avx2 => "avx2",
        }
    }
}

impl Default for Isa {
    fn default() -> Self {
        Isa::detect()
    }
}

#[cfg(target_arch = "x86_64")]
fn has_avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
        && std::arch::is_x86_feature_detected!("bmi1")
        && std::arch::is_x86_feature_detected!("bmi2")
        && std::arch::is_x86_feature_detected!("lzcnt")
        && std::arch::is_x86_feature_detected!("popcnt")
}

#[cfg(not(target_arch = "x86_64"))]
fn has_avx2() -> bool {
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every copy enables exactly [`AVX2_FEATURES`] (FMA above all would change the bits).
    #[test]
    fn every_avx2_copy_enables_the_same_features() {
        let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut copies = 0;
        let mut stack = vec![src];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    let text = std::fs::read_to_string(&path).unwrap();
                    for (at, _) in text.match_indices("#[target_feature(enable = \"") {
                        let rest = &text[at + 27..];
                        let features = &rest[..rest.find('"').unwrap()];
                        assert_eq!(features, AVX2_FEATURES, "{}", path.display());
                        copies += 1;
                    }
                }
            }
        }
        // lit fabric lanes and their lights, the model's points, Phong's fragments, Gouraud's
        // vertices, Blinn–Phong's lights, the sRGB encoder, the visibility pass's blocks and
        // the forward path's colour blocks, the shading pass's gather, the triangle setup's
        // groups of eight, the occlusion test, the visibility pass's and the forward blocks'
        // loops, the shading pass's scan.
        assert_eq!(copies, 15);
    }

    #[test]
    fn auto_resolves_to_the_best_available() {
        let all = Simd::available();
        assert_eq!(all[0], Simd::Baseline);
        assert_eq!(Simd::Auto.resolve(), all.last().unwrap().resolve());
        assert_eq!(Simd::Baseline.resolve(), Ok(Isa::BASELINE));
        assert_eq!(Isa::detect(), Simd::Auto.resolve().unwrap());
        match Simd::Avx2.resolve() {
            Ok(isa) => assert!(isa.avx2() && all.contains(&Simd::Avx2) && isa.name() == "avx2"),
            Err(e) => assert!(e.contains("not available") && all.len() == 1, "{e}"),
        }
    }
}
