//! The one place where nalgebra types become parry (glam) types and back.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};

/// nalgebra isometry → parry pose.
#[inline]
pub(crate) fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = &iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        Vector::new(t.x, t.y, t.z),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// nalgebra point → parry vector.
#[inline]
pub(crate) fn to_vector(p: &Point3<f64>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

/// parry vector → nalgebra point.
#[inline]
pub(crate) fn to_point(v: Vector) -> Point3<f64> {
    Point3::new(v.x, v.y, v.z)
}

/// parry vector → nalgebra vector.
#[inline]
pub(crate) fn to_na_vector(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}
