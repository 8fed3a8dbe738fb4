//! Complete controller cycles: sample check → wrench processing → force limits → admittance or
//! hybrid step → workspace check of the goal → Cartesian step limit → damped-least-squares
//! mapping → joint clamping → command check, ready to be written. These are "the controller step" that the
//! allocation test and the benchmark measure. Every reaction to a fault is the
//! [`FaultMonitor`]'s; the stacks only route the cycle through it.

use nalgebra::Vector6;

use armkit::control::{
    limit_pose_step, AdmittanceController, AdmittanceParams, CartesianToJoint, CommandMode,
    ControlError, ControlFrame, DlsStep, FaultLimits, FaultMonitor, HybridController, HybridParams,
    HybridTarget, JointCommand, JointLimiter, Reaction, RobotState, SafetyLimits, StopReason,
    WrenchConfig, WrenchProcessor,
};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::spatial::Se3;
use armkit::{Data, Model};

use crate::fault::CommandCorruption;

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
    /// The fault monitor's other thresholds.
    pub faults: FaultLimits,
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
    /// limits and fault thresholds, 0.25 m/s and 1 rad/s, DLS damping 1e-3, half the joint
    /// speed limits.
    pub fn new(wrench: WrenchConfig) -> Self {
        Self {
            period: 1e-3,
            sensor_frame: "flange".into(),
            tool_frame: "tool".into(),
            wrench,
            limits: SafetyLimits::default(),
            faults: FaultLimits::default(),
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
    monitor: FaultMonitor,
    dls: DlsStep,
    limiter: JointLimiter,
    q_command: Vec<f64>,
    q_next: Vec<f64>,
    previous_goal: Se3,
    world_t_sensor: Se3,
    world_t_tool: Se3,
    /// The processed wrench of the last new sample, sensor frame [N, N·m].
    sensor_wrench: Vector6<f64>,
    corruption: Option<CommandCorruption>,
}

/// What the sample stage of a cycle leaves to the controller.
enum Sensed {
    /// The external wrench at the tool point, world axes [N, N·m]: step the controller.
    Wrench(Vector6<f64>),
    /// The monitor ramps the joints to zero velocity (command already set).
    Ramp,
    /// Protective stop.
    Stop(StopReason),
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
            monitor: FaultMonitor::new(model, config.limits, config.faults, config.period)?,
            dls: DlsStep::new(model, tool_frame, config.dls_damping, 1)?,
            limiter: JointLimiter::new(model, config.joint_velocity_scale)?,
            q_command: vec![0.0; n],
            q_next: vec![0.0; n],
            previous_goal: Se3::identity(),
            world_t_sensor: Se3::identity(),
            world_t_tool: Se3::identity(),
            sensor_wrench: Vector6::zeros(),
            corruption: None,
            model: model.clone(),
            config,
        })
    }

    /// Forward kinematics at the monitor's joint positions: sensor and tool poses.
    fn measure(&mut self) -> Result<(), ControlError> {
        forward_kinematics(&self.model, &mut self.data, self.monitor.q())?;
        self.world_t_sensor = frame_placement(&self.model, &self.data, self.sensor_frame);
        self.world_t_tool = frame_placement(&self.model, &self.data, self.tool_frame);
        Ok(())
    }

    fn start(&mut self, state: &RobotState, deadline_misses: u64) -> Result<(), ControlError> {
        self.monitor.reset(state, deadline_misses)?;
        self.measure()?;
        self.wrench
            .zero_bias(&state.flange_wrench, &self.world_t_sensor.rotation)?;
        self.sensor_wrench.fill(0.0);
        self.q_command.copy_from_slice(&state.q);
        self.previous_goal = self.world_t_tool;
        Ok(())
    }

    /// The sample stage: the monitor's sample check, wrench processing of a new sample and the
    /// force limits.
    fn sense(&mut self, state: &RobotState, deadline_misses: u64) -> Result<Sensed, ControlError> {
        if let Reaction::Stop(stop) = self.monitor.check_sample(state, deadline_misses)? {
            return Ok(Sensed::Stop(stop));
        }
        self.measure()?;
        if self.monitor.fresh_wrench() {
            self.sensor_wrench = self
                .wrench
                .process(&state.flange_wrench, &self.world_t_sensor.rotation)?;
        }
        match self.monitor.check_wrench(self.wrench.compensated()) {
            Reaction::Stop(stop) => return Ok(Sensed::Stop(stop)),
            Reaction::Ramp(_) => {
                self.monitor.ramp(&state.q_target, &mut self.q_command);
                self.follow_command()?;
                return Ok(Sensed::Ramp);
            }
            _ => {}
        }
        Ok(Sensed::Wrench(WrenchProcessor::to_control_frame(
            &self.sensor_wrench,
            &self.world_t_sensor,
            &self.world_t_tool,
            ControlFrame::Base,
        )))
    }

    /// After the monitor changed the command: the goal becomes the tool pose it commands.
    fn follow_command(&mut self) -> Result<(), ControlError> {
        forward_kinematics(&self.model, &mut self.data, &self.q_command)?;
        self.previous_goal = frame_placement(&self.model, &self.data, self.tool_frame);
        Ok(())
    }

    /// The command stage: the workspace check of the controller's goal, the Cartesian step
    /// limit, DLS, joint clamping and the monitor's command check. Returns the stop, if any.
    fn map(
        &mut self,
        mut goal: Se3,
        state: &RobotState,
    ) -> Result<Option<StopReason>, ControlError> {
        if let Reaction::Hold(_) = self.monitor.check_goal(&goal) {
            self.monitor.hold(&state.q_target, &mut self.q_command);
            self.follow_command()?;
            return Ok(None);
        }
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
        if let Some(corruption) = &self.corruption {
            corruption.apply(
                &state.q_target,
                self.monitor.max_velocity(),
                c.period,
                &mut self.q_next,
            );
        }
        let reaction = self
            .monitor
            .check_command(&state.q_target, &mut self.q_next);
        if let Reaction::Stop(stop) = reaction {
            return Ok(Some(stop));
        }
        std::mem::swap(&mut self.q_command, &mut self.q_next);
        if reaction == Reaction::Proceed {
            self.previous_goal = goal;
        } else {
            self.follow_command()?;
        }
        Ok(None)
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
        self.start_with_misses(state, 0)
    }

    /// [`AdmittanceStack::start`] on a driver that already counted `deadline_misses`.
    pub fn start_with_misses(
        &mut self,
        state: &RobotState,
        deadline_misses: u64,
    ) -> Result<(), ControlError> {
        self.common.start(state, deadline_misses)?;
        self.admittance.reset(&self.common.world_t_tool)
    }

    /// One cycle; on `Ok(None)` write [`AdmittanceStack::command`], on `Ok(Some(stop))` stop.
    pub fn step(
        &mut self,
        state: &RobotState,
        deadline_misses: u64,
    ) -> Result<Option<StopReason>, ControlError> {
        let previous = self.common.previous_goal;
        let mut w = match self.common.sense(state, deadline_misses)? {
            Sensed::Wrench(w) => w,
            Sensed::Ramp => {
                self.admittance
                    .follow_commanded(&previous, &self.common.previous_goal)?;
                return Ok(None);
            }
            Sensed::Stop(stop) => return Ok(Some(stop)),
        };
        if self.admittance.params().frame == ControlFrame::Tool {
            let r = self.admittance.world_t_goal().rotation.transpose();
            let f = r * w.fixed_rows::<3>(0);
            let t = r * w.fixed_rows::<3>(3);
            w = Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
        }
        let goal = *self.admittance.step(&w)?;
        if let Some(stop) = self.common.map(goal, state)? {
            return Ok(Some(stop));
        }
        // Anti-windup: the controller continues from the rate-limited (or held) goal.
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

    /// The monitor's reaction in the last cycle.
    pub fn reaction(&self) -> Reaction {
        self.common.monitor.reaction()
    }

    /// The fault monitor.
    pub fn monitor(&self) -> &FaultMonitor {
        &self.common.monitor
    }

    /// A corruption applied to the candidate command before the monitor's check (fault
    /// injection).
    pub(crate) fn set_corruption(&mut self, corruption: Option<CommandCorruption>) {
        self.common.corruption = corruption;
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
        self.start_with_misses(state, world_t_task, 0)
    }

    /// [`HybridStack::start`] on a driver that already counted `deadline_misses`.
    pub fn start_with_misses(
        &mut self,
        state: &RobotState,
        world_t_task: &Se3,
        deadline_misses: u64,
    ) -> Result<(), ControlError> {
        self.common.start(state, deadline_misses)?;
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
            Sensed::Wrench(w) => w,
            Sensed::Ramp => return Ok(None),
            Sensed::Stop(stop) => return Ok(Some(stop)),
        };
        let r = self.hybrid.world_t_task().rotation.transpose();
        let f = r * w.fixed_rows::<3>(0);
        let t = r * w.fixed_rows::<3>(3);
        self.wrench_task = Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
        let goal = *self.hybrid.step(target, &self.wrench_task)?;
        self.common.map(goal, state)
    }

    /// The joint command of the last cycle.
    pub fn command(&self) -> JointCommand<'_> {
        self.common.command()
    }

    /// The hybrid controller.
    pub fn hybrid(&self) -> &HybridController {
        &self.hybrid
    }

    /// The monitor's reaction in the last cycle.
    pub fn reaction(&self) -> Reaction {
        self.common.monitor.reaction()
    }

    /// The fault monitor.
    pub fn monitor(&self) -> &FaultMonitor {
        &self.common.monitor
    }

    /// A corruption applied to the candidate command before the monitor's check (fault
    /// injection).
    pub(crate) fn set_corruption(&mut self, corruption: Option<CommandCorruption>) {
        self.common.corruption = corruption;
    }

    /// The last processed wrench's unfiltered compensated value, sensor frame [N, N·m].
    pub fn compensated_wrench(&self) -> &Vector6<f64> {
        self.common.wrench.compensated()
    }

    /// The measured external wrench of the last cycle in task axes at the tool point.
    pub fn wrench_task(&self) -> &Vector6<f64> {
        &self.wrench_task
    }
}
