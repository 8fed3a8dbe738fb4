//! CRBA, the composite rigid-body algorithm for the joint-space inertia matrix (Walker & Orin
//! 1982; Featherstone 2008, §6.2).

use nalgebra::DMatrix;

use super::check_inputs;
use crate::kinematics::joint_local_placement;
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
    for (i, joint) in model.joints.iter().enumerate() {
        data.local_placements[i] = joint_local_placement(joint, q[i]);
        data.composites[i] = data.bodies[i];
    }
    data.mass_matrix.fill(0.0);
    for i in (0..n).rev() {
        let mut f = data.composites[i].mul(&data.subspaces[i]);
        data.mass_matrix[(i, i)] = data.subspaces[i].dot(&f);
        let mut j = i;
        while let Some(p) = model.joints[j].parent {
            f = data.local_placements[j].act_force(&f);
            j = p;
            let m = data.subspaces[j].dot(&f);
            data.mass_matrix[(j, i)] = m;
            data.mass_matrix[(i, j)] = m;
        }
        if let Some(p) = model.joints[i].parent {
            let moved = data.composites[i].transformed(&data.local_placements[i]);
            data.composites[p].add(&moved);
        }
    }
}
