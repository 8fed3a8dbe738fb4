//! The joint-torque regressor: RNEA is linear in the inertial parameters, `τ = Y(q, v, a)·π`
//! (Atkeson, An & Hollerbach, "Estimation of inertial parameters of manipulator loads and
//! links", IJRR 1986; pinocchio's `computeJointTorqueRegressor`).
//!
//! `π` stacks ten parameters per joint body, in pinocchio's order `m, m·c_x, m·c_y, m·c_z,
//! I_xx, I_xy, I_yy, I_xz, I_yz, I_zz` [kg, kg·m, kg·m²], with the centre of mass `c` and the
//! rotational inertia `I` about the joint frame's origin, in the joint frame's axes. The
//! armature is not among them (`τ = Y·π + armature·a`).
//!
//! Body `j`'s force `I_j·a_j + v_j ×* I_j·v_j` is `Y_j(v_j, a_j)·π_j` (a 6 × 10 matrix of the
//! body-frame velocity and acceleration, gravity included as a base acceleration); joint `i`
//! carries the forces of its subtree, so block `(i, j)` of `Y` is `S_iᵀ·X*_{0j}·Y_j` for `j`
//! in the subtree of `i`, and zero otherwise. The columns are moved to world coordinates and
//! projected on the world joint axes.

use nalgebra::{DMatrix, Vector3, Vector6};

use super::world::{join, world_axes_and_inertias};
use crate::error::check_vector;
use crate::kinematics::local_placements;
use crate::spatial::{Inertia, Motion};
use crate::{Data, Error, Model};

/// The regressor `Y` (nv × 10·nv) at `(q, v, a)` into `data.derivatives.regressor`, with
/// `rnea(q, v, a) = Y·π + armature·a` for the bodies' parameters `π` (see the module
/// documentation for their order). Needs no inertial data in the model. Allocation-free.
pub fn joint_torque_regressor<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DMatrix<f64>, Error> {
    let n = model.nv();
    for (what, x) in [("q", q), ("v", v), ("a", a)] {
        check_vector(what, x, n)?;
    }
    world_axes_and_inertias(model, data, q);
    local_placements(model, data, q);
    let base = Motion::new(-model.gravity, Vector3::zeros());
    let w = &mut data.derivatives;
    let y = w.regressor.as_mut_slice(); // column-major: (i, c) at c·n + i
    y.fill(0.0);
    for (j, joint) in model.joints.iter().enumerate() {
        let local = data.local_placements[j];
        let s = data.subspaces[j];
        let vj = s * v[j];
        let (vel, acc) = match joint.parent {
            Some(p) => (
                local.act_inv_motion(&data.velocities[p]) + vj,
                local.act_inv_motion(&data.accelerations[p]),
            ),
            None => (vj, local.act_inv_motion(&base)),
        };
        let acc = acc + s * a[j] + vel.cross(&vj);
        data.velocities[j] = vel;
        data.accelerations[j] = acc;
        let world = &data.joint_placements[j];
        let columns = body_regressor(&vel, &acc).map(|(f, m)| {
            let f = world.rotation * f;
            let m = world.rotation * m + world.translation.cross(&f);
            join(&f, &m)
        });
        let ancestors = std::iter::once(j).chain(w.ancestors[j].iter().copied());
        for i in ancestors {
            let si: &Vector6<f64> = &w.bodies[i].s;
            for (c, column) in columns.iter().enumerate() {
                y[(10 * j + c) * n + i] = si.dot(column);
            }
        }
    }
    Ok(&data.derivatives.regressor)
}

/// The ten columns `(f, n)` of body `Y(v, a)`: `I·a + v ×* I·v` for each unit parameter.
/// With `v = (v_l, ω)`, `a = (a_l, α)` and `ā = a_l + ω × v_l`: the mass gives `(ā, 0)`; the
/// first moment `h` gives `(α × h + ω × (ω × h), h × ā)`; the rotational inertia `I` gives
/// `(0, I·α + ω × I·ω)`.
fn body_regressor(v: &Motion, a: &Motion) -> [(Vector3<f64>, Vector3<f64>); 10] {
    let w = v.angular;
    let alpha = a.angular;
    let abar = a.linear + w.cross(&v.linear);
    let zero = Vector3::zeros();
    let first = |e: Vector3<f64>| (alpha.cross(&e) + w.cross(&w.cross(&e)), e.cross(&abar));
    // I·x for the unit parameters xx, xy, yy, xz, yz, zz.
    let unit = |p: usize, x: &Vector3<f64>| match p {
        0 => Vector3::new(x.x, 0.0, 0.0),
        1 => Vector3::new(x.y, x.x, 0.0),
        2 => Vector3::new(0.0, x.y, 0.0),
        3 => Vector3::new(x.z, 0.0, x.x),
        4 => Vector3::new(0.0, x.z, x.y),
        _ => Vector3::new(0.0, 0.0, x.z),
    };
    let rotational = |p: usize| (zero, unit(p, &alpha) + w.cross(&unit(p, &w)));
    [
        (abar, zero),
        first(Vector3::x()),
        first(Vector3::y()),
        first(Vector3::z()),
        rotational(0),
        rotational(1),
        rotational(2),
        rotational(3),
        rotational(4),
        rotational(5),
    ]
}

/// The ten parameters of one body, in the regressor's order: `m, m·c, I_o` with the
/// rotational inertia `I_o` about the frame origin as `xx, xy, yy, xz, yz, zz`.
pub fn inertial_parameters(inertia: &Inertia) -> [f64; 10] {
    let h = inertia.com * inertia.mass;
    let i = inertia.inertia_origin();
    [
        inertia.mass,
        h.x,
        h.y,
        h.z,
        i[(0, 0)],
        i[(0, 1)],
        i[(1, 1)],
        i[(0, 2)],
        i[(1, 2)],
        i[(2, 2)],
    ]
}

/// `π` of the whole model: [`inertial_parameters`] of each joint's body, stacked (10·nv).
pub fn model_inertial_parameters(model: &Model) -> Vec<f64> {
    model
        .inertias
        .iter()
        .flat_map(inertial_parameters)
        .collect()
}
