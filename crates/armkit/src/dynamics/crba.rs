//! CRBA, the composite rigid-body algorithm for the joint-space inertia matrix (Walker & Orin
//! 1982; Featherstone 2008, §6.2).
//!
//! Serial chains of revolute joints whose axes and fixed placements are axis-aligned (the UR,
//! Panda and RealMan arms) run in joint frames turned to rotate about z
//! ([`super::axis_chain`]). Every other model runs in world coordinates: composite inertias of
//! subtrees then add without transforms, and `M_ij = S_iᵀ·(I^c_j·S_j)` needs only dot products
//! with the world-frame joint axes `S_i`.

use nalgebra::DMatrix;

use super::axis_chain::crba_turned;
use super::check_inputs;
use crate::spatial::trig::sin_cos_slice;
use nalgebra::Vector3;

use crate::kinematics::{forward_kinematics, world_axis};
use crate::model::JointKind;
use crate::spatial::Motion;
use crate::{Data, Error, Model};

/// The joint-space inertia matrix `M(q)` (full, symmetric) into `data.mass_matrix`.
/// Allocation-free.
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>, Error> {
    check_inputs(model, &[("q", q)])?;
    run(model, data, q);
    Ok(&data.mass_matrix)
}

pub(super) fn run(model: &Model, data: &mut Data, q: &[f64]) {
    let n = model.nv();
    if let Some(links) = &data.axis_chain {
        sin_cos_slice(q, &mut data.sin[..n], &mut data.cos[..n]);
        crba_turned(
            links,
            &mut data.axis_composites,
            &mut data.axis_columns,
            &data.sin,
            &data.cos,
            &mut data.mass_matrix,
        );
        return;
    }
    // Joint placements are valid: q was checked by the caller.
    let _ = forward_kinematics(model, data, q);
    for i in 0..n {
        let world = &data.joint_placements[i];
        data.composites[i] = data.bodies[i].transformed(world);
        let joint = &model.joints[i];
        let a = world_axis(&world.rotation, &joint.axis);
        data.world_axes[i] = match joint.kind {
            JointKind::Prismatic => Motion::new(a, Vector3::zeros()),
            _ => Motion::new(world.translation.cross(&a), a),
        };
    }
    for i in (0..n).rev() {
        if let Some(p) = model.joints[i].parent {
            let child = data.composites[i];
            data.composites[p].add(&child);
        }
    }
    data.mass_matrix.fill(0.0);
    for j in 0..n {
        let f = data.composites[j].mul(&data.world_axes[j]);
        data.mass_matrix[(j, j)] = data.world_axes[j].dot(&f);
        let mut next = model.joints[j].parent;
        while let Some(i) = next {
            let m = data.world_axes[i].dot(&f);
            data.mass_matrix[(i, j)] = m;
            data.mass_matrix[(j, i)] = m;
            next = model.joints[i].parent;
        }
    }
}
