//! What happens to one 2×2 quad once its coverage is known: depth test, perspective-correct
//! interpolation, shading and the write. The tiled rasterizer and the naive oracle both call
//! [`shade_quad`], so they can only differ in *which* quads they visit, never in what a quad
//! computes; deferred tiles interpolate with the same expressions ([`bary_depth`],
//! [`interpolate_lane`], `raster::gather`).
//!
//! Lanes are numbered `0 = (x, y)`, `1 = (x+1, y)`, `2 = (x, y+1)`, `3 = (x+1, y+1)`. Lanes
//! that are not shaded are still interpolated ("helper" lanes, as on a GPU), so that
//! `ddx`/`ddy` see the whole quad. Every lane value is the same expression of the same inputs
//! whether or not it is shaded, so which lanes are interpolated cannot change a bit of the
//! result.

use super::setup::Triangle;
use super::{Blend, MAX_VARYINGS, Shader};
use glam::{Vec2, Vec3, Vec4};

/// The interpolated varyings of the four lanes of a quad, varying-major: `vary[k][l]` is
/// varying `k` at lane `l`. Interpolation computes a varying at all four lanes in one
/// four-wide step ([`interpolate`]); lane-major, each lane was a row to transpose into.
pub struct Quad {
    pub vary: [[f32; 4]; MAX_VARYINGS],
}

impl Quad {
    /// A quad of zeros.
    pub fn zero() -> Quad {
        Quad {
            vary: [[0.0; 4]; MAX_VARYINGS],
        }
    }

    /// The quad whose lane `l` has the varyings `lanes[l]`.
    pub fn from_lanes(lanes: [[f32; MAX_VARYINGS]; 4]) -> Quad {
        Quad {
            vary: core::array::from_fn(|k| core::array::from_fn(|l| lanes[l][k])),
        }
    }
}

/// One covered pixel as its shader sees it.
pub struct Fragment<'a> {
    quad: &'a Quad,
    lane: usize,
    /// Pixel coordinates.
    pub x: i32,
    pub y: i32,
    /// Screen-space depth `z/w` in [0, 1].
    pub depth: f32,
    /// Whether the triangle faces the viewer; a two-sided shader flips its normal when not.
    pub front: bool,
}

impl<'a> Fragment<'a> {
    /// A fragment of lane `lane` of `quad`: what the rasterizer hands a shader. Public so that
    /// benches and tests can run a shader on fragments of their own making.
    pub fn new(quad: &'a Quad, lane: usize, x: i32, y: i32, depth: f32, front: bool) -> Fragment<'a> {
        Fragment {
            quad,
            lane: lane & 3,
            x,
            y,
            depth,
            front,
        }
    }

    /// Varying `k` at this pixel.
    #[inline(always)]
    pub fn get(&self, k: usize) -> f32 {
        self.quad.vary[k][self.lane]
    }
    #[inline(always)]
    pub fn vec2(&self, k: usize) -> Vec2 {
        Vec2::new(self.get(k), self.get(k + 1))
    }
    #[inline(always)]
    pub fn vec3(&self, k: usize) -> Vec3 {
        Vec3::new(self.get(k), self.get(k + 1), self.get(k + 2))
    }
    #[inline(always)]
    pub fn vec4(&self, k: usize) -> Vec4 {
        Vec4::new(self.get(k), self.get(k + 1), self.get(k + 2), self.get(k + 3))
    }
    /// `∂/∂x` of varying `k`: the difference across this pixel's quad row (coarse, like a
    /// GPU's `dFdx`). `k` must be in the shader's [`Shader::DERIVATIVES`].
    #[inline(always)]
    pub fn ddx(&self, k: usize) -> f32 {
        let row = self.lane & 2;
        self.quad.vary[k][row + 1] - self.quad.vary[k][row]
    }
    /// `∂/∂y` of varying `k`: the difference down this pixel's quad column.
    #[inline(always)]
    pub fn ddy(&self, k: usize) -> f32 {
        let col = self.lane & 1;
        self.quad.vary[k][col + 2] - self.quad.vary[k][col]
    }
}

/// A batch of visible pixels in lanes (structure of arrays): what the deferred tiles hand
/// [`Shader::pixels`]. Lane `i` is pixel `(x[i], y[i])`: every varying, and for the varyings
/// the shader differentiates ([`Shader::DERIVATIVES`]) their values at its quad's row partner
/// `(x ^ 1, y)` and column partner `(x, y ^ 1)`, each interpolated exactly as the forward path
/// interpolates that lane of the quad. So a shader reads a varying of all the lanes as one
/// array, where a batch of [`Fragment`]s is one quad per pixel read a float at a time.
pub struct Pixels<const N: usize> {
    /// `vary[k][i]`: varying `k` at pixel `i`.
    pub vary: [[f32; N]; MAX_VARYINGS],
    /// `row[k][i]`, `column[k][i]`: derivative varying `k` at pixel `i`'s row and column
    /// partners (only the slots of [`Shader::DERIVATIVES`] are kept).
    pub row: [[f32; N]; MAX_VARYINGS],
    pub column: [[f32; N]; MAX_VARYINGS],
    pub x: [i32; N],
    pub y: [i32; N],
    /// Screen-space depth `z/w`.
    pub depth: [f32; N],
    /// Whether each pixel's triangle faces the viewer.
    pub front: [bool; N],
}

impl<const N: usize> Pixels<N> {
    /// A batch of zeros, to be filled.
    pub fn new() -> Pixels<N> {
        Pixels {
            vary: [[0.0; N]; MAX_VARYINGS],
            row: [[0.0; N]; MAX_VARYINGS],
            column: [[0.0; N]; MAX_VARYINGS],
            x: [0; N],
            y: [0; N],
            depth: [0.0; N],
            front: [true; N],
        }
    }

    /// Varying `k` at every pixel.
    #[inline(always)]
    pub fn get(&self, k: usize) -> &[f32; N] {
        &self.vary[k]
    }

    /// `∂/∂x` of derivative varying `k` at every pixel: [`Fragment::ddx`]'s difference, the
    /// right pixel of the quad row less the left one.
    #[inline(always)]
    pub fn ddx(&self, k: usize) -> [f32; N] {
        odd_less_even(&self.vary[k], &self.row[k], &self.x)
    }

    /// `∂/∂y` of derivative varying `k` at every pixel: [`Fragment::ddy`]'s difference, the
    /// bottom pixel of the quad column less the top one.
    #[inline(always)]
    pub fn ddy(&self, k: usize) -> [f32; N] {
        odd_less_even(&self.vary[k], &self.column[k], &self.y)
    }

    /// The lane of pixel `i` in its quad.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> usize {
        (self.x[i] & 1) as usize | ((self.y[i] & 1) as usize) << 1
    }

    /// Sets pixel `i` to lane `lane` of `quad` at `(x, y)`: its varyings, and every slot at
    /// its row and column partners (`lane ^ 1`, `lane ^ 2`), as the shading pass would have
    /// interpolated them. For batches made outside a tile (tests, benches).
    pub fn set_lane(&mut self, i: usize, quad: &Quad, lane: usize, (x, y): (i32, i32), depth: f32, front: bool) {
        for k in 0..MAX_VARYINGS {
            self.vary[k][i] = quad.vary[k][lane];
            self.row[k][i] = quad.vary[k][lane ^ 1];
            self.column[k][i] = quad.vary[k][lane ^ 2];
        }
        (self.x[i], self.y[i], self.depth[i], self.front[i]) = (x, y, depth, front);
    }

    /// Pixel `i` as its quad, its own lane with every varying and its partners with the
    /// derivative varyings `derivatives`: what [`Shader::pixels`]' default hands
    /// [`Shader::fragments`]. The other slots are zero.
    pub fn quad(&self, i: usize, derivatives: core::ops::Range<usize>) -> Quad {
        let lane = self.lane(i);
        let mut q = Quad::zero();
        for k in 0..MAX_VARYINGS {
            q.vary[k][lane] = self.vary[k][i];
        }
        for k in derivatives {
            q.vary[k][lane ^ 1] = self.row[k][i];
            q.vary[k][lane ^ 2] = self.column[k][i];
        }
        q
    }
}

/// Per pixel, the value at the odd coordinate (`at`) of a quad pair less the one at the even:
/// `partner − own` where the pixel's own coordinate is even, `own − partner` where it is odd
/// (both computed and one kept: negating one difference would turn a +0 into −0).
///
/// A plain loop, not `array::from_fn`: called from the shaders' AVX2 batches, its closure
/// was left out of line, compiled without AVX2 and unvectorised (53 instructions a pixel for
/// fabric's four derivatives).
#[inline(always)]
fn odd_less_even<const N: usize>(own: &[f32; N], partner: &[f32; N], at: &[i32; N]) -> [f32; N] {
    let mut out = [0.0; N];
    for i in 0..N {
        let (rising, falling) = (partner[i] - own[i], own[i] - partner[i]);
        out[i] = if at[i] & 1 == 0 { rising } else { falling };
    }
    out
}

/// [`Shader::pixels`]' default: each pixel of `p` as its quad ([`Pixels::quad`]), the batch
/// shaded through [`Shader::fragments`], so the same bits as the batches of fragments.
pub fn pixels_as_fragments<S: Shader + ?Sized, const N: usize>(shader: &S, p: &Pixels<N>, mask: u32) -> [Vec3; N] {
    let quads: [Quad; N] = core::array::from_fn(|i| p.quad(i, S::DERIVATIVES));
    let frags: [Fragment<'_>; N] =
        core::array::from_fn(|i| Fragment::new(&quads[i], p.lane(i), p.x[i], p.y[i], p.depth[i], p.front[i]));
    shader.fragments(&frags, mask)
}

impl<const N: usize> Default for Pixels<N> {
    fn default() -> Self {
        Self::new()
    }
}

/// The pixels a quad may write: a window of the frame, row-major with `stride`, whose top-left
/// pixel is `(x0, y0)`. A tile is one window; the naive oracle's whole frame is another. Made
/// by `target::Buffers::target`, whose padding to even sides puts all four pixels of every
/// quad of the window in the buffers.
pub struct Target<'a> {
    pub color: &'a mut [Vec3],
    pub depth: &'a mut [f32],
    pub x0: i32,
    pub y0: i32,
    pub stride: usize,
}

impl Target<'_> {
    #[inline(always)]
    pub fn index(&self, x: i32, y: i32) -> usize {
        (y - self.y0) as usize * self.stride + (x - self.x0) as usize
    }
}

/// Lane offsets within a quad.
pub const LANE_DX: [i32; 4] = [0, 1, 0, 1];
pub const LANE_DY: [i32; 4] = [0, 0, 1, 1];

/// The edge values `e[i][l]` of edge `i` at lane `l` of one quad.
pub type Lanes = [[i64; 4]; 3];

/// The coverage mask of a quad (bit `l` = lane `l`) from its edge values, with the fill rule.
#[inline(always)]
pub fn coverage(tri: &Triangle, e: &Lanes) -> u32 {
    coverage_biased(tri.bias, e)
}

/// [`coverage`] with the triangle's fill-rule biases given.
#[inline(always)]
pub fn coverage_biased(bias: [i8; 3], e: &Lanes) -> u32 {
    let bias = bias.map(i64::from);
    let mut mask = 0;
    for l in 0..4 {
        // Inside ⇔ every biased edge value is ≥ 0 ⇔ their bitwise OR has no sign bit.
        let any_out = (e[0][l] + bias[0]) | (e[1][l] + bias[1]) | (e[2][l] + bias[2]);
        mask |= ((any_out >= 0) as u32) << l;
    }
    mask
}

/// The edge values `e[i][l]` of the quad whose top-left pixel is `(qx, qy)`, each evaluated
/// from scratch (the tiled walk steps them incrementally; integers, so the values are equal).
#[inline(always)]
pub fn edges_at(tri: &Triangle, qx: i32, qy: i32) -> Lanes {
    tri.edges
        .map(|edge| core::array::from_fn(|l| edge.at(qx + LANE_DX[l], qy + LANE_DY[l])))
}

/// A quad's edge values as floats, `e[i][l] as f32`: the only form in which interpolation
/// reads them. Converting an integer rounds it to nearest whatever width holds it, so the
/// walk may convert through `i32` where the values fit (`step`) and get these bits.
pub type LaneFloats = [[f32; 4]; 3];

/// [`LaneFloats`] of edge values, converted from `i64`.
#[inline(always)]
pub fn lane_floats(e: &Lanes) -> LaneFloats {
    e.map(|edge| edge.map(|v| v as f32))
}

/// The screen-space barycentrics of a quad's lanes, vertex-major: `b[j][l]` is vertex `j`'s
/// weight at lane `l`.
pub type Bary = [[f32; 4]; 3];

/// Screen-space barycentrics and depth of each lane (z/w is affine in screen space): each
/// lane's [`bary_depth`], computed four lanes at a time (in SSE2 registers on x86-64: `imp`).
#[inline(always)]
pub fn lane_depths(tri: &Triangle, e: &LaneFloats) -> (Bary, [f32; 4]) {
    imp::lane_depths(tri, e)
}

/// The barycentrics and depth of one pixel from its three edge values (as floats).
#[inline(always)]
pub fn bary_depth(tri: &Triangle, e: [f32; 3]) -> ([f32; 3], f32) {
    let b = [e[0] * tri.inv_area, e[1] * tri.inv_area, e[2] * tri.inv_area];
    (b, b[0] * tri.z[0] + b[1] * tri.z[1] + b[2] * tri.z[2])
}

/// The three edge values at the centre of pixel `(x, y)`.
#[inline(always)]
pub fn pixel_edges(tri: &Triangle, x: i32, y: i32) -> [i64; 3] {
    tri.edges.map(|e| e.at(x, y))
}

/// [`bary_depth`] of a pixel from its edge values as integers ([`pixel_edges`]): for pixel
/// `(x, y)`, lane `(x & 1) + 2·(y & 1)` of [`lane_depths`] of the quad that holds it, the same
/// bits (the edge values are the same integers).
#[inline(always)]
pub fn edges_depth(tri: &Triangle, e: [i64; 3]) -> ([f32; 3], f32) {
    bary_depth(tri, e.map(|v| v as f32))
}

/// The edge values of the quad partners of pixel `(x, y)`, from its own (`e`): its row
/// partner `(x ^ 1, y)` one step of `a` away, its column partner `(x, y ^ 1)` one step of
/// `b`. Integer steps, so they are the values [`pixel_edges`] gives there, without its six
/// multiplications.
#[inline(always)]
pub fn partner_edges(tri: &Triangle, e: [i64; 3], x: i32, y: i32) -> [[i64; 3]; 2] {
    // +1 towards a partner right or below (even coordinates), −1 left or above (odd).
    let (dx, dy) = (1 - 2 * i64::from(x & 1), 1 - 2 * i64::from(y & 1));
    [
        core::array::from_fn(|i| e[i] + dx * tri.edges[i].a()),
        core::array::from_fn(|i| e[i] + dy * tri.edges[i].b()),
    ]
}

/// Perspective-correct varyings (interpolate attr/w and 1/w, divide), every varying at every
/// lane, each lane's [`interpolate_lane`] computed four lanes at a time (in SSE2 registers on
/// x86-64: `imp`). `vary` is the triangle's ([`super::setup::Batch::vary_of`]).
#[inline(always)]
pub fn interpolate<S: Shader>(tri: &Triangle, vary: &[f32], bary: &Bary) -> Quad {
    let mut quad = Quad::zero();
    if S::INTERPOLATED > 0 {
        imp::interpolate(tri, &vary[..3 * S::INTERPOLATED], S::INTERPOLATED, bary, &mut quad);
    }
    quad
}

/// The varyings `slots` of one pixel, from its barycentrics: a lane of [`interpolate`], and
/// what the deferred path's baseline gather (`raster::gather::rows`) calls for a pixel.
#[inline(always)]
pub fn interpolate_lane<S: Shader>(
    tri: &Triangle,
    vary: &[f32],
    bary: &[f32; 3],
    slots: core::ops::Range<usize>,
    out: &mut [f32; MAX_VARYINGS],
) {
    if S::INTERPOLATED > 0 {
        let n = S::INTERPOLATED;
        let v = [&vary[..n], &vary[n..2 * n], &vary[2 * n..3 * n]];
        let p = [bary[0] * tri.inv_w[0], bary[1] * tri.inv_w[1], bary[2] * tri.inv_w[2]];
        let r = 1.0 / (p[0] + p[1] + p[2]);
        for k in slots {
            out[k] = (p[0] * v[0][k] + p[1] * v[1][k] + p[2] * v[2][k]) * r;
        }
    }
}

/// The lanes of `mask` whose depth `z` passes the LESS test against the target (NaN fails).
/// Every lane is compared at once ([`super::quad32`]), without a branch per lane (the lanes
/// of small triangles are unpredictable): the target's buffers are padded to even sides
/// (`target::Buffers`), so all four pixels of a quad are there to read even where an odd
/// frame edge cuts it.
#[inline(always)]
pub fn depth_pass(target: &Target<'_>, qx: i32, qy: i32, z: &[f32; 4], mask: u32) -> u32 {
    super::quad32::less(target.depth, target.index(qx, qy), target.stride, z, mask)
}

/// Writes `value[l]` into lane `l`'s pixel of `buf` for the lanes in `mask` and leaves the
/// others as they were: four stores, with no branch per lane. `buf` is row-major with
/// `stride`, and `i` is the index of the quad's top-left pixel (see [`super::quad32`]).
#[inline(always)]
pub fn store_lanes<T: Copy>(buf: &mut [T], i: usize, stride: usize, mask: u32, value: [T; 4]) {
    let (top, bottom) = buf[i..i + stride + 2].split_at_mut(stride);
    let (top, bottom) = (&mut top[..2], &mut bottom[..2]);
    for l in 0..4 {
        let px = if l < 2 { &mut top[l] } else { &mut bottom[l - 2] };
        *px = if mask & (1 << l) != 0 { value[l] } else { *px };
    }
}

/// The lanes set in `mask`, in order.
#[inline(always)]
pub fn lanes(mut mask: u32) -> impl Iterator<Item = usize> {
    core::iter::from_fn(move || {
        (mask != 0).then(|| {
            let l = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            l
        })
    })
}

/// Depth-tests, interpolates, shades and writes the covered lanes (`mask`) of the quad whose
/// top-left pixel is `(qx, qy)`; `e[i][l]` is edge `i` at lane `l` ([`LaneFloats`]), and
/// `vary` the triangle's varyings. Returns how many lanes were shaded.
#[inline(always)]
pub fn shade_quad<S: Shader>(
    shader: &S,
    tri: &Triangle,
    vary: &[f32],
    (qx, qy): (i32, i32),
    e: &LaneFloats,
    mut mask: u32,
    target: &mut Target<'_>,
) -> u64 {
    let (bary, z) = lane_depths(tri, e);
    if S::DEPTH_TEST {
        mask = depth_pass(target, qx, qy, &z, mask);
        if mask == 0 {
            return 0;
        }
    }
    let quad = interpolate::<S>(tri, vary, &bary);
    let frags: [Fragment<'_>; 4] = core::array::from_fn(|l| Fragment {
        quad: &quad,
        lane: l,
        x: qx + LANE_DX[l],
        y: qy + LANE_DY[l],
        depth: z[l],
        front: tri.front,
    });
    let colors = shader.fragments(&frags, mask);
    let (i, stride) = (target.index(qx, qy), target.stride);
    match S::BLEND {
        Blend::Replace => store_lanes(target.color, i, stride, mask, colors),
        Blend::Add => {
            for l in lanes(mask) {
                target.color[target.index(frags[l].x, frags[l].y)] += colors[l];
            }
        }
    }
    if S::DEPTH_TEST {
        super::quad32::store(target.depth, i, stride, mask, z);
    }
    u64::from(mask.count_ones())
}

/// [`lane_depths`] and [`interpolate`] on x86-64: one SSE2 register per vertex's weights,
/// per depth and per varying, every product and sum four lanes at once. Written as loops over
/// arrays, LLVM's SLP vectoriser packed lanes of different edges together and spent more
/// shuffles than arithmetic: a covered quad's depth took 67 instructions, 45 here, and Gouraud's
/// tile stage 123.5 M instructions a frame, 101.0 M here. The same `×`, `+` and `÷` in the same
/// order as `portable`, so the same bits.
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod imp {
    use super::{Bary, LaneFloats, Quad, Triangle};
    use core::arch::x86_64::{__m128, _mm_add_ps, _mm_div_ps, _mm_loadu_ps, _mm_mul_ps, _mm_set1_ps, _mm_storeu_ps};

    // SAFETY (every `unsafe` block below): SSE2 register arithmetic, and loads and stores of
    // four floats from and into `[f32; 4]` arrays; this module is compiled only where SSE2
    // is enabled for the whole build.

    #[inline(always)]
    fn load(a: &[f32; 4]) -> __m128 {
        // SAFETY: see the module comment.
        unsafe { _mm_loadu_ps(a.as_ptr()) }
    }

    #[inline(always)]
    fn store(a: &mut [f32; 4], v: __m128) {
        // SAFETY: see the module comment.
        unsafe { _mm_storeu_ps(a.as_mut_ptr(), v) }
    }

    #[inline(always)]
    pub fn lane_depths(tri: &Triangle, e: &LaneFloats) -> (Bary, [f32; 4]) {
        // SAFETY: see the module comment.
        unsafe {
            let ia = _mm_set1_ps(tri.inv_area);
            let b = [0, 1, 2].map(|j| _mm_mul_ps(load(&e[j]), ia));
            let z = _mm_add_ps(
                _mm_add_ps(
                    _mm_mul_ps(b[0], _mm_set1_ps(tri.z[0])),
                    _mm_mul_ps(b[1], _mm_set1_ps(tri.z[1])),
                ),
                _mm_mul_ps(b[2], _mm_set1_ps(tri.z[2])),
            );
            let (mut bo, mut zo) = ([[0.0; 4]; 3], [0.0; 4]);
            for j in 0..3 {
                store(&mut bo[j], b[j]);
            }
            store(&mut zo, z);
            (bo, zo)
        }
    }

    #[inline(always)]
    pub fn interpolate(tri: &Triangle, vary: &[f32], n: usize, bary: &Bary, quad: &mut Quad) {
        let v = [&vary[..n], &vary[n..2 * n], &vary[2 * n..3 * n]];
        // SAFETY: see the module comment.
        unsafe {
            let p = [0, 1, 2].map(|j| _mm_mul_ps(load(&bary[j]), _mm_set1_ps(tri.inv_w[j])));
            let r = _mm_div_ps(_mm_set1_ps(1.0), _mm_add_ps(_mm_add_ps(p[0], p[1]), p[2]));
            for k in 0..n {
                let s = _mm_add_ps(
                    _mm_add_ps(
                        _mm_mul_ps(p[0], _mm_set1_ps(v[0][k])),
                        _mm_mul_ps(p[1], _mm_set1_ps(v[1][k])),
                    ),
                    _mm_mul_ps(p[2], _mm_set1_ps(v[2][k])),
                );
                store(&mut quad.vary[k], _mm_mul_ps(s, r));
            }
        }
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
mod imp {
    pub use super::portable::{interpolate, lane_depths};
}

/// [`lane_depths`] and [`interpolate`] lane by lane: what other targets run, and the
/// reference of the tests.
#[cfg_attr(all(target_arch = "x86_64", target_feature = "sse2"), allow(dead_code))]
mod portable {
    use super::{Bary, LaneFloats, Quad, Triangle};

    #[inline(always)]
    pub fn lane_depths(tri: &Triangle, e: &LaneFloats) -> (Bary, [f32; 4]) {
        let mut b = [[0.0f32; 4]; 3];
        for j in 0..3 {
            for l in 0..4 {
                b[j][l] = e[j][l] * tri.inv_area;
            }
        }
        let mut z = [0.0f32; 4];
        for l in 0..4 {
            z[l] = b[0][l] * tri.z[0] + b[1][l] * tri.z[1] + b[2][l] * tri.z[2];
        }
        (b, z)
    }

    #[inline(always)]
    pub fn interpolate(tri: &Triangle, vary: &[f32], n: usize, bary: &Bary, quad: &mut Quad) {
        let v = [&vary[..n], &vary[n..2 * n], &vary[2 * n..3 * n]];
        let mut p = [[0.0f32; 4]; 3];
        for j in 0..3 {
            for l in 0..4 {
                p[j][l] = bary[j][l] * tri.inv_w[j];
            }
        }
        let mut r = [0.0f32; 4];
        for l in 0..4 {
            r[l] = 1.0 / (p[0][l] + p[1][l] + p[2][l]);
        }
        for k in 0..n {
            for l in 0..4 {
                quad.vary[k][l] = (p[0][l] * v[0][k] + p[1][l] * v[1][k] + p[2][l] * v[2][k]) * r[l];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::xorshift::XorShift32;

    /// A pixel's lane of a [`Pixels`] batch, built from its quad, reads as its [`Fragment`]
    /// does: the same varyings and the same bits of `ddx` and `ddy`, for every lane of random
    /// quads; and [`Pixels::quad`] gives a quad whose fragment reads the same again.
    #[test]
    fn pixels_read_as_their_fragments() {
        let mut rng = XorShift32(0x9e37_79b9);
        let mut value = || f32::from_bits(rng.bits() & 0xbfff_ffff);
        for case in 0..500 {
            let quad = Quad {
                vary: core::array::from_fn(|_| core::array::from_fn(|_| value())),
            };
            let mut p = Pixels::<4>::new();
            let (qx, qy) = (2 * (case % 7) - 6, 2 * (case / 7) - 40);
            for l in 0..4 {
                p.set_lane(l, &quad, l, (qx + LANE_DX[l], qy + LANE_DY[l]), 0.5, true);
                assert_eq!(p.lane(l), l);
            }
            for l in 0..4 {
                let f = Fragment::new(&quad, l, p.x[l], p.y[l], 0.5, true);
                let q = p.quad(l, 0..MAX_VARYINGS);
                let g = Fragment::new(&q, l, p.x[l], p.y[l], 0.5, true);
                for k in 0..MAX_VARYINGS {
                    let bits = |v: f32| v.to_bits();
                    assert_eq!(bits(p.get(k)[l]), bits(f.get(k)), "case {case}, lane {l}, varying {k}");
                    assert_eq!(bits(p.ddx(k)[l]), bits(f.ddx(k)), "case {case}, lane {l}, ddx {k}");
                    assert_eq!(bits(p.ddy(k)[l]), bits(f.ddy(k)), "case {case}, lane {l}, ddy {k}");
                    assert_eq!(
                        [g.get(k), g.ddx(k), g.ddy(k)].map(bits),
                        [f.get(k), f.ddx(k), f.ddy(k)].map(bits),
                        "case {case}, lane {l}, varying {k} through Pixels::quad"
                    );
                }
            }
        }
    }

    /// The partners' edge values stepped from a pixel's own are `Edge::at` at the partners,
    /// for pixels of both parities and triangles up to the guard band's extents.
    #[test]
    fn partner_edges_are_the_edges_at_the_partners() {
        let mut rng = XorShift32(0x0da7_7e55);
        for case in 0..4000 {
            let scale = [4, 4096, 1 << 16, 1 << 27][case % 4];
            let mut p = || {
                let r = |rng: &mut XorShift32| (rng.bits() % (2 * scale as u32)) as i64 - scale;
                [r(&mut rng), r(&mut rng)]
            };
            let tri = Triangle::for_test([p(), p(), p()]);
            let (x, y) = ((rng.bits() % 4096) as i32 - 2048, (rng.bits() % 4096) as i32 - 2048);
            let [row, column] = partner_edges(&tri, pixel_edges(&tri, x, y), x, y);
            assert_eq!(
                row,
                pixel_edges(&tri, x ^ 1, y),
                "case {case}, row partner of ({x}, {y})"
            );
            assert_eq!(
                column,
                pixel_edges(&tri, x, y ^ 1),
                "case {case}, column partner of ({x}, {y})"
            );
        }
    }

    /// The SSE2 depths and interpolation (`imp`) equal the lane-by-lane loops (`portable`)
    /// bit for bit, on random bits (NaN, ∞, subnormals and zeros of both signs among them)
    /// and on ordinary triangles, for every varying count. A NaN is compared as NaN: Rust
    /// leaves its sign and payload unspecified (LLVM may swap a product's operands), and
    /// nothing downstream reads them.
    #[test]
    fn quad_arithmetic_equals_the_lane_by_lane_reference() {
        let mut rng = XorShift32(0x1a2b_3c4d);
        let pick = [0.0f32, -0.0, 1.0, -1.0, f32::INFINITY, f32::NAN, 1e-40, 3e38];
        let mut value = |wild: bool| {
            let b = rng.bits();
            match b % 4 {
                0 if wild => f32::from_bits(rng.bits()),
                1 if wild => pick[(b >> 8) as usize % pick.len()],
                _ => (rng.bits() % 2001) as f32 / 1000.0 - 1.0,
            }
        };
        let bits = |a: &[[f32; 4]]| {
            let canonical = |v: f32| if v.is_nan() { f32::NAN.to_bits() } else { v.to_bits() };
            a.iter().flatten().map(|&v| canonical(v)).collect::<Vec<_>>()
        };
        for case in 0..20_000 {
            let wild = case % 2 == 0;
            let mut tri = Triangle::for_test([[0, 0], [256, 0], [0, 256]]);
            tri.z = core::array::from_fn(|_| value(wild));
            tri.inv_w = core::array::from_fn(|_| value(wild));
            tri.inv_area = value(wild);
            let e: LaneFloats = core::array::from_fn(|_| core::array::from_fn(|_| 1e3 * value(wild)));
            let (b, z) = imp::lane_depths(&tri, &e);
            let (pb, pz) = portable::lane_depths(&tri, &e);
            assert_eq!(bits(&b), bits(&pb), "case {case}: barycentrics");
            assert_eq!(bits(&[z]), bits(&[pz]), "case {case}: depths");
            let n = 1 + case % MAX_VARYINGS;
            let vary: Vec<f32> = (0..3 * n).map(|_| value(wild)).collect();
            let (mut q, mut pq) = (Quad::zero(), Quad::zero());
            imp::interpolate(&tri, &vary, n, &b, &mut q);
            portable::interpolate(&tri, &vary, n, &b, &mut pq);
            assert_eq!(bits(&q.vary), bits(&pq.vary), "case {case}: {n} varyings");
        }
    }
}
