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
    let t = cfg.tile as i32;
    for (i, tri) in tris.iter().enumerate() {
        for ty in tri.y0 / t..=tri.y1 / t {
            for tx in tri.x0 / t..=tri.x1 / t {
                lists[(ty as u32 * grid.tiles_x + tx as u32) as usize].push(i as u32);
            }
        }
    }
    bins.grid = grid;
}
