//! Constant frames in which the joint rotations of the analytic solvers are plane rotations, so
//! that each branch of a solve costs a few scalar products instead of 3-vector rotations.
//!
//! - The shoulder frame of joint 1 and the parallel axes after it (unit axes `h1` and `h`, not
//!   parallel): `z = h1`, `x = perp = (h × h1)/|h × h1|`, `y = h1 × perp`. There
//!   `R1 = rot_z(q1)` and `h = (0, hy, hz)` with `hy = |h × h1| > 0`.
//! - The arm plane: `(perp, h × perp, h)`, a right-handed frame in which a rotation about `h` (by
//!   `q2`, `q3` and, for the UR family, `q4`) turns the first two coordinates.
//!
//! A frame is stored as the rotation whose rows are its axes in the base frame, so that
//! `frame · x` gives the coordinates of a base-frame vector `x`.

use nalgebra::{Matrix3, Vector3};

use super::subproblem::{SinCos, Sp4};

/// `rot_z(θ)·v`: `v`'s first two coordinates turned by `θ`.
#[inline]
pub(crate) fn rotate_z(theta: SinCos, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        theta.c * v.x - theta.s * v.y,
        theta.s * v.x + theta.c * v.y,
        v.z,
    )
}

/// The rows `x`, `z × x`, `z` of a right-handed frame with the unit axis `z` and a unit `x`
/// perpendicular to it.
pub(crate) fn frame(x: &Vector3<f64>, z: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::from_rows(&[x.transpose(), z.cross(x).transpose(), z.transpose()])
}

/// Joint 1 and the parallel axes after it (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Shoulder {
    /// Rows: the shoulder frame's axes in the base frame.
    frame: Matrix3<f64>,
    /// Rows: the arm plane's axes in the base frame.
    plane: Matrix3<f64>,
    /// `h = (0, hy, hz)` in the shoulder frame.
    hy: f64,
    hz: f64,
}

impl Shoulder {
    /// The frames of the axis `h1` of joint 1 and the common axis `h` (unit, not parallel).
    pub fn new(h1: &Vector3<f64>, h: &Vector3<f64>) -> Self {
        let perp = h.cross(h1).normalize();
        let frame = frame(&perp, h1);
        let plane =
            Matrix3::from_rows(&[perp.transpose(), h.cross(&perp).transpose(), h.transpose()]);
        Self {
            frame,
            plane,
            hy: h.dot(&frame.row(1).transpose()),
            hz: h.dot(h1),
        }
    }

    /// The rows of the shoulder frame (`frame · x` is `x` in shoulder coordinates).
    pub fn frame(&self) -> &Matrix3<f64> {
        &self.frame
    }

    /// A base-frame vector in arm-plane coordinates.
    pub fn in_plane(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.plane * x
    }

    /// Subproblem 4 of joint 1, `eᵀ·rot(h1, q1)·h = d`, for `e` in the shoulder frame:
    /// `hy·(e_y·cos q1 − e_x·sin q1) + hz·e_z = d`.
    #[inline]
    pub fn q1(&self, e: &Vector3<f64>) -> Sp4 {
        Sp4::from_coefficients(self.hz * e.z, -self.hy * e.x, self.hy * e.y, e.norm())
    }

    /// `R1ᵀ·x` for `x` in the shoulder frame, in arm-plane coordinates: the components of `x`
    /// along `R1·perp`, `R1·(h × perp)` and `R1·h`.
    #[inline]
    pub fn unwind(&self, q1: SinCos, x: &Vector3<f64>) -> Vector3<f64> {
        let w = rotate_z(q1.neg(), x);
        Vector3::new(
            w.x,
            self.hz * w.y - self.hy * w.z,
            self.hy * w.y + self.hz * w.z,
        )
    }
}

/// `rot(k, θ)·x = x∥ + cos θ·x⊥ + sin θ·(k × x)` for a constant axis `k` and vector `x`, with
/// the three parts in the coordinates of a constant frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Swing {
    par: Vector3<f64>,
    cos: Vector3<f64>,
    sin: Vector3<f64>,
}

impl Swing {
    /// The parts of `rot(k, θ)·x` (base frame, `k` unit) in the coordinates `frame · (…)`.
    pub fn new(k: &Vector3<f64>, x: &Vector3<f64>, frame: &Matrix3<f64>) -> Self {
        let par = k * k.dot(x);
        Self {
            par: frame * par,
            cos: frame * (x - par),
            sin: frame * k.cross(x),
        }
    }

    /// `rot(k, θ)·x`.
    #[inline]
    pub fn at(&self, theta: SinCos) -> Vector3<f64> {
        self.par + self.cos * theta.c + self.sin * theta.s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ik::subproblem::rotate;

    #[test]
    fn shoulder_frames_turn_joint_1_and_the_parallel_axes() {
        let h1 = Vector3::new(0.1, -0.2, 1.0).normalize();
        let h = Vector3::new(0.3, 1.0, 0.4).normalize();
        let s = Shoulder::new(&h1, &h);
        let (q1, x) = (SinCos::of(0.7), Vector3::new(0.3, -0.5, 0.9));
        // unwind: the arm-plane coordinates of R1ᵀ·x.
        let expected = s.in_plane(&rotate(&h1, q1.neg(), &x));
        assert!((s.unwind(q1, &(s.frame() * x)) - expected).norm() < 1e-15);
        // A rotation about h turns the first two arm-plane coordinates.
        let a = SinCos::of(-1.1);
        let turned = rotate_z(a, &s.in_plane(&x));
        assert!((turned - s.in_plane(&rotate(&h, a, &x))).norm() < 1e-15);
        // Joint 1's equation.
        let e = s.frame() * x;
        let d = x.dot(&rotate(&h1, q1, &h));
        let r = s.q1(&e).solve(d, 1e-12);
        assert_eq!(r.kind, crate::ik::subproblem::RootKind::Two);
        let lhs = [r.phi.add(r.delta), r.phi.sub(r.delta)];
        assert!(lhs
            .iter()
            .any(|r| (r.s - q1.s).abs() + (r.c - q1.c).abs() < 1e-14));
        // Swing in a frame.
        let f = frame(&Vector3::new(1.0, 0.0, 0.0), &Vector3::z());
        let k = Vector3::new(0.0, 0.6, 0.8);
        let sw = Swing::new(&k, &x, &f);
        assert!((sw.at(a) - f * rotate(&k, a, &x)).norm() < 1e-15);
    }
}
