//! Small fixed-size vector algebra used by the kernels (no allocation).

use serde::{Deserialize, Serialize};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A 3-vector of `f64`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec3(pub [f64; 3]);

impl Vec3 {
    /// The zero vector.
    pub const ZERO: Vec3 = Vec3([0.0; 3]);
    /// `e_x`, the direction of the belt's motion.
    pub const EX: Vec3 = Vec3([1.0, 0.0, 0.0]);
    /// `e_y`, transverse to the belt.
    pub const EY: Vec3 = Vec3([0.0, 1.0, 0.0]);
    /// `e_z`, upwards (gravity is `-g e_z`).
    pub const EZ: Vec3 = Vec3([0.0, 0.0, 1.0]);

    /// The vector `(x, y, z)`.
    #[inline]
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Vec3([x, y, z])
    }
    /// First component.
    #[inline]
    pub fn x(self) -> f64 {
        self.0[0]
    }
    /// Second component.
    #[inline]
    pub fn y(self) -> f64 {
        self.0[1]
    }
    /// Third component (the height above the belt for a position).
    #[inline]
    pub fn z(self) -> f64 {
        self.0[2]
    }
    /// Scalar product `a . b`.
    #[inline]
    pub fn dot(self, o: Vec3) -> f64 {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }
    /// Vector product `a x b` (right-handed).
    #[inline]
    pub fn cross(self, o: Vec3) -> Vec3 {
        let [a, b, c] = self.0;
        let [d, e, f] = o.0;
        Vec3([b * f - c * e, c * d - a * f, a * e - b * d])
    }
    /// Squared Euclidean norm `|a|^2`.
    #[inline]
    pub fn norm2(self) -> f64 {
        self.dot(self)
    }
    /// Euclidean norm `|a|`.
    #[inline]
    pub fn norm(self) -> f64 {
        self.norm2().sqrt()
    }
    /// Unit vector along `self`; the zero vector stays zero.
    #[inline]
    pub fn normalized(self) -> Vec3 {
        let n = self.norm();
        if n > 0.0 { self * (1.0 / n) } else { self }
    }
    /// Whether every component is finite (neither NaN nor infinite).
    #[inline]
    pub fn is_finite(self) -> bool {
        self.0.iter().all(|v| v.is_finite())
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    #[inline]
    fn add(self, o: Vec3) -> Vec3 {
        Vec3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}
impl Sub for Vec3 {
    type Output = Vec3;
    #[inline]
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}
impl Neg for Vec3 {
    type Output = Vec3;
    #[inline]
    fn neg(self) -> Vec3 {
        Vec3([-self.0[0], -self.0[1], -self.0[2]])
    }
}
impl Mul<f64> for Vec3 {
    type Output = Vec3;
    #[inline]
    fn mul(self, s: f64) -> Vec3 {
        Vec3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
}
impl AddAssign for Vec3 {
    #[inline]
    fn add_assign(&mut self, o: Vec3) {
        *self = *self + o;
    }
}
impl SubAssign for Vec3 {
    #[inline]
    fn sub_assign(&mut self, o: Vec3) {
        *self = *self - o;
    }
}

/// Matrix of the cross product: `skew(a) v = a x v`.
#[inline]
pub fn skew(a: Vec3) -> [[f64; 3]; 3] {
    let [x, y, z] = a.0;
    [[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]]
}

/// Seeded uniform numbers on `[-1, 1)` for the unit tests' random inputs (ChaCha8, so
/// every test sees the same numbers on every machine).
#[cfg(test)]
pub(crate) fn test_uniform(seed: u64) -> impl FnMut() -> f64 {
    use rand::{Rng, SeedableRng};
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    move || r.random_range(-1.0..1.0)
}
