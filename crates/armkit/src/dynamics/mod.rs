//! Rigid-body dynamics of a [`Model`](crate::Model): the recursive algorithms of Featherstone,
//! *Rigid Body Dynamics Algorithms* (Springer, 2008), in joint frames as pinocchio implements
//! them, plus the explicit link-frame Newton–Euler recursion of Craig (*Introduction to
//! Robotics*, 3rd ed., §6.5) for DH models.
//!
//! Equation of motion: `M(q)·a + C(q, v)·v + g(q) = τ + Σ J_iᵀ·f_ext,i`, with the joints'
//! armature on the diagonal of `M`; joint friction `τ_f(v)` is subtracted from `τ` where a
//! function says so (`*_with_friction`, the simulator). Gravity is
//! `model.gravity` [m/s²] in the base frame. External forces are given per joint body, in the
//! joint frame, as the wrench the environment applies to the body. All functions validate their
//! inputs (lengths, finiteness, the model carrying inertias) and then run without allocating.

mod aba;
mod aba_derivatives;
mod axis_chain;
mod body;
mod center_of_mass;
mod coriolis;
mod crba;
mod derivative_data;
mod energy;
mod friction;
mod gravity;
mod minv;
mod newton_euler;
mod regressor;
mod rnea;
mod rnea_derivatives;
mod world;

pub(crate) use aba::AbaJoint;
pub use aba::{aba, aba_with_forces};
pub use aba_derivatives::{aba_derivatives, aba_derivatives_with_forces, AbaDerivatives};
pub(crate) use axis_chain::{axis_chain, AxisLink, Inertia6};
pub(crate) use body::BodyInertia;
pub use center_of_mass::{center_of_mass, center_of_mass_velocity, jacobian_center_of_mass};
pub use coriolis::coriolis_matrix;
pub use crba::crba;
pub(crate) use crba::ColumnPair;
pub use derivative_data::DerivativeData;
pub use energy::{kinetic_energy, potential_energy};
pub use friction::{aba_with_friction, friction_torques, rnea_with_friction};
pub use gravity::{gravity, nonlinear_effects};
pub use minv::mass_matrix_inverse;
pub use newton_euler::newton_euler;
pub use regressor::{inertial_parameters, joint_torque_regressor, model_inertial_parameters};
pub use rnea::{rnea, rnea_with_forces};
pub use rnea_derivatives::{rnea_derivatives, rnea_derivatives_with_forces, RneaDerivatives};

use crate::error::check_vector;
use crate::spatial::Force;
use crate::{Error, Model};

/// Checks that the model has inertial data and that each vector has one finite entry per joint.
fn check_inputs(model: &Model, vectors: &[(&'static str, &[f64])]) -> Result<(), Error> {
    if !model.has_inertias {
        return Err(Error::InvalidModel {
            reason: format!(
                "model '{}' has no inertial data (its links are massless); load a URDF with \
                 inertials or a DH file with masses",
                model.name
            ),
        });
    }
    for (what, v) in vectors {
        check_vector(what, v, model.nv())?;
    }
    Ok(())
}

/// Checks one external force per joint, all finite.
fn check_forces(model: &Model, fext: &[Force]) -> Result<(), Error> {
    if fext.len() != model.nv() {
        return Err(Error::DimensionMismatch {
            what: "external forces",
            expected: model.nv(),
            actual: fext.len(),
        });
    }
    if fext.iter().any(|f| {
        f.linear
            .iter()
            .chain(f.angular.iter())
            .any(|x| !x.is_finite())
    }) {
        return Err(Error::NotFinite {
            what: "external forces",
        });
    }
    Ok(())
}
