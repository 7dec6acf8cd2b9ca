//! Binning: each triangle is appended to the list of every tile its bounding box touches, in
//! submission order. A tile later replays exactly its list, so every pixel sees the triangles
//! that can cover it in the order they were submitted.
//!
//! The pipeline bins each setup chunk's triangles on the thread that set them up
//! ([`super::setup::Batch`]); a tile then replays the chunks in order and each chunk's list in
//! order, which is the submission order again, with no serial pass over all triangles.

use super::RasterConfig;
use super::setup::Triangle;

/// A tile's pixel rectangle: `x0..x1`, `y0..y1` (exclusive ends, clipped to the frame).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TileRect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl TileRect {
    pub fn width(&self) -> usize {
        (self.x1 - self.x0) as usize
    }
    pub fn height(&self) -> usize {
        (self.y1 - self.y0) as usize
    }
}

/// The tile grid of a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Grid {
    pub tiles_x: u32,
    pub tiles_y: u32,
    pub tile: u32,
    pub width: u32,
    pub height: u32,
}

impl Grid {
    pub fn new(cfg: &RasterConfig) -> Grid {
        Grid {
            tiles_x: cfg.width.div_ceil(cfg.tile),
            tiles_y: cfg.height.div_ceil(cfg.tile),
            tile: cfg.tile,
            width: cfg.width,
            height: cfg.height,
        }
    }

    pub fn tiles(&self) -> usize {
        (self.tiles_x * self.tiles_y) as usize
    }

    /// Tile `index`'s pixels. The rectangles of all tiles partition the frame.
    pub fn rect(&self, index: usize) -> TileRect {
        let (tx, ty) = ((index as u32 % self.tiles_x), (index as u32 / self.tiles_x));
        let x0 = tx * self.tile;
        let y0 = ty * self.tile;
        TileRect {
            x0: x0 as i32,
            y0: y0 as i32,
            x1: (x0 + self.tile).min(self.width) as i32,
            y1: (y0 + self.tile).min(self.height) as i32,
        }
    }
}

/// Each tile's list of the triangles (of one triangle list) whose bounding box touches it.
#[derive(Default)]
pub struct Bins {
    pub grid: Grid,
    /// `lists[ty * tiles_x + tx]`: indices into the triangle list, ascending.
    pub lists: Vec<Vec<u32>>,
}

/// Bins the set-up triangles by bounding box.
pub fn bin(tris: &[Triangle], cfg: &RasterConfig) -> Bins {
    let mut bins = Bins::default();
    bin_into(tris, cfg, &mut bins);
    bins
}

/// [`bin`] into lists kept from frame to frame.
pub fn bin_into(tris: &[Triangle], cfg: &RasterConfig, bins: &mut Bins) {
    let grid = Grid::new(cfg);
    bins.lists.resize_with(grid.tiles(), Vec::new);
    for l in &mut bins.lists {
        l.clear();
    }
    let lists = &mut bins.lists;
    let tile = TileOf::new(cfg.tile);
    for (i, tri) in tris.iter().enumerate() {
        let (tx0, tx1, ty0, ty1) = (tile.of(tri.x0), tile.of(tri.x1), tile.of(tri.y0), tile.of(tri.y1));
        // Most triangles of a dense mesh lie in one tile (the bench scene's 48,386 touch 55,266
        // tiles): for them one push, without the two loops' state, which LLVM kept on the
        // stack. Setup and binning of a bench-scene frame took 13.41 M instructions with the
        // loops alone, 12.53 M so (callgrind, aniso, 1 thread).
        if tx0 == tx1 && ty0 == ty1 {
            lists[(ty0 * grid.tiles_x + tx0) as usize].push(i as u32);
            continue;
        }
        for ty in ty0..=ty1 {
            for tx in tx0..=tx1 {
                lists[(ty * grid.tiles_x + tx) as usize].push(i as u32);
            }
        }
    }
    bins.grid = grid;
}

/// `p / tile` for pixel coordinates `p` in `0..2^16` (frames are at most
/// [`super::MAX_SIDE`] = 2^14 wide), as a multiplication: the four divisions per triangle (a
/// 32-bit `idiv` each) measured 0.1–0.2 ms of a frame's 2.6 ms of clip + setup + bin at one
/// thread. With `m = ⌊2^32 / tile⌋ + 1 = 2^32 / tile + δ`
/// (`0 < δ ≤ 1`), `p·m / 2^32 = p / tile + p·δ / 2^32`, and the error, below `2^-16`, is less
/// than the distance `1 / tile ≥ 2^-12` from `p / tile` up to the next integer whenever
/// `p / tile` is not one itself: the floor is exact.
#[derive(Clone, Copy)]
struct TileOf {
    m: u64,
}

impl TileOf {
    fn new(tile: u32) -> TileOf {
        debug_assert!((1..=1 << 16).contains(&tile));
        TileOf {
            m: (1u64 << 32) / u64::from(tile) + 1,
        }
    }

    #[inline(always)]
    fn of(self, p: i32) -> u32 {
        debug_assert!((0..1 << 16).contains(&p));
        ((p as u64 * self.m) >> 32) as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The multiplication is the division for every coordinate below 2^16, with every seventh
    /// side from 8 to 4096 (odd and even: the bound does not need an even side) and the ends.
    #[test]
    fn tile_of_is_the_division() {
        for tile in (8..=4096).step_by(7).chain([8, 64, 4096, 4095]) {
            let of = TileOf::new(tile);
            for p in 0..1 << 16 {
                assert_eq!(of.of(p), p as u32 / tile, "{p} / {tile}");
            }
        }
    }
}
