//! Blinn–Phong, the baseline of the paper's Table 1: `gouraud` evaluates it at the vertices
//! and interpolates the colour, `phong` evaluates it per pixel from the interpolated normal.
//!
//! `c = ambient · albedo + Σ_lights E · (albedo · max(0, N·L) + specular · max(0, N·H)^shininess)`,
//! the fixed-function OpenGL model (no 1/π, no normalisation of the lobe), with the specular term
//! only where `N·L > 0`.

use super::{Gather, LightU, Uniforms, facing_normal};
use crate::math;
use crate::math::lanes::{V3, any, each, select};
use crate::math::simd::Isa;
use crate::mesh::Vertex;
use crate::raster::vertex::BATCH;
use crate::raster::{ClipVertex, Color, Fragment, Pixels, Shader};
use crate::scene::Material;
use glam::Vec3;

/// Material constants in the form the loops want.
#[derive(Clone, Copy, Debug)]
pub struct BlinnPhong {
    pub albedo: Vec3,
    pub specular: Vec3,
    pub shininess: f32,
}

impl From<&Material> for BlinnPhong {
    fn from(m: &Material) -> Self {
        BlinnPhong {
            albedo: m.albedo.into(),
            specular: m.specular.into(),
            shininess: m.shininess,
        }
    }
}

/// Outgoing radiance towards `v` at `p` with unit normal `n`.
#[inline]
pub fn shade(u: &Uniforms, m: &BlinnPhong, p: Vec3, n: Vec3, v: Vec3) -> Vec3 {
    shade_lanes(u, m, [p], [n], [v], [true])[0]
}

/// [`shade`] for the `active` ones of `N` points at once: the same expressions lane by lane,
/// with the one costly function, `pow`, run once for all lanes
/// ([`math::pow`](mod@math::pow), SIMD). Each lane equals the one-lane result bit for bit;
/// inactive lanes return the ambient term.
#[inline]
pub fn shade_lanes<const N: usize>(
    u: &Uniforms,
    m: &BlinnPhong,
    p: [Vec3; N],
    n: [Vec3; N],
    v: [Vec3; N],
    active: [bool; N],
) -> [Vec3; N] {
    let [p, n, v] = [p, n, v].map(V3::from_vecs);
    let mut c = [V3::splat(Vec3::ZERO)];
    shade_sides_in::<N, 1, false>(u, m, [p, n, v], active, &mut c);
    each(|i| c[0].lane(i))
}

/// The colour of each lane on `SIDES` sides, into `c`: with one, the side whose normal is
/// given; with two, that side and then its back, whose normal is the negated one (Gouraud's
/// vertices, which light both).
#[inline(always)]
fn shade_sides_in<const N: usize, const SIDES: usize, const AVX2: bool>(
    u: &Uniforms,
    m: &BlinnPhong,
    at: [V3<N>; 3],
    active: [bool; N],
    c: &mut [V3<N>; SIDES],
) {
    *c = [V3::splat(u.ambient * m.albedo); SIDES];
    let s = Surface { u, m, at, active };
    for l in &u.lights {
        light_in::<N, SIDES, AVX2>(&s, l, c);
    }
}

/// What every light of [`shade_sides_in`] reads: the uniforms, the material, the points,
/// normals and view directions in lanes, and which lanes are live.
struct Surface<'a, const N: usize> {
    u: &'a Uniforms,
    m: &'a BlinnPhong,
    at: [V3<N>; 3],
    active: [bool; N],
}

/// One light's term of [`shade_sides_in`], added into `c` where the light reaches, as a call
/// of its own in the copy's instruction set, with `pow` inlined into it.
///
/// With the light loop inline in the batch and `pow` a call, the lanes that live across that
/// call went through the stack a scalar at a time, as in the fabric's loop
/// (`shade::fabric`'s `light_in`); here only `c` crosses a call, by reference. Phong's tile
/// stage: 133.9 → 128.6 M instructions a frame.
#[inline(always)]
fn light_in<const N: usize, const SIDES: usize, const AVX2: bool>(
    s: &Surface<'_, N>,
    l: &LightU,
    c: &mut [V3<N>; SIDES],
) {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        if s.u.isa.avx512() {
            // SAFETY: an `Isa` says AVX-512 only where the CPU has it (`math::simd`).
            return unsafe { light_avx512(s, l, c) };
        }
        // SAFETY: `AVX2` is true only inside the `_avx2` and `_avx512` copies, which run only
        // where the CPU has AVX2.
        return unsafe { light_avx2(s, l, c) };
    }
    light_call(s, l, c)
}

#[inline(never)]
fn light_call<const N: usize, const SIDES: usize>(s: &Surface<'_, N>, l: &LightU, c: &mut [V3<N>; SIDES]) {
    light(s, l, c)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
#[inline(never)]
fn light_avx2<const N: usize, const SIDES: usize>(s: &Surface<'_, N>, l: &LightU, c: &mut [V3<N>; SIDES]) {
    light(s, l, c)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512dq,avx512vl,avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
#[inline(never)]
fn light_avx512<const N: usize, const SIDES: usize>(s: &Surface<'_, N>, l: &LightU, c: &mut [V3<N>; SIDES]) {
    light(s, l, c)
}

/// The model's light term, `E · (albedo · N·L + specular · max(0, N·H)^shininess)` where
/// `N·L > 0`.
///
/// Two sides share one evaluation: the back's normal is `−n`, and negation is exact in every
/// product and sum of a dot product, so the back's `N·L` and `N·H` are exactly `−N·L` and
/// `−N·H` of the front. At most one side of a lane is lit, so the term is evaluated once, on
/// the lit side's values, and added to that side: the bits of two one-sided calls at half
/// the work. Gouraud's vertex stage, which lights both sides of every vertex, took 1.29 ms
/// a frame of the bench scene at 1 thread with a lane a side, 0.77 ms with a lane a vertex.
#[inline(always)]
fn light<const N: usize, const SIDES: usize>(s: &Surface<'_, N>, l: &LightU, c: &mut [V3<N>; SIDES]) {
    const { assert!(SIDES == 1 || SIDES == 2) };
    let (u, m, active) = (s.u, s.m, &s.active);
    let [pv, nv, vv] = &s.at;
    let (ldir, e) = u.incident_lanes(l, *pv);
    let ndl = nv.dot(ldir);
    let front: [bool; N] = each(|i| ndl[i] > 0.0);
    let ndl = on_lit_side::<N, SIDES>(front, ndl);
    let lit: [bool; N] = each(|i| active[i] && ndl[i] > 0.0);
    if !any(lit) {
        return;
    }
    let h = (ldir + *vv).normalize_or_zero();
    let ndh = on_lit_side::<N, SIDES>(front, nv.dot(h));
    // Unlit lanes raise ½ to the shininess: a dummy on pow's fast path, never used.
    let ndh = select(lit, each(|i| ndh[i].max(0.0)), [0.5; N]);
    let spec = math::pow::pow_lanes_inline(ndh, [m.shininess; N]);
    let add = e * (V3::splat(m.albedo).scale(ndl) + V3::splat(m.specular).scale(spec));
    for (k, c) in c.iter_mut().enumerate() {
        // With one side, a lit lane is a front one.
        let here = if SIDES == 1 {
            lit
        } else {
            each(|i| lit[i] && front[i] == (k == 0))
        };
        *c = V3::select(here, *c + add, *c);
    }
}

/// A dot product with the normal, as the side of each lane that `front` says can be lit sees
/// it: the back's is the negation (see [`light`]).
#[inline(always)]
fn on_lit_side<const N: usize, const SIDES: usize>(front: [bool; N], x: [f32; N]) -> [f32; N] {
    if SIDES == 1 {
        x
    } else {
        select(front, x, each(|i| -x[i]))
    }
}

/// Table 1, "Gouraud shading". Varyings: front colour (0..3), back colour (3..6): the vertex
/// does not know which side of its triangles will be seen, so it lights both, and setup keeps
/// the colour of the side each triangle shows ([`Shader::TWO_SIDED`]), which the tiles
/// interpolate alone.
pub struct Gouraud {
    pub u: Uniforms,
    pub m: BlinnPhong,
}

impl Shader for Gouraud {
    type Vertex = Vertex;
    const VARYINGS: usize = 6;
    const TWO_SIDED: bool = true;
    const COLOR: Color = Color::Varyings;

    fn vertex(&self, v: &Vertex) -> crate::raster::ClipVertex {
        let mut out = self.u.clip(v);
        let view = (self.u.eye - v.position).normalize_or_zero();
        let front = shade(&self.u, &self.m, v.position, v.normal, view);
        let back = shade(&self.u, &self.m, v.position, -v.normal, view);
        out.vary[..3].copy_from_slice(&front.to_array());
        out.vary[3..6].copy_from_slice(&back.to_array());
        out
    }

    /// Both sides of a batch's vertices in one call of a lane a vertex, which lights each
    /// lane on the side a light reaches (`light`): each side equal to [`shade`] of that side.
    fn vertices(&self, v: &[Vertex; BATCH], out: &mut [ClipVertex; BATCH]) {
        #[cfg(target_arch = "x86_64")]
        if self.u.isa.avx2() {
            // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
            return unsafe { self.vertices_avx2(v, out) };
        }
        self.vertices_in::<false>(v, out)
    }

    /// The shown side's colour, which setup put first.
    #[inline]
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        f.vec3(0)
    }

    /// Every lane, masked or not (the rasterizer ignores the others): reading a colour costs
    /// less than the default's branch on each lane's bit of the mask.
    #[inline]
    fn fragments<const N: usize>(&self, f: &[Fragment<'_>; N], _mask: u32) -> [Vec3; N] {
        core::array::from_fn(|l| self.fragment(&f[l]))
    }

    fn clear_color(&self) -> Vec3 {
        self.u.background
    }
    fn isa(&self) -> Isa {
        self.u.isa
    }
}

impl Gouraud {
    /// [`Shader::vertices`] compiled for AVX2 (`math::simd`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    fn vertices_avx2(&self, v: &[Vertex; BATCH], out: &mut [ClipVertex; BATCH]) {
        self.vertices_in::<true>(v, out)
    }

    #[inline(always)]
    fn vertices_in<const AVX2: bool>(&self, v: &[Vertex; BATCH], out: &mut [ClipVertex; BATCH]) {
        let p = V3::from_vecs(core::array::from_fn(|i| v[i].position));
        let n = V3::from_vecs(core::array::from_fn(|i| v[i].normal));
        // `shade`'s view vector, in lanes: `V3` is glam's arithmetic, operation for operation.
        let view = (V3::splat(self.u.eye) - p).normalize_or_zero();
        let mut sides = [V3::splat(Vec3::ZERO); 2];
        shade_sides_in::<BATCH, 2, AVX2>(&self.u, &self.m, [p, n, view], [true; BATCH], &mut sides);
        let [front, back] = sides;
        for (i, out) in out.iter_mut().enumerate() {
            *out = self.u.clip(&v[i]);
            out.vary[..3].copy_from_slice(&front.lane(i).to_array());
            out.vary[3..6].copy_from_slice(&back.lane(i).to_array());
        }
    }
}

/// Table 1, "Per-pixel lighting". Varyings: world position (0..3), normal (3..6).
pub struct Phong {
    pub u: Uniforms,
    pub m: BlinnPhong,
}

impl Shader for Phong {
    type Vertex = Vertex;
    const VARYINGS: usize = 6;
    const DEFERRED: bool = true;

    fn vertex(&self, v: &Vertex) -> crate::raster::ClipVertex {
        let mut out = self.u.clip(v);
        out.vary[..3].copy_from_slice(&v.position.to_array());
        out.vary[3..6].copy_from_slice(&v.normal.to_array());
        out
    }

    #[inline]
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        let p = f.vec3(0);
        let n = facing_normal(f.vec3(3), f.front);
        let v = (self.u.eye - p).normalize_or_zero();
        shade(&self.u, &self.m, p, n, v)
    }

    /// All the fragments in one [`shade_lanes`] call, in the instruction set of
    /// [`Uniforms::isa`].
    #[inline]
    fn fragments<const N: usize>(&self, f: &[Fragment<'_>; N], mask: u32) -> [Vec3; N] {
        let mut c = V3::splat(Vec3::ZERO);
        self.lanes(f, mask, &mut c);
        each(|i| c.lane(i))
    }

    /// A deferred batch in the same call, its varyings read as whole lanes.
    #[inline]
    fn pixels<const N: usize>(&self, p: &Pixels<N>, mask: u32, out: &mut V3<N>) {
        self.lanes(p, mask, out)
    }

    fn clear_color(&self) -> Vec3 {
        self.u.background
    }
    fn isa(&self) -> Isa {
        self.u.isa
    }
}

/// A batch's inputs: position, normal and facing, in lanes.
type Inputs<const N: usize> = (V3<N>, V3<N>, [bool; N]);

/// A deferred batch's varyings as whole lanes.
impl<const N: usize> Gather<Inputs<N>> for &Pixels<N> {
    #[inline(always)]
    fn gather(self) -> Inputs<N> {
        (V3::from_slots(&self.vary, 0), V3::from_slots(&self.vary, 3), self.front)
    }
}

/// Each fragment's varyings, a float at a time.
impl<const N: usize> Gather<Inputs<N>> for &[Fragment<'_>; N] {
    #[inline(always)]
    fn gather(self) -> Inputs<N> {
        (
            V3::from_vecs(self.each_ref().map(|f| f.vec3(0))),
            V3::from_vecs(self.each_ref().map(|f| f.vec3(3))),
            self.each_ref().map(|f| f.front),
        )
    }
}

impl Phong {
    /// The lanes of a batch whose inputs `inputs` gathers (from fragments or from
    /// [`Pixels`]), into `out`, in the instruction set of [`Uniforms::isa`]. The gathering is
    /// inlined into the set's copy.
    #[inline(always)]
    fn lanes<const N: usize>(&self, inputs: impl Gather<Inputs<N>>, mask: u32, out: &mut V3<N>) {
        #[cfg(target_arch = "x86_64")]
        if self.u.isa.avx512() {
            // SAFETY: an `Isa` says AVX-512 only where the CPU has it (`math::simd`).
            return unsafe { self.lanes_avx512(inputs, mask, out) };
        }
        #[cfg(target_arch = "x86_64")]
        if self.u.isa.avx2() {
            // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
            return unsafe { self.lanes_avx2(inputs, mask, out) };
        }
        self.lanes_in::<N, false>(self.frame(inputs.gather()), mask, out)
    }

    /// [`Self::lanes`] compiled for AVX2 (`math::simd`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    fn lanes_avx2<const N: usize>(&self, inputs: impl Gather<Inputs<N>>, mask: u32, out: &mut V3<N>) {
        self.lanes_in::<N, true>(self.frame(inputs.gather()), mask, out)
    }

    /// [`Self::lanes`] compiled for AVX-512 (`math::simd`), with the frame a call of its own:
    /// inlined into this copy, LLVM turned the normalisations of 32 lanes into 128 scalar
    /// square roots and divisions, and a phong frame took 22% longer than in AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512bw,avx512dq,avx512vl,avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    fn lanes_avx512<const N: usize>(&self, inputs: impl Gather<Inputs<N>>, mask: u32, out: &mut V3<N>) {
        self.lanes_in::<N, true>(self.frame_avx512(inputs.gather()), mask, out)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512bw,avx512dq,avx512vl,avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    #[inline(never)]
    fn frame_avx512<const N: usize>(&self, inputs: Inputs<N>) -> [V3<N>; 3] {
        self.frame(inputs)
    }

    /// The points, the normals on the seen side and the view directions of `inputs`:
    /// `Shader::fragment`'s, in lanes. `V3` is glam's arithmetic, operation for operation, and a
    /// normalised normal is finite, so negating it is scaling by −1.
    #[inline(always)]
    fn frame<const N: usize>(&self, (p, n, front): Inputs<N>) -> [V3<N>; 3] {
        let n = n.normalize_or_zero();
        let n = V3::select(each(|i| !front[i]), n.scale([-1.0; N]), n);
        let v = (V3::splat(self.u.eye) - p).normalize_or_zero();
        [p, n, v]
    }

    #[inline(always)]
    fn lanes_in<const N: usize, const AVX2: bool>(&self, at: [V3<N>; 3], mask: u32, out: &mut V3<N>) {
        let active = each(|l| mask & (1 << l) != 0);
        shade_sides_in::<N, 1, AVX2>(&self.u, &self.m, at, active, core::array::from_mut(out));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::MAX_VARYINGS;
    use crate::raster::fragment::Quad;
    use crate::scene::Scene;
    use glam::{Vec2, Vec4};

    /// The batched vertex stage and the batched Phong are the one-at-a-time code, bit for bit,
    /// on random vertices (unnormalised and zero normals, points behind the lights), in every
    /// instruction set this machine has.
    #[test]
    fn batches_equal_one_at_a_time() {
        for simd in crate::math::simd::Simd::available() {
            batches_equal_one_at_a_time_in(simd.resolve().unwrap());
        }
    }

    fn batches_equal_one_at_a_time_in(isa: crate::math::simd::Isa) {
        let scene = Scene::default();
        let (mut u, m) = (Uniforms::new(&scene), BlinnPhong::from(&scene.material));
        u.isa = isa;
        let mut rng = crate::math::xorshift::XorShift32(0x51ed_270b);
        let mut r = move || rng.range(-1.0, 1.0);
        let gouraud = Gouraud { u: u.clone(), m };
        for k in 0..2000 {
            let v: [Vertex; BATCH] = core::array::from_fn(|i| Vertex {
                position: Vec3::new(r(), r(), r()) * 3.0,
                normal: if (k + i) % 17 == 0 {
                    Vec3::ZERO
                } else {
                    Vec3::new(r(), r(), r())
                },
                uv: Vec2::ZERO,
                tangent: Vec4::X,
            });
            let mut batch = [ClipVertex::new(Vec4::NAN); BATCH];
            gouraud.vertices(&v, &mut batch);
            for i in 0..BATCH {
                let one = gouraud.vertex(&v[i]);
                assert_eq!(batch[i].pos, one.pos, "batch {k}, vertex {i}");
                assert_eq!(
                    batch[i].vary.map(f32::to_bits),
                    one.vary.map(f32::to_bits),
                    "batch {k}, vertex {i}"
                );
            }
            let p = v.map(|v| v.position);
            let n = v.map(|v| v.normal.normalize_or_zero());
            let view = p.map(|p| (u.eye - p).normalize_or_zero());
            let lanes = shade_lanes(&u, &m, p, n, view, [true; BATCH]);
            for i in 0..BATCH {
                let one = shade(&u, &m, p[i], n[i], view[i]);
                assert_eq!(lanes[i].to_array().map(f32::to_bits), one.to_array().map(f32::to_bits));
            }
            // Phong's batch of fragments (the deferred tiles' call) against one at a time,
            // both faces, some lanes masked off.
            const FRAGS: usize = crate::raster::tile::BATCH;
            let phong = Phong { u: u.clone(), m };
            let quads: [Quad; FRAGS / 4] = core::array::from_fn(|q| {
                let mut lanes = [[0.0; MAX_VARYINGS]; 4];
                for (l, lane) in lanes.iter_mut().enumerate() {
                    let vertex = &v[(2 * q + l) % BATCH];
                    lane[..3].copy_from_slice(&vertex.position.to_array());
                    lane[3..6].copy_from_slice(&vertex.normal.to_array());
                }
                Quad::from_lanes(lanes)
            });
            let frags: [Fragment<'_>; FRAGS] =
                core::array::from_fn(|i| Fragment::new(&quads[i / 4], i % 4, 0, 0, 0.5, (i + k) % 3 != 0));
            let mask = (if k % 4 == 0 { 0x5a5a_5a5a } else { u32::MAX }) >> (32 - FRAGS);
            let batch = phong.fragments(&frags, mask);
            for i in (0..FRAGS).filter(|i| mask & (1 << i) != 0) {
                let one = phong.fragment(&frags[i]);
                assert_eq!(
                    batch[i].to_array().map(f32::to_bits),
                    one.to_array().map(f32::to_bits),
                    "phong {k}, {i}"
                );
            }
        }
    }
}
