//! The model assembled: from a point of the cloth (its UV and pixel footprint) to what the
//! BRDF needs there, and from there to `f(k1, k2)`. This is the paper read top to bottom:
//! classify (§3.1) → alternate the lobe (eq. 2) → deform it (eq. 3) → occlude (Fig. 6) →
//! colour each thread (Fig. 7d) → evaluate AS with `D(T⁻¹(h))` (eq. 4).

use super::brdf;
use super::deform::{self, Shape};
use super::filter::{self, Band};
use super::mdf::{Lobe, yarn_lobe};
use super::noise;
use super::params::FabricParams;
use super::weave::{self, Grid, Pattern, Sample, Yarn};
use core::f32::consts::PI;
use glam::Vec3;

/// Parameters resolved for evaluation.
#[derive(Clone, Debug)]
pub struct Model {
    pub pattern: Pattern,
    pub grid: Grid,
    pub lobe: Lobe,
    pub shape: Shape,
    pub ao: bool,
    pub noise: f32,
    pub slub: f32,
    pub slub_freq: f32,
    pub seed: u32,
    pub warp_color: Vec3,
    pub weft_color: Vec3,
    pub gap_albedo: Vec3,
    pub r_s: f32,
    pub filter: bool,
    /// Area fractions of visible warp, weft and gap over a repeat (for the far-field mix).
    pub fractions: [f32; 3],
}

/// What [`Model::far_field`] gives.
pub(crate) struct FarField {
    pub warp: Lobe,
    pub weft: Lobe,
    pub ao: f32,
}

/// Everything about one point of the cloth that does not depend on the light.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    pub sample: Sample,
    /// The lobe of the visible yarn (turned for the warp, widened by the band).
    pub lobe: Lobe,
    /// The MDF deformation (eq. 3, clamped), zero in the `aniso` mode.
    pub d: (f32, f32),
    pub ao: f32,
    /// Yarn colour with its thread noise (or the gap albedo).
    pub color: Vec3,
    pub band: Band,
    /// Evaluated as the proposed method (else as `aniso`): decides the far field too.
    pub full: bool,
}

impl Model {
    /// Resolves validated parameters.
    pub fn new(p: &FabricParams) -> Model {
        let pattern = p.weave.pattern().expect("validated parameters");
        let fw = pattern.warp_fraction();
        let (ww, wf) = (p.w_warp, p.w_weft);
        let fractions = [
            ww * (fw + (1.0 - fw) * (1.0 - wf)),
            wf * ((1.0 - fw) + fw * (1.0 - ww)),
            (1.0 - ww) * (1.0 - wf),
        ];
        Model {
            pattern,
            grid: p.grid(),
            lobe: p.lobe(),
            shape: Shape {
                c_y: p.c_y,
                c_f: p.c_f,
                n_s: p.n_s,
                s_f: p.s_f,
                paper_literal: p.paper_literal,
            },
            ao: p.ao,
            noise: p.noise,
            slub: p.slub,
            slub_freq: p.slub_freq,
            seed: p.seed,
            warp_color: p.warp_color.into(),
            weft_color: p.weft_color.into(),
            gap_albedo: p.gap_albedo.into(),
            r_s: p.r_s,
            filter: p.filter,
            fractions,
        }
    }

    /// The point at texture coordinates `(u, v)` seen with a footprint of `cells` yarn cells per
    /// pixel. `full`: the proposed method (deformation, AO, noise); otherwise `aniso`, the
    /// alternating anisotropy alone.
    #[inline]
    pub fn point(&self, u: f32, v: f32, cells: f32, full: bool) -> Point {
        let sample = weave::classify(&self.pattern, &self.grid, u, v);
        let band = if self.filter {
            Band::at(cells, self.shape.n_s)
        } else {
            Band::FULL
        };
        let warp = sample.yarn == Yarn::Warp;
        let base = yarn_lobe(self.lobe, warp);
        if sample.yarn == Yarn::Gap {
            return Point {
                sample,
                lobe: base,
                d: (0.0, 0.0),
                ao: 1.0,
                color: self.gap_albedo,
                band,
                full,
            };
        }
        let color = if warp { self.warp_color } else { self.weft_color };
        if !full {
            return Point {
                sample,
                lobe: base,
                d: (0.0, 0.0),
                ao: 1.0,
                color,
                band,
                full,
            };
        }
        // Eq. 3 with the band's fading, the clamp, and the variance the fading removed moved
        // into the lobe.
        let s = Shape {
            c_y: self.shape.c_y * band.curvature,
            c_f: self.shape.c_f * band.twist,
            ..self.shape
        };
        let d = deform::clamp(deform::deformation(&s, &sample, warp));
        let (cy, cf) = (self.shape.c_y, self.shape.c_f);
        let var_twist = (cf * cf - s.c_f * s.c_f) / 3.0;
        let var_curv = (cy * cy - s.c_y * s.c_y) / 3.0;
        let lobe = filter::widen_lobe(base, warp, var_twist, var_curv);
        // Fig. 6, keeping the mean occlusion of the full deformation when it is faded.
        let ao = if self.ao {
            let lost = filter::mean_abs_deformation(cf, cy) - filter::mean_abs_deformation(s.c_f, s.c_y);
            (deform::ambient_occlusion(d) - lost).max(0.0)
        } else {
            1.0
        };
        let (index, along) = if warp {
            (sample.end, sample.v_w)
        } else {
            (sample.pick, sample.u_w)
        };
        let k = noise::factor(warp, index, along, self.seed, self.noise, self.slub, self.slub_freq);
        let k = 1.0 + (k - 1.0) * (1.0 - band.mix);
        Point {
            sample,
            lobe,
            d,
            ao,
            color: color * k,
            band,
            full,
        }
    }

    /// `f(k1, k2)` at a point (tangent-space unit directions, N = z).
    #[inline]
    pub fn brdf(&self, p: &Point, k1: Vec3, k2: Vec3) -> Vec3 {
        let near = self.eval(p.sample.yarn, p.color, p.lobe, p.d, p.ao, k1, k2);
        if p.band.mix <= 0.0 {
            return near;
        }
        near * (1.0 - p.band.mix) + self.far(k1, k2, p.full) * p.band.mix
    }

    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn eval(&self, yarn: Yarn, color: Vec3, lobe: Lobe, d: (f32, f32), ao: f32, k1: Vec3, k2: Vec3) -> Vec3 {
        match yarn {
            Yarn::Gap if k1.z > 0.0 && k2.z > 0.0 => color * (1.0 / PI),
            Yarn::Gap => Vec3::ZERO,
            _ => brdf::eval(color, lobe, d, ao, self.r_s, k1, k2),
        }
    }

    /// The far field's lobes and occlusion (`full`: the proposed method's, else `aniso`'s):
    /// each yarn's lobe widened by all of its deformation's variance, and the mean occlusion.
    pub(crate) fn far_field(&self, full: bool) -> FarField {
        let (cy, cf) = if full {
            (self.shape.c_y, self.shape.c_f)
        } else {
            (0.0, 0.0)
        };
        let (vt, vc) = (cf * cf / 3.0, cy * cy / 3.0);
        FarField {
            warp: filter::widen_lobe(self.lobe.turned(), true, vt, vc),
            weft: filter::widen_lobe(self.lobe, false, vt, vc),
            ao: if full && self.ao {
                (1.0 - filter::mean_abs_deformation(cf, cy)).max(0.0)
            } else {
                1.0
            },
        }
    }

    /// The far field: the area-weighted mix of the warp, weft and gap BRDFs of
    /// [`Model::far_field`].
    fn far(&self, k1: Vec3, k2: Vec3, full: bool) -> Vec3 {
        let FarField { warp, weft, ao } = self.far_field(full);
        let [fw, ff, fg] = self.fractions;
        self.eval(Yarn::Warp, self.warp_color, warp, (0.0, 0.0), ao, k1, k2) * fw
            + self.eval(Yarn::Weft, self.weft_color, weft, (0.0, 0.0), ao, k1, k2) * ff
            + self.eval(Yarn::Gap, self.gap_albedo, weft, (0.0, 0.0), 1.0, k1, k2) * fg
    }

    /// What the point reflects of uniform ambient light: its colour, occluded (Fig. 6).
    pub fn ambient_reflectance(&self, p: &Point) -> Vec3 {
        p.color * p.ao
    }
}
