//! Deterministic scalar math.
//!
//! `+ − × ÷ sqrt` are correctly rounded by IEEE 754 on every platform Rust supports, but std's
//! `powf`, `exp`, `ln`, `sin`, `cos` and `tan` call the platform's libm and may differ in the last
//! bit between systems. Golden images must be the same bits everywhere, so every transcendental
//! function in woven goes through this module, which forwards to the pure-Rust `libm` crate.
//! Nothing here may use `mul_add`: a fused multiply-add rounds once instead of twice.

pub mod lanes;
pub mod pow;
pub mod simd;
#[cfg(test)]
pub(crate) mod xorshift;

/// `x^y`: libm's `powf`, bit for bit (the same bits on every platform), computed by
/// [`pow::pow_lanes`], the version that also runs in SIMD lanes.
#[inline]
pub fn pow(x: f32, y: f32) -> f32 {
    pow::pow(x, y)
}

/// `sin x`, platform-independent.
#[inline]
pub fn sin(x: f32) -> f32 {
    libm::sinf(x)
}

/// `cos x`, platform-independent.
#[inline]
pub fn cos(x: f32) -> f32 {
    libm::cosf(x)
}

/// `tan x`, platform-independent.
#[inline]
pub fn tan(x: f32) -> f32 {
    libm::tanf(x)
}

/// Natural logarithm, platform-independent.
#[inline]
pub fn ln(x: f32) -> f32 {
    libm::logf(x)
}

/// Degrees to radians with one correctly rounded multiply.
#[inline]
pub fn radians(deg: f32) -> f32 {
    deg * (core::f32::consts::PI / 180.0)
}
