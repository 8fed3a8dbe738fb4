//! The safety monitor of a control cycle: it sees every sample the driver reads and every
//! joint command before it is written, and reacts to faults with a named [`Reaction`].
//!
//! Samples, in this order:
//! - emergency-stop input pressed → stop (`EmergencyStop`);
//! - a non-finite force/torque reading → stop (`SensorFault`);
//! - a reading at or beyond the sensor's range on any axis → stop (`SensorSaturated`): the true
//!   load is unknown;
//! - no new force/torque sample (its time did not advance): up to `max_stale_cycles` the last
//!   sample is used (filter), then the joints ramp to zero velocity, and after
//!   `sensor_timeout_cycles` → stop (`SensorTimeout`);
//! - a joint position further than `encoder_tolerance` from its prediction `q + q̇·Δt`: the
//!   prediction replaces it (filter); `encoder_fault_cycles` such samples in a row → stop
//!   (`EncoderFault`);
//! - then force/torque limits and the watchdog on missed cycles ([`SafetyMonitor`]) → stop.
//!
//! Goals and commands:
//! - a tool goal outside the workspace box → hold the drives' current target;
//! - a non-finite command → stop (`CommandFault`); a command outside the joint position limits
//!   → hold; a command that moves a joint from the drives' target faster than its velocity
//!   limit → stop (`JointVelocityLimit`, as Franka's reflex), except in a cycle that follows
//!   missed cycles, where the step is scaled back to the limits (the commands written while
//!   the drives held their target did not arrive, so the controller is ahead of the drives).
//!
//! The anchors are the vendors' reactions: Franka stops after missed command packets and on
//! commands that violate joint limits, UR raises a protective stop on force and joint-limit
//! violations. Allocation-free after [`FaultMonitor::new`].

use nalgebra::{Vector3, Vector6};

use super::{check_positive, Anomaly, ControlError, Reaction, RobotState, SafetyLimits};
use super::{SafetyMonitor, StopReason};
use crate::spatial::Se3;
use crate::Model;

/// Thresholds of a [`FaultMonitor`] beyond the force, torque and watchdog limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultLimits {
    /// Full-scale range of each sensor axis `[fx, fy, fz, τx, τy, τz]` [N, N·m].
    pub sensor_range: [f64; 6],
    /// Consecutive cycles without a new force/torque sample in which the last one is used.
    pub max_stale_cycles: u64,
    /// Consecutive cycles without a new sample that stop the arm (beyond `max_stale_cycles`
    /// the joints ramp to zero velocity until then).
    pub sensor_timeout_cycles: u64,
    /// Time in which a ramp brings the commanded joint velocities to zero \[s\].
    pub ramp_time: f64,
    /// Largest plausible distance of a measured joint position from `q + q̇·Δt` \[rad\].
    pub encoder_tolerance: f64,
    /// Consecutive implausible samples of the encoders that stop the arm.
    pub encoder_fault_cycles: u64,
    /// Box `(min, max)` the tool goal must stay in, world \[m\].
    pub workspace: Option<(Vector3<f64>, Vector3<f64>)>,
}

impl Default for FaultLimits {
    /// A ±300 N, ±30 N·m sensor (Robotiq FT 300's range), the last sample held for 10 cycles,
    /// a stop after 50 without a sample, 50 ms ramps, 0.02 rad encoder tolerance, a stop after
    /// 3 implausible encoder samples in a row, no workspace box.
    fn default() -> Self {
        Self {
            sensor_range: [300.0, 300.0, 300.0, 30.0, 30.0, 30.0],
            max_stale_cycles: 10,
            sensor_timeout_cycles: 50,
            ramp_time: 0.05,
            encoder_tolerance: 0.02,
            encoder_fault_cycles: 3,
            workspace: None,
        }
    }
}

/// The monitor. One per controller; [`FaultMonitor::reset`] at the start of a task.
#[derive(Clone, Debug)]
pub struct FaultMonitor {
    limits: FaultLimits,
    wrench: SafetyMonitor,
    period: f64,
    lower: Vec<f64>,
    upper: Vec<f64>,
    max_velocity: Vec<f64>,
    /// Accepted joint positions and velocities of the last sample.
    q: Vec<f64>,
    dq: Vec<f64>,
    /// Velocity of the last command written, `(command − target)/T` [rad/s].
    command_velocity: Vec<f64>,
    ramp_velocity: Vec<f64>,
    ramp_cycles: u64,
    ramping: bool,
    last_time: f64,
    last_wrench_time: f64,
    primed: bool,
    stale: u64,
    glitches: u64,
    last_misses: u64,
    new_misses: u64,
    stop: Option<StopReason>,
    reaction: Reaction,
}

impl FaultMonitor {
    /// A monitor of `model`'s joint limits (velocity limits as the model states them) with the
    /// force/torque/watchdog `limits` and the fault thresholds `faults`, for cycles of
    /// `period` \[s\].
    pub fn new(
        model: &Model,
        limits: SafetyLimits,
        faults: FaultLimits,
        period: f64,
    ) -> Result<Self, ControlError> {
        check_positive("period", None, period, false)?;
        check_positive("ramp_time", None, faults.ramp_time, false)?;
        check_positive("encoder_tolerance", None, faults.encoder_tolerance, false)?;
        for (i, r) in faults.sensor_range.iter().enumerate() {
            check_positive("sensor_range", Some(i), *r, false)?;
        }
        if faults.sensor_timeout_cycles <= faults.max_stale_cycles {
            return Err(ControlError::InvalidParameter {
                name: "sensor_timeout_cycles",
                axis: None,
                value: faults.sensor_timeout_cycles as f64,
                reason: "must exceed max_stale_cycles",
            });
        }
        if faults.encoder_fault_cycles == 0 {
            return Err(ControlError::InvalidParameter {
                name: "encoder_fault_cycles",
                axis: None,
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        if let Some((lo, hi)) = &faults.workspace {
            super::check_finite("workspace", lo.iter().chain(hi.iter()))?;
            if let Some(i) = (0..3).find(|&i| lo[i] > hi[i]) {
                return Err(ControlError::InvalidParameter {
                    name: "workspace",
                    axis: Some(i),
                    value: lo[i],
                    reason: "lower bound above upper bound",
                });
            }
        }
        let n = model.nv();
        Ok(Self {
            limits: faults,
            wrench: SafetyMonitor::new(limits)?,
            period,
            lower: model.lower_limits().collect(),
            upper: model.upper_limits().collect(),
            max_velocity: model.joints.iter().map(|j| j.limits.velocity).collect(),
            q: vec![0.0; n],
            dq: vec![0.0; n],
            command_velocity: vec![0.0; n],
            ramp_velocity: vec![0.0; n],
            ramp_cycles: 0,
            ramping: false,
            last_time: 0.0,
            last_wrench_time: 0.0,
            primed: false,
            stale: 0,
            glitches: 0,
            last_misses: 0,
            new_misses: 0,
            stop: None,
            reaction: Reaction::Proceed,
        })
    }

    /// The fault thresholds.
    pub fn limits(&self) -> &FaultLimits {
        &self.limits
    }

    /// The joints' velocity limits [rad/s].
    pub fn max_velocity(&self) -> &[f64] {
        &self.max_velocity
    }

    /// Clears every latch and counter and takes `state` as the last good sample (the arm at
    /// rest, the sensor fresh), with `deadline_misses` the driver's count so far.
    pub fn reset(&mut self, state: &RobotState, deadline_misses: u64) -> Result<(), ControlError> {
        self.check_len(state)?;
        self.wrench.reset();
        self.q.copy_from_slice(&state.q);
        self.dq.copy_from_slice(&state.dq);
        self.command_velocity.fill(0.0);
        self.ramp_velocity.fill(0.0);
        self.ramping = false;
        self.ramp_cycles = 0;
        self.last_time = state.time;
        // The sample the task starts from counts as new in the first cycle.
        self.last_wrench_time = f64::NEG_INFINITY;
        self.primed = true;
        self.stale = 0;
        self.glitches = 0;
        self.last_misses = deadline_misses;
        self.new_misses = 0;
        self.stop = None;
        self.reaction = Reaction::Proceed;
        Ok(())
    }

    fn check_len(&self, state: &RobotState) -> Result<(), ControlError> {
        let n = self.q.len();
        for (what, len) in [
            ("q", state.q.len()),
            ("dq", state.dq.len()),
            ("q_target", state.q_target.len()),
        ] {
            if len != n {
                return Err(ControlError::DimensionMismatch {
                    what,
                    expected: n,
                    actual: len,
                });
            }
        }
        Ok(())
    }

    /// Keeps the strongest reaction of the cycle; a stop latches.
    fn escalate(&mut self, r: Reaction) -> Reaction {
        if let Reaction::Stop(s) = r {
            self.stop.get_or_insert(s);
        }
        if r.severity() > self.reaction.severity() {
            self.reaction = r;
        }
        r
    }

    /// The first check of a cycle, on the sample `state` and the driver's total deadline
    /// misses. On [`Reaction::Proceed`] or a filtered encoder glitch the sample's wrench is
    /// new and may be processed; on a filtered stale sample or a ramp it is not. Joint
    /// positions to use are [`FaultMonitor::q`].
    pub fn check_sample(
        &mut self,
        state: &RobotState,
        deadline_misses: u64,
    ) -> Result<Reaction, ControlError> {
        self.check_len(state)?;
        self.reaction = Reaction::Proceed;
        self.new_misses = deadline_misses.saturating_sub(self.last_misses);
        self.last_misses = deadline_misses;
        if let Some(s) = self.stop {
            return Ok(self.escalate(Reaction::Stop(s)));
        }
        if state.estop {
            return Ok(self.escalate(Reaction::Stop(StopReason::EmergencyStop)));
        }
        let raw = &state.flange_wrench;
        if !raw.iter().all(|v| v.is_finite()) {
            return Ok(self.escalate(Reaction::Stop(StopReason::SensorFault)));
        }
        if let Some(axis) = (0..6).find(|&i| raw[i].abs() >= self.limits.sensor_range[i]) {
            return Ok(self.escalate(Reaction::Stop(StopReason::SensorSaturated {
                axis,
                value: raw[axis],
                range: self.limits.sensor_range[axis],
            })));
        }
        if !(state.time.is_finite() && state.q.iter().chain(&state.dq).all(|v| v.is_finite())) {
            return Ok(self.escalate(Reaction::Stop(StopReason::EncoderFault {
                joint: state.q.iter().position(|v| !v.is_finite()).unwrap_or(0),
                jump: f64::INFINITY,
            })));
        }
        // Encoders: compare with the prediction from the last accepted sample.
        let dt = if self.primed {
            state.time - self.last_time
        } else {
            0.0
        };
        let mut worst = (0, 0.0_f64);
        for i in 0..self.q.len() {
            let jump = (state.q[i] - (self.q[i] + self.dq[i] * dt)).abs();
            if jump > worst.1 {
                worst = (i, jump);
            }
        }
        let glitch = self.primed && worst.1 > self.limits.encoder_tolerance;
        if glitch {
            self.glitches += 1;
            if self.glitches >= self.limits.encoder_fault_cycles {
                return Ok(self.escalate(Reaction::Stop(StopReason::EncoderFault {
                    joint: worst.0,
                    jump: worst.1,
                })));
            }
            for i in 0..self.q.len() {
                self.q[i] += self.dq[i] * dt;
            }
            self.escalate(Reaction::Filter(Anomaly::EncoderGlitch {
                joint: worst.0,
                jump: worst.1,
            }));
        } else {
            self.glitches = 0;
            self.q.copy_from_slice(&state.q);
            self.dq.copy_from_slice(&state.dq);
        }
        self.last_time = state.time;
        self.primed = true;
        // Force/torque sample age.
        if state.wrench_time > self.last_wrench_time {
            self.stale = 0;
            self.last_wrench_time = state.wrench_time;
            self.ramping = false;
        } else {
            self.stale += 1;
            let cycles = self.stale;
            if cycles > self.limits.sensor_timeout_cycles {
                return Ok(self.escalate(Reaction::Stop(StopReason::SensorTimeout {
                    cycles,
                    limit: self.limits.sensor_timeout_cycles,
                })));
            }
            if cycles > self.limits.max_stale_cycles {
                return Ok(self.escalate(Reaction::Ramp(Anomaly::SensorLost { cycles })));
            }
            self.escalate(Reaction::Filter(Anomaly::StaleSample { cycles }));
        }
        Ok(self.reaction)
    }

    /// Whether this cycle's force/torque sample is new (to be processed).
    pub fn fresh_wrench(&self) -> bool {
        self.stale == 0
    }

    /// The second check of a cycle: force and torque limits on the compensated, unfiltered
    /// wrench [N, N·m] (the last one when the sample is stale) and the watchdog.
    pub fn check_wrench(&mut self, compensated: &Vector6<f64>) -> Reaction {
        match self.wrench.check(compensated, self.last_misses) {
            Some(s) => self.escalate(Reaction::Stop(s)),
            None => self.reaction,
        }
    }

    /// Checks the tool goal `world_t_goal` against the workspace box: outside, the cycle holds.
    pub fn check_goal(&mut self, world_t_goal: &Se3) -> Reaction {
        if let Some((lo, hi)) = &self.limits.workspace {
            let p = &world_t_goal.translation;
            if let Some(axis) = (0..3).find(|&i| !(p[i] >= lo[i] && p[i] <= hi[i])) {
                return self.escalate(Reaction::Hold(Anomaly::OutsideWorkspace {
                    axis,
                    value: p[axis],
                }));
            }
        }
        Reaction::Proceed
    }

    /// Holds: writes the drives' target `q_target` into `command`.
    pub fn hold(&mut self, q_target: &[f64], command: &mut [f64]) {
        command.copy_from_slice(q_target);
        self.command_velocity.fill(0.0);
    }

    /// One cycle of the ramp to zero velocity: the velocity of the last command written
    /// decreases linearly to zero over the ramp time; the command (into `command`) is
    /// `q_target` advanced by it, within the position limits.
    pub fn ramp(&mut self, q_target: &[f64], command: &mut [f64]) {
        if !self.ramping {
            self.ramping = true;
            self.ramp_cycles = 0;
            self.ramp_velocity.copy_from_slice(&self.command_velocity);
        }
        self.ramp_cycles += 1;
        let scale = (1.0 - self.ramp_cycles as f64 * self.period / self.limits.ramp_time).max(0.0);
        for i in 0..command.len() {
            let v = self.ramp_velocity[i] * scale;
            command[i] = (q_target[i] + v * self.period).clamp(self.lower[i], self.upper[i]);
            self.command_velocity[i] = (command[i] - q_target[i]) / self.period;
        }
    }

    /// The last check of a cycle, on the joint position `command` \[rad\] about to be written
    /// while the drives head to `q_target`. May change `command` (held, or scaled back after
    /// missed cycles); on [`Reaction::Stop`] nothing may be written.
    pub fn check_command(&mut self, q_target: &[f64], command: &mut [f64]) -> Reaction {
        let n = self.q.len();
        if command.len() != n || q_target.len() != n {
            return self.escalate(Reaction::Stop(StopReason::CommandFault));
        }
        if let Some(s) = self.stop {
            return self.escalate(Reaction::Stop(s));
        }
        if !command.iter().chain(q_target).all(|v| v.is_finite()) {
            return self.escalate(Reaction::Stop(StopReason::CommandFault));
        }
        if let Some(joint) =
            (0..n).find(|&i| !(command[i] >= self.lower[i] && command[i] <= self.upper[i]))
        {
            let a = Anomaly::BeyondJointLimit {
                joint,
                value: command[joint],
                min: self.lower[joint],
                max: self.upper[joint],
            };
            self.hold(q_target, command);
            return self.escalate(Reaction::Hold(a));
        }
        let mut scale: f64 = 1.0;
        let mut worst = (0, 0.0, 0.0);
        for i in 0..n {
            let speed = (command[i] - q_target[i]).abs() / self.period;
            let limit = self.max_velocity[i];
            if speed > limit && limit / speed < scale {
                scale = limit / speed;
                worst = (i, speed, limit);
            }
        }
        let mut reaction = Reaction::Proceed;
        if scale < 1.0 {
            let (joint, speed, limit) = worst;
            if self.new_misses == 0 {
                return self.escalate(Reaction::Stop(StopReason::JointVelocityLimit {
                    joint,
                    speed,
                    limit,
                }));
            }
            for i in 0..n {
                command[i] = q_target[i] + (command[i] - q_target[i]) * scale;
            }
            reaction = self.escalate(Reaction::Filter(Anomaly::Resync {
                joint,
                speed,
                limit,
            }));
        }
        for i in 0..n {
            self.command_velocity[i] = (command[i] - q_target[i]) / self.period;
        }
        reaction
    }

    /// Joint positions to use this cycle (the sample's, or their prediction after an encoder
    /// glitch) \[rad\].
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The strongest reaction of the current cycle.
    pub fn reaction(&self) -> Reaction {
        self.reaction
    }

    /// The latched stop, if any.
    pub fn stopped(&self) -> Option<StopReason> {
        self.stop
    }

    /// Deadline misses the driver reported since the previous sample.
    pub fn new_misses(&self) -> u64 {
        self.new_misses
    }
}
