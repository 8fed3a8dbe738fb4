//! Relative motions `A·X = X·B` built from pose pairs, and the linear steps shared by the
//! closed-form solvers.

use nalgebra::{Isometry3, Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};

use super::{lie, CalibrationError, Method};

/// One relative motion between two recorded poses `i` and `j`.
///
/// Eye-in-hand: `a = T_gripper2base[j]⁻¹ · T_gripper2base[i]` (motion of the gripper) and
/// `b = T_target2cam[j] · T_target2cam[i]⁻¹` (motion of the camera), so that `a·X = X·b` with
/// `X = T_cam2gripper`. Eye-to-hand uses `T_base2gripper = T_gripper2base⁻¹` in place of the
/// robot poses and then `X = T_cam2base`.
///
/// The rotation angles are not stored: [`Motion::log_a`] and [`Motion::log_b`] compute them for
/// the solvers that need them (Tsai and Daniilidis work on the quaternions alone).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Robot-side motion `A` (translation \[m\]); its rotation quaternion has scalar part ≥ 0.
    pub a: Isometry3<f64>,
    /// Camera-side motion `B` (translation \[m\]); the sign of its rotation quaternion is
    /// consistent with that of `A` (`q_A = q_X·q_B·q_X⁻¹`, not `−`). This matters for rotations
    /// near 180°, where noise flips the naive sign.
    pub b: Isometry3<f64>,
}

impl Motion {
    /// Motion from pose `i` to pose `j` of `robot` (`T_gripper2base`, or its inverse for
    /// eye-to-hand) and `camera` (`T_target2cam`).
    pub fn between(
        robot: &[Isometry3<f64>],
        camera: &[Isometry3<f64>],
        i: usize,
        j: usize,
    ) -> Self {
        Self::from_parts(robot[j].inv_mul(&robot[i]), camera[j] * camera[i].inverse())
    }

    fn from_parts(mut a: Isometry3<f64>, mut b: Isometry3<f64>) -> Self {
        for q in [&mut a.rotation, &mut b.rotation] {
            if q.w < 0.0 {
                *q = UnitQuaternion::new_unchecked(-q.into_inner());
            }
        }
        Motion { a, b }
    }

    /// Rotation vector of `A` (axis · angle \[rad\], angle ≤ π).
    pub fn log_a(&self) -> Vector3<f64> {
        lie::log_unwrapped(&self.a.rotation)
    }

    /// Rotation vector of `B` consistent with its quaternion sign (the angle may slightly
    /// exceed π).
    pub fn log_b(&self) -> Vector3<f64> {
        lie::log_unwrapped(&self.b.rotation)
    }

    /// Flips the sign of `B`'s quaternion so that `r_x·q_B·r_x⁻¹` points the same way as
    /// `q_A`.
    fn align(&mut self, r_x: &UnitQuaternion<f64>) {
        let rotated = (r_x * self.b.rotation * r_x.inverse()).into_inner();
        if rotated.dot(self.a.rotation.quaternion()) < 0.0 {
            self.b.rotation = UnitQuaternion::new_unchecked(-self.b.rotation.into_inner());
        }
    }
}

/// Scalar part below which a motion's rotation (beyond ≈ 157°) is "near 180°" and the sign of
/// its camera quaternion cannot be trusted.
const AMBIGUOUS_W: f64 = 0.2;

/// Aligns the quaternion signs of near-180° motions using a rotation estimated from the
/// unambiguous motions: Procrustes on the quaternion vector parts `v = sin(θ/2)·axis`, which
/// `R_X` maps onto each other (`v_A = R_X·v_B`) just as the rotation vectors, without an
/// arctangent per motion.
fn align_signs(motions: &mut [Motion]) {
    let ambiguous = |m: &Motion| m.a.rotation.w < AMBIGUOUS_W || m.b.rotation.w < AMBIGUOUS_W;
    if !motions.iter().any(ambiguous) {
        return;
    }
    let m: Matrix3<f64> = motions
        .iter()
        .filter(|m| !ambiguous(m))
        .map(|m| m.a.rotation.imag() * m.b.rotation.imag().transpose())
        .sum();
    if let Some(r_x) = project_to_so3(&m) {
        for mo in motions.iter_mut().filter(|m| ambiguous(m)) {
            mo.align(&r_x);
        }
    }
}

/// All `n(n−1)/2` motions `(i, j)`, `i < j`, of `n` pose pairs, with consistent quaternion
/// signs (see [`Motion::b`]).
///
/// All pairs rather than consecutive ones: every pose then enters with the same weight
/// whatever the recording order, and the closed forms are measurably more accurate.
pub fn all_pair_motions(robot: &[Isometry3<f64>], camera: &[Isometry3<f64>]) -> Vec<Motion> {
    let n = robot.len().min(camera.len());
    // Once per pose: `R_Hᵀ` and `R_C` as matrices (a pair then rotates its translations with 9
    // multiplications each instead of a quaternion's 18) and `C⁻¹`.
    let per_pose: Vec<(Matrix3<f64>, Matrix3<f64>, Isometry3<f64>)> = (0..n)
        .map(|k| {
            (
                robot[k]
                    .rotation
                    .inverse()
                    .to_rotation_matrix()
                    .into_inner(),
                camera[k].rotation.to_rotation_matrix().into_inner(),
                camera[k].inverse(),
            )
        })
        .collect();
    let mut out = Vec::with_capacity(n * n.saturating_sub(1) / 2);
    for i in 0..n {
        let (h_i, c_i_inv) = (&robot[i], &per_pose[i].2);
        for j in i + 1..n {
            let (h_j, c_j) = (&robot[j], &camera[j]);
            let (h_j_rt, c_j_r, _) = &per_pose[j];
            // A = H_j⁻¹·H_i, B = C_j·C_i⁻¹.
            let a = Isometry3::from_parts(
                (h_j_rt * (h_i.translation.vector - h_j.translation.vector)).into(),
                h_j.rotation.inverse() * h_i.rotation,
            );
            let b = Isometry3::from_parts(
                (c_j.translation.vector + c_j_r * c_i_inv.translation.vector).into(),
                c_j.rotation * c_i_inv.rotation,
            );
            out.push(Motion::from_parts(a, b));
        }
    }
    align_signs(&mut out);
    out
}

/// Translation of `X` given its rotation: least squares over the stacked systems
/// `(R_A − I)·p_X = R_X·p_B − p_A` (normal equations, 3×3). With `v` the vector part of the
/// quaternion of `R_A`, `(R_A − I)ᵀ(R_A − I) = 2·I − R_A − R_Aᵀ = 4·(|v|²·I − v·vᵀ)`, so the
/// matrix is `4·(tr(V)·I − V)` with `V = Σ v·vᵀ`, and no rotation matrix is formed.
pub(crate) fn translation_least_squares(
    motions: &[Motion],
    r_x: &UnitQuaternion<f64>,
    method: Method,
) -> Result<Vector3<f64>, CalibrationError> {
    let rot_x = r_x.to_rotation_matrix().into_inner();
    let mut vv = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for m in motions {
        let v = m.a.rotation.imag();
        let d = rot_x * m.b.translation.vector - m.a.translation.vector;
        vv += v * v.transpose();
        rhs += lie::rotation_minus_identity(&m.a.rotation.inverse(), &d);
    }
    let lhs = (Matrix3::identity() * vv.trace() - vv) * 4.0;
    lhs.cholesky()
        .map(|ch| ch.solve(&rhs))
        .ok_or(CalibrationError::SolverFailed {
            method,
            reason: "the translation system (R_A − I) is singular",
        })
}

/// Nearest rotation (Frobenius) to a 3×3 matrix, with the determinant forced to +1.
pub(crate) fn project_to_so3(m: &Matrix3<f64>) -> Option<UnitQuaternion<f64>> {
    let svd = m.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    let d = (u * v_t).determinant().signum();
    let r = u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * v_t;
    Some(UnitQuaternion::from_rotation_matrix(
        &Rotation3::from_matrix_unchecked(r),
    ))
}

/// `T_target2base` (eye-in-hand) or `T_target2gripper` (eye-to-hand) implied by `x`: the mean of
/// `robot[i] · X · camera[i]` (chordal quaternion mean, arithmetic mean of translations).
pub(crate) fn mean_target_pose(
    robot: &[Isometry3<f64>],
    camera: &[Isometry3<f64>],
    x: &Isometry3<f64>,
) -> Isometry3<f64> {
    let mut q_sum = Quaternion::new(0.0, 0.0, 0.0, 0.0);
    let mut t_sum = Vector3::zeros();
    let mut first: Option<Quaternion<f64>> = None;
    for (g, c) in robot.iter().zip(camera) {
        let y = g * x * c;
        let q = *y.rotation.quaternion();
        let q0 = *first.get_or_insert(q);
        q_sum += if q.dot(&q0) < 0.0 { -q } else { q };
        t_sum += y.translation.vector;
    }
    let n = robot.len().max(1) as f64;
    let rotation = UnitQuaternion::try_new(q_sum, 1e-300).unwrap_or_else(UnitQuaternion::identity);
    Isometry3::from_parts((t_sum / n).into(), rotation)
}
