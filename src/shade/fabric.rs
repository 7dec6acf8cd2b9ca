//! The fabric modes: `aniso` (Table 1, "alternating anisotropy") and `fabric` (the proposed
//! method), and the debug views of the model (`yarn`, `sigma`, `deform`, `ao`). All of them
//! build the tangent frame from the mesh's MikkTSpace tangents and hand the fabric model
//! (`crate::fabric`) tangent-space directions and UVs; the model knows nothing of pixels.
//!
//! Which of them a shader is, is the const parameter `LOOK`: a compile-time constant, so each
//! look gets its own monomorphised fragment function, with no per-pixel dispatch.

use super::{Gather, LightU, Uniforms, facing_normal};
use crate::fabric::lanes::Points;
use crate::fabric::model::{Model, Point};
use crate::fabric::{Yarn, filter, noise};
use crate::math::lanes::{V3, any, each};
use crate::math::simd::Isa;
use crate::mesh::Vertex;
use crate::raster::{ClipVertex, Encoding, Fragment, Pixels, Shader};
use glam::Vec3;

pub const ANISO: u8 = 0;
pub const FULL: u8 = 1;
pub const YARN: u8 = 2;
pub const SIGMA: u8 = 3;
pub const DEFORM: u8 = 4;
pub const AO: u8 = 5;

/// Varying slots: world position, normal, tangent (xyz + handedness), UV.
const P: usize = 0;
const N: usize = 3;
const T: usize = 6;
const UV: usize = 10;

pub struct FabricShader<const LOOK: u8> {
    pub u: Uniforms,
    pub model: Model,
}

/// The tangent frame at a fragment: T along u (the weft), B along v (the warp), N the shading
/// normal. On a back face N is flipped towards the viewer, while T and B keep their directions
/// on the cloth, so the weave does not mirror when the cloth turns over.
struct Frame {
    t: Vec3,
    b: Vec3,
    n: Vec3,
}

impl Frame {
    #[inline]
    fn at(f: &Fragment<'_>) -> Frame {
        let geo = f.vec3(N).normalize_or_zero();
        let n = facing_normal(geo, f.front);
        let t4 = f.vec4(T);
        let t = (t4.truncate() - geo * geo.dot(t4.truncate())).normalize_or_zero();
        let b = geo.cross(t) * if t4.w < 0.0 { -1.0 } else { 1.0 };
        Frame { t, b, n }
    }

    #[inline]
    fn local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.t), v.dot(self.b), v.dot(self.n))
    }
}

impl<const LOOK: u8> FabricShader<LOOK> {
    const FULL_MODEL: bool = LOOK != ANISO;

    #[inline]
    fn point(&self, f: &Fragment<'_>) -> Point {
        let (u, v) = (f.get(UV), f.get(UV + 1));
        let g = &self.model.grid;
        let cells = filter::cells_per_pixel(f.ddx(UV), f.ddx(UV + 1), f.ddy(UV), f.ddy(UV + 1), g.ends, g.picks);
        self.model.point(u, v, cells, Self::FULL_MODEL)
    }

    #[inline]
    fn lit(&self, f: &Fragment<'_>, pt: &Point) -> Vec3 {
        let frame = Frame::at(f);
        let pos = f.vec3(P);
        let k2 = frame.local((self.u.eye - pos).normalize_or_zero());
        let mut c = self.u.ambient * self.model.ambient_reflectance(pt);
        for l in &self.u.lights {
            let (dir, e) = self.u.incident(l, pos);
            let k1 = frame.local(dir);
            if k1.z > 0.0 {
                c += self.model.brdf(pt, k1, k2) * (e * k1.z);
            }
        }
        c
    }
}

/// [`Lanes`] gathered from `L` fragments.
struct Inputs<const L: usize> {
    u: [f32; L],
    v: [f32; L],
    /// `∂u/∂x, ∂v/∂x, ∂u/∂y, ∂v/∂y`: the footprint's derivatives.
    duv: [[f32; L]; 4],
    normal: V3<L>,
    tangent: V3<L>,
    /// The tangent's `w`: the bitangent's sign.
    handedness: [f32; L],
    position: V3<L>,
    front: [bool; L],
}

impl<const L: usize> Inputs<L> {
    /// From a batch of fragments: each one's varyings, a float at a time.
    #[inline(always)]
    fn of_fragments(f: &[Fragment<'_>; L]) -> Inputs<L> {
        Inputs {
            u: each(|i| f[i].get(UV)),
            v: each(|i| f[i].get(UV + 1)),
            duv: [
                each(|i| f[i].ddx(UV)),
                each(|i| f[i].ddx(UV + 1)),
                each(|i| f[i].ddy(UV)),
                each(|i| f[i].ddy(UV + 1)),
            ],
            normal: V3::from_vecs(each(|i| f[i].vec3(N))),
            tangent: V3::from_vecs(each(|i| f[i].vec3(T))),
            handedness: each(|i| f[i].get(T + 3)),
            position: V3::from_vecs(each(|i| f[i].vec3(P))),
            front: each(|i| f[i].front),
        }
    }
}

/// What the lit lanes read of `L` pixels, [`Shader::fragment`]'s inputs in lanes: a deferred
/// batch's [`Pixels`] where they lie, or the [`Inputs`] gathered from fragments.
///
/// Read in place, the deferred lanes are not copied first. Built into an `Inputs` value, they
/// were: the positions with a `memcpy` of 384 bytes a batch and the rest with `vmovups`, 0.81 M
/// instructions of a one-light aniso frame (0.63 M of it the `memcpy`).
trait Lanes<const L: usize> {
    fn u(&self) -> &[f32; L];
    fn v(&self) -> &[f32; L];
    /// `∂u/∂x, ∂v/∂x, ∂u/∂y, ∂v/∂y`: the footprint's derivatives, each up to its sign.
    fn duv(&self) -> [[f32; L]; 4];
    fn normal(&self) -> V3<L>;
    fn tangent(&self) -> V3<L>;
    /// The tangent's `w`: the bitangent's sign.
    fn handedness(&self) -> &[f32; L];
    fn position(&self) -> V3<L>;
    fn front(&self) -> &[bool; L];
}

impl<const L: usize> Lanes<L> for Inputs<L> {
    #[inline(always)]
    fn u(&self) -> &[f32; L] {
        &self.u
    }
    #[inline(always)]
    fn v(&self) -> &[f32; L] {
        &self.v
    }
    #[inline(always)]
    fn duv(&self) -> [[f32; L]; 4] {
        self.duv
    }
    #[inline(always)]
    fn normal(&self) -> V3<L> {
        self.normal
    }
    #[inline(always)]
    fn tangent(&self) -> V3<L> {
        self.tangent
    }
    #[inline(always)]
    fn handedness(&self) -> &[f32; L] {
        &self.handedness
    }
    #[inline(always)]
    fn position(&self) -> V3<L> {
        self.position
    }
    #[inline(always)]
    fn front(&self) -> &[bool; L] {
        &self.front
    }
}

/// Each varying's lanes as the gather left them.
impl<const L: usize> Lanes<L> for &Pixels<L> {
    #[inline(always)]
    fn u(&self) -> &[f32; L] {
        self.get(UV)
    }
    #[inline(always)]
    fn v(&self) -> &[f32; L] {
        self.get(UV + 1)
    }
    /// Each up to its sign: the partner's value less the pixel's own, which is `Pixels::ddx`
    /// (or `ddy`) where the pixel is the quad's left (top) one and its negation where it is
    /// the right (bottom) one. The footprint reads their squares only
    /// ([`filter::cells_per_pixel`]), and rounding is symmetric, so `(a − b)² = (b − a)²` to
    /// the bit. Picking each lane's sign was 0.93 M instructions of a one-light aniso frame.
    #[inline(always)]
    fn duv(&self) -> [[f32; L]; 4] {
        [
            partner_less_own(&self.vary[UV], &self.row[UV]),
            partner_less_own(&self.vary[UV + 1], &self.row[UV + 1]),
            partner_less_own(&self.vary[UV], &self.column[UV]),
            partner_less_own(&self.vary[UV + 1], &self.column[UV + 1]),
        ]
    }
    #[inline(always)]
    fn normal(&self) -> V3<L> {
        V3::from_slots(&self.vary, N)
    }
    #[inline(always)]
    fn tangent(&self) -> V3<L> {
        V3::from_slots(&self.vary, T)
    }
    #[inline(always)]
    fn handedness(&self) -> &[f32; L] {
        self.get(T + 3)
    }
    #[inline(always)]
    fn position(&self) -> V3<L> {
        V3::from_slots(&self.vary, P)
    }
    #[inline(always)]
    fn front(&self) -> &[bool; L] {
        &self.front
    }
}

/// `partner − own`, lane by lane. A plain loop in a function, not a closure, which a batch's
/// AVX2 copy may leave out of line and compile without AVX2.
#[inline(always)]
fn partner_less_own<const L: usize>(own: &[f32; L], partner: &[f32; L]) -> [f32; L] {
    let mut out = [0.0; L];
    for i in 0..L {
        out[i] = partner[i] - own[i];
    }
    out
}

impl<'a, const L: usize> Gather<&'a Pixels<L>> for &'a Pixels<L> {
    #[inline(always)]
    fn gather(self) -> &'a Pixels<L> {
        self
    }
}

impl<const L: usize> Gather<Inputs<L>> for &[Fragment<'_>; L] {
    #[inline(always)]
    fn gather(self) -> Inputs<L> {
        Inputs::of_fragments(self)
    }
}

impl<const LOOK: u8> FabricShader<LOOK> {
    /// [`Self::lit`] of [`Self::point`] for `L` pixels at once, whose inputs `inputs` gathers
    /// (from fragments or from [`Pixels`]), into `out`: the frame, the model
    /// ([`crate::fabric::lanes`]) and the lights in lanes, each lane equal to
    /// [`Shader::fragment`] bit for bit, in the instruction set of [`Uniforms::isa`]. The
    /// gathering is inlined into the set's copy.
    #[inline(always)]
    fn lit_lanes<const L: usize, I: Lanes<L>>(&self, inputs: impl Gather<I>, out: &mut V3<L>) {
        #[cfg(target_arch = "x86_64")]
        if self.u.isa.avx512() {
            // SAFETY: an `Isa` says AVX-512 only where the CPU has it (`math::simd`).
            return unsafe { self.lit_lanes_avx512(inputs, out) };
        }
        #[cfg(target_arch = "x86_64")]
        if self.u.isa.avx2() {
            // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
            return unsafe { self.lit_lanes_avx2(inputs, out) };
        }
        self.lit_lanes_in(inputs.gather(), out)
    }

    /// [`Self::lit_lanes`] compiled for AVX2 (`math::simd`: x86-64-v3 without FMA).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    fn lit_lanes_avx2<const L: usize, I: Lanes<L>>(&self, inputs: impl Gather<I>, out: &mut V3<L>) {
        self.lit_lanes_in(inputs.gather(), out)
    }

    /// [`Self::lit_lanes`] compiled for AVX-512 (`math::simd`: x86-64-v4).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512bw,avx512dq,avx512vl,avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    fn lit_lanes_avx512<const L: usize, I: Lanes<L>>(&self, inputs: impl Gather<I>, out: &mut V3<L>) {
        self.lit_lanes_in(inputs.gather(), out)
    }

    /// [`Self::lit_lanes`]'s body, inlined into each instruction set's copy; the model's points
    /// ([`Model::points_in`]) and each light's term ([`Self::light_in`]) are calls of their own
    /// in the same set.
    ///
    /// A batch of 32 is one call, though its lane arrays spill: in four calls of 8 lanes, a
    /// frame took 48% (aniso) and 67% (fabric) longer. LLVM unrolls loops of 8 before it
    /// vectorises them, and leaves branches and scalar operations in what it then recovers.
    #[inline(always)]
    fn lit_lanes_in<const L: usize, I: Lanes<L>>(&self, f: I, c: &mut V3<L>) {
        // Frame::at
        let geo = f.normal().normalize_or_zero();
        let n = geo.normalize_or_zero();
        let back = each(|i| !f.front()[i]);
        let n = V3::select(back, n.scale([-1.0; L]), n);
        let t4 = f.tangent();
        let t = (t4 - geo.scale(geo.dot(t4))).normalize_or_zero();
        let b = geo
            .cross(t)
            .scale(each(|i| if f.handedness()[i] < 0.0 { -1.0 } else { 1.0 }));
        let pos = f.position();
        let k2 = local((V3::splat(self.u.eye) - pos).normalize_or_zero(), [t, b, n]);

        let g = &self.model.grid;
        let [dudx, dvdx, dudy, dvdy] = f.duv();
        let cells = each(|i| filter::cells_per_pixel(dudx[i], dvdx[i], dudy[i], dvdy[i], g.ends, g.picks));
        // Built where every light reads them: copied there, a frame took 0.3 M instructions
        // more. The points stay where the call returns them, and each light borrows them on
        // their own: moved into the `Surface`, their 1.4 KiB were copied once a batch (2.8 M
        // instructions a frame), and read through a pointer stored in it, the lights took
        // 6 M more.
        let pt = self.model.points_in(self.u.isa, f.u(), f.v(), cells, Self::FULL_MODEL);
        let at = Surface {
            t: &t,
            b: &b,
            n: &n,
            pos: &pos,
            k2: &k2,
        };
        // `aniso`'s occlusion is 1 in every lane (`Model::points_in` without the full model),
        // and `x·1` is `x`: its lanes skip the product, whose ones LLVM cannot see through
        // the points' call.
        let occluded = if Self::FULL_MODEL {
            pt.color.scale(pt.ao)
        } else {
            pt.color
        };
        *c = V3::splat(self.u.ambient) * occluded;
        for l in &self.u.lights {
            self.light_in(l, &pt, &at, c);
        }
    }

    /// One light's term of [`Self::lit_lanes`], added into `c` where the light reaches:
    /// [`Self::lit`]'s loop body, with the model's BRDF inlined, as a call of its own in the
    /// instruction set of [`Uniforms::isa`].
    ///
    /// Inline in the light loop, with the BRDF a call, LLVM kept the lanes that live across
    /// that call (the lit mask, `e`, `k1.z`, the frame) as 32 scalars each, spilled one by
    /// one and rebuilt after it: some 16 M of the loop's 18.4 M instructions a frame moved
    /// lanes. Here only `c` crosses a call, by reference.
    #[inline(always)]
    fn light_in<const L: usize>(&self, l: &LightU, pt: &Points<L>, at: &Surface<'_, L>, c: &mut V3<L>) {
        #[cfg(target_arch = "x86_64")]
        if self.u.isa.avx512() {
            // SAFETY: an `Isa` says AVX-512 only where the CPU has it (`math::simd`).
            return unsafe { self.light_avx512(l, pt, at, c) };
        }
        #[cfg(target_arch = "x86_64")]
        if self.u.isa.avx2() {
            // SAFETY: an `Isa` says AVX2 only where the CPU has it (`math::simd`).
            return unsafe { self.light_avx2(l, pt, at, c) };
        }
        self.light_call(l, pt, at, c)
    }

    #[inline(never)]
    fn light_call<const L: usize>(&self, l: &LightU, pt: &Points<L>, at: &Surface<'_, L>, c: &mut V3<L>) {
        self.light(l, pt, at, c)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    #[inline(never)]
    fn light_avx2<const L: usize>(&self, l: &LightU, pt: &Points<L>, at: &Surface<'_, L>, c: &mut V3<L>) {
        self.light(l, pt, at, c)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512bw,avx512dq,avx512vl,avx2,avx,bmi1,bmi2,lzcnt,popcnt,sse4.2")]
    #[inline(never)]
    fn light_avx512<const L: usize>(&self, l: &LightU, pt: &Points<L>, at: &Surface<'_, L>, c: &mut V3<L>) {
        self.light(l, pt, at, c)
    }

    #[inline(always)]
    fn light<const L: usize>(&self, l: &LightU, pt: &Points<L>, at: &Surface<'_, L>, c: &mut V3<L>) {
        let (dir, e) = self.u.incident_lanes(l, *at.pos);
        let k1 = local(dir, [*at.t, *at.b, *at.n]);
        let lit = each(|i| k1.z[i] > 0.0);
        if !any(lit) {
            return;
        }
        let add = self.model.brdf_lanes(pt, k1, *at.k2, Self::FULL_MODEL) * e.scale(k1.z);
        *c = V3::select(lit, *c + add, *c);
    }
}

/// What every light of [`FabricShader::lit_lanes`] reads besides the model's points: the
/// tangent frame `[t, b, n]`, the world positions and the view direction in the frame.
///
/// Each a reference to the value the batch made, so that building it copies none of them.
/// As values they were copied in once a batch (1.17 M instructions of a one-light aniso
/// frame). Then LLVM still copied the positions, with one `memcpy` a batch (0.63 M), until
/// the batch read them where the deferred lanes hold them ([`Lanes`]). A single
/// reference to the frame as an array made LLVM copy the array instead (+0.67 M, thirty-third
/// pass).
struct Surface<'a, const L: usize> {
    t: &'a V3<L>,
    b: &'a V3<L>,
    n: &'a V3<L>,
    pos: &'a V3<L>,
    k2: &'a V3<L>,
}

/// `Frame::local` in lanes: `d` in the frame `[t, b, n]`. A function, not a closure, because
/// a closure inside [`FabricShader::lit_lanes_avx2`] would be compiled without its features.
#[inline(always)]
fn local<const L: usize>(d: V3<L>, [t, b, n]: [V3<L>; 3]) -> V3<L> {
    V3::new(d.dot(t), d.dot(b), d.dot(n))
}

/// The `yarn` view's colours: warp amber, weft blue, gap black, each thread's shade varying
/// with its index so single threads can be followed.
pub const WARP_VIEW: Vec3 = Vec3::new(0.95, 0.6, 0.15);
pub const WEFT_VIEW: Vec3 = Vec3::new(0.2, 0.55, 0.95);

impl<const LOOK: u8> Shader for FabricShader<LOOK> {
    type Vertex = Vertex;
    const VARYINGS: usize = 12;
    const DERIVATIVES: core::ops::Range<usize> = UV..UV + 2;
    const DEFERRED: bool = true;
    const ENCODING: Encoding = if LOOK == ANISO || LOOK == FULL {
        Encoding::Srgb
    } else {
        Encoding::Direct
    };

    fn vertex(&self, v: &Vertex) -> ClipVertex {
        let mut out = self.u.clip(v);
        out.vary[P..P + 3].copy_from_slice(&v.position.to_array());
        out.vary[N..N + 3].copy_from_slice(&v.normal.to_array());
        out.vary[T..T + 4].copy_from_slice(&v.tangent.to_array());
        out.vary[UV..UV + 2].copy_from_slice(&v.uv.to_array());
        out
    }

    #[inline]
    fn fragment(&self, f: &Fragment<'_>) -> Vec3 {
        let pt = self.point(f);
        let s = &pt.sample;
        match LOOK {
            ANISO | FULL => self.lit(f, &pt),
            YARN => {
                let tint = |warp, i| 0.6 + 0.4 * noise::uniform(warp, i, 0, 0);
                match s.yarn {
                    Yarn::Warp => WARP_VIEW * tint(true, s.end),
                    Yarn::Weft => WEFT_VIEW * tint(false, s.pick),
                    Yarn::Gap => Vec3::ZERO,
                }
            }
            SIGMA => match s.yarn {
                Yarn::Gap => Vec3::splat(0.1),
                yarn => Vec3::new(
                    0.5 + 0.5 * s.sigma_u.clamp(-1.0, 1.0),
                    0.5 + 0.5 * s.sigma_v.clamp(-1.0, 1.0),
                    if yarn == Yarn::Warp { 1.0 } else { 0.0 },
                ),
            },
            DEFORM => Vec3::new(0.5 + 0.5 * pt.d.0, 0.5 + 0.5 * pt.d.1, 0.5),
            _ => Vec3::splat(pt.ao),
        }
    }

    /// The lit looks (`aniso`, `fabric`) shade four pixels in lanes (`lit_lanes`);
    /// the debug views one by one.
    #[inline]
    fn fragments<const L: usize>(&self, f: &[Fragment<'_>; L], mask: u32) -> [Vec3; L] {
        if LOOK == ANISO || LOOK == FULL {
            let mut c = V3::splat(Vec3::ZERO);
            self.lit_lanes::<L, Inputs<L>>(f, &mut c);
            each(|i| if mask & (1 << i) == 0 { Vec3::ZERO } else { c.lane(i) })
        } else {
            core::array::from_fn(|l| {
                if mask & (1 << l) != 0 {
                    self.fragment(&f[l])
                } else {
                    Vec3::ZERO
                }
            })
        }
    }

    /// The lit looks read a deferred batch's lanes as they are; the debug views take the
    /// default, one fragment at a time.
    #[inline]
    fn pixels<const L: usize>(&self, p: &Pixels<L>, mask: u32, out: &mut V3<L>) {
        if LOOK == ANISO || LOOK == FULL {
            self.lit_lanes::<L, &Pixels<L>>(p, out)
        } else {
            *out = V3::from_vecs(crate::raster::fragment::pixels_as_fragments(self, p, mask));
        }
    }

    fn clear_color(&self) -> Vec3 {
        if Self::ENCODING == Encoding::Srgb {
            self.u.background
        } else {
            Vec3::splat(0.08)
        }
    }
    fn isa(&self) -> Isa {
        self.u.isa
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fabric::params::{FabricParams, PRESETS};
    use crate::math::simd::Simd;
    use crate::raster::MAX_VARYINGS;
    use crate::raster::fragment::Quad;
    use crate::scene::Scene;

    use crate::math::xorshift::XorShift32 as Rng;

    /// Random quads near the default scene's cloth: positions in the unit box, unnormalised
    /// normals and tangents (some zero, some facing away), UV footprints from a tenth of a cell
    /// to several cells per pixel (the far field), now and then a huge or non-finite UV.
    ///
    /// With `near`, the UV steps are at most `near`, not 0.1, and at least a twentieth of it.
    /// Where `near` is a fifth of a cell per pixel, a whole batch of 32 is as close as a batch
    /// of the cloth in front of the camera: the filter fades the twist (`N_s` to the cell) but
    /// not the yarn. Such batches take the model's shortcuts.
    fn quad(rng: &mut Rng, near: Option<f32>) -> Quad {
        let mut q = [[0.0; MAX_VARYINGS]; 4];
        let (u0, v0) = (rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
        let step = match near {
            Some(top) => top * 10f32.powf(rng.range(-1.3, 0.0)),
            None => 10f32.powf(rng.range(-4.0, -1.0)),
        };
        for (l, lane) in q.iter_mut().enumerate() {
            for x in &mut lane[..10] {
                *x = rng.range(-1.0, 1.0);
            }
            lane[T + 3] = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
            lane[UV] = u0 + step * (l & 1) as f32 * rng.range(0.5, 1.5);
            lane[UV + 1] = v0 + step * (l >> 1) as f32 * rng.range(0.5, 1.5);
        }
        match (rng.unit() * 40.0) as u32 {
            0 => q[1][N..N + 3].copy_from_slice(&[0.0; 3]),
            1 => q[2][UV] = f32::NAN,
            2 => q[3][UV + 1] = 3.0e9,
            _ => {}
        }
        Quad::from_lanes(q)
    }

    fn check<const LOOK: u8>(params: &FabricParams, name: &str) {
        check_lanes::<LOOK, 1>(params, name);
        check_lanes::<LOOK, 4>(params, name);
        check_lanes::<LOOK, 8>(params, name);
        check_lanes::<LOOK, 16>(params, name);
        check_lanes::<LOOK, 32>(params, name);
    }

    /// Batches of `B` fragments, taken from consecutive random quads, through the lane path.
    /// `B` lanes against the scalar model, in every instruction set this machine has.
    fn check_lanes<const LOOK: u8, const B: usize>(params: &FabricParams, name: &str) {
        for simd in Simd::available() {
            check_lanes_in::<LOOK, B>(params, &format!("{name} ({})", simd.name()), simd);
        }
    }

    fn check_lanes_in<const LOOK: u8, const B: usize>(params: &FabricParams, name: &str, simd: Simd) {
        let scene = Scene {
            fabric: params.clone(),
            ..Scene::default()
        };
        let mut u = Uniforms::new(&scene);
        u.isa = simd.resolve().unwrap();
        let shader = FabricShader::<LOOK> {
            u,
            model: Model::new(params),
        };
        let mut rng = Rng(0x1234_5678);
        // A fifth of a cell per pixel at most: the footprint's longer axis is at most 1.5
        // steps of the ends or the picks.
        let near = 0.2 / (1.5 * params.ends.max(params.picks));
        for n in 0..12_000 / B {
            let quads: [Quad; B] = core::array::from_fn(|_| quad(&mut rng, (n % 4 == 1).then_some(near)));
            let front = n % 3 != 0;
            let frags: [Fragment<'_>; B] =
                core::array::from_fn(|l| Fragment::new(&quads[l], (l + n) % 4, 0, 0, 0.5, front ^ (l == 2)));
            let mask = if n % 5 == 0 { 0xbbbb_bbbb } else { u32::MAX } >> (32 - B);
            let lanes = shader.fragments(&frags, mask);
            for l in 0..B {
                if mask & (1 << l) == 0 {
                    continue;
                }
                let want = shader.fragment(&frags[l]);
                let same = lanes[l].to_array().map(f32::to_bits) == want.to_array().map(f32::to_bits);
                assert!(
                    same,
                    "{name}, look {LOOK}, quad {n}, lane {l}: lanes {} but scalar {want}",
                    lanes[l]
                );
            }
        }
    }

    /// The lane path of the lit looks is the scalar model, bit for bit, on every preset and
    /// with each switch of the model flipped.
    #[test]
    fn lanes_equal_the_scalar_model() {
        for (name, _, preset) in PRESETS {
            let p = preset();
            check::<ANISO>(&p, name);
            check::<FULL>(&p, name);
        }
        let base = FabricParams::preset("fig7d").unwrap();
        let variants = [
            FabricParams {
                paper_literal: true,
                ..base.clone()
            },
            FabricParams {
                ao: false,
                ..base.clone()
            },
            FabricParams {
                filter: false,
                ..base.clone()
            },
            FabricParams {
                slub: 0.0,
                noise: 0.0,
                ..base.clone()
            },
            FabricParams {
                w_warp: 0.6,
                w_weft: 0.7,
                ..base.clone()
            },
            // Deformations past the clamp of eq. 3.
            FabricParams {
                c_y: 1.0,
                c_f: 1.0,
                ..base.clone()
            },
        ];
        for p in &variants {
            check::<FULL>(p, "fig7d variant");
        }
    }
}
