//! Complete controller cycles: wrench processing → safety check → admittance or hybrid step →
//! Cartesian step limit → damped-least-squares mapping → joint clamping, ready to be written.
//! These are "the controller step" that the allocation test and the benchmark measure.

use nalgebra::Vector6;

use armkit::control::{
    limit_pose_step, AdmittanceController, AdmittanceParams, CartesianToJoint, CommandMode,
    ControlError, ControlFrame, DlsStep, HybridController, HybridParams, HybridTarget,
    JointCommand, JointLimiter, RobotState, SafetyLimits, SafetyMonitor, StopReason, WrenchConfig,
    WrenchProcessor,
};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::spatial::Se3;
use armkit::{Data, Model};

/// Settings shared by the controller stacks.
#[derive(Clone, Debug, PartialEq)]
pub struct StackConfig {
    /// Cycle period \[s\].
    pub period: f64,
    /// Name of the force/torque sensor frame.
    pub sensor_frame: String,
    /// Name of the controlled tool frame.
    pub tool_frame: String,
    /// Wrench processing.
    pub wrench: WrenchConfig,
    /// Force/torque limits and the watchdog.
    pub limits: SafetyLimits,
    /// Cartesian speed limit of the goal [m/s].
    pub max_linear_velocity: f64,
    /// Cartesian angular speed limit of the goal [rad/s].
    pub max_angular_velocity: f64,
    /// Damping of the DLS step [m or rad].
    pub dls_damping: f64,
    /// Fraction of the joints' velocity limits allowed, in (0, 1].
    pub joint_velocity_scale: f64,
}

impl StackConfig {
    /// 1 kHz, sensor at "flange", tool "tool", the given wrench settings, default safety
    /// limits, 0.25 m/s and 1 rad/s, DLS damping 1e-3, half the joint speed limits.
    pub fn new(wrench: WrenchConfig) -> Self {
        Self {
            period: 1e-3,
            sensor_frame: "flange".into(),
            tool_frame: "tool".into(),
            wrench,
            limits: SafetyLimits::default(),
            max_linear_velocity: 0.25,
            max_angular_velocity: 1.0,
            dls_damping: 1e-3,
            joint_velocity_scale: 0.5,
        }
    }
}

/// What both stacks share: kinematics, wrench processing, safety, mapping and clamping.
#[derive(Clone, Debug)]
struct Common {
    model: Model,
    data: Data,
    config: StackConfig,
    sensor_frame: usize,
    tool_frame: usize,
    wrench: WrenchProcessor,
    monitor: SafetyMonitor,
    dls: DlsStep,
    limiter: JointLimiter,
    q_command: Vec<f64>,
    q_next: Vec<f64>,
    previous_goal: Se3,
    world_t_sensor: Se3,
    world_t_tool: Se3,
}

impl Common {
    fn new(model: &Model, config: StackConfig) -> Result<Self, ControlError> {
        let sensor_frame = model.frame_id(&config.sensor_frame)?;
        let tool_frame = model.frame_id(&config.tool_frame)?;
        let n = model.nv();
        Ok(Self {
            data: Data::new(model),
            sensor_frame,
            tool_frame,
            wrench: WrenchProcessor::new(config.wrench, config.period)?,
            monitor: SafetyMonitor::new(config.limits)?,
            dls: DlsStep::new(model, tool_frame, config.dls_damping, 1)?,
            limiter: JointLimiter::new(model, config.joint_velocity_scale)?,
            q_command: vec![0.0; n],
            q_next: vec![0.0; n],
            previous_goal: Se3::identity(),
            world_t_sensor: Se3::identity(),
            world_t_tool: Se3::identity(),
            model: model.clone(),
            config,
        })
    }

    fn measure(&mut self, q: &[f64]) -> Result<(), ControlError> {
        forward_kinematics(&self.model, &mut self.data, q)?;
        self.world_t_sensor = frame_placement(&self.model, &self.data, self.sensor_frame);
        self.world_t_tool = frame_placement(&self.model, &self.data, self.tool_frame);
        Ok(())
    }

    fn start(&mut self, state: &RobotState) -> Result<(), ControlError> {
        self.measure(&state.q)?;
        self.wrench
            .zero_bias(&state.flange_wrench, &self.world_t_sensor.rotation)?;
        self.monitor.reset();
        self.q_command.copy_from_slice(&state.q);
        self.previous_goal = self.world_t_tool;
        Ok(())
    }

    /// Processes the wrench and checks safety; returns the wrench at the tool point in world
    /// axes, or the stop.
    fn sense(
        &mut self,
        state: &RobotState,
        deadline_misses: u64,
    ) -> Result<Result<Vector6<f64>, StopReason>, ControlError> {
        self.measure(&state.q)?;
        let w = match self
            .wrench
            .process(&state.flange_wrench, &self.world_t_sensor.rotation)
        {
            Ok(w) => w,
            Err(ControlError::NotFinite { .. }) => {
                let nan = Vector6::repeat(f64::NAN);
                return Ok(Err(self
                    .monitor
                    .check(&nan, deadline_misses)
                    .unwrap_or(StopReason::SensorFault)));
            }
            Err(e) => return Err(e),
        };
        if let Some(stop) = self
            .monitor
            .check(self.wrench.compensated(), deadline_misses)
        {
            return Ok(Err(stop));
        }
        Ok(Ok(WrenchProcessor::to_control_frame(
            &w,
            &self.world_t_sensor,
            &self.world_t_tool,
            ControlFrame::Base,
        )))
    }

    fn map(&mut self, mut goal: Se3) -> Result<(), ControlError> {
        let c = &self.config;
        limit_pose_step(
            &self.previous_goal,
            &mut goal,
            c.period,
            c.max_linear_velocity,
            c.max_angular_velocity,
        );
        self.dls.solve(
            &self.model,
            &mut self.data,
            &goal,
            &self.q_command,
            &mut self.q_next,
        )?;
        self.limiter
            .clamp(&self.q_command, &mut self.q_next, c.period)?;
        std::mem::swap(&mut self.q_command, &mut self.q_next);
        self.previous_goal = goal;
        Ok(())
    }

    fn command(&self) -> JointCommand<'_> {
        JointCommand {
            mode: CommandMode::Position,
            values: &self.q_command,
        }
    }
}

/// One admittance control cycle, allocation-free after construction.
#[derive(Clone, Debug)]
pub struct AdmittanceStack {
    common: Common,
    admittance: AdmittanceController,
}

impl AdmittanceStack {
    /// A stack for `model` (kinematics only are used).
    pub fn new(
        model: &Model,
        params: AdmittanceParams,
        config: StackConfig,
    ) -> Result<Self, ControlError> {
        let admittance = AdmittanceController::new(params, config.period)?;
        Ok(Self {
            common: Common::new(model, config)?,
            admittance,
        })
    }

    /// Starts at the measured state: zeroes the sensor bias (no external load may act now)
    /// and puts the admittance equilibrium at the current tool pose.
    pub fn start(&mut self, state: &RobotState) -> Result<(), ControlError> {
        self.common.start(state)?;
        self.admittance.reset(&self.common.world_t_tool)
    }

    /// One cycle; on `Ok(None)` write [`AdmittanceStack::command`], on `Ok(Some(stop))` stop.
    pub fn step(
        &mut self,
        state: &RobotState,
        deadline_misses: u64,
    ) -> Result<Option<StopReason>, ControlError> {
        let mut w = match self.common.sense(state, deadline_misses)? {
            Ok(w) => w,
            Err(stop) => return Ok(Some(stop)),
        };
        if self.admittance.params().frame == ControlFrame::Tool {
            let r = self.admittance.world_t_goal().rotation.transpose();
            let f = r * w.fixed_rows::<3>(0);
            let t = r * w.fixed_rows::<3>(3);
            w = Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
        }
        let goal = *self.admittance.step(&w)?;
        let previous = self.common.previous_goal;
        self.common.map(goal)?;
        // Anti-windup: the controller continues from the rate-limited goal.
        self.admittance
            .follow_commanded(&previous, &self.common.previous_goal)?;
        Ok(None)
    }

    /// The joint command of the last cycle.
    pub fn command(&self) -> JointCommand<'_> {
        self.common.command()
    }

    /// The admittance controller.
    pub fn admittance(&self) -> &AdmittanceController {
        &self.admittance
    }

    /// The last processed wrench's unfiltered compensated value, sensor frame [N, N·m].
    pub fn compensated_wrench(&self) -> &Vector6<f64> {
        self.common.wrench.compensated()
    }
}

/// One hybrid force/position control cycle, allocation-free after construction.
#[derive(Clone, Debug)]
pub struct HybridStack {
    common: Common,
    hybrid: HybridController,
    wrench_task: Vector6<f64>,
}

impl HybridStack {
    /// A stack for `model` (kinematics only are used).
    pub fn new(
        model: &Model,
        params: HybridParams,
        config: StackConfig,
    ) -> Result<Self, ControlError> {
        let hybrid = HybridController::new(params, config.period)?;
        Ok(Self {
            common: Common::new(model, config)?,
            hybrid,
            wrench_task: Vector6::zeros(),
        })
    }

    /// Starts at the measured state with the task frame `world_t_task`: zeroes the sensor
    /// bias (no contact yet) and enters the approach phase.
    pub fn start(&mut self, state: &RobotState, world_t_task: &Se3) -> Result<(), ControlError> {
        self.common.start(state)?;
        self.hybrid.reset(world_t_task, &self.common.world_t_tool)
    }

    /// One cycle; on `Ok(None)` write [`HybridStack::command`], on `Ok(Some(stop))` stop.
    pub fn step(
        &mut self,
        state: &RobotState,
        target: &HybridTarget,
        deadline_misses: u64,
    ) -> Result<Option<StopReason>, ControlError> {
        let w = match self.common.sense(state, deadline_misses)? {
            Ok(w) => w,
            Err(stop) => return Ok(Some(stop)),
        };
        let r = self.hybrid.world_t_task().rotation.transpose();
        let f = r * w.fixed_rows::<3>(0);
        let t = r * w.fixed_rows::<3>(3);
        self.wrench_task = Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
        let goal = *self.hybrid.step(target, &self.wrench_task)?;
        self.common.map(goal)?;
        Ok(None)
    }

    /// The joint command of the last cycle.
    pub fn command(&self) -> JointCommand<'_> {
        self.common.command()
    }

    /// The hybrid controller.
    pub fn hybrid(&self) -> &HybridController {
        &self.hybrid
    }

    /// The measured external wrench of the last cycle in task axes at the tool point.
    pub fn wrench_task(&self) -> &Vector6<f64> {
        &self.wrench_task
    }
}
