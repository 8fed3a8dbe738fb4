//! The simulated arm: ABA forward dynamics integrated by semi-implicit Euler at
//! `substeps / period`, a computed-torque PID joint servo (RNEA with the commanded
//! acceleration, gains placing a triple pole at `−ω`: `K_p = 3ω²`, `K_d = 3ω`, `K_i = ω³`)
//! that interpolates each position command linearly over the next period (one cycle of delay,
//! as real drives do), torques saturated at the joints' effort limits, contact and scripted
//! forces applied at the tool point as an external force on the tool's body.
//!
//! Joint friction acts on the plant as `τ_f = damping·v + friction·tanh(v / v_s)` (viscous
//! plus Coulomb, the sign smoothed over `v_s` = [`SimConfig::friction_smoothing`] so that the
//! integrator sees a continuous right-hand side); the armature is in the plant's ABA. The servo
//! compensates both from the plant model, as drives with friction feed-forward do; in torque
//! mode the commanded torque meets the friction unaided. [`Simulator::friction_work`] counts
//! the energy friction has taken.

use nalgebra::{Matrix3, Vector3, Vector6};

use armkit::control::{CommandMode, Driver, JointCommand, RobotState};
use armkit::dynamics::{aba_with_forces, rnea};
use armkit::kinematics::{forward_kinematics, frame_jacobian, frame_placement, ReferenceFrame};
use armkit::model::JointDynamics;
use armkit::spatial::{Force, Inertia, Se3};
use armkit::{Data, Model};

use crate::sensor::Sensor;
use crate::{ScriptedForce, SensorConfig, SimError, Surface};

/// A tool carried at the flange (a point mass; its rotational inertia is neglected).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolLoad {
    /// Mass \[kg\].
    pub mass: f64,
    /// Centre of mass in the sensor (flange) frame \[m\].
    pub com: Vector3<f64>,
}

/// Configuration of a [`Simulator`].
#[derive(Clone, Debug, PartialEq)]
pub struct SimConfig {
    /// Control period \[s\] (1e-3 for 1 kHz).
    pub period: f64,
    /// Integration sub-steps per period.
    pub substeps: usize,
    /// Servo bandwidth `ω` [rad/s].
    pub servo_bandwidth: f64,
    /// The tool at the flange.
    pub tool: ToolLoad,
    /// The force/torque sensor.
    pub sensor: SensorConfig,
    /// Name of the sensor frame (at the flange).
    pub sensor_frame: String,
    /// Name of the tool frame (the contact point).
    pub tool_frame: String,
    /// Surfaces the tool point can touch.
    pub surfaces: Vec<Surface>,
    /// Scripted forces on the tool point.
    pub pushes: Vec<ScriptedForce>,
    /// Initial joint positions \[rad\].
    pub q0: Vec<f64>,
    /// Friction, damping and armature of each joint of the plant; `None`: the model's own.
    pub joint_dynamics: Option<Vec<JointDynamics>>,
    /// Speed `v_s` over which Coulomb friction is smoothed [rad/s or m/s].
    pub friction_smoothing: f64,
}

/// The joint friction [`SimConfig::new`] gives every joint: 0.5 N·m·s/rad viscous, 1 N·m
/// Coulomb, 0.05 kg·m² armature.
pub const DEFAULT_JOINT_DYNAMICS: JointDynamics = JointDynamics {
    damping: 0.5,
    friction: 1.0,
    armature: 0.05,
};

impl SimConfig {
    /// 1 kHz, 4 sub-steps, a 150 rad/s servo, a 0.5 kg tool 5 cm out along the flange z axis,
    /// the default sensor, no surfaces or pushes, [`DEFAULT_JOINT_DYNAMICS`] on every joint
    /// with Coulomb friction smoothed over 0.01 rad/s, starting at rest at `q0`.
    pub fn new(q0: Vec<f64>) -> Self {
        Self {
            joint_dynamics: Some(vec![DEFAULT_JOINT_DYNAMICS; q0.len()]),
            friction_smoothing: 0.01,
            period: 1e-3,
            substeps: 4,
            servo_bandwidth: 150.0,
            tool: ToolLoad {
                mass: 0.5,
                com: Vector3::new(0.0, 0.0, 0.05),
            },
            sensor: SensorConfig::default(),
            sensor_frame: "flange".into(),
            tool_frame: "tool".into(),
            surfaces: Vec::new(),
            pushes: Vec::new(),
            q0,
        }
    }
}

/// The simulated arm. Implements [`Driver`]; `read` advances the simulation by one period.
#[derive(Clone, Debug)]
pub struct Simulator {
    config: SimConfig,
    /// The robot with the tool's mass added to the sensor's body.
    plant: Model,
    data: Data,
    servo_data: Data,
    sensor: Sensor,
    sensor_frame: usize,
    tool_frame: usize,
    body: usize,
    gains: [f64; 3],
    q: Vec<f64>,
    v: Vec<f64>,
    tau: Vec<f64>,
    a_cmd: Vec<f64>,
    integral: Vec<f64>,
    segment_from: Vec<f64>,
    segment_to: Vec<f64>,
    pending: Vec<f64>,
    mode: CommandMode,
    /// Torque after friction, per joint (scratch).
    net: Vec<f64>,
    friction_work: f64,
    fext: Vec<Force>,
    external_world: Vector6<f64>,
    contact_world: Vector3<f64>,
    time: f64,
    started: bool,
    wrote: bool,
    stopped: bool,
    misses: u64,
}

impl Simulator {
    /// A simulator of `model` (which must carry inertias) configured by `config`.
    pub fn new(model: &Model, config: SimConfig) -> Result<Self, SimError> {
        let n = model.nv();
        armkit::control::JointCommand {
            mode: CommandMode::Position,
            values: &config.q0,
        }
        .check(n)?;
        for (name, value, ok) in [
            ("period", config.period, config.period > 0.0),
            ("substeps", config.substeps as f64, config.substeps > 0),
            (
                "servo_bandwidth",
                config.servo_bandwidth,
                config.servo_bandwidth > 0.0,
            ),
            ("tool.mass", config.tool.mass, config.tool.mass >= 0.0),
            (
                "friction_smoothing",
                config.friction_smoothing,
                config.friction_smoothing > 0.0,
            ),
        ] {
            if !(ok && value.is_finite()) {
                return Err(SimError::InvalidConfig {
                    name,
                    value,
                    reason: "must be finite and positive",
                });
            }
        }
        let sensor_frame = model.frame_id(&config.sensor_frame)?;
        let tool_frame = model.frame_id(&config.tool_frame)?;
        let body = model.frames[tool_frame]
            .parent
            .ok_or_else(|| armkit::Error::InvalidModel {
                reason: "the tool frame is fixed to the base".into(),
            })?;
        let mut plant = model.clone();
        if let Some(dynamics) = &config.joint_dynamics {
            if dynamics.len() != n {
                return Err(SimError::InvalidConfig {
                    name: "joint_dynamics",
                    value: dynamics.len() as f64,
                    reason: "must have one entry per joint",
                });
            }
            for (joint, d) in plant.joints.iter_mut().zip(dynamics) {
                for value in [d.damping, d.friction, d.armature] {
                    if !(value.is_finite() && value >= 0.0) {
                        return Err(SimError::InvalidConfig {
                            name: "joint_dynamics",
                            value,
                            reason: "must be finite and not negative",
                        });
                    }
                }
                joint.dynamics = *d;
            }
        }
        if let Some(j) = model.frames[sensor_frame].parent {
            let com = model.frames[sensor_frame]
                .placement
                .transform_point(&config.tool.com);
            plant.inertias[j] =
                plant.inertias[j] + Inertia::new(config.tool.mass, com, Matrix3::zeros());
        }
        let data = Data::new(&plant);
        let w = config.servo_bandwidth;
        let mut sim = Self {
            sensor: Sensor::new(config.sensor),
            servo_data: data.clone(),
            data,
            sensor_frame,
            tool_frame,
            body,
            gains: [3.0 * w * w, 3.0 * w, w * w * w],
            q: config.q0.clone(),
            v: vec![0.0; n],
            tau: vec![0.0; n],
            a_cmd: vec![0.0; n],
            integral: vec![0.0; n],
            segment_from: config.q0.clone(),
            segment_to: config.q0.clone(),
            pending: config.q0.clone(),
            mode: CommandMode::Position,
            net: vec![0.0; n],
            friction_work: 0.0,
            fext: vec![Force::zero(); n],
            external_world: Vector6::zeros(),
            contact_world: Vector3::zeros(),
            time: 0.0,
            started: false,
            wrote: false,
            stopped: false,
            misses: 0,
            plant,
            config,
        };
        sim.update_external()?;
        Ok(sim)
    }

    /// The configuration.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The simulated robot (tool mass included).
    pub fn plant(&self) -> &Model {
        &self.plant
    }

    /// Simulated time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// True joint positions \[rad\].
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// True joint velocities [rad/s].
    pub fn v(&self) -> &[f64] {
        &self.v
    }

    /// The surfaces the tool point can touch, to move, add or remove during a run.
    pub fn surfaces_mut(&mut self) -> &mut Vec<Surface> {
        &mut self.config.surfaces
    }

    /// The scripted forces on the tool point, to change during a run.
    pub fn pushes_mut(&mut self) -> &mut Vec<ScriptedForce> {
        &mut self.config.pushes
    }

    /// The energy joint friction has taken since the start \[J\]: `∫ τ_f·v dt`.
    pub fn friction_work(&self) -> f64 {
        self.friction_work
    }

    /// Whether a protective stop is active.
    pub fn is_stopped(&self) -> bool {
        self.stopped
    }

    /// True pose of the tool frame, `world_t_tool`.
    pub fn world_t_tool(&mut self) -> Result<Se3, SimError> {
        forward_kinematics(&self.plant, &mut self.data, &self.q)?;
        Ok(frame_placement(&self.plant, &self.data, self.tool_frame))
    }

    /// True external wrench on the tool at the tool point, world axes [N, N·m] (contact and
    /// scripted forces; the tool's weight excluded).
    pub fn external_wrench(&self) -> &Vector6<f64> {
        &self.external_world
    }

    /// True contact force of the surfaces on the tool, world \[N\].
    pub fn contact_force(&self) -> &Vector3<f64> {
        &self.contact_world
    }

    /// Tool-point velocity (world) and placement at the current state; fills `self.data`'s
    /// placements.
    fn tool_state(&mut self) -> Result<(Vector3<f64>, Vector3<f64>), SimError> {
        frame_jacobian(
            &self.plant,
            &mut self.data,
            &self.q,
            self.tool_frame,
            ReferenceFrame::LocalWorldAligned,
        )?;
        let p = frame_placement(&self.plant, &self.data, self.tool_frame).translation;
        let mut vel = Vector3::zeros();
        for (j, vj) in self.v.iter().enumerate() {
            vel += self.data.jacobian.fixed_view::<3, 1>(0, j) * *vj;
        }
        Ok((p, vel))
    }

    /// Recomputes the external wrench and the joint-frame force on the tool's body.
    fn update_external(&mut self) -> Result<(), SimError> {
        let (p, vel) = self.tool_state()?;
        let mut contact = Vector3::zeros();
        for s in &self.config.surfaces {
            contact += s.force(&p, &vel);
        }
        let mut f = contact;
        let mut t = Vector3::zeros();
        for push in &self.config.pushes {
            let k = push.scale(self.time);
            f += push.force * k;
            t += push.torque * k;
        }
        self.contact_world = contact;
        self.external_world = Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
        let joint = &self.data.joint_placements[self.body];
        let rt = joint.rotation.transpose();
        self.fext[self.body] = Force::new(rt * f, rt * (t + (p - joint.translation).cross(&f)));
        Ok(())
    }

    /// One integration sub-step of length `h` at fraction `sigma` of the period.
    fn substep(&mut self, h: f64, sigma: f64) -> Result<(), SimError> {
        self.update_external()?;
        let n = self.q.len();
        if self.mode == CommandMode::Torque && !self.stopped {
            // tau holds the commanded torques.
        } else {
            let [kp, kd, ki] = self.gains;
            let period = self.config.period;
            for i in 0..n {
                let from = self.segment_from[i];
                let to = self.segment_to[i];
                let q_d = from + sigma * (to - from);
                let v_d = (to - from) / period;
                let e = q_d - self.q[i];
                self.integral[i] += e * h;
                self.a_cmd[i] = kp * e + kd * (v_d - self.v[i]) + ki * self.integral[i];
            }
            let tau = rnea(
                &self.plant,
                &mut self.servo_data,
                &self.q,
                &self.v,
                &self.a_cmd,
            )?;
            self.tau.copy_from_slice(tau.as_slice());
            for ((t, j), &v) in self.tau.iter_mut().zip(&self.plant.joints).zip(&self.v) {
                *t += j
                    .dynamics
                    .smooth_friction_torque(v, self.config.friction_smoothing);
            }
        }
        for (t, j) in self.tau.iter_mut().zip(&self.plant.joints) {
            *t = t.clamp(-j.limits.effort, j.limits.effort);
        }
        for (i, j) in self.plant.joints.iter().enumerate() {
            let v = self.v[i];
            let friction = j
                .dynamics
                .smooth_friction_torque(v, self.config.friction_smoothing);
            self.net[i] = self.tau[i] - friction;
            self.friction_work += friction * v * h;
        }
        let ddq = aba_with_forces(
            &self.plant,
            &mut self.data,
            &self.q,
            &self.v,
            &self.net,
            &self.fext,
        )?;
        for i in 0..n {
            self.v[i] += ddq[i] * h;
            self.q[i] += self.v[i] * h;
        }
        if self.q.iter().chain(&self.v).any(|x| !x.is_finite()) {
            return Err(SimError::Diverged { time: self.time });
        }
        Ok(())
    }

    /// Advances the simulation by one period with the current command.
    fn advance(&mut self) -> Result<(), SimError> {
        if !self.stopped && self.mode != CommandMode::Torque {
            self.segment_from.copy_from_slice(&self.segment_to);
            if self.mode == CommandMode::Velocity {
                for i in 0..self.q.len() {
                    self.segment_to[i] += self.pending[i] * self.config.period;
                }
            } else {
                self.segment_to.copy_from_slice(&self.pending);
            }
        } else if self.stopped {
            self.segment_from.copy_from_slice(&self.segment_to);
        }
        let m = self.config.substeps;
        let h = self.config.period / m as f64;
        let t0 = self.time;
        for k in 0..m {
            self.time = t0 + k as f64 * h;
            self.substep(h, (k + 1) as f64 / m as f64)?;
        }
        self.time = t0 + self.config.period;
        self.update_external()
    }

    /// The sensor's true reading (no bias, no noise): external wrench plus tool weight, in the
    /// sensor frame at its origin [N, N·m]. Needs placements from `update_external`.
    fn true_sensor_wrench(&self) -> Vector6<f64> {
        let world_t_sensor = frame_placement(&self.plant, &self.data, self.sensor_frame);
        let p_tool = frame_placement(&self.plant, &self.data, self.tool_frame).translation;
        let rt = world_t_sensor.rotation.transpose();
        let f: Vector3<f64> = self.external_world.fixed_rows::<3>(0).into();
        let t: Vector3<f64> = self.external_world.fixed_rows::<3>(3).into();
        let f_s = rt * f;
        let t_s = rt * (t + (p_tool - world_t_sensor.translation).cross(&f));
        let g_s = rt * (self.plant.gravity * self.config.tool.mass);
        let tg_s = self.config.tool.com.cross(&g_s);
        Vector6::new(
            f_s.x + g_s.x,
            f_s.y + g_s.y,
            f_s.z + g_s.z,
            t_s.x + tg_s.x,
            t_s.y + tg_s.y,
            t_s.z + tg_s.z,
        )
    }
}

impl Driver for Simulator {
    type Error = SimError;

    fn dof(&self) -> usize {
        self.q.len()
    }

    fn period(&self) -> f64 {
        self.config.period
    }

    fn read(&mut self, state: &mut RobotState) -> Result<(), SimError> {
        if self.started {
            if !self.wrote && !self.stopped {
                self.misses += 1;
            }
            self.advance()?;
        } else {
            self.started = true;
        }
        self.wrote = false;
        let n = self.q.len();
        for (what, len) in [
            ("q", state.q.len()),
            ("dq", state.dq.len()),
            ("tau", state.tau.len()),
            ("q_target", state.q_target.len()),
        ] {
            if len != n {
                return Err(armkit::control::ControlError::DimensionMismatch {
                    what,
                    expected: n,
                    actual: len,
                }
                .into());
            }
        }
        state.time = self.time;
        state.q.copy_from_slice(&self.q);
        state.dq.copy_from_slice(&self.v);
        state.tau.copy_from_slice(&self.tau);
        let target = if self.mode == CommandMode::Torque && !self.stopped {
            &self.q
        } else {
            &self.segment_to
        };
        state.q_target.copy_from_slice(target);
        let w = self.true_sensor_wrench();
        state.flange_wrench = self.sensor.read(&w);
        state.wrench_time = self.time;
        state.estop = false;
        Ok(())
    }

    fn write(&mut self, command: JointCommand<'_>) -> Result<(), SimError> {
        if self.stopped {
            return Err(SimError::Stopped);
        }
        command.check(self.q.len())?;
        match command.mode {
            CommandMode::Torque => self.tau.copy_from_slice(command.values),
            _ => self.pending.copy_from_slice(command.values),
        }
        if command.mode != self.mode && command.mode != CommandMode::Torque {
            // Switching into a servoed mode: start the segment at the current position.
            self.segment_to.copy_from_slice(&self.q);
            self.integral.fill(0.0);
        }
        self.mode = command.mode;
        self.wrote = true;
        Ok(())
    }

    fn protective_stop(&mut self) -> Result<(), SimError> {
        self.stopped = true;
        self.mode = CommandMode::Position;
        self.segment_to.copy_from_slice(&self.q);
        self.segment_from.copy_from_slice(&self.q);
        self.pending.copy_from_slice(&self.q);
        Ok(())
    }

    fn deadline_misses(&self) -> u64 {
        self.misses
    }
}
