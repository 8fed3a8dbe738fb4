//! armkit-sim: the built-in simulator of an arm behind [`armkit::control::Driver`], and
//! closed-loop scenarios of armkit's force controllers run against it.
//!
//! The simulator integrates the arm's rigid-body dynamics from ABA (semi-implicit Euler,
//! `substeps` per control period, 4 kHz by default at a 1 kHz period), drives the joints with a
//! computed-torque PID servo that follows position commands with a one-cycle delay and a finite
//! bandwidth, models a flange force/torque sensor (bias, seeded Gaussian noise, tool weight),
//! contact of the tool point with planes and boxes (spring–damper normal force, regularised
//! Coulomb friction) and scripted external forces (a hand pushing the tool). Everything is
//! deterministic for a given seed.

mod bench;
mod contact;
mod error;
pub mod fault;
pub mod fault_run;
pub mod faults;
mod push;
pub mod response;
pub mod scenarios;
mod sensor;
mod simulator;
pub mod soak;
mod stack;

pub use bench::bench;
pub use contact::{Shape, Surface};
pub use error::SimError;
pub use fault::{Fault, FaultEvent, FaultSchedule, Injector};
pub use push::ScriptedForce;
pub use sensor::SensorConfig;
pub use simulator::{SimConfig, Simulator, ToolLoad, DEFAULT_JOINT_DYNAMICS};
pub use stack::{AdmittanceStack, HybridStack, StackConfig};
