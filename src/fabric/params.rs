//! Every parameter of the model, with its default, its range and its meaning, and the presets
//! named after the paper's figures plus a few real fabrics. A scene's `[fabric]` block is a
//! [`FabricParams`]; `--set fabric.ex=20` and `--preset fig11b` reach it.

use super::mdf::Lobe;
use super::weave::{Grid, Pattern};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The weave, as a scene file writes it: `weave = { kind = "twill", over = 2, under = 1, step = 1 }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Weave {
    Plain,
    Twill {
        over: u32,
        under: u32,
        step: u32,
    },
    Satin {
        n: u32,
        #[serde(rename = "move")]
        step: u32,
    },
    /// The paper's `(n_w, n_π, n_σ)`; `n_w = "inf"` is its `n_w = ∞`.
    Kang {
        #[serde(serialize_with = "ser_count", deserialize_with = "de_count")]
        n_w: Option<u32>,
        n_pi: u32,
        n_sigma: u32,
    },
    /// Rows of `1` (warp up) and `0` (weft up), first row = pick 0.
    Matrix {
        rows: Vec<String>,
    },
}

fn ser_count<S: Serializer>(v: &Option<u32>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(n) => s.serialize_u32(*n),
        None => s.serialize_str("inf"),
    }
}

fn de_count<'de, D: Deserializer<'de>>(d: D) -> Result<Option<u32>, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Count {
        N(u32),
        F(f64),
        S(String),
    }
    match Count::deserialize(d)? {
        Count::N(n) => Ok(Some(n)),
        Count::F(f) if f.is_infinite() && f > 0.0 => Ok(None),
        Count::S(s) if matches!(s.as_str(), "inf" | "infinity" | "∞") => Ok(None),
        _ => Err(serde::de::Error::custom("n_w must be a whole number or \"inf\"")),
    }
}

/// Largest repeat side accepted.
pub const MAX_REPEAT: u32 = 64;

impl Weave {
    /// The pattern, or a message naming what is out of range.
    pub fn pattern(&self) -> Result<Pattern, String> {
        let side = |name: &str, v: u32, lo: u32| {
            if v < lo || v > MAX_REPEAT {
                Err(format!("weave.{name} must be in {lo}..={MAX_REPEAT}, got {v}"))
            } else {
                Ok(())
            }
        };
        Ok(match self {
            Weave::Plain => Pattern::plain(),
            Weave::Twill { over, under, step } => {
                side("over", *over, 1)?;
                side("under", *under, 1)?;
                side("step", *step, 0)?;
                Pattern::twill(*over, *under, *step)
            }
            Weave::Satin { n, step } => {
                side("n", *n, 3)?;
                if *step == 0 || *step >= *n || gcd(*n, *step) != 1 {
                    return Err(format!(
                        "weave.move must be in 1..{n} and share no factor with n = {n}, got {step}"
                    ));
                }
                Pattern::satin(*n, *step)
            }
            Weave::Kang { n_w, n_pi, n_sigma } => {
                if let Some(w) = n_w {
                    side("n_w", *w, 1)?;
                    side("n_pi", *n_pi, 1)?;
                    if w + n_pi > MAX_REPEAT {
                        return Err(format!("weave.n_w + weave.n_pi must be at most {MAX_REPEAT}"));
                    }
                }
                side("n_sigma", *n_sigma, 0)?;
                Pattern::kang(*n_w, *n_pi, *n_sigma)
            }
            Weave::Matrix { rows } => {
                if rows.len() > MAX_REPEAT as usize || rows.iter().any(|r| r.len() > MAX_REPEAT as usize) {
                    return Err(format!("weave.rows: at most {MAX_REPEAT} × {MAX_REPEAT}"));
                }
                let parsed: Option<Vec<Vec<bool>>> = rows
                    .iter()
                    .map(|r| {
                        r.chars()
                            .map(|c| match c {
                                '1' => Some(true),
                                '0' => Some(false),
                                _ => None,
                            })
                            .collect()
                    })
                    .collect();
                parsed
                    .and_then(|m| Pattern::from_matrix(&m))
                    .ok_or("weave.rows must be equal-length, non-empty strings of 0 and 1")?
            }
        })
    }
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// The model's parameters. Colours are linear RGB.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FabricParams {
    pub weave: Weave,
    /// Warp ends per unit of u, weft picks per unit of v.
    pub ends: f32,
    pub picks: f32,
    /// Yarn widths as fractions of a cell (spec §2), in (0, 1]; below 1 the cloth has holes.
    pub w_warp: f32,
    pub w_weft: f32,
    /// Eq. 1's exponents of the weft lobe (`e_x` along the yarn direction x).
    pub ex: f32,
    pub ey: f32,
    /// Eq. 3: yarn curvature `c_y`, fibre curvature `c_f`, twists per cell `N_s`, slope `s_f`.
    pub c_y: f32,
    pub c_f: f32,
    pub n_s: f32,
    pub s_f: f32,
    /// Use the twist phase exactly as printed in eq. 3 (see `deform::deformation`).
    pub paper_literal: bool,
    /// Fig. 6's approximate ambient occlusion.
    pub ao: bool,
    /// Fig. 7d's thread-wise noise: brightness amplitude per thread, slub amplitude and knots
    /// per cell along the thread, seed.
    pub noise: f32,
    pub slub: f32,
    pub slub_freq: f32,
    pub seed: u32,
    pub warp_color: [f32; 3],
    pub weft_color: [f32; 3],
    /// Lambertian albedo of what shows through the gaps.
    pub gap_albedo: [f32; 3],
    /// Normal-incidence Fresnel reflectance `R_s`.
    pub r_s: f32,
    /// Band-limit the pattern by the pixel footprint (spec §10); off shows the raw aliasing.
    pub filter: bool,
}

impl Default for FabricParams {
    /// A mid-weight plain-weave silk-like cloth with every term of the method on.
    fn default() -> Self {
        FabricParams {
            weave: Weave::Plain,
            ends: 60.0,
            picks: 60.0,
            w_warp: 1.0,
            w_weft: 1.0,
            ex: 100.0,
            ey: 0.1,
            c_y: 0.5,
            c_f: 0.75,
            n_s: 4.0,
            s_f: 0.5,
            paper_literal: false,
            ao: true,
            noise: 0.25,
            slub: 0.0,
            slub_freq: 0.5,
            seed: 1,
            warp_color: [0.12, 0.018, 0.024],
            weft_color: [0.10, 0.015, 0.02],
            gap_albedo: [0.01, 0.01, 0.01],
            r_s: 0.04,
            filter: true,
        }
    }
}

impl FabricParams {
    /// Checks every value. The error is (parameter, what is wrong), e.g.
    /// `("fabric.c_y", "must be in [0, 1], got 1.5")`.
    pub fn validate(&self) -> Result<(), (String, String)> {
        self.weave.pattern().map_err(|m| {
            let (key, msg) = m.split_once(' ').unwrap_or(("weave", &m));
            (format!("fabric.{key}"), msg.to_string())
        })?;
        let range = |name: &str, v: f32, lo: f32, hi: f32, open_lo: bool| {
            let ok = v.is_finite() && (if open_lo { v > lo } else { v >= lo }) && v <= hi;
            if ok {
                Ok(())
            } else {
                let l = if open_lo { "(" } else { "[" };
                Err((format!("fabric.{name}"), format!("must be in {l}{lo}, {hi}], got {v}")))
            }
        };
        range("ends", self.ends, 0.0, 1e5, true)?;
        range("picks", self.picks, 0.0, 1e5, true)?;
        range("w_warp", self.w_warp, 0.0, 1.0, true)?;
        range("w_weft", self.w_weft, 0.0, 1.0, true)?;
        range("ex", self.ex, 0.0, 1e6, true)?;
        range("ey", self.ey, 0.0, 1e6, true)?;
        range("c_y", self.c_y, 0.0, 1.0, false)?;
        range("c_f", self.c_f, 0.0, 1.0, false)?;
        range("n_s", self.n_s, 0.0, 64.0, false)?;
        range("s_f", self.s_f, 0.0, 1.0, false)?;
        range("noise", self.noise, 0.0, 2.0, false)?;
        range("slub", self.slub, 0.0, 2.0, false)?;
        range("slub_freq", self.slub_freq, 0.0, 64.0, true)?;
        range("r_s", self.r_s, 0.0, 1.0, false)?;
        for (name, c) in [
            ("warp_color", self.warp_color),
            ("weft_color", self.weft_color),
            ("gap_albedo", self.gap_albedo),
        ] {
            for (k, v) in c.iter().enumerate() {
                range(&format!("{name}[{k}]"), *v, 0.0, 1.0, false)?;
            }
        }
        Ok(())
    }

    /// The weft lobe of eqs. 1–2.
    pub fn lobe(&self) -> Lobe {
        Lobe {
            ex: self.ex,
            ey: self.ey,
        }
    }

    pub fn grid(&self) -> Grid {
        Grid {
            ends: self.ends,
            picks: self.picks,
            w_warp: self.w_warp,
            w_weft: self.w_weft,
        }
    }

    /// A named preset (see [`PRESETS`]).
    pub fn preset(name: &str) -> Option<FabricParams> {
        PRESETS.iter().find(|p| p.0 == name).map(|p| (p.2)())
    }
}

/// The paper's figures: Fig. 7's close-up yarns, Fig. 11's weave comparison.
fn fig7a() -> FabricParams {
    FabricParams {
        ex: 100.0,
        ey: 0.1,
        c_y: 0.5,
        c_f: 0.0,
        ao: false,
        noise: 0.0,
        ..FabricParams::default()
    }
}

fn fig7b() -> FabricParams {
    FabricParams {
        c_f: 0.75,
        n_s: 4.0,
        s_f: 0.5,
        ..fig7a()
    }
}

fn fig7c() -> FabricParams {
    FabricParams { ao: true, ..fig7b() }
}

fn fig7d() -> FabricParams {
    FabricParams {
        noise: 0.35,
        slub: 0.3,
        ..fig7c()
    }
}

fn fig11(weave: Weave) -> FabricParams {
    FabricParams {
        weave,
        ex: 20.0,
        ey: 2.0,
        noise: 0.15,
        warp_color: [0.30, 0.22, 0.05],
        weft_color: [0.26, 0.19, 0.04],
        ..FabricParams::default()
    }
}

/// Name, description, constructor.
#[allow(clippy::type_complexity)]
pub const PRESETS: &[(&str, &str, fn() -> FabricParams)] = &[
    (
        "fig7a",
        "Fig. 7a: MDF deformation without twist (e_x = 100, e_y = 0.1, c_y = 0.5)",
        fig7a,
    ),
    (
        "fig7b",
        "Fig. 7b: + twisted fibres (c_f = 0.75, N_s = 4, s_f = 0.5)",
        fig7b,
    ),
    ("fig7c", "Fig. 7c: + approximate ambient occlusion", fig7c),
    ("fig7d", "Fig. 7d: + thread-wise noise", fig7d),
    ("fig11a", "Fig. 11a: satin, n_w = ∞ (e_x = 20, e_y = 2)", || {
        fig11(Weave::Kang {
            n_w: None,
            n_pi: 1,
            n_sigma: 1,
        })
    }),
    (
        "fig11b",
        "Fig. 11b: twill, n_w = 2, n_π = 1, n_σ = 1 (e_x = 20, e_y = 2)",
        || {
            fig11(Weave::Kang {
                n_w: Some(2),
                n_pi: 1,
                n_sigma: 1,
            })
        },
    ),
    (
        "silk-satin",
        "silk charmeuse: 8-end warp-faced satin, fine filament yarn, very glossy",
        || FabricParams {
            weave: Weave::Satin { n: 8, step: 3 },
            ends: 120.0,
            picks: 100.0,
            ex: 300.0,
            ey: 1.0,
            c_y: 0.35,
            c_f: 0.1,
            n_s: 1.0,
            noise: 0.08,
            warp_color: [0.78, 0.70, 0.55],
            weft_color: [0.70, 0.62, 0.48],
            r_s: 0.05,
            ..FabricParams::default()
        },
    ),
    (
        "cotton-twill",
        "cotton drill/chino: 2/1 twill in khaki, spun yarn, matte",
        || FabricParams {
            weave: Weave::Twill {
                over: 2,
                under: 1,
                step: 1,
            },
            ends: 70.0,
            picks: 55.0,
            ex: 12.0,
            ey: 2.0,
            c_y: 0.6,
            c_f: 0.6,
            n_s: 3.0,
            noise: 0.2,
            slub: 0.1,
            warp_color: [0.36, 0.29, 0.16],
            weft_color: [0.33, 0.27, 0.15],
            ..FabricParams::default()
        },
    ),
    (
        "linen-plain",
        "linen: loose plain weave of slubby flax with visible gaps",
        || FabricParams {
            weave: Weave::Plain,
            ends: 40.0,
            picks: 38.0,
            w_warp: 0.82,
            w_weft: 0.78,
            ex: 6.0,
            ey: 1.5,
            c_y: 0.7,
            c_f: 0.5,
            n_s: 2.0,
            noise: 0.3,
            slub: 0.6,
            slub_freq: 0.35,
            warp_color: [0.55, 0.50, 0.40],
            weft_color: [0.52, 0.47, 0.37],
            gap_albedo: [0.02, 0.02, 0.02],
            ..FabricParams::default()
        },
    ),
    (
        "denim",
        "denim: 3/1 right-hand twill, indigo warp over an undyed weft",
        || FabricParams {
            weave: Weave::Twill {
                over: 3,
                under: 1,
                step: 1,
            },
            ends: 65.0,
            picks: 45.0,
            ex: 10.0,
            ey: 2.0,
            c_y: 0.65,
            c_f: 0.6,
            n_s: 3.0,
            noise: 0.4,
            slub: 0.25,
            warp_color: [0.03, 0.06, 0.16],
            weft_color: [0.60, 0.58, 0.52],
            ..FabricParams::default()
        },
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_presets_validate() {
        FabricParams::default().validate().unwrap();
        for (name, _, f) in PRESETS {
            f().validate().unwrap_or_else(|e| panic!("{name}: {e:?}"));
        }
        assert!(FabricParams::preset("fig11b").is_some());
        assert!(FabricParams::preset("fig12").is_none());
    }

    #[test]
    fn out_of_range_names_the_parameter_and_its_range() {
        let p = FabricParams {
            c_y: 1.5,
            ..FabricParams::default()
        };
        assert_eq!(
            p.validate().unwrap_err(),
            ("fabric.c_y".into(), "must be in [0, 1], got 1.5".into())
        );
        let p = FabricParams {
            ex: 0.0,
            ..FabricParams::default()
        };
        let (key, msg) = p.validate().unwrap_err();
        assert!(key == "fabric.ex" && msg.starts_with("must be in (0"), "{key}: {msg}");
        let p = FabricParams {
            weave: Weave::Satin { n: 6, step: 2 },
            ..FabricParams::default()
        };
        assert_eq!(p.validate().unwrap_err().0, "fabric.weave.move");
    }

    #[test]
    fn paper_presets_say_what_the_figures_say() {
        let a = FabricParams::preset("fig7a").unwrap();
        assert_eq!((a.ex, a.ey, a.c_y, a.c_f), (100.0, 0.1, 0.5, 0.0));
        let b = FabricParams::preset("fig7b").unwrap();
        assert_eq!((b.c_f, b.n_s), (0.75, 4.0));
        assert!(!b.ao && FabricParams::preset("fig7c").unwrap().ao);
        assert_eq!(a.noise, 0.0);
        assert!(FabricParams::preset("fig7d").unwrap().noise > 0.0);
        let s = FabricParams::preset("fig11a").unwrap();
        assert_eq!(s.weave.pattern().unwrap().warp_fraction(), 1.0);
        let t = FabricParams::preset("fig11b").unwrap();
        assert_eq!(t.weave.pattern().unwrap(), Pattern::twill(2, 1, 1));
        assert_eq!((t.ex, t.ey), (20.0, 2.0));
    }

    #[test]
    fn infinite_n_w_round_trips_through_toml() {
        let p = FabricParams::preset("fig11a").unwrap();
        let text = toml::to_string(&p).unwrap();
        assert!(text.contains("n_w = \"inf\""), "{text}");
        let back: FabricParams = toml::from_str(&text).unwrap();
        assert_eq!(back, p);
        let w: Weave = toml::from_str("kind = \"kang\"\nn_w = inf\nn_pi = 1\nn_sigma = 1\n").unwrap();
        assert_eq!(w.pattern().unwrap().warp_fraction(), 1.0);
    }
}
