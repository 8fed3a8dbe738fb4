//! 6-D motion (twist) and force (wrench) vectors, linear part first.

use nalgebra::{Vector3, Vector6};

/// A spatial motion vector: linear velocity [m/s] of the point at the frame origin and angular
/// velocity [rad/s] (or their time derivatives), both in the same frame's axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Linear part [m/s] or [m/s²].
    pub linear: Vector3<f64>,
    /// Angular part [rad/s] or [rad/s²].
    pub angular: Vector3<f64>,
}

/// A spatial force vector: force \[N\] and moment about the frame origin [N·m].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Force \[N\].
    pub linear: Vector3<f64>,
    /// Moment about the frame origin [N·m].
    pub angular: Vector3<f64>,
}

impl Motion {
    /// A motion from its linear and angular parts.
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    /// The zero motion.
    pub fn zero() -> Self {
        Self::default()
    }

    /// The motion cross product `self × m` (derivative of `m` in a frame moving with `self`).
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion::new(
            self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            self.angular.cross(&m.angular),
        )
    }

    /// The dual cross product `self ×* f`.
    pub fn cross_force(&self, f: &Force) -> Force {
        Force::new(
            self.angular.cross(&f.linear),
            self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        )
    }

    /// Power of a force on this motion \[W\].
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }

    /// The 6-vector `[linear; angular]`.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        )
    }

    /// A motion from the 6-vector `[linear; angular]`.
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self::new(v.fixed_rows::<3>(0).into(), v.fixed_rows::<3>(3).into())
    }
}

impl Force {
    /// A force from its linear (force) and angular (moment) parts.
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    /// The zero force.
    pub fn zero() -> Self {
        Self::default()
    }

    /// The 6-vector `[force; moment]`.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        )
    }

    /// A force from the 6-vector `[force; moment]`.
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self::new(v.fixed_rows::<3>(0).into(), v.fixed_rows::<3>(3).into())
    }
}

macro_rules! impl_linear_ops {
    ($t:ty) => {
        impl std::ops::Add for $t {
            type Output = $t;
            fn add(self, rhs: $t) -> $t {
                <$t>::new(self.linear + rhs.linear, self.angular + rhs.angular)
            }
        }
        impl std::ops::AddAssign for $t {
            fn add_assign(&mut self, rhs: $t) {
                self.linear += rhs.linear;
                self.angular += rhs.angular;
            }
        }
        impl std::ops::Sub for $t {
            type Output = $t;
            fn sub(self, rhs: $t) -> $t {
                <$t>::new(self.linear - rhs.linear, self.angular - rhs.angular)
            }
        }
        impl std::ops::SubAssign for $t {
            fn sub_assign(&mut self, rhs: $t) {
                self.linear -= rhs.linear;
                self.angular -= rhs.angular;
            }
        }
        impl std::ops::Neg for $t {
            type Output = $t;
            fn neg(self) -> $t {
                <$t>::new(-self.linear, -self.angular)
            }
        }
        impl std::ops::Mul<f64> for $t {
            type Output = $t;
            fn mul(self, s: f64) -> $t {
                <$t>::new(self.linear * s, self.angular * s)
            }
        }
    };
}
impl_linear_ops!(Motion);
impl_linear_ops!(Force);
