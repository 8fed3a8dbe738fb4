//! Collision-free motion planning for armkit, in OMPL's spirit: every planner sees only a
//! [`JointSpace`] (limits, weights, interpolation, wrapping), a [`MotionValidator`] (state
//! validity and edges checked at 1/32 rad) and a seeded [`Sampler`], so one collision checker
//! serves every planner and one conformance suite runs them all.
//!
//! Planners: [`Rrt`] (LaValle 1998), [`RrtStar`] (Karaman & Frazzoli 2011), [`RrtConnect`]
//! (Kuffner & LaValle 2000); [`simplify`] shortens their paths. [`plan_path`] is the one-call
//! entry: a model, its collision geometry and a scene in, a simplified path out.

pub mod error;
pub mod goal;
pub mod lanes;
pub mod motion;
pub mod nearest;
pub mod planner;
pub mod rrt;
pub mod rrt_connect;
pub mod rrt_star;
pub mod simplify;
pub mod solution;
pub mod srdf;
pub mod state_space;
pub mod table_cache;
pub mod termination;
pub mod validity;

pub use error::{PlanningError, Result};
pub use goal::{snap_problem, Goal, InverseKinematics, Snapped};
pub use motion::{
    first_violation, path_length, DiscreteMotionValidator, MotionValidator, PathViolation,
    DEFAULT_RESOLUTION,
};
pub use planner::{
    plan_path, verify_and_shorten, verify_path, PlanOptions, PlannedPath, PlannerKind,
    PlanningRobot, VERIFY_RESOLUTION,
};
pub use rrt::Rrt;
pub use rrt_connect::RrtConnect;
pub use rrt_star::RrtStar;
pub use simplify::Simplifier;
pub use solution::{CostSample, Solution, Status};
pub use srdf::{
    compute_disabled_collisions, count_pair_collisions, CollisionMatrix, DisableReason,
    DisabledCollision,
};
pub use state_space::{JointSpace, LimitViolation, Sampler, LIMIT_TOLERANCE};
pub use table_cache::{DiskCache, TableCache};
pub use termination::Termination;
pub use validity::{ArmChecker, ArmGeometry, GeometryChecker, SphereChecker, StateValidityChecker};
