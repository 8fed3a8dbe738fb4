//! armkit: robot-arm models, kinematics, dynamics and control, built on nalgebra.
//!
//! The data flow is `Model` (immutable, built from a DH table, a URDF or a preset) and `Data`
//! (a preallocated workspace, one per thread); algorithms take both and never allocate after
//! `Data::new`. SI units and radians throughout; 6-D vectors are linear first, then angular.

pub mod alloc_count;
pub mod calibration;
pub mod control;
pub mod dynamics;
mod error;
pub mod ik;
pub mod kinematics;
pub mod model;
pub mod spatial;
pub mod trajectory;

pub use error::Error;
pub use model::{Data, Model};
