//! The soak run: hand-guiding with random pushes and hybrid wipes, alternating in phases, for
//! a long stretch of simulated time, reporting what drifts or grows: the admittance goal
//! against the measured tool pose at rest, the kinetic energy at rest, the peak forces, the
//! hybrid force error, the controller step's wall-clock time (p50, p99, max) and the heap
//! allocations of the whole loop (simulator included).

use std::time::Instant;

use nalgebra::{Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use armkit::alloc_count::{allocations, allocations_during};
use armkit::control::{
    AdmittanceParams, ContactState, Driver, HybridParams, HybridTarget, RobotState, Selection,
    StopReason, WrenchConfig,
};
use armkit::dynamics::kinetic_energy;
use armkit::spatial::Se3;
use armkit::{Data, Model};

use crate::{
    AdmittanceStack, HybridStack, ScriptedForce, Shape, SimConfig, SimError, Simulator,
    StackConfig, Surface,
};

/// Settings of [`soak`].
#[derive(Clone, Debug, PartialEq)]
pub struct SoakConfig {
    /// Simulated time \[s\].
    pub duration: f64,
    /// Length of each phase (hand-guiding, then wiping, in turn) \[s\].
    pub phase: f64,
    /// Seed of the pushes.
    pub seed: u64,
    /// Simulator settings (start pose, sensor).
    pub sim: SimConfig,
}

impl SoakConfig {
    /// `duration` \[s\] in 10 s phases, seed 1.
    pub fn new(duration: f64, sim: SimConfig) -> Self {
        Self {
            duration,
            phase: 10.0,
            seed: 1,
            sim,
        }
    }
}

/// Wall-clock time of the controller step [ns].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StepTimes {
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
}

/// Result of [`soak`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SoakReport {
    /// Simulated time \[s\].
    pub simulated_s: f64,
    /// Wall-clock time \[s\].
    pub wall_s: f64,
    /// Simulated over wall-clock time.
    pub real_time_factor: f64,
    /// Control cycles.
    pub cycles: u64,
    /// Hand-guiding phases.
    pub admittance_phases: u32,
    /// Wiping phases.
    pub hybrid_phases: u32,
    /// Random pushes.
    pub pushes: u32,
    /// Largest distance of the admittance goal from the measured tool position at the end of
    /// a hand-guiding phase (1 s after the last push) \[m\].
    pub goal_pose_drift_m: f64,
    /// The same at the end of the last hand-guiding phase \[m\].
    pub final_goal_pose_drift_m: f64,
    /// Largest kinetic energy of the arm \[J\].
    pub kinetic_energy_peak_j: f64,
    /// Largest kinetic energy at the end of a phase (at rest) \[J\].
    pub rest_kinetic_energy_max_j: f64,
    /// Peak hand force \[N\].
    pub peak_push_force_n: f64,
    /// Peak contact force of the surface on the tool \[N\].
    pub peak_contact_force_n: f64,
    /// Peak compensated sensor force \[N\].
    pub peak_sensed_force_n: f64,
    /// RMS of target − true normal force while wiping (2 s after each contact) \[N\].
    pub hybrid_force_rms_error_n: f64,
    /// Cycles in which the monitor reacted (anything but proceed).
    pub monitor_reactions: u64,
    /// The protective stop that ended the run early, if any.
    pub stop: Option<String>,
    /// Controller step time [ns].
    pub step_ns: StepTimes,
    /// Heap allocations of the loop (simulator, controllers, pushes).
    pub allocations: u64,
    /// Whether allocations were counted (the counting allocator is the global allocator).
    pub allocations_counted: bool,
}

/// One nanosecond bins up to 200 µs; slower steps count in the last bin (and in `max`).
const BINS: usize = 200_000;

fn percentile(histogram: &[u32], total: u64, p: f64) -> f64 {
    let rank = ((total as f64 * p).ceil() as u64).max(1);
    let mut seen = 0;
    for (ns, &count) in histogram.iter().enumerate() {
        seen += u64::from(count);
        if seen >= rank {
            return ns as f64;
        }
    }
    (BINS - 1) as f64
}

fn far_plane() -> Shape {
    Shape::Plane {
        point: Vector3::new(0.0, 0.0, -100.0),
        normal: Vector3::z(),
    }
}

/// Runs the soak: phases of hand-guiding (random pushes of 5–20 N, 0.3–1.2 s, towards
/// random points within 5 cm of the start, the last second quiet) and of hybrid wiping (a
/// 10 N press on a 1e4 N/m plane placed 3 mm under the tool, ±3 cm along x at up to 3 cm/s,
/// the last second with no target force, then the plane removed), in turn.
pub fn soak(model: &Model, config: &SoakConfig) -> Result<SoakReport, SimError> {
    let mut sim_config = config.sim.clone();
    let k = 1e4;
    let mut plane = Surface::plane(Vector3::zeros(), Vector3::z(), k, 2.0 * k.sqrt());
    plane.shape = far_plane();
    plane.friction = 0.3;
    sim_config.surfaces = vec![plane];
    sim_config.pushes = vec![ScriptedForce {
        start: -1.0,
        duration: 0.0,
        ramp: 0.1,
        force: Vector3::zeros(),
        torque: Vector3::zeros(),
    }];
    let mut sim = Simulator::new(model, sim_config.clone())?;
    let wrench = WrenchConfig {
        tool_mass: sim_config.tool.mass,
        tool_com: sim_config.tool.com,
        ..WrenchConfig::default()
    };
    let params = AdmittanceParams {
        selected: [true, true, true, false, false, false],
        max_linear_velocity: 0.25,
        ..AdmittanceParams::new([10.0; 6], [100.0; 6], [0.0; 6])
    };
    let mut guide = AdmittanceStack::new(model, params, StackConfig::new(wrench))?;
    let mut wipe = HybridStack::new(
        model,
        HybridParams::new(Selection::new([false, false, true, false, false, false])),
        StackConfig::new(wrench),
    )?;
    let plant = sim.plant().clone();
    let mut data = Data::new(&plant);
    let mut state = RobotState::new(model.nv());
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut histogram = vec![0u32; BINS];
    let period = sim.period();
    let steps = (config.duration / period).round() as u64;
    let phase_cycles = ((config.phase / period).round() as u64).max(2000);
    let home = sim.world_t_tool()?.translation;
    let mut target = HybridTarget {
        task_t_reference: Se3::identity(),
        wrench: Vector6::zeros(),
        wrench_rate: Vector6::zeros(),
    };
    let mut task_t_tool0 = Se3::identity();
    let mut wipe_x = 0.0;
    let mut r = SoakReport {
        simulated_s: 0.0,
        wall_s: 0.0,
        real_time_factor: 0.0,
        cycles: 0,
        admittance_phases: 0,
        hybrid_phases: 0,
        pushes: 0,
        goal_pose_drift_m: 0.0,
        final_goal_pose_drift_m: 0.0,
        kinetic_energy_peak_j: 0.0,
        rest_kinetic_energy_max_j: 0.0,
        peak_push_force_n: 0.0,
        peak_contact_force_n: 0.0,
        peak_sensed_force_n: 0.0,
        hybrid_force_rms_error_n: 0.0,
        monitor_reactions: 0,
        stop: None,
        step_ns: StepTimes {
            p50: 0.0,
            p99: 0.0,
            max: 0.0,
        },
        allocations: 0,
        allocations_counted: allocations_during(|| drop(std::hint::black_box(Box::new(1u8)))) == 1,
    };
    let (mut force_sq, mut force_n, mut max_ns, mut contact_at) = (0.0, 0u64, 0u64, None);
    let mut stop: Option<StopReason> = None;
    sim.read(&mut state)?;
    let allocations_before = allocations();
    let wall = Instant::now();
    for cycle in 0..steps {
        let phase = cycle / phase_cycles;
        let in_phase = cycle % phase_cycles;
        let t_phase = in_phase as f64 * period;
        let hybrid = phase % 2 == 1;
        let quiet = in_phase + (1.0 / period) as u64 >= phase_cycles;
        if in_phase == 0 {
            if hybrid {
                let p = sim.world_t_tool()?.translation;
                sim.surfaces_mut()[0].shape = Shape::Plane {
                    point: Vector3::new(0.0, 0.0, p.z - 0.003),
                    normal: Vector3::z(),
                };
                let world_t_task = Se3::from_translation(p.x, p.y, p.z - 0.003);
                wipe.start_with_misses(&state, &world_t_task, sim.deadline_misses())?;
                task_t_tool0 = world_t_task.inv_mul(&sim.world_t_tool()?);
                target.task_t_reference = task_t_tool0;
                contact_at = None;
                wipe_x = 0.0;
                r.hybrid_phases += 1;
            } else {
                guide.start_with_misses(&state, sim.deadline_misses())?;
                r.admittance_phases += 1;
            }
        }
        if hybrid {
            target.wrench[2] = if quiet { 0.0 } else { -10.0 };
            if contact_at.is_none() && wipe.hybrid().state() == ContactState::Contact {
                contact_at = Some(t_phase);
            }
            if !quiet {
                wipe_x = contact_at.map_or(0.0, |tc| {
                    0.03 * (std::f64::consts::TAU * (t_phase - tc) / 6.0).sin()
                });
            }
            target.task_t_reference.translation = task_t_tool0.translation + Vector3::x() * wipe_x;
        } else {
            let push = &mut sim.pushes_mut()[0];
            let quiet_from = (phase * phase_cycles + phase_cycles) as f64 * period - 1.0;
            if !quiet && state.time >= push.start + push.duration + 0.2 {
                let goal = home
                    + Vector3::new(
                        rng.random_range(-0.05..0.05),
                        rng.random_range(-0.05..0.05),
                        rng.random_range(-0.05..0.05),
                    );
                let p = sim.world_t_tool()?.translation;
                let dir = (goal - p).try_normalize(1e-9).unwrap_or_else(Vector3::x);
                let (start, duration, force) = (
                    state.time + rng.random_range(0.0..0.5),
                    rng.random_range(0.3..1.2),
                    rng.random_range(5.0..20.0),
                );
                // Pushes end before the quiet second.
                if start + duration <= quiet_from {
                    let push = &mut sim.pushes_mut()[0];
                    push.start = start;
                    push.duration = duration;
                    push.force = dir * force;
                    r.pushes += 1;
                }
            }
        }
        let misses = sim.deadline_misses();
        let t0 = Instant::now();
        let outcome = if hybrid {
            wipe.step(&state, &target, misses)?
        } else {
            guide.step(&state, misses)?
        };
        let ns = t0.elapsed().as_nanos() as u64;
        histogram[(ns as usize).min(BINS - 1)] += 1;
        max_ns = max_ns.max(ns);
        let (reaction, command, sensed) = if hybrid {
            (wipe.reaction(), wipe.command(), *wipe.compensated_wrench())
        } else {
            (
                guide.reaction(),
                guide.command(),
                *guide.compensated_wrench(),
            )
        };
        r.monitor_reactions += u64::from(reaction.severity() > 0);
        r.peak_sensed_force_n = r.peak_sensed_force_n.max(sensed.fixed_rows::<3>(0).norm());
        if let Some(s) = outcome {
            stop = Some(s);
            break;
        }
        sim.write(command)?;
        sim.read(&mut state)?;
        let ke = kinetic_energy(&plant, &mut data, sim.q(), sim.v())?;
        r.kinetic_energy_peak_j = r.kinetic_energy_peak_j.max(ke);
        let push_force = sim.config().pushes[0].force * sim.config().pushes[0].scale(state.time);
        r.peak_push_force_n = r.peak_push_force_n.max(push_force.norm());
        let contact = *sim.contact_force();
        r.peak_contact_force_n = r.peak_contact_force_n.max(contact.norm());
        if hybrid && !quiet {
            if let Some(tc) = contact_at {
                if t_phase >= tc + 2.0 {
                    force_sq += (10.0 - contact.z).powi(2);
                    force_n += 1;
                }
            }
        }
        if in_phase + 1 == phase_cycles {
            r.rest_kinetic_energy_max_j = r.rest_kinetic_energy_max_j.max(ke);
            if hybrid {
                sim.surfaces_mut()[0].shape = far_plane();
            } else {
                let p = sim.world_t_tool()?.translation;
                let drift = (guide.admittance().world_t_goal().translation - p).norm();
                r.goal_pose_drift_m = r.goal_pose_drift_m.max(drift);
                r.final_goal_pose_drift_m = drift;
            }
        }
        r.cycles += 1;
    }
    r.wall_s = wall.elapsed().as_secs_f64();
    r.allocations = (allocations() - allocations_before) as u64;
    r.simulated_s = r.cycles as f64 * period;
    r.real_time_factor = r.simulated_s / r.wall_s.max(1e-12);
    r.hybrid_force_rms_error_n = (force_sq / force_n.max(1) as f64).sqrt();
    let total = r.cycles + u64::from(stop.is_some());
    r.step_ns = StepTimes {
        p50: percentile(&histogram, total, 0.5),
        p99: percentile(&histogram, total, 0.99),
        max: max_ns as f64,
    };
    r.stop = stop.map(|s| format!("{}: {s}", s.name()));
    Ok(r)
}
