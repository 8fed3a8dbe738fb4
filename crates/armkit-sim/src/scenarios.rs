//! Closed-loop scenarios in the simulator, with the metrics the acceptance checks and the CLI
//! report: an admittance force step against the ideal mass–damper–spring response, hand
//! guiding, hybrid force/position wiping of a plane, and joint trajectory tracking with a
//! computed-torque controller.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Vector3, Vector6};
use serde::Serialize;

use armkit::control::{
    AdmittanceParams, CommandMode, ContactState, Driver, HybridParams, HybridTarget, JointCommand,
    RobotState, Selection, StopReason, WrenchConfig,
};
use armkit::dynamics::rnea;
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::spatial::Se3;
use armkit::trajectory::{JointSample, Trajectory};
use armkit::{Data, Model};

use crate::response::{ideal_displacement, ideal_velocity_zero_stiffness, metrics, StepMetrics};
use crate::{
    AdmittanceStack, HybridStack, ScriptedForce, SimConfig, SimError, Simulator, StackConfig,
    Surface,
};

/// The UR5e-style start pose used by the scenarios: elbow up, tool pointing down \[rad\].
pub fn home_pose() -> Vec<f64> {
    vec![0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0]
}

/// The wrench settings matching the simulator's default tool (0.5 kg, 5 cm along flange z).
fn wrench_config(sim: &SimConfig) -> WrenchConfig {
    WrenchConfig {
        tool_mass: sim.tool.mass,
        tool_com: sim.tool.com,
        ..WrenchConfig::default()
    }
}

/// A step of the admittance experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct AdmittanceStepConfig {
    /// Virtual mass of the linear axes \[kg\].
    pub mass: f64,
    /// Damping of the linear axes [N·s/m].
    pub damping: f64,
    /// Stiffness of the linear axes [N/m] (0: free drift at `F/D`).
    pub stiffness: f64,
    /// World axis of the force (0, 1, 2 = x, y, z).
    pub axis: usize,
    /// Force step \[N\].
    pub force: f64,
    /// Time of the step \[s\].
    pub step_time: f64,
    /// Simulated time after the step \[s\].
    pub duration: f64,
    /// Simulator settings (start pose, sensor, seed).
    pub sim: SimConfig,
}

impl AdmittanceStepConfig {
    /// A 10 N step along world x at 0.1 s, observed for `duration` \[s\], from the home pose.
    pub fn new(mass: f64, damping: f64, stiffness: f64, duration: f64) -> Self {
        Self {
            mass,
            damping,
            stiffness,
            axis: 0,
            force: 10.0,
            step_time: 0.1,
            duration,
            sim: SimConfig::new(home_pose()),
        }
    }
}

/// One sample of a step response.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepSample {
    /// Time since the step \[s\].
    pub t: f64,
    /// Ideal displacement \[m\].
    pub ideal: f64,
    /// Admittance goal displacement \[m\].
    pub reference: f64,
    /// Measured tool displacement \[m\].
    pub measured: f64,
    /// Processed force along the axis \[N\].
    pub force: f64,
}

/// Result of [`admittance_step`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AdmittanceStepReport {
    /// Damping ratio `D / (2·√(M·K))` (infinite for `K = 0`).
    pub damping_ratio: f64,
    /// Metrics of the closed-form response (of the velocity for `K = 0`).
    pub ideal: StepMetrics,
    /// Metrics of the measured tool displacement (of its velocity for `K = 0`).
    pub measured: StepMetrics,
    /// `|overshoot_measured − overshoot_ideal|`, as a fraction of the final value.
    pub overshoot_error: f64,
    /// Relative settling-time error.
    pub settling_time_error: f64,
    /// Relative final-value error (against `F/K`, or `F/D` for `K = 0`).
    pub final_value_error: f64,
    /// Largest distance of the measured from the ideal displacement \[m\].
    pub max_deviation: f64,
    /// Wall-clock time per simulated second \[s\].
    pub wall_per_sim_second: f64,
    /// The response, one sample per cycle.
    #[serde(skip)]
    pub trace: Vec<StepSample>,
}

/// Runs the admittance step experiment: a scripted force step on the tool in free space, the
/// admittance stack in closed loop, and the measured tool displacement against the ideal
/// response of `M`, `D`, `K`.
pub fn admittance_step(
    model: &Model,
    config: &AdmittanceStepConfig,
) -> Result<AdmittanceStepReport, SimError> {
    let start = std::time::Instant::now();
    if config.axis > 2 {
        return Err(SimError::InvalidConfig {
            name: "axis",
            value: config.axis as f64,
            reason: "must be 0, 1 or 2",
        });
    }
    let (m, d, k, f) = (config.mass, config.damping, config.stiffness, config.force);
    let mut force = Vector3::zeros();
    force[config.axis] = f;
    let mut sim_config = config.sim.clone();
    sim_config
        .pushes
        .push(ScriptedForce::step(config.step_time, force));
    let mut sim = Simulator::new(model, sim_config.clone())?;
    let rot_k: f64 = 20.0;
    let rot_m = 0.05;
    let rot_d = 2.0 * (rot_m * rot_k).sqrt();
    let params = AdmittanceParams::new(
        [m, m, m, rot_m, rot_m, rot_m],
        [d, d, d, rot_d, rot_d, rot_d],
        [k, k, k, rot_k, rot_k, rot_k],
    );
    let mut stack =
        AdmittanceStack::new(model, params, StackConfig::new(wrench_config(&sim_config)))?;
    let mut state = RobotState::new(model.nv());
    sim.read(&mut state)?;
    stack.start(&state)?;
    let p0 = sim.world_t_tool()?.translation[config.axis];
    let steps = ((config.step_time + config.duration) / sim.period()).round() as usize;
    let mut trace = Vec::with_capacity(steps);
    for _ in 0..steps {
        if let Some(stop) = stack.step(&state, sim.deadline_misses())? {
            return Err(SimError::InvalidConfig {
                name: "protective stop during the step",
                value: state.time,
                reason: stop_text(stop),
            });
        }
        sim.write(stack.command())?;
        sim.read(&mut state)?;
        let t = state.time - config.step_time;
        if t >= 0.0 {
            trace.push(StepSample {
                t,
                ideal: ideal_displacement(m, d, k, f, t),
                reference: stack.admittance().displacement()[config.axis],
                measured: sim.world_t_tool()?.translation[config.axis] - p0,
                force: f,
            });
        }
    }
    let max_deviation = trace
        .iter()
        .map(|s| (s.measured - s.ideal).abs())
        .fold(0.0, f64::max);
    let (ideal, measured, target) = if k > 0.0 {
        let target = f / k;
        let ideal: Vec<(f64, f64)> = trace.iter().map(|s| (s.t, s.ideal)).collect();
        let meas: Vec<(f64, f64)> = trace.iter().map(|s| (s.t, s.measured)).collect();
        (metrics(&ideal, target), metrics(&meas, target), target)
    } else {
        // Zero stiffness: compare velocities (central differences over ±10 ms).
        let target = f / d;
        let w = 10;
        let dt = sim.period();
        let mut ideal = Vec::new();
        let mut meas = Vec::new();
        for i in w..trace.len().saturating_sub(w) {
            let t = trace[i].t;
            ideal.push((t, ideal_velocity_zero_stiffness(m, d, f, t)));
            meas.push((
                t,
                (trace[i + w].measured - trace[i - w].measured) / (2.0 * w as f64 * dt),
            ));
        }
        (metrics(&ideal, target), metrics(&meas, target), target)
    };
    let sim_seconds = config.step_time + config.duration;
    Ok(AdmittanceStepReport {
        damping_ratio: if k > 0.0 {
            d / (2.0 * (m * k).sqrt())
        } else {
            f64::INFINITY
        },
        overshoot_error: (measured.overshoot - ideal.overshoot).abs(),
        settling_time_error: if ideal.settling_time > 0.0 {
            (measured.settling_time - ideal.settling_time).abs() / ideal.settling_time
        } else {
            0.0
        },
        final_value_error: (measured.final_value - target).abs() / target.abs(),
        ideal,
        measured,
        max_deviation,
        wall_per_sim_second: start.elapsed().as_secs_f64() / sim_seconds,
        trace,
    })
}

fn stop_text(stop: StopReason) -> &'static str {
    match stop {
        StopReason::ForceLimit { .. } => "force limit",
        StopReason::TorqueLimit { .. } => "torque limit",
        StopReason::Watchdog { .. } => "watchdog",
        _ => "sensor fault",
    }
}

/// Result of [`handguide`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HandguideReport {
    /// Final tool displacement, world \[m\].
    pub displacement: [f64; 3],
    /// Final displacement of the ideal mass–damper driven by the same force \[m\].
    pub ideal_displacement: [f64; 3],
    /// Largest distance between measured and ideal tool positions \[m\].
    pub max_deviation: f64,
    /// Peak tool speed [m/s].
    pub peak_speed: f64,
    /// One sample per period.
    #[serde(skip)]
    pub trace: Vec<HandguideSample>,
}

/// One period of [`handguide`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandguideSample {
    /// Time \[s\].
    pub t: f64,
    /// Tool displacement since the start, world \[m\].
    pub displacement: [f64; 3],
    /// Displacement of the ideal mass–damper \[m\].
    pub ideal: [f64; 3],
    /// Force of the hand on the tool, world \[N\].
    pub force: [f64; 3],
}

impl HandguideSample {
    /// `[t, x, y, z, ideal x, ideal y, ideal z, fx, fy, fz]`.
    pub fn row(&self) -> [f64; 10] {
        let ([x, y, z], [ix, iy, iz], [fx, fy, fz]) = (self.displacement, self.ideal, self.force);
        [self.t, x, y, z, ix, iy, iz, fx, fy, fz]
    }
}

/// Hand guiding: zero stiffness, a hand pushes the tool along x, then y, then lets go; the
/// tool should glide like the mass `mass` \[kg\] with damping `damping` [N·s/m].
pub fn handguide(
    model: &Model,
    mass: f64,
    damping: f64,
    duration: f64,
    sim: SimConfig,
) -> Result<HandguideReport, SimError> {
    let mut sim_config = sim;
    let push = |start: f64, f: Vector3<f64>| ScriptedForce {
        start,
        duration: 0.8,
        ramp: 0.2,
        force: f,
        torque: Vector3::zeros(),
    };
    sim_config.pushes = vec![
        push(0.2, Vector3::new(15.0, 0.0, 0.0)),
        push(1.2, Vector3::new(0.0, -10.0, 5.0)),
    ];
    let pushes = sim_config.pushes.clone();
    let mut simu = Simulator::new(model, sim_config.clone())?;
    let params = AdmittanceParams {
        selected: [true, true, true, false, false, false],
        max_linear_velocity: 0.25,
        ..AdmittanceParams::new([mass; 6], [damping; 6], [0.0; 6])
    };
    let mut stack =
        AdmittanceStack::new(model, params, StackConfig::new(wrench_config(&sim_config)))?;
    let mut state = RobotState::new(model.nv());
    simu.read(&mut state)?;
    stack.start(&state)?;
    let p0 = simu.world_t_tool()?.translation;
    let dt = simu.period();
    let steps = (duration / dt).round() as usize;
    // The ideal mass–damper, integrated exactly enough at 10 sub-steps per cycle.
    let (mut x, mut v) = (Vector3::<f64>::zeros(), Vector3::<f64>::zeros());
    let mut trace = Vec::with_capacity(steps);
    let (mut max_dev, mut peak_speed, mut last) = (0.0_f64, 0.0_f64, p0);
    for _ in 0..steps {
        if let Some(stop) = stack.step(&state, simu.deadline_misses())? {
            return Err(SimError::InvalidConfig {
                name: "protective stop while hand guiding",
                value: state.time,
                reason: stop_text(stop),
            });
        }
        simu.write(stack.command())?;
        let t0 = state.time;
        for i in 0..10 {
            let t = t0 + (i as f64 + 0.5) * dt / 10.0;
            let f: Vector3<f64> = pushes.iter().map(|p| p.force * p.scale(t)).sum();
            v += (f - v * damping) / mass * (dt / 10.0);
            x += v * (dt / 10.0);
        }
        simu.read(&mut state)?;
        let p = simu.world_t_tool()?.translation;
        let d = p - p0;
        max_dev = max_dev.max((d - x).norm());
        peak_speed = peak_speed.max((p - last).norm() / dt);
        last = p;
        let f = simu.external_wrench();
        trace.push(HandguideSample {
            t: state.time,
            displacement: [d.x, d.y, d.z],
            ideal: [x.x, x.y, x.z],
            force: [f[0], f[1], f[2]],
        });
    }
    let d = last - p0;
    Ok(HandguideReport {
        displacement: [d.x, d.y, d.z],
        ideal_displacement: [x.x, x.y, x.z],
        max_deviation: max_dev,
        peak_speed,
        trace,
    })
}

/// The path the position axes follow in the plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[non_exhaustive]
pub enum PathShape {
    /// Hold the contact point (press only).
    Hold,
    /// A straight line along world x.
    Line,
    /// A circle through the start point, counter-clockwise about world z.
    Circle,
}

/// The hybrid wiping experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct HybridWipeConfig {
    /// Target normal force \[N\].
    pub force: f64,
    /// Surface stiffness [N/m].
    pub surface_stiffness: f64,
    /// Surface damping [N·s/m].
    pub surface_damping: f64,
    /// Coulomb friction coefficient of the surface.
    pub friction: f64,
    /// The path.
    pub path: PathShape,
    /// Path length \[m\] (the circumference for a circle).
    pub length: f64,
    /// Path speed [m/s].
    pub speed: f64,
    /// Gap between the tool and the surface at the start \[m\].
    pub gap: f64,
    /// Time in contact before the path starts \[s\].
    pub settle: f64,
    /// Time after the end of the path \[s\].
    pub dwell: f64,
    /// Controller parameters (selection: world z).
    pub params: HybridParams,
    /// Simulator settings.
    pub sim: SimConfig,
}

impl HybridWipeConfig {
    /// Press `force` \[N\] on a plane of `stiffness` [N/m] (damping `2·√(k·1 kg)`, friction 0.3)
    /// while following a 10 cm `path` at 2 cm/s.
    pub fn new(force: f64, stiffness: f64, path: PathShape) -> Self {
        Self {
            force,
            surface_stiffness: stiffness,
            surface_damping: 2.0 * stiffness.sqrt(),
            friction: 0.3,
            path,
            length: 0.1,
            speed: 0.02,
            gap: 0.003,
            settle: 1.5,
            dwell: 0.2,
            params: HybridParams::new(Selection::new([false, false, true, false, false, false])),
            sim: SimConfig::new(home_pose()),
        }
    }
}

/// Result of [`hybrid_wipe`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HybridWipeReport {
    /// Surface stiffness [N/m].
    pub surface_stiffness: f64,
    /// Time contact was established \[s\].
    pub contact_time: f64,
    /// Start of the path (end of settling) \[s\].
    pub motion_start: f64,
    /// RMS of target − true normal force after settling \[N\].
    pub force_rms_error: f64,
    /// Largest |target − true normal force| after settling \[N\].
    pub force_max_error: f64,
    /// RMS of target − sensed normal force after settling \[N\].
    pub sensed_force_rms_error: f64,
    /// Mean true normal force after settling \[N\].
    pub force_mean: f64,
    /// RMS in-plane distance of the tool from the reference after settling \[m\].
    pub path_rms_error: f64,
    /// Largest in-plane distance of the tool from the reference after settling \[m\].
    pub path_max_error: f64,
    /// Peak-to-peak normal force over the last 0.5 s in contact \[N\] (a limit cycle shows here).
    pub force_peak_to_peak_end: f64,
    /// Losses of contact.
    pub contact_losses: u32,
    /// One sample per period.
    #[serde(skip)]
    pub trace: Vec<WipeSample>,
}

/// One period of [`hybrid_wipe`], task frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WipeSample {
    /// Time \[s\].
    pub t: f64,
    /// Reference position in the plane (x, y) \[m\].
    pub reference: [f64; 2],
    /// Tool position \[m\].
    pub tool: [f64; 3],
    /// True normal contact force \[N\].
    pub normal_force: f64,
    /// Sensed normal force \[N\].
    pub sensed_force: f64,
    /// Whether the controller is in contact (else approaching).
    pub in_contact: bool,
}

impl WipeSample {
    /// `[t, x_ref, y_ref, x, y, z, f_normal, f_sensed, state (0 approach, 1 contact)]`.
    pub fn row(&self) -> [f64; 9] {
        let ([xr, yr], [x, y, z]) = (self.reference, self.tool);
        let state = if self.in_contact { 1.0 } else { 0.0 };
        [
            self.t,
            xr,
            yr,
            x,
            y,
            z,
            self.normal_force,
            self.sensed_force,
            state,
        ]
    }

    /// In-plane distance of the tool from the reference \[m\].
    fn path_error(&self) -> f64 {
        ((self.tool[0] - self.reference[0]).powi(2) + (self.tool[1] - self.reference[1]).powi(2))
            .sqrt()
    }
}

/// Smooth arc length along the path at time `t` since its start: constant `speed` with 0.1 s
/// quadratic blends at both ends, ending at `length`.
fn arc_length(t: f64, length: f64, speed: f64) -> f64 {
    let tb = 0.1;
    let total = length / speed + tb;
    let a = speed / tb;
    if t <= 0.0 {
        0.0
    } else if t < tb {
        0.5 * a * t * t
    } else if t < total - tb {
        0.5 * a * tb * tb + speed * (t - tb)
    } else if t < total {
        let r = total - t;
        length - 0.5 * a * r * r
    } else {
        length
    }
}

/// Hybrid force/position control on a plane: approach, establish contact, settle, then follow
/// the path on the position axes (world x, y and the orientation) while pressing `force` along
/// world −z.
pub fn hybrid_wipe(model: &Model, config: &HybridWipeConfig) -> Result<HybridWipeReport, SimError> {
    let mut sim_config = config.sim.clone();
    // Place the plane `gap` below the tool point at the start.
    let mut probe = Simulator::new(model, sim_config.clone())?;
    let world_t_tool0 = probe.world_t_tool()?;
    let p0 = world_t_tool0.translation;
    let plane_z = p0.z - config.gap;
    let mut surface = Surface::plane(
        Vector3::new(0.0, 0.0, plane_z),
        Vector3::z(),
        config.surface_stiffness,
        config.surface_damping,
    );
    surface.friction = config.friction;
    sim_config.surfaces.push(surface);
    let mut sim = Simulator::new(model, sim_config.clone())?;
    let mut stack = HybridStack::new(
        model,
        config.params,
        StackConfig::new(wrench_config(&sim_config)),
    )?;
    let world_t_task = Se3::from_translation(p0.x, p0.y, plane_z);
    let task_t_tool0 = world_t_task.inv_mul(&world_t_tool0);
    let mut state = RobotState::new(model.nv());
    sim.read(&mut state)?;
    stack.start(&state, &world_t_task)?;
    let path_time = config.length / config.speed + 0.1;
    let mut target = HybridTarget {
        task_t_reference: task_t_tool0,
        wrench: Vector6::new(0.0, 0.0, -config.force, 0.0, 0.0, 0.0),
        wrench_rate: Vector6::zeros(),
    };
    let radius = config.length / std::f64::consts::TAU;
    let reference_at = |t: f64| -> Vector3<f64> {
        let s = arc_length(t, config.length, config.speed);
        match config.path {
            PathShape::Hold => Vector3::zeros(),
            PathShape::Line => Vector3::new(s, 0.0, 0.0),
            PathShape::Circle => {
                let th = s / radius;
                Vector3::new(radius * (th.cos() - 1.0), radius * th.sin(), 0.0)
            }
        }
    };
    let mut contact_time = None;
    let mut trace = Vec::new();
    let max_time = 3.0 + config.settle + path_time + config.dwell;
    let mut t_end = max_time;
    while state.time < t_end {
        let motion_t = contact_time.map_or(0.0, |tc: f64| state.time - tc - config.settle);
        let r = reference_at(motion_t);
        target.task_t_reference.translation =
            task_t_tool0.translation + Vector3::new(r.x, r.y, 0.0);
        if let Some(stop) = stack.step(&state, &target, sim.deadline_misses())? {
            return Err(SimError::InvalidConfig {
                name: "protective stop while wiping",
                value: state.time,
                reason: stop_text(stop),
            });
        }
        if contact_time.is_none() && stack.hybrid().state() == ContactState::Contact {
            contact_time = Some(state.time);
            t_end = state.time + config.settle + path_time + config.dwell;
        }
        sim.write(stack.command())?;
        sim.read(&mut state)?;
        let p = sim.world_t_tool()?.translation - world_t_task.translation;
        let sensed = stack.wrench_task()[2];
        trace.push(WipeSample {
            t: state.time,
            reference: [
                task_t_tool0.translation.x + r.x,
                task_t_tool0.translation.y + r.y,
            ],
            tool: [p.x, p.y, p.z],
            normal_force: sim.contact_force().z,
            sensed_force: sensed,
            in_contact: stack.hybrid().state() == ContactState::Contact,
        });
    }
    let contact_time = contact_time.ok_or(SimError::InvalidConfig {
        name: "gap",
        value: config.gap,
        reason: "no contact established within 3 s",
    })?;
    let motion_start = contact_time + config.settle;
    let after: Vec<&WipeSample> = trace.iter().filter(|r| r.t >= motion_start).collect();
    let n = after.len().max(1) as f64;
    let f = config.force;
    let rms = |g: &dyn Fn(&WipeSample) -> f64| {
        (after.iter().map(|r| g(r).powi(2)).sum::<f64>() / n).sqrt()
    };
    let force_rms_error = rms(&|r| f - r.normal_force);
    let sensed_force_rms_error = rms(&|r| f - r.sensed_force);
    let path_rms_error = rms(&WipeSample::path_error);
    let path_max_error = after.iter().map(|r| r.path_error()).fold(0.0, f64::max);
    let force_max_error = after
        .iter()
        .map(|r| (f - r.normal_force).abs())
        .fold(0.0, f64::max);
    let force_mean = after.iter().map(|r| r.normal_force).sum::<f64>() / n;
    let last_t = trace.last().map_or(0.0, |r| r.t);
    let (lo, hi) = trace
        .iter()
        .filter(|r| r.t >= last_t - 0.5)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(r.normal_force), b.max(r.normal_force))
        });
    Ok(HybridWipeReport {
        surface_stiffness: config.surface_stiffness,
        contact_time,
        motion_start,
        force_rms_error,
        force_max_error,
        sensed_force_rms_error,
        force_mean,
        path_rms_error,
        path_max_error,
        force_peak_to_peak_end: hi - lo,
        contact_losses: stack.hybrid().contact_losses(),
        trace,
    })
}

/// Result of [`track_trajectory`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrackReport {
    /// Duration of the trajectory \[s\].
    pub duration: f64,
    /// RMS joint tracking error over all joints and samples \[rad\].
    pub rms_error: f64,
    /// Largest joint tracking error \[rad\].
    pub max_error: f64,
    /// Largest tool position error \[m\].
    pub max_tool_error: f64,
    /// Wall-clock time per simulated second \[s\].
    pub wall_per_sim_second: f64,
    /// One sample per period.
    #[serde(skip)]
    pub trace: Vec<TrackSample>,
}

/// One period of [`track_trajectory`].
#[derive(Clone, Debug, PartialEq)]
pub struct TrackSample {
    /// Time \[s\].
    pub t: f64,
    /// Measured joint positions \[rad\].
    pub q: Vec<f64>,
    /// Tool position error \[m\].
    pub tool_error: f64,
}

/// Executes `trajectory` in the simulator (no contact) with a computed-torque controller at
/// the simulator's period: `τ = RNEA(q, q̇, q̈_d + K_p·e + K_d·ė) + τ_f(q̇)` (the plant's
/// joint friction compensated with the simulator's smoothing) with `K_p = ω²`,
/// `K_d = 2ω`, `ω` = `bandwidth` [rad/s], on the simulator's model (tool included), written
/// as torque commands; reports the tracking errors.
pub fn track_trajectory(
    model: &Model,
    trajectory: &dyn Trajectory,
    bandwidth: f64,
    sim: SimConfig,
) -> Result<TrackReport, SimError> {
    let start_wall = std::time::Instant::now();
    let n = model.nv();
    if trajectory.dof() != n {
        return Err(armkit::control::ControlError::DimensionMismatch {
            what: "trajectory",
            expected: n,
            actual: trajectory.dof(),
        }
        .into());
    }
    let mut sample = JointSample::new(n);
    let t0 = trajectory.start_time();
    trajectory
        .sample_into(t0, &mut sample)
        .map_err(|_| SimError::InvalidConfig {
            name: "trajectory",
            value: t0,
            reason: "cannot be sampled",
        })?;
    let mut sim_config = sim;
    sim_config.q0 = sample.position.clone();
    let mut simu = Simulator::new(model, sim_config)?;
    let plant = simu.plant().clone();
    let smoothing = simu.config().friction_smoothing;
    let mut data = Data::new(&plant);
    let tool = plant.frame_id(&simu.config().tool_frame)?;
    let mut ref_data = Data::new(&plant);
    let mut state = RobotState::new(n);
    let mut a = vec![0.0; n];
    let mut tau = vec![0.0; n];
    let (kp, kd) = (bandwidth * bandwidth, 2.0 * bandwidth);
    let dt = simu.period();
    let steps = (trajectory.duration() / dt).round() as usize + 1;
    let (mut sum, mut count, mut max_error, mut max_tool) = (0.0, 0usize, 0.0_f64, 0.0_f64);
    let mut trace = Vec::with_capacity(steps);
    simu.read(&mut state)?;
    for _ in 0..steps {
        let t = t0 + state.time;
        trajectory
            .sample_into(t, &mut sample)
            .map_err(|_| SimError::InvalidConfig {
                name: "trajectory",
                value: t,
                reason: "cannot be sampled",
            })?;
        for (i, ai) in a.iter_mut().enumerate() {
            let e = sample.position[i] - state.q[i];
            sum += e * e;
            count += 1;
            max_error = max_error.max(e.abs());
            *ai = sample.acceleration[i] + kp * e + kd * (sample.velocity[i] - state.dq[i]);
        }
        forward_kinematics(&plant, &mut ref_data, &sample.position)?;
        forward_kinematics(&plant, &mut data, &state.q)?;
        let err = frame_placement(&plant, &ref_data, tool).translation
            - frame_placement(&plant, &data, tool).translation;
        max_tool = max_tool.max(err.norm());
        trace.push(TrackSample {
            t: state.time,
            q: state.q.clone(),
            tool_error: err.norm(),
        });
        tau.copy_from_slice(rnea(&plant, &mut data, &state.q, &state.dq, &a)?.as_slice());
        for ((t, j), &v) in tau.iter_mut().zip(&plant.joints).zip(&state.dq) {
            *t += j.dynamics.smooth_friction_torque(v, smoothing);
        }
        simu.write(JointCommand {
            mode: CommandMode::Torque,
            values: &tau,
        })?;
        simu.read(&mut state)?;
    }
    Ok(TrackReport {
        duration: trajectory.duration(),
        rms_error: (sum / count.max(1) as f64).sqrt(),
        max_error,
        max_tool_error: max_tool,
        wall_per_sim_second: start_wall.elapsed().as_secs_f64() / (steps as f64 * dt),
        trace,
    })
}
