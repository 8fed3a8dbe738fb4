//! Daniilidis, "Hand-eye calibration using dual quaternions", Int. J. Robotics Research 18(3),
//! 1999.
//!
//! Each motion's dual quaternions `ǎ = a + ε·a′`, `b̌` (signs made consistent) give
//! the 6×8 block `[[a − b, [a + b]×, 0, 0], [a′ − b′, [a′ + b′]×, a − b, [a + b]×]]` acting on
//! `(q, q′)` of `X`; rotation and translation come together from the two-dimensional null
//! space of the stacked blocks (here via the 8×8 normal matrix) and the unit / orthogonality
//! constraints `|q| = 1`, `q·q′ = 0`.

use nalgebra::{
    Isometry3, Matrix3, Matrix4, Quaternion, SMatrix, SVector, SymmetricEigen, UnitQuaternion,
    Vector3, Vector4,
};

use super::lie::rotation_minus_identity;
use super::{CalibrationError, Method, Motion};

/// Vector parts of the real and the dual part of the unit dual quaternion `q + ε·½·(0, p)·q` of
/// `m` (the sign of `m`'s quaternion kept): `v` and `½·(w·p + p × v)`.
fn dual_quaternion_vectors(m: &Isometry3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let (w, v) = (m.rotation.w, m.rotation.imag());
    let p = m.translation.vector;
    (v, (p * w + p.cross(&v)) * 0.5)
}

/// Running sum of `S_iᵀ·S_j` for 3×4 blocks `S = [d, [s]×]`, kept as its parts:
/// `S_iᵀ·S_j = [[d_i·d_j, (d_i × s_j)ᵀ], [d_j × s_i, (s_i·s_j)·I − s_j·s_iᵀ]]`.
#[derive(Default)]
struct BlockGram {
    dd: f64,
    di_sj: Vector3<f64>,
    dj_si: Vector3<f64>,
    sj_si: Matrix3<f64>,
}

impl BlockGram {
    fn add(
        &mut self,
        (d_i, s_i): (&Vector3<f64>, &Vector3<f64>),
        (d_j, s_j): (&Vector3<f64>, &Vector3<f64>),
    ) {
        self.dd += d_i.dot(d_j);
        self.di_sj += d_i.cross(s_j);
        self.dj_si += d_j.cross(s_i);
        self.sj_si += s_j * s_i.transpose();
    }

    /// `add((d, s), (d, s))`, with the one cross product formed once.
    fn add_square(&mut self, (d, s): (&Vector3<f64>, &Vector3<f64>)) {
        let d_s = d.cross(s);
        self.dd += d.norm_squared();
        self.di_sj += d_s;
        self.dj_si += d_s;
        self.sj_si += s * s.transpose();
    }

    fn matrix(&self) -> Matrix4<f64> {
        let mut m = Matrix4::zeros();
        m[(0, 0)] = self.dd;
        m.fixed_view_mut::<1, 3>(0, 1)
            .copy_from(&self.di_sj.transpose());
        m.fixed_view_mut::<3, 1>(1, 0).copy_from(&self.dj_si);
        m.fixed_view_mut::<3, 3>(1, 1)
            .copy_from(&(Matrix3::identity() * self.sj_si.trace() - self.sj_si));
        m
    }
}

/// Solves `A·X = X·B` by Daniilidis' dual-quaternion method.
pub fn daniilidis(motions: &[Motion]) -> Result<Isometry3<f64>, CalibrationError> {
    // With `S₁ = [a − b, [a + b]×]` and `S₂ = [a′ − b′, [a′ + b′]×]` (3×4) a block is
    // `[[S₁, 0], [S₂, S₁]]`, so its normal matrix is `[[S₁ᵀS₁ + S₂ᵀS₂, S₂ᵀS₁], [S₁ᵀS₂, S₁ᵀS₁]]`:
    // three 4×4 sums, each from a few dot, cross and outer products per motion.
    let (mut s11, mut s22, mut s21) = (
        BlockGram::default(),
        BlockGram::default(),
        BlockGram::default(),
    );
    for m in motions {
        let (a, a_) = dual_quaternion_vectors(&m.a);
        let (b, b_) = dual_quaternion_vectors(&m.b);
        let one = (&(a - b), &(a + b));
        let two = (&(a_ - b_), &(a_ + b_));
        s11.add_square(one);
        s22.add_square(two);
        s21.add(two, one);
    }
    let (s11, s22, s21) = (s11.matrix(), s22.matrix(), s21.matrix());
    let mut normal = SMatrix::<f64, 8, 8>::zeros();
    normal.fixed_view_mut::<4, 4>(0, 0).copy_from(&(s11 + s22));
    normal.fixed_view_mut::<4, 4>(0, 4).copy_from(&s21);
    normal
        .fixed_view_mut::<4, 4>(4, 0)
        .copy_from(&s21.transpose());
    normal.fixed_view_mut::<4, 4>(4, 4).copy_from(&s11);
    let eig = SymmetricEigen::new(normal);
    let mut idx: [usize; 8] = [0, 1, 2, 3, 4, 5, 6, 7];
    idx.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let v1: SVector<f64, 8> = eig.eigenvectors.column(idx[0]).into();
    let v2: SVector<f64, 8> = eig.eigenvectors.column(idx[1]).into();
    let (u1, w1) = (
        v1.fixed_rows::<4>(0).into_owned(),
        v1.fixed_rows::<4>(4).into_owned(),
    );
    let (u2, w2) = (
        v2.fixed_rows::<4>(0).into_owned(),
        v2.fixed_rows::<4>(4).into_owned(),
    );
    // Both roots of the orthogonality constraint give a candidate; with noise the textbook
    // rule (larger real-part norm) can pick the spurious one, so keep the one that fits the
    // motions best (Frobenius norm of A·X − X·B: metres and unitless rotation entries; for
    // rotations `‖R₁ − R₂‖² = 8·(1 − (q₁·q₂)²)`).
    let candidates: Vec<Isometry3<f64>> = null_space_weights(&u1, &w1, &u2, &w2)
        .into_iter()
        .flatten()
        .filter_map(|(l1, l2)| candidate(&(u1 * l1 + u2 * l2), &(w1 * l1 + w2 * l2)))
        .collect();
    match candidates[..] {
        [x] => Ok(x),
        [x1, x2] => {
            let [m1, m2] = misfits(motions, [&x1, &x2]);
            Ok(if m2 < m1 { x2 } else { x1 })
        }
        _ => Err(CalibrationError::SolverFailed {
            method: Method::Daniilidis,
            reason: "no unit dual quaternion in the null space",
        }),
    }
}

/// Squared Frobenius norm of `A·X − X·B` summed over the motions (metres and unitless rotation
/// entries) for two candidates `X`, in one pass. For rotations `‖R₁ − R₂‖² = 8·(1 − (q₁·q₂)²)`,
/// and for unit quaternions `(q_A·q_X)·(q_X·q_B) = q_A·(q_X·q_B·q_X⁻¹) = w_A·w_B + v_A·(R_X·v_B)`;
/// the translation of `A·X − X·B` is `(R_A − I)·p_X + p_A − R_X·p_B`.
fn misfits(motions: &[Motion], xs: [&Isometry3<f64>; 2]) -> [f64; 2] {
    let r_x = xs.map(|x| x.rotation.to_rotation_matrix().into_inner());
    let p_x = xs.map(|x| x.translation.vector);
    let mut sums = [0.0; 2];
    for m in motions {
        let (qa, qb) = (&m.a.rotation, &m.b.rotation);
        for k in 0..2 {
            let cos = qa.w * qb.w + qa.imag().dot(&(r_x[k] * qb.imag()));
            let d = rotation_minus_identity(qa, &p_x[k]) + m.a.translation.vector
                - r_x[k] * m.b.translation.vector;
            sums[k] += 8.0 * (1.0 - cos * cos) + d.norm_squared();
        }
    }
    sums
}

/// `X` from the real part `q` and the dual part `d` of its dual quaternion.
fn candidate(q: &Vector4<f64>, d: &Vector4<f64>) -> Option<Isometry3<f64>> {
    let q = Quaternion::new(q[0], q[1], q[2], q[3]);
    let d = Quaternion::new(d[0], d[1], d[2], d[3]);
    let rotation = UnitQuaternion::try_new(q, 1e-300)?;
    let t = (d * rotation.quaternion().conjugate() * 2.0).imag();
    Some(Isometry3::from_parts(t.into(), rotation))
}

/// Both `(λ₁, λ₂)` (one per root) with `|λ₁u₁ + λ₂u₂| = 1` and `(λ₁u₁ + λ₂u₂)·(λ₁w₁ + λ₂w₂) = 0`.
fn null_space_weights(
    u1: &Vector4<f64>,
    w1: &Vector4<f64>,
    u2: &Vector4<f64>,
    w2: &Vector4<f64>,
) -> [Option<(f64, f64)>; 2] {
    // Orthogonality: a·s² + b·s + c = 0 for s = λ₁/λ₂ (or, swapped, for λ₂/λ₁).
    let (a, b, c) = (u1.dot(w1), u1.dot(w2) + u2.dot(w1), u2.dot(w2));
    let swapped = a.abs() < c.abs();
    let (a, c) = if swapped { (c, a) } else { (a, c) };
    let (p, q) = if swapped { (u2, u1) } else { (u1, u2) };
    let roots = if a.abs() > 1e-300 {
        let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
        [(-b + disc) / (2.0 * a), (-b - disc) / (2.0 * a)]
    } else if b.abs() > 1e-300 {
        [-c / b, -c / b]
    } else {
        [0.0, 0.0]
    };
    // Norm: |s·p + q|² · λ² = 1.
    roots.map(|s| {
        let n2 = (p * s + q).norm_squared();
        if n2.is_nan() || n2 <= 1e-300 {
            return None;
        }
        let lq = 1.0 / n2.sqrt();
        let lp = s * lq;
        Some(if swapped { (lq, lp) } else { (lp, lq) })
    })
}
