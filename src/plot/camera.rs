//! The orthographic camera of the 3D thread pictures (`thread.png`, the animation's
//! near-belt panel).

use crate::math::Vec3;

/// Orthographic camera: screen axes `right`, `up`, and `toward` (towards the viewer).
///
/// For an azimuth `a` (from +x in the belt plane) and an elevation `e` (above the
/// belt plane), `toward = (cos e cos a, cos e sin a, sin e)`, `right = e_z x toward`
/// normalised, `up = toward x right`; a point `p` projects to `(p . right, p . up)`.
pub(crate) struct Camera {
    pub right: Vec3,
    pub up: Vec3,
    pub toward: Vec3,
}

impl Camera {
    /// The camera looking from azimuth `az_deg` and elevation `el_deg` (degrees).
    pub fn new(az_deg: f64, el_deg: f64) -> Self {
        let (az, el) = (az_deg.to_radians(), el_deg.to_radians());
        let toward = Vec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        let right = Vec3::EZ.cross(toward).normalized();
        let up = toward.cross(right);
        Camera { right, up, toward }
    }

    /// Screen coordinates of `p`.
    pub fn project(&self, p: Vec3) -> (f64, f64) {
        (p.dot(self.right), p.dot(self.up))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn screen_axes_are_orthonormal_and_toward_is_their_normal() {
        let c = Camera::new(-60.0, 20.0);
        for (a, b) in [(c.right, c.up), (c.up, c.toward), (c.right, c.toward)] {
            assert!(a.dot(b).abs() < 1e-15);
        }
        for v in [c.right, c.up, c.toward] {
            assert!((v.norm() - 1.0).abs() < 1e-15);
        }
        // The belt's normal points up on the screen and a point on the line of sight
        // projects onto the origin.
        assert!(c.project(Vec3::EZ).1 > 0.0);
        let (x, y) = c.project(c.toward * 3.0);
        assert!(x.abs() < 1e-15 && y.abs() < 1e-15);
    }
}
