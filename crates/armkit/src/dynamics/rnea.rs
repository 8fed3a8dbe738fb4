//! RNEA, the recursive Newton–Euler algorithm for inverse dynamics (Luh, Walker & Paul 1980;
//! Featherstone 2008, §5.3): `τ = M(q)·a + C(q, v)·v + g(q) − Σ J_iᵀ·f_ext,i`.

use nalgebra::DVector;

use super::axis_chain::rnea_turned;
use super::{check_forces, check_inputs};
use crate::kinematics::local_placements;
use crate::spatial::trig::sin_cos_slice;
use crate::spatial::{Force, Motion};
use crate::{Data, Error, Model};

/// Joint torques [N·m or N] for positions `q`, velocities `v` and accelerations `a`, into
/// `data.tau`. Allocation-free.
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("a", a)])?;
    run(model, data, q, v, a, None);
    Ok(&data.tau)
}

/// RNEA with external forces `fext[i]` on each joint's body (joint frame, applied by the
/// environment on the robot).
pub fn rnea_with_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: &[Force],
) -> Result<&'a DVector<f64>, Error> {
    check_inputs(model, &[("q", q), ("v", v), ("a", a)])?;
    check_forces(model, fext)?;
    run(model, data, q, v, a, Some(fext));
    Ok(&data.tau)
}

pub(super) fn run(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: Option<&[Force]>,
) {
    if let (Some(links), None) = (&data.axis_chain, fext) {
        let n = model.nv();
        sin_cos_slice(q, &mut data.sin[..n], &mut data.cos[..n]);
        let g = model.gravity;
        rnea_turned(
            links,
            &[g.x, g.y, g.z],
            &mut data.axis_forces,
            &data.sin,
            &data.cos,
            v,
            a,
            data.tau.as_mut_slice(),
        );
        return;
    }
    let base_acceleration = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    local_placements(model, data, q);
    for (i, joint) in model.joints.iter().enumerate() {
        let local = data.local_placements[i];
        let s = data.subspaces[i];
        let vj = s * v[i];
        let (vi, ai) = match joint.parent {
            Some(p) => (
                local.act_inv_motion(&data.velocities[p]) + vj,
                local.act_inv_motion(&data.accelerations[p]),
            ),
            None => (vj, local.act_inv_motion(&base_acceleration)),
        };
        let ai = ai + s * a[i] + vi.cross(&vj);
        data.velocities[i] = vi;
        data.accelerations[i] = ai;
        let body = &data.bodies[i];
        let mut f = body.mul(&ai) + vi.cross_force(&body.mul(&vi));
        if let Some(fext) = fext {
            f -= fext[i];
        }
        data.forces[i] = f;
    }
    for i in (0..model.nv()).rev() {
        let f = data.forces[i];
        data.tau[i] = data.subspaces[i].dot(&f);
        if let Some(p) = model.joints[i].parent {
            let fp = data.local_placements[i].act_force(&f);
            data.forces[p] += fp;
        }
    }
}
