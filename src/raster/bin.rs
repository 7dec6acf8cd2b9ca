//! Binning: each triangle is appended to the list of every tile its bounding box touches, in
//! submission order. A tile later replays exactly its list, so every pixel sees the triangles
//! that can cover it in the order they were submitted.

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

/// The tile grid of a frame and each tile's triangle list.
pub struct Bins {
    pub tiles_x: u32,
    pub tiles_y: u32,
    pub tile: u32,
    pub width: u32,
    pub height: u32,
    /// `lists[ty * tiles_x + tx]`: indices into the triangle list, ascending.
    pub lists: Vec<Vec<u32>>,
}

impl Bins {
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

/// Bins the set-up triangles by bounding box.
pub fn bin(tris: &[Triangle], cfg: &RasterConfig) -> Bins {
    let mut bins = Bins {
        tiles_x: 0,
        tiles_y: 0,
        tile: cfg.tile,
        width: cfg.width,
        height: cfg.height,
        lists: Vec::new(),
    };
    bin_into(tris, cfg, &mut bins);
    bins
}

/// [`bin`] into lists kept from frame to frame.
pub fn bin_into(tris: &[Triangle], cfg: &RasterConfig, bins: &mut Bins) {
    let tiles_x = cfg.width.div_ceil(cfg.tile);
    let tiles_y = cfg.height.div_ceil(cfg.tile);
    bins.lists.resize_with((tiles_x * tiles_y) as usize, Vec::new);
    for l in &mut bins.lists {
        l.clear();
    }
    let lists = &mut bins.lists;
    let t = cfg.tile as i32;
    for (i, tri) in tris.iter().enumerate() {
        for ty in tri.y0 / t..=tri.y1 / t {
            for tx in tri.x0 / t..=tri.x1 / t {
                lists[(ty as u32 * tiles_x + tx as u32) as usize].push(i as u32);
            }
        }
    }
    bins.tiles_x = tiles_x;
    bins.tiles_y = tiles_y;
    bins.tile = cfg.tile;
    bins.width = cfg.width;
    bins.height = cfg.height;
}
