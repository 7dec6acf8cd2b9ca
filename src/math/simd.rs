//! Which instruction set the SIMD paths run in (`--simd`): the shading lanes and two pieces
//! of the rasterizer.
//!
//! The shaders' lanes are compiled twice: for the build's target (SSE2 on any x86-64) and, on
//! x86-64, for AVX2, which `auto` picks when the CPU has it (and the deferred modes' a third
//! time, for AVX-512: below). The copies are few and large, one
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
//! AVX-512 (`--simd avx512`) is a third set, for the deferred modes' shading: the fabric's
//! lit lanes, their terms per light and the model's points, Phong's batches, their frames
//! and Blinn–Phong's lights, and the shading pass's scan and gather that feed them. Their
//! 32-lane batches are two 512-bit registers a value where AVX2 takes four, with 32 registers
//! where AVX2 has 16, and mask registers for the selects. It is the same IEEE 754 arithmetic
//! again; its features imply FMA, which changes nothing where no source says `mul_add`. Every
//! other copy (the rasterizer's, the sRGB encoder, Gouraud's vertex batches, which call the
//! AVX-512 lights) stays AVX2 in it.
//!
//! `auto` picks it only on a core whose 512-bit units are full width and that measured
//! faster with it: AMD family 1Ah, Zen 5 (`woven bench` at 2 threads: phong −7.5%, aniso
//! −14.9%, fabric −22.2%). Elsewhere it measured no faster:
//! - on this project's Zen 4 it was slower than AVX2 (Zen 4 splits 512-bit operations in
//!   two);
//! - on an Intel Xeon with full-width units, aniso and fabric were within the noise.
//!
//! Phong's batch compiled with it was slower on the Xeon (25%) and, at first, on the Zen 5
//! (22%): LLVM turned its normalisations into scalar divisions and roots. Its AVX-512 copy
//! has them in a call of their own (`Phong::frame_avx512`), where they stay in vectors.
//!
//! Measured and left out: an AVX2 copy of the rasterizer's whole tile stage (no faster; its
//! integer edge steps and scattered depth tests are not wider for it), the forward tiles'
//! walk in the visibility pass's AVX2 blocks (slower: Gouraud +0.9 ms a frame), and AVX-512
//! copies of the visibility pass's and the forward tiles' loops (no faster on the Zen 5:
//! their work is in `raster::block`'s AVX2 intrinsics).

/// The target features of every AVX2 copy: x86-64-v3 without FMA. `#[target_feature]` takes
/// only a literal, so each copy spells this out; a test holds them to it.
pub const AVX2_FEATURES: &str = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2";

/// The target features of every AVX-512 copy: AVX-512 F, BW, DQ and VL over
/// [`AVX2_FEATURES`] (x86-64-v4; F implies FMA, which no source line asks for).
pub const AVX512_FEATURES: &str = "avx512f,avx512bw,avx512dq,avx512vl,avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2";

/// An instruction set to ask for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Simd {
    /// AVX-512 on a Zen 5 or later (AMD family 1Ah), else AVX2 if this CPU has it, else baseline.
    #[default]
    Auto,
    /// AVX2 with BMI1/2, LZCNT and POPCNT: x86-64-v3 without FMA.
    Avx2,
    /// AVX-512 (F, BW, DQ, VL) in the shading of phong, aniso and fabric, AVX2 elsewhere.
    Avx512,
    /// The build's own target: SSE2 on x86-64.
    Baseline,
}

impl Simd {
    /// The set this choice runs in on this CPU, or why it cannot run.
    pub fn resolve(self) -> Result<Isa, String> {
        match self {
            Simd::Auto if has_avx512() && full_width_512() => Ok(Isa(Kind::Avx512)),
            Simd::Auto if has_avx2() => Ok(Isa(Kind::Avx2)),
            Simd::Auto | Simd::Baseline => Ok(Isa::BASELINE),
            Simd::Avx2 if has_avx2() => Ok(Isa(Kind::Avx2)),
            Simd::Avx2 => Err("AVX2 (with BMI1, BMI2, LZCNT and POPCNT) is not available on this CPU".into()),
            Simd::Avx512 if has_avx512() => Ok(Isa(Kind::Avx512)),
            Simd::Avx512 => Err("AVX-512 (F, BW, DQ and VL, with AVX2) is not available on this CPU".into()),
        }
    }

    /// Every set this CPU can run, baseline first: what the determinism tests go through.
    pub fn available() -> Vec<Simd> {
        [Simd::Baseline, Simd::Avx2, Simd::Avx512]
            .into_iter()
            .filter(|s| s.resolve().is_ok())
            .collect()
    }

    /// The name `--simd` takes.
    pub fn name(self) -> &'static str {
        match self {
            Simd::Auto => "auto",
            Simd::Avx2 => "avx2",
            Simd::Avx512 => "avx512",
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
    Avx512,
}

impl Isa {
    /// The build's own target, which runs anywhere the binary does.
    pub const BASELINE: Isa = Isa(Kind::Baseline);

    /// What `auto` resolves to here.
    pub fn detect() -> Isa {
        Simd::Auto.resolve().unwrap_or(Isa::BASELINE)
    }

    /// Whether the AVX2 copies run: this CPU has AVX2 (and its companions), as they require.
    /// True in the AVX-512 set too, for the copies it has no AVX-512 version of.
    #[inline(always)]
    pub fn avx2(self) -> bool {
        matches!(self.0, Kind::Avx2 | Kind::Avx512)
    }

    /// Whether the AVX-512 copies run (the deferred modes' shading): this CPU has
    /// [`AVX512_FEATURES`].
    #[inline(always)]
    pub fn avx512(self) -> bool {
        self.0 == Kind::Avx512
    }

    /// The name `--simd` takes for it.
    pub fn name(self) -> &'static str {
        match self.0 {
            Kind::Baseline => "baseline",
            Kind::Avx2 => "avx2",
            Kind::Avx512 => "avx512",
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

#[cfg(target_arch = "x86_64")]
fn has_avx512() -> bool {
    has_avx2()
        && std::arch::is_x86_feature_detected!("avx512f")
        && std::arch::is_x86_feature_detected!("avx512bw")
        && std::arch::is_x86_feature_detected!("avx512dq")
        && std::arch::is_x86_feature_detected!("avx512vl")
}

/// Whether this is a core on which `auto` measured AVX-512 faster (see the module's doc):
/// AMD family 1Ah (Zen 5) and later, whose 512-bit units are full width. The feature bits
/// cannot tell: Zen 4 has the same ones and splits each 512-bit operation in two.
#[cfg(target_arch = "x86_64")]
fn full_width_512() -> bool {
    use std::arch::x86_64::__cpuid;
    let vendor = __cpuid(0);
    amd_zen5_or_later((vendor.ebx, vendor.edx, vendor.ecx), __cpuid(1).eax)
}

/// CPUID leaf 0's vendor words (EBX, EDX, ECX) of AMD: "Auth", "enti", "cAMD".
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
const AUTHENTIC_AMD: (u32, u32, u32) = (0x6874_7541, 0x6974_6e65, 0x444d_4163);

/// [`full_width_512`] of CPUID's vendor words (leaf 0: EBX, EDX, ECX) and signature (leaf 1:
/// EAX): "AuthenticAMD" and a family, base plus extended where the base is 0xF, of 1Ah or more.
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
fn amd_zen5_or_later(vendor: (u32, u32, u32), signature: u32) -> bool {
    let amd = vendor == AUTHENTIC_AMD;
    let base = (signature >> 8) & 0xf;
    let family = if base == 0xf {
        base + ((signature >> 20) & 0xff)
    } else {
        base
    };
    amd && family >= 0x1a
}

#[cfg(not(target_arch = "x86_64"))]
fn has_avx2() -> bool {
    false
}

#[cfg(not(target_arch = "x86_64"))]
fn has_avx512() -> bool {
    false
}

#[cfg(not(target_arch = "x86_64"))]
fn full_width_512() -> bool {
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every copy enables exactly [`AVX2_FEATURES`] or [`AVX512_FEATURES`] (FMA would not
    /// change the bits without a `mul_add`, but nothing else may come in unmeasured).
    #[test]
    fn every_copy_enables_one_of_the_two_sets() {
        let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let (mut avx2, mut avx512) = (0, 0);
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
                        match &rest[..rest.find('"').unwrap()] {
                            AVX2_FEATURES => avx2 += 1,
                            AVX512_FEATURES => avx512 += 1,
                            other => panic!("{}: a copy enables {other}", path.display()),
                        }
                    }
                }
            }
        }
        // AVX2: lit fabric lanes and their lights, the model's points, Phong's fragments,
        // Gouraud's vertices, Blinn–Phong's lights, the sRGB encoder, the visibility pass's
        // blocks and the forward path's colour blocks, the shading pass's gather, the triangle
        // setup's groups of eight, the occlusion test, the visibility pass's and the forward
        // blocks' loops, the shading pass's scan, its queue's groups of eight and its colours'
        // writes, and the block walk's constants in their test. AVX-512: the first four and
        // Blinn–Phong's lights, Phong's frame, the gather and the scan.
        assert_eq!((avx2, avx512), (18, 8));
    }

    /// The family test on the signatures of the cores measured: this session's Zen 5 (family
    /// 1Ah, model 2), a Zen 4 (19h) and the Intel Xeon (family 6, model 167), and the vendors.
    #[test]
    fn only_zen5_and_later_count_as_full_width() {
        let amd = AUTHENTIC_AMD;
        let intel = (0x756e_6547, 0x4965_6e69, 0x6c65_746e); // "Genu" "ineI" "ntel"
        assert!(amd_zen5_or_later(amd, 0x00b0_0f21), "Zen 5");
        assert!(amd_zen5_or_later(amd, 0x00b4_0f40), "a later Zen 5 model");
        assert!(amd_zen5_or_later(amd, 0x00c0_0f00), "family 1Bh");
        assert!(!amd_zen5_or_later(amd, 0x00a1_0f11), "Zen 4");
        assert!(!amd_zen5_or_later(amd, 0x0080_0f12), "Zen 2");
        assert!(!amd_zen5_or_later(intel, 0x000a_0671), "the Intel Xeon");
        assert!(
            !amd_zen5_or_later(intel, 0x00b0_0f21),
            "an Intel vendor with Zen 5's signature"
        );
    }

    #[test]
    fn auto_resolves_to_the_measured_best() {
        let all = Simd::available();
        assert_eq!(all[0], Simd::Baseline);
        let best = if all.contains(&Simd::Avx512) && full_width_512() {
            Simd::Avx512
        } else if all.contains(&Simd::Avx2) {
            Simd::Avx2
        } else {
            Simd::Baseline
        };
        assert_eq!(Simd::Auto.resolve(), best.resolve());
        assert_eq!(Simd::Baseline.resolve(), Ok(Isa::BASELINE));
        assert_eq!(Isa::detect(), Simd::Auto.resolve().unwrap());
        match Simd::Avx2.resolve() {
            Ok(isa) => assert!(isa.avx2() && !isa.avx512() && all.contains(&Simd::Avx2) && isa.name() == "avx2"),
            Err(e) => assert!(e.contains("not available") && all.len() == 1, "{e}"),
        }
        match Simd::Avx512.resolve() {
            // The AVX-512 set runs the AVX2 copies where it has none of its own.
            Ok(isa) => assert!(isa.avx2() && isa.avx512() && all.contains(&Simd::Avx512) && isa.name() == "avx512"),
            Err(e) => assert!(e.contains("not available") && !all.contains(&Simd::Avx512), "{e}"),
        }
    }
}
