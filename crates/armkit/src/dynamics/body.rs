//! Spatial inertia in origin form, the working representation of the recursions.

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::spatial::{so3::hat, Force, Inertia, Motion, Se3};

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
        let y = r * self.first_moment;
        let yp = y.dot(p);
        let pp = p.dot(p);
        // [y]×[p]× + [p]×[y]× = y·pᵀ + p·yᵀ − 2(y·p)·I, and [p]×² = p·pᵀ − (p·p)·I.
        let mut rot = r * self.rotational * r.transpose();
        for a in 0..3 {
            for b in 0..3 {
                let delta = if a == b { 1.0 } else { 0.0 };
                rot[(a, b)] -= y[a] * p[b] + p[a] * y[b] - 2.0 * yp * delta
                    + self.mass * (p[a] * p[b] - pp * delta);
            }
        }
        BodyInertia {
            mass: self.mass,
            first_moment: y + self.mass * p,
            rotational: rot,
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
    pub fn to_matrix(&self) -> Matrix6<f64> {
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
