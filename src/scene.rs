//! The scene format (TOML): what to draw, from where, under which lights, in which mode.
//!
//! Every key has a default, and the defaults are the built-in scene that `woven render` draws
//! with no arguments, so a scene file only says what differs. `woven render --print-scene` prints
//! the complete effective scene. Unknown keys are errors (a typo must not silently fall back
//! to a default), and so is any value outside its range; messages name the key.
//!
//! ```toml
//! mesh = "builtin:drape"        # an OBJ path, or builtin:drape|curtain|swatch|sphere|cylinder|pillow|plane
//! mode = "fabric"               # gouraud, phong, aniso, fabric, or a debug view
//! width = 1280
//! height = 720
//! background = [0.02, 0.02, 0.025]   # linear RGB
//! ambient = [0.03, 0.03, 0.035]
//! cull = "none"                 # none (two-sided cloth), back, front
//!
//! [camera]
//! eye = [2.4, 1.7, 3.2]
//! target = [0.0, -0.15, 0.0]
//! up = [0.0, 1.0, 0.0]
//! fov_y = 36.0                  # degrees
//! near = 0.1
//! far = 50.0
//!
//! [[lights]]
//! kind = "directional"          # travels along `direction`
//! direction = [-0.3, -0.45, -1.0]
//! color = [1.0, 0.96, 0.9]
//! intensity = 3.2
//!
//! [[lights]]
//! kind = "point"                # falls off as intensity / distance²
//! position = [-2.0, 1.0, 2.0]
//! intensity = 3.5
//!
//! [material]                    # Blinn–Phong, read by gouraud and phong
//! albedo = [0.30, 0.035, 0.04]
//! specular = [0.3, 0.3, 0.3]
//! shininess = 28.0
//! ```

use crate::camera::Camera;
use crate::fabric::FabricParams;
use crate::raster::{Cull, MAX_SIDE};
use crate::shade::Mode;
use crate::{Error, Result};
use glam::Vec3;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    /// An OBJ path (relative to the scene file) or `builtin:NAME[@RES]` (see
    /// [`crate::mesh::BUILTINS`]), or a list of them drawn together.
    pub mesh: MeshSource,
    pub mode: Mode,
    pub width: u32,
    pub height: u32,
    /// Linear RGB of pixels no triangle covers.
    pub background: [f32; 3],
    /// Linear RGB ambient light.
    pub ambient: [f32; 3],
    pub cull: Cull,
    pub camera: CameraDesc,
    pub lights: Vec<Light>,
    pub material: Material,
    /// The fabric model of the `aniso`, `fabric` and model debug modes.
    pub fabric: FabricParams,
    /// The folder relative mesh paths are resolved against (the scene file's).
    #[serde(skip)]
    pub base_dir: PathBuf,
}

/// One mesh, or several drawn together as one (concatenated in the order given).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "expected a mesh (an OBJ path or builtin:NAME) or a list of meshes"
)]
pub enum MeshSource {
    One(String),
    Many(Vec<String>),
}

impl MeshSource {
    pub fn sources(&self) -> Vec<&str> {
        match self {
            MeshSource::One(s) => vec![s.as_str()],
            MeshSource::Many(v) => v.iter().map(String::as_str).collect(),
        }
    }
}

impl From<&str> for MeshSource {
    fn from(s: &str) -> Self {
        MeshSource::One(s.to_string())
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraDesc {
    pub eye: [f32; 3],
    pub target: [f32; 3],
    pub up: [f32; 3],
    /// Vertical field of view, degrees.
    pub fov_y: f32,
    pub near: f32,
    pub far: f32,
}

/// A light. Directional lights travel along `direction`; point lights fall off as
/// `intensity / distance²`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Light {
    Directional {
        direction: [f32; 3],
        #[serde(default = "white")]
        color: [f32; 3],
        #[serde(default = "one")]
        intensity: f32,
    },
    Point {
        position: [f32; 3],
        #[serde(default = "white")]
        color: [f32; 3],
        #[serde(default = "one")]
        intensity: f32,
    },
}

fn white() -> [f32; 3] {
    [1.0; 3]
}
fn one() -> f32 {
    1.0
}

/// The Blinn–Phong material of the `gouraud` and `phong` modes (linear RGB).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Material {
    pub albedo: [f32; 3],
    pub specular: [f32; 3],
    pub shininess: f32,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            albedo: [0.30, 0.035, 0.04],
            specular: [0.3, 0.3, 0.3],
            shininess: 28.0,
        }
    }
}

impl Default for CameraDesc {
    fn default() -> Self {
        CameraDesc {
            eye: [2.4, 1.7, 3.2],
            target: [0.0, -0.15, 0.0],
            up: [0.0, 1.0, 0.0],
            fov_y: 36.0,
            near: 0.1,
            far: 50.0,
        }
    }
}

/// The built-in default scene: the simulated drape (`meshes/drape.obj`, a square cloth fallen
/// over a sphere) in the full fabric model, under a warm key light from beside the camera (so
/// the yarn highlights show) and a cool fill.
impl Default for Scene {
    fn default() -> Self {
        Scene {
            mesh: MeshSource::One("builtin:drape".into()),
            mode: Mode::Fabric,
            width: 1280,
            height: 720,
            background: [0.02, 0.02, 0.025],
            ambient: [0.03, 0.03, 0.035],
            cull: Cull::None,
            camera: CameraDesc::default(),
            lights: vec![
                Light::Directional {
                    direction: [-0.3, -0.45, -1.0],
                    color: [1.0, 0.96, 0.9],
                    intensity: 3.2,
                },
                Light::Point {
                    position: [-2.0, 1.0, 2.0],
                    color: [0.7, 0.8, 1.0],
                    intensity: 3.5,
                },
            ],
            material: Material::default(),
            fabric: FabricParams::default(),
            base_dir: PathBuf::new(),
        }
    }
}

/// Most lights a scene may have.
pub const MAX_LIGHTS: usize = 16;

impl Scene {
    /// Reads a scene file; relative mesh paths will resolve against its folder.
    pub fn load(path: &Path) -> Result<Scene> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::input(path, format!("cannot read scene: {e}")))?;
        let mut scene = Scene::parse(&text, path)?;
        scene.base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Ok(scene)
    }

    /// Parses scene text; errors carry `path`, line and column.
    pub fn parse(text: &str, path: &Path) -> Result<Scene> {
        let scene: Scene = toml::from_str(text).map_err(|e| {
            let at = e
                .span()
                .map(|s| line_col(text, s.start))
                .map(|(l, c)| format!("line {l}, column {c}: "))
                .unwrap_or_default();
            Error::input(path, format!("{at}{}", e.message()))
        })?;
        scene.validate()?;
        Ok(scene)
    }

    /// The scene as TOML (complete: every key with its value).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).expect("a scene always serializes")
    }

    /// Applies one `KEY=VALUE` override (`camera.fov_y=30`, `lights.0.intensity=2`,
    /// `material.albedo=[0.5, 0.5, 0.5]`). The value is TOML; a bare word is taken as a string.
    pub fn apply_set(&mut self, assignment: &str) -> Result<()> {
        let what = format!("--set {assignment}");
        let (key, raw) = assignment
            .split_once('=')
            .ok_or_else(|| Error::invalid(&what, "expected KEY=VALUE"))?;
        let key = key.trim();
        let value = parse_value(raw.trim());
        let mut root = toml::Value::try_from(&*self).expect("a scene always serializes");
        let mut slot = &mut root;
        let mut walked = String::new();
        for part in key.split('.') {
            let here = if walked.is_empty() {
                "the scene".to_string()
            } else {
                format!("`{walked}`")
            };
            slot = match slot {
                toml::Value::Table(t) => {
                    let known = t.keys().cloned().collect::<Vec<_>>().join(", ");
                    t.get_mut(part).ok_or_else(|| {
                        Error::invalid(&what, format!("unknown key `{part}` in {here} (known: {known})"))
                    })?
                }
                toml::Value::Array(a) => {
                    let n = a.len();
                    part.parse::<usize>().ok().and_then(|i| a.get_mut(i)).ok_or_else(|| {
                        Error::invalid(
                            &what,
                            format!("{here} has {n} entries, `{part}` is not an index 0..{n}"),
                        )
                    })?
                }
                _ => {
                    return Err(Error::invalid(
                        &what,
                        format!("{here} is a value, it has no key `{part}`"),
                    ));
                }
            };
            if !walked.is_empty() {
                walked.push('.');
            }
            walked.push_str(part);
        }
        *slot = value;
        let base = std::mem::take(&mut self.base_dir);
        let mut next: Scene = root
            .try_into()
            .map_err(|e: toml::de::Error| Error::invalid(&what, e.message()))?;
        next.base_dir = base;
        next.validate().map_err(|e| Error::invalid(&what, e))?;
        *self = next;
        Ok(())
    }

    /// Checks every value against its range; the error names the key.
    pub fn validate(&self) -> Result<()> {
        let bad = |key: &str, msg: String| Err(Error::invalid(format!("scene key `{key}`"), msg));
        for (key, v) in [("width", self.width), ("height", self.height)] {
            if v == 0 || v > MAX_SIDE {
                return bad(key, format!("must be in 1..={MAX_SIDE}, got {v}"));
            }
        }
        for (key, c) in [("background", self.background), ("ambient", self.ambient)] {
            check_color(key, c)?;
        }
        let c = &self.camera;
        for (key, v) in [("camera.eye", c.eye), ("camera.target", c.target), ("camera.up", c.up)] {
            check_finite(key, v)?;
        }
        let forward = Vec3::from(c.target) - Vec3::from(c.eye);
        if forward.length_squared() == 0.0 {
            return bad("camera.target", "must differ from camera.eye".into());
        }
        if forward
            .normalize()
            .cross(Vec3::from(c.up).normalize_or_zero())
            .length_squared()
            < 1e-8
        {
            return bad("camera.up", "must not be zero or parallel to the view direction".into());
        }
        if !(c.fov_y > 0.5 && c.fov_y < 179.5) {
            return bad(
                "camera.fov_y",
                format!("must be in (0.5, 179.5) degrees, got {}", c.fov_y),
            );
        }
        if !(c.near > 0.0 && c.near.is_finite()) {
            return bad("camera.near", format!("must be positive, got {}", c.near));
        }
        if !(c.far > c.near && c.far.is_finite() && c.far / c.near < 1e7) {
            return bad(
                "camera.far",
                format!("must be above camera.near and below 1e7 × near, got {}", c.far),
            );
        }
        if self.lights.len() > MAX_LIGHTS {
            return bad(
                "lights",
                format!("at most {MAX_LIGHTS} lights, got {}", self.lights.len()),
            );
        }
        for (i, l) in self.lights.iter().enumerate() {
            let (v, vkey, color, intensity) = match l {
                Light::Directional {
                    direction,
                    color,
                    intensity,
                } => (direction, "direction", color, intensity),
                Light::Point {
                    position,
                    color,
                    intensity,
                } => (position, "position", color, intensity),
            };
            check_finite(&format!("lights.{i}.{vkey}"), *v)?;
            if matches!(l, Light::Directional { .. }) && Vec3::from(*v).length_squared() == 0.0 {
                return bad(&format!("lights.{i}.direction"), "must not be zero".into());
            }
            check_color(&format!("lights.{i}.color"), *color)?;
            if !(*intensity >= 0.0 && intensity.is_finite()) {
                return bad(
                    &format!("lights.{i}.intensity"),
                    format!("must be finite and ≥ 0, got {intensity}"),
                );
            }
        }
        check_color("material.albedo", self.material.albedo)?;
        check_color("material.specular", self.material.specular)?;
        let s = self.material.shininess;
        if !(0.0..=10000.0).contains(&s) {
            return bad("material.shininess", format!("must be in 0..=10000, got {s}"));
        }
        self.fabric.validate().or_else(|(key, msg)| bad(&key, msg))
    }

    /// Loads the scene's mesh (or meshes, concatenated), relative paths against the scene's folder.
    pub fn load_mesh(&self) -> Result<crate::mesh::Mesh> {
        let sources = self.mesh.sources();
        if sources.is_empty() {
            return Err(Error::invalid("scene key `mesh`", "names no mesh"));
        }
        let meshes = sources
            .iter()
            .map(|s| crate::mesh::Mesh::load(s, &self.base_dir))
            .collect::<Result<Vec<_>>>()?;
        Ok(crate::mesh::Mesh::concat(meshes))
    }

    pub fn camera(&self) -> Camera {
        let c = &self.camera;
        Camera {
            eye: c.eye.into(),
            target: c.target.into(),
            up: c.up.into(),
            fov_y: c.fov_y,
            near: c.near,
            far: c.far,
        }
    }
}

fn check_finite(key: &str, v: [f32; 3]) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::invalid(
            format!("scene key `{key}`"),
            format!("must be finite, got {v:?}"),
        ))
    }
}

fn check_color(key: &str, v: [f32; 3]) -> Result<()> {
    if v.iter().all(|x| x.is_finite() && *x >= 0.0 && *x <= 1e6) {
        Ok(())
    } else {
        Err(Error::invalid(
            format!("scene key `{key}`"),
            format!("must be a linear colour with components in 0..=1e6, got {v:?}"),
        ))
    }
}

/// A `--set` value: TOML if it parses as one (`30`, `true`, `[1, 2, 3]`, `"x"`), else the raw
/// text as a string (`mode=phong`).
fn parse_value(raw: &str) -> toml::Value {
    toml::from_str::<toml::Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()))
}

/// 1-based line and column (in characters) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_round_trips_and_validates() {
        let s = Scene::default();
        s.validate().unwrap();
        let back = Scene::parse(&s.to_toml(), Path::new("x.toml")).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn partial_file_fills_defaults() {
        let s = Scene::parse("width = 64\n[camera]\nfov_y = 20.0\n", Path::new("p.toml")).unwrap();
        assert_eq!((s.width, s.height, s.camera.fov_y), (64, 720, 20.0));
        assert_eq!(s.camera.eye, CameraDesc::default().eye);
    }

    #[test]
    fn parse_errors_have_line_and_column() {
        let e = Scene::parse("width = 64\nheight = \"tall\"\n", Path::new("bad.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("bad.toml: line 2, column 10:"), "{e}");
        let e = Scene::parse("widht = 64\n", Path::new("typo.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1, column 1") && e.contains("widht"), "{e}");
        assert!(!e.contains('\n'));
    }

    #[test]
    fn set_reaches_nested_keys_and_rejects_unknown_ones() {
        let mut s = Scene::default();
        s.apply_set("camera.fov_y=25").unwrap();
        s.apply_set("lights.1.intensity=2.5").unwrap();
        s.apply_set("mode=normals").unwrap();
        s.apply_set("material.albedo=[0.1, 0.2, 0.3]").unwrap();
        assert_eq!(s.camera.fov_y, 25.0);
        assert_eq!(s.mode, Mode::Normals);
        assert_eq!(s.material.albedo, [0.1, 0.2, 0.3]);
        assert!(matches!(s.lights[1], Light::Point { intensity, .. } if intensity == 2.5));
        let e = s.apply_set("camera.fovy=3").unwrap_err().to_string();
        assert!(e.contains("unknown key `fovy`") && e.contains("fov_y"), "{e}");
        let e = s.apply_set("lights.7.intensity=1").unwrap_err().to_string();
        assert!(e.contains("not an index"), "{e}");
        let e = s.apply_set("camera.fov_y=500").unwrap_err().to_string();
        assert!(e.contains("camera.fov_y") && e.contains("500"), "{e}");
        let e = s.apply_set("width=wide").unwrap_err().to_string();
        assert!(e.starts_with("--set width=wide:"), "{e}");
        assert_eq!(s.camera.fov_y, 25.0, "a failed --set leaves the scene unchanged");
    }
}
