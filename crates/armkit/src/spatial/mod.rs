//! Spatial algebra: rigid transforms, 6-D motion and force vectors, spatial inertia and
//! rotation parametrisations.
//!
//! Every 6-D quantity is ordered linear first, then angular, as in pinocchio.

mod inertia;
mod motion;
mod se3;
pub mod so3;
pub mod trig;

pub use inertia::Inertia;
pub use motion::{Force, Motion};
pub use se3::Se3;
pub(crate) use se3::{mat3_mul, mat3_vec};
