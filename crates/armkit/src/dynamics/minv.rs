//! The inverse of the joint-space inertia matrix by the articulated-body recursion of
//! Carpentier, "Analytical inverse of the joint space inertia matrix" (2018, the algorithm of
//! pinocchio's `computeMinverse`), in O(n²) without forming or factorising `M`.
//!
//! Column `j` of `M⁻¹` is the joint acceleration that ABA gives for a unit torque on joint `j`
//! with no velocity and no gravity. All columns run at once, in world coordinates (so
//! articulated inertias and bias forces add up the tree without transforms):
//! - inward, per joint `i`: `U = Iᴬ·S`, `D = Sᵀ·U + armature`; row `i` of `M⁻¹` (columns of
//!   `i`'s subtree) starts as `D⁻¹·(e_i − Sᵀ·Pᴬ)`, the bias-force columns become
//!   `Pᴬ + U·row`, and the parent receives `Iᴬ − U·Uᵀ/D`;
//! - outward: row `i` (columns `j ≥ i`) gains `−D⁻¹·Uᵀ·A_λ`, the accelerations of the parent
//!   for each unit torque, and `A_i = A_λ + S·row`.
//!
//! The upper triangle so found is mirrored.

use nalgebra::DMatrix;

use super::check_inputs;
use super::world::world_axes_and_inertias;
use crate::{Data, Error, Model};

/// `M(q)⁻¹` (full, symmetric; armature included) into `data.mass_matrix_inverse`.
/// Allocation-free. Fails if `M` is singular (a joint whose subtree has no inertia about its
/// axis).
pub fn mass_matrix_inverse<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DMatrix<f64>, Error> {
    check_inputs(model, &[("q", q)])?;
    run(model, data, q)?;
    Ok(&data.mass_matrix_inverse)
}

pub(super) fn run(model: &Model, data: &mut Data, q: &[f64]) -> Result<(), Error> {
    world_axes_and_inertias(model, data, q);
    from_world(model, data)
}

/// The recursion, after [`world_axes_and_inertias`].
pub(super) fn from_world(model: &Model, data: &mut Data) -> Result<(), Error> {
    let n = model.nv();
    let w = &mut data.derivatives;
    let minv = data.mass_matrix_inverse.as_mut_slice(); // column-major: (i, j) at j·n + i
    minv.fill(0.0);
    for body in &mut w.bodies[..n] {
        body.articulated = body.body.to_matrix();
    }
    for i in (0..n).rev() {
        let body = &w.bodies[i];
        let u = body.articulated * body.s;
        let d = body.s.dot(&u) + model.joints[i].dynamics.armature;
        if d <= 0.0 || !d.is_finite() {
            return Err(Error::InvalidModel {
                reason: format!(
                    "the joint-space inertia matrix is singular at joint {i} (a massless subtree)"
                ),
            });
        }
        let d_inv = 1.0 / d;
        minv[i * n + i] = d_inv;
        for &j in &w.descendants[i] {
            minv[j * n + i] = -d_inv * body.s.dot(&w.columns[j]);
        }
        w.columns[i] = u * d_inv;
        for &j in &w.descendants[i] {
            w.columns[j] += u * minv[j * n + i];
        }
        let body = &mut w.bodies[i];
        body.u = u;
        body.d_inv = d_inv;
        if let Some(p) = model.joints[i].parent {
            let articulated = body.articulated - u * u.transpose() * d_inv;
            w.bodies[p].articulated += articulated;
        }
    }
    for (i, joint) in model.joints.iter().enumerate() {
        let body = w.bodies[i];
        for j in i..n {
            let mut m = minv[j * n + i];
            if let Some(p) = joint.parent {
                m -= body.d_inv * body.u.dot(&w.accelerations[p * n + j]);
            }
            minv[j * n + i] = m;
            minv[i * n + j] = m;
            w.accelerations[i * n + j] = match joint.parent {
                Some(p) => w.accelerations[p * n + j] + body.s * m,
                None => body.s * m,
            };
        }
    }
    Ok(())
}
