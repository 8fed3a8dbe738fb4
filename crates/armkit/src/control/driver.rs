//! The driver interface of a cyclic read → compute → write loop at a fixed period, as robot
//! interfaces run it (UR RTDE at 500 Hz, Franka FCI at 1 kHz).

use nalgebra::Vector6;

use super::ControlError;

/// What the robot reports each cycle. Owned by the caller and reused, so reading allocates
/// nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotState {
    /// Time of the sample since the driver started \[s\].
    pub time: f64,
    /// Joint positions \[rad\].
    pub q: Vec<f64>,
    /// Joint velocities [rad/s].
    pub dq: Vec<f64>,
    /// Joint torques [N·m] (measured or the drive's commanded torque).
    pub tau: Vec<f64>,
    /// Raw flange force/torque sensor reading, sensor (flange) frame at the sensor origin,
    /// `[f; τ]` [N, N·m] (bias and tool load included).
    pub flange_wrench: Vector6<f64>,
    /// Time the force/torque sample was taken \[s\]: `time` for a fresh sample; a sensor that
    /// delivered no new sample repeats the last one with its old time.
    pub wrench_time: f64,
    /// Joint positions the drives are holding or heading to \[rad\] (Franka's `q_d`, UR's
    /// `target_q`): the next position command is interpolated from here.
    pub q_target: Vec<f64>,
    /// Whether the emergency-stop input is pressed.
    pub estop: bool,
}

impl RobotState {
    /// Zeroed state for `dof` joints (the only allocations).
    pub fn new(dof: usize) -> Self {
        Self {
            time: 0.0,
            q: vec![0.0; dof],
            dq: vec![0.0; dof],
            tau: vec![0.0; dof],
            flange_wrench: Vector6::zeros(),
            wrench_time: 0.0,
            q_target: vec![0.0; dof],
            estop: false,
        }
    }
}

/// Which quantity a joint command sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum CommandMode {
    /// Joint positions \[rad\], followed by the robot's joint servo.
    Position,
    /// Joint velocities [rad/s].
    Velocity,
    /// Joint torques [N·m] (gravity is not compensated by the driver).
    Torque,
}

/// One joint command, borrowing the caller's buffer (no allocation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointCommand<'a> {
    /// What `values` are.
    pub mode: CommandMode,
    /// One value per joint, in the unit of `mode`.
    pub values: &'a [f64],
}

impl<'a> JointCommand<'a> {
    /// Checks that the command has `dof` finite values.
    pub fn check(&self, dof: usize) -> Result<(), ControlError> {
        if self.values.len() != dof {
            return Err(ControlError::DimensionMismatch {
                what: "joint command",
                expected: dof,
                actual: self.values.len(),
            });
        }
        super::check_finite("joint command", self.values)
    }
}

/// A robot (or simulator) driven by a cyclic loop at a fixed period:
///
/// ```text
/// loop { driver.read(&mut state)?; /* compute */ driver.write(command)?; }
/// ```
///
/// `read` blocks until the next cycle starts (a simulator advances its clock by one period) and
/// fills the state; `write` sets the command applied from then on. A cycle in which no command
/// was written by the next `read` is a missed deadline: the driver keeps the last command and
/// counts it in [`Driver::deadline_misses`].
pub trait Driver {
    /// The driver's error type.
    type Error: std::error::Error + Send + Sync + 'static;
    /// Number of joints.
    fn dof(&self) -> usize;
    /// The cycle period \[s\].
    fn period(&self) -> f64;
    /// Waits for the next cycle and reads the robot's state into `state`.
    fn read(&mut self, state: &mut RobotState) -> Result<(), Self::Error>;
    /// Writes the command of this cycle.
    fn write(&mut self, command: JointCommand<'_>) -> Result<(), Self::Error>;
    /// Brings the arm to a controlled stop and holds it (a protective stop); later commands
    /// are refused until the driver is reset.
    fn protective_stop(&mut self) -> Result<(), Self::Error>;
    /// Cycles that ended without a command since the driver started.
    fn deadline_misses(&self) -> u64;
}
