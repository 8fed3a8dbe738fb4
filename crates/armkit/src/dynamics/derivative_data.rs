//! The workspace and outputs of the world-frame algorithms: the inverse mass matrix recursion,
//! the analytic derivatives of RNEA and ABA, and the inertial-parameter regressor.

use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3, Vector6};

use super::BodyInertia;
use crate::Model;

/// Outputs of [`super::rnea_derivatives`], [`super::aba_derivatives`] and
/// [`super::joint_torque_regressor`], and the preallocated scratch of those and of
/// [`super::mass_matrix_inverse`]. Held by [`crate::Data`] (`data.derivatives`).
#[derive(Clone, Debug)]
pub struct DerivativeData {
    /// `∂τ/∂q`, nv × nv [N·m/rad].
    pub dtau_dq: DMatrix<f64>,
    /// `∂τ/∂v`, nv × nv [N·m·s/rad].
    pub dtau_dv: DMatrix<f64>,
    /// `∂q̈/∂q`, nv × nv [1/s²].
    pub ddq_dq: DMatrix<f64>,
    /// `∂q̈/∂v`, nv × nv [1/s].
    pub ddq_dv: DMatrix<f64>,
    /// Joint-torque regressor `Y`, nv × 10·nv, with `τ = Y·π`.
    pub regressor: DMatrix<f64>,
    /// Per-joint world-frame quantities.
    pub(crate) bodies: Vec<WorldBody>,
    /// Strict descendants of each joint, ascending.
    pub(crate) descendants: Vec<Vec<usize>>,
    /// Strict ancestors of each joint, nearest first.
    pub(crate) ancestors: Vec<Vec<usize>>,
    /// One 6-vector per joint (M⁻¹: the bias-force columns of unit torques).
    pub(crate) columns: Vec<Vector6<f64>>,
    /// One number per joint (a copy of `q̈` for the ABA derivatives).
    pub(crate) joint_vector: Vec<f64>,
    /// nv × nv 6-vectors, row `i` the accelerations of body `i` for unit torques (M⁻¹).
    pub(crate) accelerations: Vec<Vector6<f64>>,
}

/// One joint's quantities in world coordinates (spatial vectors `[linear; angular]` about the
/// world origin).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct WorldBody {
    /// Joint axis of motion `S`.
    pub s: Vector6<f64>,
    /// Body velocity [m/s, rad/s].
    pub v: Vector6<f64>,
    /// Body acceleration, gravity included as a base acceleration [m/s², rad/s²].
    pub a: Vector6<f64>,
    /// `∂v/∂q_i` less the rigid motion of the subtree: `v_λ × S`.
    pub dv_dq: Vector6<f64>,
    /// `∂a/∂q_i` less the rigid motion and the bodies' own velocity term:
    /// `a_λ × S + v_λ × (v_λ × S)`.
    pub da_dq: Vector6<f64>,
    /// `∂a/∂v_i` less the bodies' own velocity term: `2·v_λ × S`.
    pub da_dv: Vector6<f64>,
    /// The body's inertia about the world origin.
    pub body: BodyInertia,
    /// The subtree's (composite) inertia about the world origin.
    pub composite: BodyInertia,
    /// Articulated inertia (M⁻¹) [kg, kg·m, kg·m²].
    pub articulated: Matrix6<f64>,
    /// Linear momentum of the subtree [N·s]: with `variation`, the composite of
    /// `B·x = I·(x × v) + v ×* (I·x) + x ×* (I·v)`, which is `(−2·p × x_ω, B₂₂·x_ω)`.
    pub momentum: Vector3<f64>,
    /// `B₂₂ = [ω]×·I_o − I_o·[ω]× − [v]×[h]× − [h]×[v]× − [n]×` summed over the subtree
    /// (`h` the first moment, `n` the angular momentum).
    pub variation: Matrix3<f64>,
    /// Body (then subtree) force [N, N·m].
    pub force: Vector6<f64>,
    /// ABA's `U = Iᴬ·S` (M⁻¹).
    pub u: Vector6<f64>,
    /// ABA's `1 / D` (M⁻¹).
    pub d_inv: f64,
}

impl DerivativeData {
    /// Allocates the workspace for `model`.
    pub(crate) fn new(model: &Model) -> Self {
        let n = model.nv();
        let mut ancestors = vec![Vec::new(); n];
        let mut descendants = vec![Vec::new(); n];
        for (j, joint) in model.joints.iter().enumerate() {
            let mut next = joint.parent;
            while let Some(i) = next {
                ancestors[j].push(i);
                descendants[i].push(j);
                next = model.joints[i].parent;
            }
        }
        Self {
            dtau_dq: DMatrix::zeros(n, n),
            dtau_dv: DMatrix::zeros(n, n),
            ddq_dq: DMatrix::zeros(n, n),
            ddq_dv: DMatrix::zeros(n, n),
            regressor: DMatrix::zeros(n, 10 * n),
            bodies: vec![WorldBody::default(); n],
            descendants,
            ancestors,
            columns: vec![Vector6::zeros(); n],
            joint_vector: vec![0.0; n],
            accelerations: vec![Vector6::zeros(); n * n],
        }
    }
}
