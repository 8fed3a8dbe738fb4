//! Collision checking of many configurations at once, for sphere robots against primitive
//! scenes, in the manner of VAMP (W. Thomason, Z. Kingston and L. E. Kavraki, "Motions in
//! microseconds via vectorized sampling-based planning", ICRA 2024): every quantity of the
//! forward kinematics and of the sphere tests is a vector of `N` `f32`, one lane per
//! configuration, so one instruction advances all of them. `N` is VAMP's eight (AVX2), or
//! sixteen (AVX-512) on request ([`LaneBatch`]): on the MotionBenchMaker UR5 problems sixteen
//! lanes took the open scenes 4–25 % less time than eight and the narrow passages of cage
//! 10–30 % more, so eight is the default.
//!
//! * [`LaneF32`], [`LaneMask`]: the lane vector and lane set, plain arrays the compiler turns
//!   into SIMD code.
//! * [`LaneChain`]: forward kinematics of a joint tree in lanes.
//! * [`LaneSpheres`]: robot spheres and scene primitives; "does any lane collide".
//! * self-collision tables (inside [`LaneSpheres`]): the cells of the joints between two
//!   bodies where they cannot touch.
//!
//! Single precision is made conservative by inflating every sphere by [`PADDING`], well above
//! the worst rounding error of the chain, so a batch reported free is free in `f64` too.

mod batch;
mod chain;
mod self_table;
mod spheres;
mod vector;

pub use batch::{has_avx512, LaneBatch};
pub use chain::{LaneChain, LaneFrames};
pub use spheres::LaneSpheres;
pub use vector::{LaneF32, LaneMask};

/// Largest joint value the lanes take [rad or m]; beyond it (rare: continuous joints wrap
/// into [−π, π)) checkers fall back to `f64`. The single-precision rounding of the angle
/// stays below 1e-6 rad.
pub const MAX_ANGLE: f64 = 16.0;

/// Radius added to every robot sphere in single precision \[m\]. The rounding error of posing a
/// sphere two metres from the origin through six joints is a few micrometres (single precision
/// resolves 1.2e-7 m at one metre; the sines carry 3e-7 relative error).
pub const PADDING: f32 = 2e-5;
