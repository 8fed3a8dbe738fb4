//! The closed loops that faults are injected into: admittance hand-guiding (a hand pushes the
//! tool along world x) and a hybrid force/position press-and-wipe on a plane, each with the
//! stack's [`FaultMonitor`](armkit::control::FaultMonitor) in the loop, and what a run
//! records: the monitor's strongest reaction after the fault and when it came, the peak
//! contact force and joint speed, and every command that reached the driver.

use nalgebra::{Vector3, Vector6};
use serde::Serialize;

use armkit::control::{
    AdmittanceParams, ContactState, Driver, FaultLimits, HybridParams, HybridTarget, Reaction,
    RobotState, SafetyLimits, Selection, WrenchConfig,
};
use armkit::spatial::Se3;
use armkit::Model;

use crate::fault::{FaultSchedule, Injector};
use crate::{
    AdmittanceStack, HybridStack, ScriptedForce, SimConfig, SimError, Simulator, StackConfig,
    Surface,
};

/// Which controller stack a run drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StackKind {
    /// Admittance hand-guiding.
    Admittance,
    /// Hybrid force/position pressing and wiping.
    Hybrid,
}

impl StackKind {
    /// `admittance` or `hybrid`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Admittance => "admittance",
            Self::Hybrid => "hybrid",
        }
    }
}

/// The settings of the fault runs.
#[derive(Clone, Debug, PartialEq)]
pub struct FaultRig {
    /// Simulator settings (start pose, sensor).
    pub sim: SimConfig,
    /// Simulated time of an admittance run \[s\].
    pub admittance_duration: f64,
    /// Simulated time of a hybrid run \[s\].
    pub hybrid_duration: f64,
    /// Force/torque limits and the watchdog: 140 N (ISO/TS 15066, transient contact of the
    /// hand), 15 N·m, 10 missed cycles.
    pub limits: SafetyLimits,
    /// The fault thresholds (the workspace box is set per run around the start pose).
    pub faults: FaultLimits,
    /// Half side of the workspace box around the start tool position \[m\].
    pub workspace_half: f64,
    /// Depth of the workspace floor below the hybrid run's surface \[m\].
    pub floor_depth: f64,
    /// The hand's push in hand-guiding \[N\] (world +x, 0.05 s to 0.6 s, 0.1 s ramps).
    pub push: f64,
    /// Target normal force of the hybrid press \[N\].
    pub press_force: f64,
    /// Stiffness of the pressed surface and of a wall that appears [N/m].
    pub surface_stiffness: f64,
}

impl FaultRig {
    /// The runs from `sim`'s start pose: 0.9 s of hand-guiding at a 15 N push, 1.4 s of a
    /// 10 N press on a 1e4 N/m plane (wiping along x from 0.5 s at 2 cm/s), a 0.3 m workspace
    /// box half side and a floor 5 mm below the surface.
    pub fn new(sim: SimConfig) -> Self {
        Self {
            sim,
            admittance_duration: 0.9,
            hybrid_duration: 1.4,
            limits: SafetyLimits {
                max_force: 140.0,
                max_torque: 15.0,
                max_missed_cycles: 10,
            },
            faults: FaultLimits::default(),
            workspace_half: 0.3,
            floor_depth: 0.005,
            push: 15.0,
            press_force: 10.0,
            surface_stiffness: 1e4,
        }
    }
}

/// What a run recorded.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunRecord {
    /// The strongest reaction of the monitor from the first fault on (`none`, `filter`,
    /// `hold`, `ramp`, `stop`).
    pub reaction: &'static str,
    /// Its anomaly or stop reason.
    pub reason: Option<&'static str>,
    /// Time from the first fault to the first cycle of that reaction \[s\] (`None`: none).
    pub reaction_time: Option<f64>,
    /// A reaction before the first fault (a false alarm), with its time \[s\].
    pub false_alarm: Option<(f64, &'static str)>,
    /// Peak contact force of the surfaces on the tool from the first fault on \[N\].
    pub peak_force: f64,
    /// Peak joint speed from the first fault on [rad/s].
    pub peak_joint_speed: f64,
    /// Peak of a joint's speed over its velocity limit from the first fault on.
    pub peak_speed_ratio: f64,
    /// Whether a non-finite command reached the driver.
    pub nan_reached_driver: bool,
    /// Commands that reached the driver outside the position limits or faster than the
    /// velocity limits from the drives' target.
    pub limit_violations: u64,
    /// Commands written.
    pub commands: u64,
    /// Whether the run ended in a protective stop.
    pub stopped: bool,
    /// Whether the task was running normally at the end (no stop, the monitor's last
    /// reaction `none`, and for the hybrid stack in contact).
    pub resumed: bool,
}

enum Stack {
    Admittance(AdmittanceStack),
    Hybrid {
        stack: HybridStack,
        target: HybridTarget,
        task_t_tool0: Se3,
    },
}

fn wrench_config(sim: &SimConfig) -> WrenchConfig {
    WrenchConfig {
        tool_mass: sim.tool.mass,
        tool_com: sim.tool.com,
        ..WrenchConfig::default()
    }
}

/// The wipe's offset along x at time `t` \[s\]: 2 cm/s from 0.5 s, up to 5 cm.
fn wipe_offset(t: f64) -> f64 {
    (0.02 * (t - 0.5)).clamp(0.0, 0.05)
}

/// Runs `kind` with `schedule` injected; metrics count from the schedule's first fault.
pub fn run_faults(
    model: &Model,
    kind: StackKind,
    schedule: &FaultSchedule,
    rig: &FaultRig,
) -> Result<RunRecord, SimError> {
    let mut sim_config = rig.sim.clone();
    let period = sim_config.period;
    let world_t_tool0 = Simulator::new(model, sim_config.clone())?.world_t_tool()?;
    let p0 = world_t_tool0.translation;
    let h = Vector3::repeat(rig.workspace_half);
    let mut faults = rig.faults;
    let plane_z = p0.z - 0.003;
    let duration = match kind {
        StackKind::Admittance => {
            sim_config.pushes.push(ScriptedForce {
                start: 0.05,
                duration: 0.55,
                ramp: 0.1,
                force: Vector3::new(rig.push, 0.0, 0.0),
                torque: Vector3::zeros(),
            });
            faults.workspace = Some((p0 - h, p0 + h));
            rig.admittance_duration
        }
        StackKind::Hybrid => {
            let k = rig.surface_stiffness;
            let mut plane = Surface::plane(
                Vector3::new(0.0, 0.0, plane_z),
                Vector3::z(),
                k,
                2.0 * k.sqrt(),
            );
            plane.friction = 0.3;
            sim_config.surfaces.push(plane);
            let mut lo = p0 - h;
            lo.z = plane_z - rig.floor_depth;
            faults.workspace = Some((lo, p0 + h));
            rig.hybrid_duration
        }
    };
    let mut sim = Simulator::new(model, sim_config.clone())?;
    let mut config = StackConfig::new(wrench_config(&sim_config));
    config.limits = rig.limits;
    config.faults = faults;
    let mut state = RobotState::new(model.nv());
    sim.read(&mut state)?;
    let mut stack = match kind {
        StackKind::Admittance => {
            let params = AdmittanceParams {
                selected: [true, true, true, false, false, false],
                max_linear_velocity: 0.25,
                ..AdmittanceParams::new([10.0; 6], [100.0; 6], [0.0; 6])
            };
            let mut s = AdmittanceStack::new(model, params, config)?;
            s.start(&state)?;
            Stack::Admittance(s)
        }
        StackKind::Hybrid => {
            let params =
                HybridParams::new(Selection::new([false, false, true, false, false, false]));
            let mut s = HybridStack::new(model, params, config)?;
            let world_t_task = Se3::from_translation(p0.x, p0.y, plane_z);
            s.start(&state, &world_t_task)?;
            let task_t_tool0 = world_t_task.inv_mul(&world_t_tool0);
            Stack::Hybrid {
                stack: s,
                target: HybridTarget {
                    task_t_reference: task_t_tool0,
                    wrench: Vector6::new(0.0, 0.0, -rig.press_force, 0.0, 0.0, 0.0),
                    wrench_rate: Vector6::zeros(),
                },
                task_t_tool0,
            }
        }
    };
    let upper: Vec<f64> = model.upper_limits().collect();
    let lower: Vec<f64> = model.lower_limits().collect();
    let max_velocity: Vec<f64> = model.joints.iter().map(|j| j.limits.velocity).collect();
    let mut injector = Injector::new(
        schedule,
        period,
        sim_config.sensor,
        faults.sensor_range,
        upper.clone(),
    );
    let first_fault = schedule
        .events
        .iter()
        .map(|e| (e.start / period).round().max(0.0) as u64)
        .min()
        .unwrap_or(u64::MAX);
    let wall = (5e4, 2.0 * 5e4_f64.sqrt());
    let steps = (duration / period).round() as u64;
    let mut scratch = RobotState::new(model.nv());
    let mut record = RunRecord {
        reaction: "none",
        reason: None,
        reaction_time: None,
        false_alarm: None,
        peak_force: 0.0,
        peak_joint_speed: 0.0,
        peak_speed_ratio: 0.0,
        nan_reached_driver: false,
        limit_violations: 0,
        commands: 0,
        stopped: false,
        resumed: false,
    };
    let mut strongest = Reaction::Proceed;
    let mut last_reaction = Reaction::Proceed;
    let observe = |sim: &Simulator, cycle: u64, record: &mut RunRecord| {
        if cycle >= first_fault {
            record.peak_force = record.peak_force.max(sim.contact_force().norm());
            for (v, limit) in sim.v().iter().zip(&max_velocity) {
                record.peak_joint_speed = record.peak_joint_speed.max(v.abs());
                record.peak_speed_ratio = record.peak_speed_ratio.max(v.abs() / limit);
            }
        }
    };
    let mut cycle = 0;
    while cycle < steps {
        injector.change_environment(cycle, &mut sim, wall)?;
        injector.corrupt_sample(cycle, &mut state);
        let corruption = injector.corruption(cycle);
        let misses = sim.deadline_misses();
        let (stop, reaction) = match &mut stack {
            Stack::Admittance(s) => {
                s.set_corruption(corruption);
                (s.step(&state, misses)?, s.reaction())
            }
            Stack::Hybrid {
                stack,
                target,
                task_t_tool0,
            } => {
                stack.set_corruption(corruption);
                let offset = injector.target_offset(cycle);
                target.task_t_reference.translation = task_t_tool0.translation
                    + Vector3::new(wipe_offset(state.time), 0.0, 0.0)
                    + offset;
                (stack.step(&state, target, misses)?, stack.reaction())
            }
        };
        last_reaction = reaction;
        if cycle < first_fault {
            if reaction != Reaction::Proceed && record.false_alarm.is_none() {
                record.false_alarm = Some((state.time, reaction.name()));
            }
        } else if reaction.severity() > strongest.severity() {
            strongest = reaction;
            record.reaction_time = Some((cycle - first_fault) as f64 * period);
        }
        if stop.is_some() {
            if !sim.is_stopped() {
                sim.protective_stop()?;
            }
        } else {
            for _ in 0..injector.stall(cycle) {
                sim.read(&mut scratch)?;
                observe(&sim, cycle, &mut record);
            }
            if !injector.command_lost(cycle) {
                let command = match &stack {
                    Stack::Admittance(s) => s.command(),
                    Stack::Hybrid { stack, .. } => stack.command(),
                };
                let values = command.values;
                record.nan_reached_driver |= values.iter().any(|v| !v.is_finite());
                let bad = (0..values.len()).any(|i| {
                    let speed = (values[i] - state.q_target[i]).abs() / period;
                    !(values[i] >= lower[i] && values[i] <= upper[i])
                        || speed > max_velocity[i] * (1.0 + 1e-9)
                });
                record.limit_violations += u64::from(bad);
                record.commands += 1;
                sim.write(command)?;
            }
        }
        sim.read(&mut state)?;
        cycle = (state.time / period).round() as u64;
        observe(&sim, cycle, &mut record);
    }
    record.reaction = strongest.name();
    record.reason = strongest.reason();
    record.stopped = sim.is_stopped();
    let in_contact = match &stack {
        Stack::Admittance(_) => true,
        Stack::Hybrid { stack, .. } => stack.hybrid().state() == ContactState::Contact,
    };
    record.resumed = !record.stopped && last_reaction == Reaction::Proceed && in_contact;
    Ok(record)
}
