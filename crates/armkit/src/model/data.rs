//! The preallocated workspace of the algorithms.

use nalgebra::{DMatrix, DVector, Matrix3xX, Matrix6xX, Vector3};

use super::Model;
use crate::dynamics::{
    axis_chain, AbaJoint, AxisLink, BodyInertia, ColumnPair, DerivativeData, Inertia6,
};
use crate::spatial::{Force, Motion, Se3};

/// Workspace for one thread. Created once with [`Data::new`]; the algorithms then only write
/// into it and never allocate.
#[derive(Clone, Debug)]
pub struct Data {
    /// `parent_t_joint` for the current `q` (written by the dynamics recursions).
    pub local_placements: Vec<Se3>,
    /// `world_t_joint` for the current `q` (after forward kinematics).
    pub joint_placements: Vec<Se3>,
    /// `world_t_frame` (after [`crate::kinematics::update_frame_placements`]).
    pub frame_placements: Vec<Se3>,
    /// Spatial velocity of each joint frame, in that frame [m/s, rad/s] (after
    /// [`crate::kinematics::forward_kinematics_velocity`] or
    /// [`crate::kinematics::forward_kinematics_acceleration`]; otherwise scratch of the recursions).
    pub velocities: Vec<Motion>,
    /// Spatial acceleration of each joint frame, in that frame [m/s², rad/s²] (after
    /// [`crate::kinematics::forward_kinematics_acceleration`]; otherwise scratch of the
    /// recursions: RNEA on an axis-aligned chain works in turned frames and leaves it stale).
    pub accelerations: Vec<Motion>,
    /// Spatial force transmitted to each body through its joint, in the joint frame [N, N·m]:
    /// scratch of the recursions, not an output.
    pub forces: Vec<Force>,
    /// Each joint's body inertia in origin form (from `model.inertias`).
    pub(crate) bodies: Vec<BodyInertia>,
    /// Composite rigid-body inertia of each subtree, in its joint frame (CRBA).
    pub(crate) composites: Vec<BodyInertia>,
    /// The joints in frames turned to rotate about z, when the model allows it (CRBA).
    pub(crate) axis_chain: Option<Vec<AxisLink>>,
    /// Composite inertias in the turned frames (CRBA).
    pub(crate) axis_composites: Vec<Inertia6>,
    /// Per-joint articulated-body quantities in the turned frames (ABA).
    pub(crate) axis_aba: Vec<AbaJoint>,
    /// Body forces `(f, n)` in the turned frames (RNEA).
    pub(crate) axis_forces: Vec<[[f64; 3]; 2]>,
    /// Column forces in the turned frames (CRBA).
    pub(crate) axis_columns: Vec<ColumnPair>,
    /// Joint axis of motion in the joint frame, as a unit spatial motion.
    pub(crate) subspaces: Vec<Motion>,
    /// Joint axis of motion in world coordinates (CRBA).
    pub(crate) world_axes: Vec<Motion>,
    /// Frame Jacobian, 6 × nv, linear rows first.
    pub jacobian: Matrix6xX<f64>,
    /// Time derivative of the frame Jacobian, 6 × nv.
    pub jacobian_dot: Matrix6xX<f64>,
    /// Centre of mass of the moving bodies in world coordinates \[m\] (after
    /// [`crate::dynamics::center_of_mass`] and the other centre-of-mass functions).
    pub com: Vector3<f64>,
    /// Velocity of the centre of mass in world coordinates [m/s] (after
    /// [`crate::dynamics::center_of_mass_velocity`]).
    pub com_velocity: Vector3<f64>,
    /// Jacobian of the centre of mass, 3 × nv, world axes (after
    /// [`crate::dynamics::jacobian_center_of_mass`]).
    pub com_jacobian: Matrix3xX<f64>,
    /// Joint torques [N·m or N] (RNEA output).
    pub tau: DVector<f64>,
    /// Joint accelerations [rad/s² or m/s²] (ABA output).
    pub ddq: DVector<f64>,
    /// Joint-space inertia matrix (CRBA output), full symmetric.
    pub mass_matrix: DMatrix<f64>,
    /// Coriolis matrix `C(q, v)`.
    pub coriolis: DMatrix<f64>,
    /// Generalised gravity `g(q)`.
    pub gravity: DVector<f64>,
    /// `M(q)⁻¹`.
    pub mass_matrix_inverse: DMatrix<f64>,
    /// `sin q` and `cos q` of the last recursion.
    pub(crate) sin: Vec<f64>,
    pub(crate) cos: Vec<f64>,
    /// Scratch storage for ABA and the dynamics helpers.
    pub(crate) scratch: Scratch,
    /// Derivatives of the dynamics, the regressor, and the workspace of M⁻¹.
    pub derivatives: DerivativeData,
}

/// Per-joint scratch of the articulated-body algorithm and friends.
#[derive(Clone, Debug)]
pub(crate) struct Scratch {
    pub articulated: Vec<nalgebra::Matrix6<f64>>,
    pub bias: Vec<nalgebra::Vector6<f64>>,
    pub u_vec: Vec<nalgebra::Vector6<f64>>,
    pub d_inv: Vec<f64>,
    pub u_scalar: Vec<f64>,
    pub bias_accel: Vec<Motion>,
    pub world_subspace: Vec<nalgebra::Vector6<f64>>,
    pub world_subspace_dot: Vec<nalgebra::Vector6<f64>>,
    pub coriolis_b: Vec<nalgebra::Matrix6<f64>>,
    /// Mass of each joint's subtree \[kg\] (centre-of-mass Jacobian).
    pub subtree_mass: Vec<f64>,
    /// First moment `Σ m·c` of each joint's subtree, world coordinates [kg·m].
    pub subtree_moment: Vec<Vector3<f64>>,
}

impl Data {
    /// Allocates the workspace for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.nv();
        let subspaces: Vec<Motion> = model
            .joints
            .iter()
            .map(|j| {
                let axis = j.axis.vector();
                match j.kind {
                    super::JointKind::Prismatic => Motion::new(axis, nalgebra::Vector3::zeros()),
                    _ => Motion::new(nalgebra::Vector3::zeros(), axis),
                }
            })
            .collect();
        let bodies: Vec<BodyInertia> = model.inertias.iter().map(BodyInertia::from).collect();
        Self {
            local_placements: vec![Se3::identity(); n],
            joint_placements: vec![Se3::identity(); n],
            frame_placements: vec![Se3::identity(); model.frames.len()],
            velocities: vec![Motion::zero(); n],
            accelerations: vec![Motion::zero(); n],
            forces: vec![Force::zero(); n],
            axis_chain: axis_chain(model, &bodies),
            axis_composites: vec![Inertia6::default(); n],
            axis_aba: vec![AbaJoint::default(); n],
            axis_forces: vec![[[0.0; 3]; 2]; n],
            axis_columns: vec![ColumnPair::default(); n.div_ceil(2)],
            bodies,
            composites: vec![BodyInertia::default(); n],
            world_axes: subspaces.clone(),
            subspaces,
            jacobian: Matrix6xX::zeros(n),
            jacobian_dot: Matrix6xX::zeros(n),
            com: Vector3::zeros(),
            com_velocity: Vector3::zeros(),
            com_jacobian: Matrix3xX::zeros(n),
            tau: DVector::zeros(n),
            ddq: DVector::zeros(n),
            mass_matrix: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            gravity: DVector::zeros(n),
            mass_matrix_inverse: DMatrix::zeros(n, n),
            sin: vec![0.0; n],
            cos: vec![1.0; n],
            scratch: Scratch {
                articulated: vec![nalgebra::Matrix6::zeros(); n],
                bias: vec![nalgebra::Vector6::zeros(); n],
                u_vec: vec![nalgebra::Vector6::zeros(); n],
                d_inv: vec![0.0; n],
                u_scalar: vec![0.0; n],
                bias_accel: vec![Motion::zero(); n],
                world_subspace: vec![nalgebra::Vector6::zeros(); n],
                world_subspace_dot: vec![nalgebra::Vector6::zeros(); n],
                coriolis_b: vec![nalgebra::Matrix6::zeros(); n],
                subtree_mass: vec![0.0; n],
                subtree_moment: vec![Vector3::zeros(); n],
            },
            derivatives: DerivativeData::new(model),
        }
    }
}
