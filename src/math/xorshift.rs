//! Marsaglia's 32-bit xorshift (13, 17, 5): the fixed-seed generator of the randomised unit tests
//! that compare a fast path with its reference, so that a failure is the same on every run.

pub(crate) struct XorShift32(pub u32);

impl XorShift32 {
    pub fn bits(&mut self) -> u32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 17;
        self.0 ^= self.0 << 5;
        self.0
    }

    /// Uniform in [0, 1), from the top 24 bits.
    pub fn unit(&mut self) -> f32 {
        (self.bits() >> 8) as f32 / 16_777_216.0
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
}
