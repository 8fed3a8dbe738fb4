//! Rigid-body transforms (the group SE(3)).

use nalgebra::{Isometry3, Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::{Force, Motion};

/// A rigid transform `a_t_b`: the pose of frame `b` expressed in frame `a`.
///
/// Stored as a rotation matrix and a translation \[m\] because composing matrices is the fastest
/// form for kinematic recursions. `p_a = rotation · p_b + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    /// Orientation of `b` in `a` (orthonormal, determinant +1).
    pub rotation: Matrix3<f64>,
    /// Origin of `b` in `a` \[m\].
    pub translation: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Se3 {
    /// The identity transform.
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// A transform from a rotation matrix and a translation \[m\]. The matrix is trusted to be a
    /// rotation; use [`Se3::try_from_matrix`] for unchecked input.
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// A pure translation \[m\].
    pub fn from_translation(x: f64, y: f64, z: f64) -> Self {
        Self::new(Matrix3::identity(), Vector3::new(x, y, z))
    }

    /// A rotation of `angle` \[rad\] about the x axis.
    pub fn rot_x(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self::new(
            Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
            Vector3::zeros(),
        )
    }

    /// A rotation of `angle` \[rad\] about the y axis.
    pub fn rot_y(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self::new(
            Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
            Vector3::zeros(),
        )
    }

    /// A rotation of `angle` \[rad\] about the z axis.
    pub fn rot_z(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self::new(
            Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
            Vector3::zeros(),
        )
    }

    /// The inverse transform `b_t_a`.
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        Self::new(rt, -(rt * self.translation))
    }

    /// `self⁻¹ · other` without forming the inverse.
    pub fn inv_mul(&self, other: &Se3) -> Se3 {
        let rt = self.rotation.transpose();
        Se3::new(
            rt * other.rotation,
            rt * (other.translation - self.translation),
        )
    }

    /// Maps a point given in `b` to `a` \[m\].
    pub fn transform_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation
    }

    /// Expresses a motion (twist) given in `b` in `a`.
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let angular = self.rotation * m.angular;
        Motion::new(
            self.rotation * m.linear + self.translation.cross(&angular),
            angular,
        )
    }

    /// Expresses a motion given in `a` in `b` (the inverse action).
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        let rt = self.rotation.transpose();
        Motion::new(
            rt * (m.linear - self.translation.cross(&m.angular)),
            rt * m.angular,
        )
    }

    /// Expresses a force (wrench) given in `b` in `a`.
    pub fn act_force(&self, f: &Force) -> Force {
        let linear = self.rotation * f.linear;
        Force::new(
            linear,
            self.rotation * f.angular + self.translation.cross(&linear),
        )
    }

    /// Expresses a force given in `a` in `b` (the inverse action).
    pub fn act_inv_force(&self, f: &Force) -> Force {
        let rt = self.rotation.transpose();
        Force::new(
            rt * f.linear,
            rt * (f.angular - self.translation.cross(&f.linear)),
        )
    }

    /// The homogeneous 4×4 matrix.
    pub fn to_matrix(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// The matrix as four rows of four numbers (row-major, the wire format).
    pub fn to_rows(&self) -> [[f64; 4]; 4] {
        let m = self.to_matrix();
        let mut rows = [[0.0; 4]; 4];
        for (r, row) in rows.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = m[(r, c)];
            }
        }
        rows
    }

    /// Checks a homogeneous matrix: finite entries, last row `[0 0 0 1]`, and an orthonormal
    /// rotation block with determinant +1 within `tol`. The rotation is re-orthonormalised.
    pub fn try_from_matrix(m: &Matrix4<f64>, tol: f64) -> Result<Self, crate::Error> {
        if m.iter().any(|v| !v.is_finite()) {
            return Err(crate::Error::NotFinite { what: "transform" });
        }
        let last = m.fixed_view::<1, 4>(3, 0);
        if (last - nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0)).amax() > tol {
            return Err(crate::Error::NotRigid {
                reason: "last row is not [0, 0, 0, 1]".into(),
            });
        }
        let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into();
        let ortho = (r.transpose() * r - Matrix3::identity()).amax();
        if ortho > tol || r.determinant() < 0.0 {
            return Err(crate::Error::NotRigid {
                reason: format!(
                    "rotation block is not a rotation (|RᵀR − I| = {ortho:.3e}, det = {:.6})",
                    r.determinant()
                ),
            });
        }
        let rotation = Rotation3::from_matrix(&r).into_inner();
        Ok(Self::new(rotation, m.fixed_view::<3, 1>(0, 3).into()))
    }

    /// The transform as an nalgebra isometry. The rotation is taken as orthonormal (as every
    /// `Se3` built by composition is): Shepperd's closed form, then normalisation, instead of
    /// nalgebra's iterative nearest-rotation fit.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.translation), self.quaternion())
    }

    /// A transform from an nalgebra isometry.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        Self::new(
            iso.rotation.to_rotation_matrix().into_inner(),
            iso.translation.vector,
        )
    }

    /// The orientation as a unit quaternion (the rotation taken as orthonormal).
    pub fn quaternion(&self) -> UnitQuaternion<f64> {
        let q =
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(self.rotation));
        UnitQuaternion::new_normalize(q.into_inner())
    }
}

impl Se3 {
    /// `self · rhs`: the transform `a_t_c` from `a_t_b` and `b_t_c`.
    #[inline(always)]
    pub fn compose(&self, rhs: &Se3) -> Se3 {
        Se3::new(
            mat3_mul(&self.rotation, &rhs.rotation),
            mat3_vec(&self.rotation, &rhs.translation) + self.translation,
        )
    }
}

impl std::ops::Mul for Se3 {
    type Output = Se3;
    #[inline(always)]
    fn mul(self, rhs: Se3) -> Se3 {
        self.compose(&rhs)
    }
}

impl std::ops::Mul<&Se3> for &Se3 {
    type Output = Se3;
    #[inline(always)]
    fn mul(self, rhs: &Se3) -> Se3 {
        self.compose(rhs)
    }
}

/// `a · b`, unrolled: nalgebra's generic product is slower at this size.
#[inline(always)]
pub(crate) fn mat3_mul(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    let a = a.as_slice();
    let b = b.as_slice();
    let mut out = [0.0; 9];
    // Column-major: out[:, j] = a[:, 0]·b[0, j] + a[:, 1]·b[1, j] + a[:, 2]·b[2, j].
    for j in 0..3 {
        let (b0, b1, b2) = (b[3 * j], b[3 * j + 1], b[3 * j + 2]);
        for i in 0..3 {
            out[3 * j + i] = a[i] * b0 + a[3 + i] * b1 + a[6 + i] * b2;
        }
    }
    Matrix3::from_column_slice(&out)
}

/// `a · v`, unrolled.
#[inline(always)]
pub(crate) fn mat3_vec(a: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let a = a.as_slice();
    Vector3::new(
        a[0] * v.x + a[3] * v.y + a[6] * v.z,
        a[1] * v.x + a[4] * v.y + a[7] * v.z,
        a[2] * v.x + a[5] * v.y + a[8] * v.z,
    )
}
