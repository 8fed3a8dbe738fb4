//! The Coriolis matrix `C(q, v)`, chosen so that `Ṁ − 2C` is skew-symmetric.
//!
//! Echeandia & Wensing, "Numerical Methods to Compute the Coriolis Matrix and Christoffel
//! Symbols for Rigid-Body Systems", J. Comput. Nonlinear Dynam. 16(9), 2021: with world-frame
//! body Jacobians `J_i`, `C = Σ_i J_iᵀ·(I_i·J̇_i + B_i·J_i)` where
//! `B(I, v) = ½·((v×*)·I − I·(v×) + (I·v)×̄*)` and `(f ×̄*)·u = u ×* f`. Because world-frame
//! joint columns are shared by every body they move, the sum runs over composite subtrees.

use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3, Vector6};

use super::check_inputs;
use crate::kinematics::local_placements;
use crate::spatial::so3::hat;
use crate::{Data, Error, Model};

/// `[v×]` as a 6×6 matrix on `[linear; angular]` motions.
fn motion_cross(v: &Vector6<f64>) -> Matrix6<f64> {
    let w = hat(&Vector3::new(v[3], v[4], v[5]));
    let l = hat(&Vector3::new(v[0], v[1], v[2]));
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&l);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
    m
}

/// `[f ×̄*]`: the matrix with `[f ×̄*]·u = u ×* f`.
fn force_cross_bar(f: &Vector6<f64>) -> Matrix6<f64> {
    let fl: Matrix3<f64> = hat(&Vector3::new(f[0], f[1], f[2]));
    let fa: Matrix3<f64> = hat(&Vector3::new(f[3], f[4], f[5]));
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-fl));
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-fl));
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-fa));
    m
}

/// The Coriolis matrix into `data.coriolis`. Allocation-free.
pub fn coriolis_matrix<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a DMatrix<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v)])?;
    let n = model.nv();
    local_placements(model, data, q);
    let s = &mut data.scratch;
    for (i, joint) in model.joints.iter().enumerate() {
        let local = data.local_placements[i];
        let vj = data.subspaces[i] * v[i];
        let (world, vi) = match joint.parent {
            Some(p) => (
                data.joint_placements[p].compose(&local),
                local.act_inv_motion(&data.velocities[p]) + vj,
            ),
            None => (local, vj),
        };
        data.joint_placements[i] = world;
        data.velocities[i] = vi;
        let v_world = world.act_motion(&vi).to_vector();
        let s_world = world.act_motion(&data.subspaces[i]).to_vector();
        s.world_subspace[i] = s_world;
        s.world_subspace_dot[i] = motion_cross(&v_world) * s_world;
        let inertia = data.bodies[i].transformed(&world).to_matrix();
        let vx = motion_cross(&v_world);
        s.articulated[i] = inertia;
        s.coriolis_b[i] = 0.5
            * (-vx.transpose() * inertia - inertia * vx + force_cross_bar(&(inertia * v_world)));
    }
    // Composite sums over subtrees, tip to base.
    for i in (0..n).rev() {
        if let Some(p) = model.joints[i].parent {
            let (ic, bc) = (s.articulated[i], s.coriolis_b[i]);
            s.articulated[p] += ic;
            s.coriolis_b[p] += bc;
        }
    }
    for j in 0..n {
        for k in 0..n {
            let deeper = if model.supports(j, k) {
                k
            } else if model.supports(k, j) {
                j
            } else {
                data.coriolis[(j, k)] = 0.0;
                continue;
            };
            let col = s.articulated[deeper] * s.world_subspace_dot[k]
                + s.coriolis_b[deeper] * s.world_subspace[k];
            data.coriolis[(j, k)] = s.world_subspace[j].dot(&col);
        }
    }
    Ok(&data.coriolis)
}
