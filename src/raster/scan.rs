//! The deferred shading pass's scan: a tile's visible pixels, in the order the shading pass
//! takes them (row by row, left to right), queued for its batches eight at a time.
//!
//! A pixel is visible where its depth is no longer the clear value (`target::cleared`). The
//! scan hands the queue each eight neighbours of a row that hold one, with a bit for each that
//! does, and the queue keeps those pixels' ids, positions and buffer indices in that order.
//! With AVX2 the eight are compacted in registers: a table gives the places of the set bits,
//! and one permute moves those ids to the front. A pixel at a time, the scan cost 24
//! instructions a visible pixel (a bit found, an id loaded, its triangle looked up, six
//! stores, the batch's count); eight at a time it is some 53 a group, under 7 a pixel on the
//! bench scene, and the pixels and their order are the same.

use super::tile::BATCH;
use crate::math::simd::Isa;

/// What a [`Queue`] holds: a batch, and the seven more pixels that a group of eight can bring
/// past it.
const SLOTS: usize = BATCH + 8;

/// The visible pixels found for the next batch, in scan order: lanes `0..len()` of each array.
///
/// Every slot's id is one that was queued, or 0: the ids past `len()` in a batch's lanes
/// name triangles of the tile too (its entry 0 at least), so a short batch's lanes are
/// sound to gather (`gather::Sources::set_all`), and what they give goes unread.
pub struct Queue {
    /// Each pixel's id (what the visibility pass wrote).
    id: [u32; SLOTS],
    x: [i32; SLOTS],
    y: [i32; SLOTS],
    /// Each pixel's index in the tile's buffers.
    at: [u32; SLOTS],
    len: usize,
}

impl Default for Queue {
    fn default() -> Self {
        Queue {
            id: [0; SLOTS],
            x: [0; SLOTS],
            y: [0; SLOTS],
            at: [0; SLOTS],
            len: 0,
        }
    }
}

impl Queue {
    /// How many pixels are queued.
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether none is.
    #[inline(always)]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Whether a batch's worth is queued: the caller takes it, then [`Queue::rest`].
    #[inline(always)]
    pub fn full(&self) -> bool {
        self.len >= BATCH
    }

    /// The ids of the first batch.
    #[inline(always)]
    pub fn batch_id(&self) -> &[u32; BATCH] {
        self.id[..BATCH].try_into().expect("a batch of ids")
    }

    /// The screen positions of the first batch.
    #[inline(always)]
    pub fn batch_xy(&self) -> (&[i32; BATCH], &[i32; BATCH]) {
        let x = self.x[..BATCH].try_into().expect("a batch of columns");
        (x, self.y[..BATCH].try_into().expect("a batch of rows"))
    }

    /// The indices in the tile's buffers of the first batch.
    #[inline(always)]
    pub fn batch_at(&self) -> &[u32; BATCH] {
        self.at[..BATCH].try_into().expect("a batch of indices")
    }

    /// Drops the first batch, once taken, keeping the pixels queued after it.
    #[inline(always)]
    pub fn rest(&mut self) {
        debug_assert!(self.full());
        let more = self.len - BATCH;
        self.id.copy_within(BATCH.., 0);
        self.x.copy_within(BATCH.., 0);
        self.y.copy_within(BATCH.., 0);
        self.at.copy_within(BATCH.., 0);
        self.len = more;
    }

    /// Queues the pixels `ids[from + j]` for each bit `j` set in `bits` (below 256), lowest
    /// first: pixel `from + j` of the tile's buffers is `(x + j, y)` on screen. The queue must
    /// not be [`Queue::full`]. With AVX2 (`isa`) the eight at once where all eight ids are
    /// there, else a bit at a time.
    #[inline(always)]
    pub fn push(&mut self, isa: Isa, ids: &[u32], from: usize, bits: u32, x: i32, y: i32) {
        assert!(bits < 256 && !self.full());
        #[cfg(target_arch = "x86_64")]
        if isa.avx2() {
            if let Some(eight) = ids.get(from..from + 8) {
                let eight: &[u32; 8] = eight.try_into().expect("eight ids");
                // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
                unsafe { avx2::push(self, eight, from, bits, x, y) };
                return;
            }
        }
        let _ = isa;
        let mut rest = bits;
        while rest != 0 {
            let j = rest.trailing_zeros() as usize;
            rest &= rest - 1;
            let n = self.len;
            (self.id[n], self.x[n], self.y[n]) = (ids[from + j], x + j as i32, y);
            self.at[n] = (from + j) as u32;
            self.len += 1;
        }
    }
}

/// `PLACES[m]`: the places of the set bits of `m`, lowest first, one a byte from the lowest
/// byte, the bytes after them 0.
#[cfg(target_arch = "x86_64")]
static PLACES: [u64; 256] = {
    let mut table = [0u64; 256];
    let mut m = 0;
    while m < 256 {
        let (mut bit, mut n) = (0, 0);
        while bit < 8 {
            if m >> bit & 1 != 0 {
                table[m] |= (bit as u64) << (8 * n);
                n += 1;
            }
            bit += 1;
        }
        m += 1;
    }
    table
};

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{PLACES, Queue, SLOTS};
    use core::arch::x86_64::{
        _mm_loadl_epi64, _mm256_add_epi32, _mm256_and_si256, _mm256_cmpgt_epi32, _mm256_cvtepu8_epi32,
        _mm256_loadu_si256, _mm256_permutevar8x32_epi32, _mm256_set1_epi32, _mm256_setr_epi32, _mm256_storeu_si256,
    };

    /// [`Queue::push`] of eight ids: their places from [`PLACES`], the ids moved there by one
    /// permute, and the eight lanes stored at the queue's end whole (the slots past a batch
    /// take them). The ids past the set bits are made 0 (those of pixels no triangle reached
    /// are left from earlier tiles); the next push overwrites them.
    ///
    /// SAFETY: the CPU must have AVX2; the queue must not be full.
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    pub unsafe fn push(q: &mut Queue, ids: &[u32; 8], from: usize, bits: u32, x: i32, y: i32) {
        let (n, count) = (q.len, bits.count_ones() as usize);
        assert!(n + 8 <= SLOTS && bits < 256);
        // SAFETY: `PLACES[bits]` is eight bytes; `ids` eight `u32`; each store writes eight
        // `i32` or `u32` from slot `n`, inside the arrays by the assertion.
        unsafe {
            let places = _mm256_cvtepu8_epi32(_mm_loadl_epi64(PLACES.as_ptr().add(bits as usize).cast()));
            let id = _mm256_permutevar8x32_epi32(_mm256_loadu_si256(ids.as_ptr().cast()), places);
            let live = _mm256_cmpgt_epi32(
                _mm256_set1_epi32(count as i32),
                _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
            );
            _mm256_storeu_si256(q.id.as_mut_ptr().add(n).cast(), _mm256_and_si256(id, live));
            let xs = _mm256_add_epi32(places, _mm256_set1_epi32(x));
            _mm256_storeu_si256(q.x.as_mut_ptr().add(n).cast(), xs);
            _mm256_storeu_si256(q.y.as_mut_ptr().add(n).cast(), _mm256_set1_epi32(y));
            let at = _mm256_add_epi32(places, _mm256_set1_epi32(from as i32));
            _mm256_storeu_si256(q.at.as_mut_ptr().add(n).cast(), at);
        }
        q.len = n + count;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::simd::Simd;
    use crate::math::xorshift::XorShift32;

    /// Both pushes queue the pixels of the set bits, lowest first, with their ids, positions
    /// and indices, for every eight bits and for groups at a slice's end (where the eight ids
    /// are not all there, and the scalar push takes them).
    #[test]
    fn the_set_bits_are_queued_in_order() {
        let mut rng = XorShift32(0x5ca1_0008);
        let ids: Vec<u32> = (0..61).map(|_| rng.bits()).collect();
        let isa = Simd::Avx2.resolve().unwrap_or(Isa::BASELINE);
        for bits in 0..256u32 {
            for from in [0, 13, 53, 55] {
                let bits = if from + 8 > ids.len() {
                    bits & ((1 << (ids.len() - from)) - 1)
                } else {
                    bits
                };
                let mut want = Queue {
                    len: 5,
                    ..Queue::default()
                };
                let mut got = Queue {
                    len: 5,
                    ..Queue::default()
                };
                want.push(Isa::BASELINE, &ids, from, bits, 100 + from as i32, 7);
                got.push(isa, &ids, from, bits, 100 + from as i32, 7);
                let places: Vec<usize> = (0..8).filter(|j| bits >> j & 1 != 0).collect();
                assert_eq!(want.len(), 5 + places.len());
                for (n, &j) in places.iter().enumerate() {
                    let l = 5 + n;
                    assert_eq!(
                        (want.id[l], want.x[l], want.y[l], want.at[l]),
                        (ids[from + j], 100 + (from + j) as i32, 7, (from + j) as u32),
                        "bits {bits:#b}, from {from}"
                    );
                }
                let lanes = |q: &Queue| {
                    let l = q.len();
                    (
                        q.id[..l].to_vec(),
                        q.x[..l].to_vec(),
                        q.y[..l].to_vec(),
                        q.at[..l].to_vec(),
                    )
                };
                assert_eq!(lanes(&got), lanes(&want), "bits {bits:#b}, from {from}");
            }
        }
    }

    /// What follows a batch moves to the front when the batch is dropped.
    #[test]
    fn the_rest_of_a_full_queue_moves_to_the_front() {
        let ids: Vec<u32> = (0..40).map(|i| 1000 + i).collect();
        let mut q = Queue::default();
        for from in (0..40).step_by(8) {
            if !q.full() {
                q.push(Isa::BASELINE, &ids, from, 0xff, from as i32, 0);
            }
        }
        assert!(q.full());
        q.rest();
        assert_eq!(q.len(), 0);
        let mut q = Queue {
            len: 29,
            ..Queue::default()
        };
        q.push(Isa::BASELINE, &ids, 8, 0b1011_0110, 8, 0);
        assert!(q.full());
        assert_eq!(q.batch_at()[29..], [9, 10, 12]);
        q.rest();
        assert_eq!(
            (q.len(), q.id[..2].to_vec(), q.at[..2].to_vec()),
            (2, vec![1013, 1015], vec![13, 15])
        );
    }
}
