//! Conversions from the wire formats (JSON, CLI): 4×4 row-major pose matrices.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};

use crate::error::{CollisionError, Result};

/// Pose from a 4×4 homogeneous matrix given as 16 numbers, row-major. The rotation block must
/// be orthonormal with determinant +1 (within 1e-6) and the last row (0, 0, 0, 1).
pub fn isometry_from_row_major(m: &[f64]) -> Result<Isometry3<f64>> {
    if m.len() != 16 {
        return Err(CollisionError::LengthMismatch {
            what: "4x4 pose",
            expected: 16,
            got: m.len(),
        });
    }
    let bad = || CollisionError::NonFinitePose {
        what: "4x4 pose (not a finite rigid transform)".to_owned(),
    };
    if !m.iter().all(|v| v.is_finite()) {
        return Err(bad());
    }
    let r = Matrix3::new(m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]);
    let ortho = (r.transpose() * r - Matrix3::identity()).amax();
    let last = [m[12], m[13], m[14], m[15] - 1.0]
        .iter()
        .map(|v| v.abs())
        .fold(0.0, f64::max);
    if ortho > 1e-6 || r.determinant() <= 0.0 || last > 1e-9 {
        return Err(bad());
    }
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Ok(Isometry3::from_parts(
        Translation3::new(m[3], m[7], m[11]),
        rot,
    ))
}

/// 16 numbers, row-major, of a pose.
pub fn isometry_to_row_major(pose: &Isometry3<f64>) -> [f64; 16] {
    let h = pose.to_homogeneous();
    let mut out = [0.0; 16];
    for r in 0..4 {
        for c in 0..4 {
            out[r * 4 + c] = h[(r, c)];
        }
    }
    out
}
