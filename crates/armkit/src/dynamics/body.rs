//! Spatial inertia in origin form, the working representation of the recursions.

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::spatial::{mat3_mul, mat3_vec, so3::hat, Force, Inertia, Motion, Se3};

/// A body's spatial inertia about the frame origin: mass `m` [kg], first moment `h = m·c`
/// [kg·m] and rotational inertia about the origin `I_o` [kg·m²]. Unlike the centre-of-mass form,
/// it adds component-wise, which makes composite inertias cheap.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct BodyInertia {
    pub mass: f64,
    pub first_moment: Vector3<f64>,
    pub rotational: Matrix3<f64>,
}

impl From<&Inertia> for BodyInertia {
    fn from(i: &Inertia) -> Self {
        Self {
            mass: i.mass,
            first_moment: i.com * i.mass,
            rotational: i.inertia_origin(),
        }
    }
}

impl BodyInertia {
    /// Momentum `I·v`.
    #[inline]
    pub fn mul(&self, v: &Motion) -> Force {
        Force::new(
            self.mass * v.linear - self.first_moment.cross(&v.angular),
            self.rotational * v.angular + self.first_moment.cross(&v.linear),
        )
    }

    /// The inertia expressed in the parent frame of `t` (`t` = `parent_t_self`):
    /// `h' = R·h + m·p`, `I' = R·I·Rᵀ − ([y]×[p]× + [p]×[y]×) − m·[p]×²` with `y = R·h`.
    #[inline]
    pub fn transformed(&self, t: &Se3) -> BodyInertia {
        let r = &t.rotation;
        let p = &t.translation;
        let y = mat3_vec(r, &self.first_moment);
        let yp = y.dot(p);
        let pp = p.dot(p);
        let m = self.mass;
        // R·I·Rᵀ, symmetric: form A = R·I, then only the upper triangle of A·Rᵀ.
        let a = mat3_mul(r, &self.rotational);
        let entry = |i: usize, j: usize| {
            let base = a[(i, 0)] * r[(j, 0)] + a[(i, 1)] * r[(j, 1)] + a[(i, 2)] * r[(j, 2)];
            // [y]×[p]× + [p]×[y]× = y·pᵀ + p·yᵀ − 2(y·p)·I, and [p]×² = p·pᵀ − (p·p)·I.
            let delta = if i == j { 1.0 } else { 0.0 };
            base - (y[i] * p[j] + p[i] * y[j] - 2.0 * yp * delta) - m * (p[i] * p[j] - pp * delta)
        };
        let (xx, yy, zz) = (entry(0, 0), entry(1, 1), entry(2, 2));
        let (xy, xz, yz) = (entry(0, 1), entry(0, 2), entry(1, 2));
        BodyInertia {
            mass: m,
            first_moment: y + m * p,
            rotational: Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz),
        }
    }

    /// Component-wise sum (both in the same frame).
    #[inline]
    pub fn add(&mut self, other: &BodyInertia) {
        self.mass += other.mass;
        self.first_moment += other.first_moment;
        self.rotational += other.rotational;
    }

    /// The 6×6 matrix acting on `[linear; angular]` motions.
    pub fn to_matrix(self) -> Matrix6<f64> {
        let h = hat(&self.first_moment);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-h));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&h);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotational);
        m
    }
}
