//! Spatial inertia of a rigid body.

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::{Force, Motion, Se3};

/// The spatial inertia of a rigid body, expressed in some frame `F`: mass \[kg\], centre of mass
/// in `F` \[m\] and rotational inertia about the centre of mass in `F`'s axes [kg·m²].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass \[kg\].
    pub mass: f64,
    /// Centre of mass \[m\].
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass [kg·m²] (symmetric).
    pub inertia_com: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::zero()
    }
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

impl Inertia {
    /// A body from its mass \[kg\], centre of mass \[m\] and inertia about the centre of mass [kg·m²].
    pub fn new(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        Self {
            mass,
            com,
            inertia_com,
        }
    }

    /// The massless body.
    pub fn zero() -> Self {
        Self::new(0.0, Vector3::zeros(), Matrix3::zeros())
    }

    /// Checks that the inertia is usable at all: finite mass, centre of mass and inertia, and
    /// a non-negative mass. Returns a description of the violation.
    pub fn check_finite(&self) -> Result<(), String> {
        if !self.mass.is_finite()
            || self.com.iter().any(|v| !v.is_finite())
            || self.inertia_com.iter().any(|v| !v.is_finite())
        {
            return Err("non-finite mass, centre of mass or inertia".into());
        }
        if self.mass < 0.0 {
            return Err(format!("negative mass {}", self.mass));
        }
        Ok(())
    }

    /// Checks that the inertia is physically consistent: [`Inertia::check_finite`], and a
    /// symmetric rotational inertia whose eigenvalues are non-negative and satisfy the triangle
    /// inequality. Returns a description of the first violation.
    pub fn check(&self) -> Result<(), String> {
        self.check_finite()?;
        let i = &self.inertia_com;
        let asym = (i - i.transpose()).amax();
        if asym > 1e-9 * i.amax().max(1.0) {
            return Err(format!(
                "inertia tensor is not symmetric (asymmetry {asym:.3e})"
            ));
        }
        let eig = i.symmetric_eigenvalues();
        let scale = eig.amax().max(1e-300);
        if eig.iter().any(|&e| e < -1e-9 * scale) {
            return Err(format!(
                "inertia tensor is not positive semi-definite (eigenvalues {:.3e}, {:.3e}, {:.3e})",
                eig[0], eig[1], eig[2]
            ));
        }
        let (a, b, c) = (eig[0], eig[1], eig[2]);
        let tol = 1e-9 * scale;
        if a + b < c - tol || a + c < b - tol || b + c < a - tol {
            return Err("inertia eigenvalues violate the triangle inequality".into());
        }
        Ok(())
    }

    /// Rotational inertia about the frame origin [kg·m²]: `I_c + m·[c]×ᵀ·[c]×`.
    pub fn inertia_origin(&self) -> Matrix3<f64> {
        let c = skew(&self.com);
        self.inertia_com - self.mass * c * c
    }

    /// The momentum `I·v` of the body moving with spatial velocity `v` (same frame).
    pub fn mul_motion(&self, v: &Motion) -> Force {
        let linear = self.mass * (v.linear - self.com.cross(&v.angular));
        Force::new(
            linear,
            self.inertia_com * v.angular + self.com.cross(&linear),
        )
    }

    /// The inertia expressed in the parent frame of `t` (`t` maps this frame to the parent).
    pub fn transformed(&self, t: &Se3) -> Inertia {
        Inertia::new(
            self.mass,
            t.transform_point(&self.com),
            t.rotation * self.inertia_com * t.rotation.transpose(),
        )
    }

    /// The 6×6 spatial inertia matrix acting on `[linear; angular]` motions.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let c = skew(&self.com);
        let m = self.mass;
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-m * c));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * c));
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(self.inertia_com - m * c * c));
        out
    }
}

impl std::ops::Add for Inertia {
    type Output = Inertia;
    /// The inertia of two bodies rigidly joined (both expressed in the same frame).
    fn add(self, rhs: Inertia) -> Inertia {
        let mass = self.mass + rhs.mass;
        if mass <= 0.0 {
            return Inertia::zero();
        }
        let com = (self.com * self.mass + rhs.com * rhs.mass) / mass;
        let d1 = skew(&(self.com - com));
        let d2 = skew(&(rhs.com - com));
        let inertia_com =
            self.inertia_com - self.mass * d1 * d1 + rhs.inertia_com - rhs.mass * d2 * d2;
        Inertia::new(mass, com, inertia_com)
    }
}
