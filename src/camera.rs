//! View and projection matrices, written out so that a reader sees every convention and so that
//! `tan` goes through libm (glam's own `perspective_rh` calls std's platform `tan`).
//!
//! Right-handed world and eye space (the eye looks down −z), clip space with `0 ≤ z ≤ w` for
//! visible points (depth 0 at the near plane, 1 at the far plane), NDC y up.

use crate::math;
use glam::{Mat4, Vec3, Vec4};

/// A perspective camera as the scene file describes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    /// Vertical field of view in degrees.
    pub fov_y: f32,
    pub near: f32,
    pub far: f32,
}

impl Camera {
    /// World → eye: the eye at the origin looking down −z, `up` projected to +y.
    pub fn view(&self) -> Mat4 {
        let f = (self.target - self.eye).normalize();
        let s = f.cross(self.up).normalize();
        let u = s.cross(f);
        Mat4::from_cols(
            Vec4::new(s.x, u.x, -f.x, 0.0),
            Vec4::new(s.y, u.y, -f.y, 0.0),
            Vec4::new(s.z, u.z, -f.z, 0.0),
            Vec4::new(-s.dot(self.eye), -u.dot(self.eye), f.dot(self.eye), 1.0),
        )
    }

    /// Eye → clip for an image of aspect ratio `aspect` (width / height).
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let g = 1.0 / math::tan(math::radians(self.fov_y) * 0.5);
        let (n, f) = (self.near, self.far);
        Mat4::from_cols(
            Vec4::new(g / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, g, 0.0, 0.0),
            Vec4::new(0.0, 0.0, f / (n - f), -1.0),
            Vec4::new(0.0, 0.0, n * f / (n - f), 0.0),
        )
    }

    /// World → clip.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> Camera {
        Camera {
            eye: Vec3::new(1.0, 2.0, 5.0),
            target: Vec3::new(0.0, 0.5, 0.0),
            up: Vec3::Y,
            fov_y: 50.0,
            near: 0.5,
            far: 20.0,
        }
    }

    #[test]
    fn near_and_far_map_to_0_and_1() {
        let c = cam();
        let vp = c.view_projection(1.5);
        let dir = (c.target - c.eye).normalize();
        for (d, want) in [(c.near, 0.0), (c.far, 1.0)] {
            let p = vp * (c.eye + dir * d).extend(1.0);
            assert!((p.z / p.w - want).abs() < 1e-5, "{d}: {}", p.z / p.w);
            assert!((p.x / p.w).abs() < 1e-5 && (p.y / p.w).abs() < 1e-5);
        }
    }

    #[test]
    fn up_is_up_and_fov_is_vertical() {
        let c = cam();
        let view = c.view();
        let dir = (c.target - c.eye).normalize();
        let right = dir.cross(c.up).normalize();
        let up = right.cross(dir);
        // A point at the top edge of the frustum at distance 3 lands on NDC y = 1.
        let half = math::tan(math::radians(c.fov_y) * 0.5);
        let p = c.projection(2.0) * view * (c.eye + dir * 3.0 + up * 3.0 * half).extend(1.0);
        assert!((p.y / p.w - 1.0).abs() < 1e-5);
    }
}
