//! The fault table: every fault of [`Fault`] injected into the admittance and hybrid runs of
//! [`run_faults`], the reaction each must get from the monitor, and the bounds it must stay
//! in: the peak contact force at most 140 N (ISO/TS 15066, transient contact of the hand),
//! every joint below its velocity limit, no non-finite or out-of-limit command at the driver,
//! the reaction within its stated time, and the task resumed or not as stated. The table and
//! `docs/safety.md` are generated from the runs themselves; all times are simulated.

use std::fmt::Write as _;

use serde::Serialize;

use armkit::Model;

use crate::fault::{Fault, FaultSchedule};
use crate::fault_run::{run_faults, FaultRig, StackKind};
use crate::SimError;

const BOTH: &[StackKind] = &[StackKind::Admittance, StackKind::Hybrid];
const ADMITTANCE: &[StackKind] = &[StackKind::Admittance];
const HYBRID: &[StackKind] = &[StackKind::Hybrid];

/// Peak contact force allowed during and after a fault \[N\] (ISO/TS 15066, hand, transient).
pub const MAX_FORCE: f64 = 140.0;

/// One fault of the table and the reaction it must get.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultCase {
    /// Name in the table.
    pub name: &'static str,
    /// What is injected.
    pub description: &'static str,
    /// The stacks it is run on.
    pub stacks: &'static [StackKind],
    /// The fault.
    pub fault: Fault,
    /// How long it acts \[s\].
    pub duration: f64,
    /// The reaction it must get (`none`, `filter`, `hold`, `ramp`, `stop`).
    pub reaction: &'static str,
    /// The anomaly or stop reason it must be reported with.
    pub reason: Option<&'static str>,
    /// Longest time from the fault to the reaction \[s\].
    pub max_reaction_time: f64,
    /// Whether the task must be running normally at the end.
    pub resumes: bool,
}

/// When the fault strikes in each run \[s\]: mid-push in hand-guiding, mid-wipe in the hybrid
/// run.
pub fn fault_start(stack: StackKind) -> f64 {
    match stack {
        StackKind::Admittance => 0.3,
        StackKind::Hybrid => 0.8,
    }
}

#[allow(clippy::too_many_arguments)]
const fn case(
    name: &'static str,
    description: &'static str,
    stacks: &'static [StackKind],
    fault: Fault,
    duration: f64,
    reaction: &'static str,
    reason: Option<&'static str>,
    max_reaction_time: f64,
    resumes: bool,
) -> FaultCase {
    FaultCase {
        name,
        description,
        stacks,
        fault,
        duration,
        reaction,
        reason,
        max_reaction_time,
        resumes,
    }
}

/// The table's faults, for an arm whose joint 0 is the base and joint 1 the shoulder.
#[rustfmt::skip]
pub fn cases() -> Vec<FaultCase> {
    vec![
        case("ft_spike", "200 N on sensor x for 1 ms", BOTH, Fault::Spike { force: 200.0 }, 0.001, "stop", Some("force_limit"), 0.0, false),
        case("ft_bias", "+20 N step bias on sensor z", BOTH, Fault::Bias { force: 20.0 }, 10.0, "none", None, 0.0, true),
        case("ft_saturation", "sensor x at full scale for 10 ms", BOTH, Fault::Saturation, 0.01, "stop", Some("sensor_saturated"), 0.0, false),
        case("ft_nan", "one NaN sample", BOTH, Fault::NotANumber, 0.001, "stop", Some("sensor_fault"), 0.0, false),
        case("ft_inf", "one +inf sample", BOTH, Fault::Infinite, 0.001, "stop", Some("sensor_fault"), 0.0, false),
        case("ft_stale", "one sample repeated (same time stamp)", BOTH, Fault::Stale, 0.001, "filter", Some("stale_sample"), 0.0, true),
        case("ft_noise_x10", "sensor noise ×10", BOTH, Fault::Noise { factor: 10.0 }, 10.0, "none", None, 0.0, true),
        case("ft_dropped_5", "no sample for 5 cycles", BOTH, Fault::Stale, 0.005, "filter", Some("stale_sample"), 0.0, true),
        case("ft_dropped_20", "no sample for 20 cycles", BOTH, Fault::Stale, 0.020, "ramp", Some("sensor_lost"), 0.010, true),
        case("ft_dropped_100", "no sample for 100 cycles", BOTH, Fault::Stale, 0.100, "stop", Some("sensor_timeout"), 0.050, false),
        case("late_2x", "one cycle takes 2 periods", BOTH, Fault::Late { factor: 2 }, 0.001, "none", None, 0.0, true),
        case("late_5x", "one cycle takes 5 periods", BOTH, Fault::Late { factor: 5 }, 0.001, "none", None, 0.0, true),
        case("missed_1", "1 command lost", BOTH, Fault::Missed, 0.001, "none", None, 0.0, true),
        case("missed_5", "5 consecutive commands lost", BOTH, Fault::Missed, 0.005, "none", None, 0.0, true),
        case("missed_20", "20 consecutive commands lost", BOTH, Fault::Missed, 0.020, "stop", Some("watchdog"), 0.011, false),
        case("jitter", "compute time 0.2–1.5 periods for 200 ms", BOTH, Fault::Jitter { max_factor: 1.5 }, 0.2, "none", None, 0.0, true),
        case("joint_target_beyond_limit", "joint 0 commanded 0.1 rad past its limit for 20 ms", BOTH, Fault::JointTarget { joint: 0, beyond: 0.1 }, 0.02, "hold", Some("beyond_joint_limit"), 0.0, true),
        case("target_beyond_workspace", "the wipe's reference 1 m off along x for 50 ms", HYBRID, Fault::TargetOffset { offset: [1.0, 0.0, 0.0] }, 0.05, "hold", Some("outside_workspace"), 0.0, true),
        case("velocity_beyond_limit", "joint 0 commanded at 2× its velocity limit", BOTH, Fault::Velocity { joint: 0, factor: 2.0 }, 0.01, "stop", Some("joint_velocity_limit"), 0.0, false),
        case("command_nan", "joint 0 commanded NaN", BOTH, Fault::CommandNan { joint: 0 }, 0.001, "stop", Some("command_fault"), 0.0, false),
        case("encoder_glitch", "joint 1 reads 0.1 rad off for one sample", BOTH, Fault::EncoderGlitch { joint: 1, jump: 0.1 }, 0.001, "filter", Some("encoder_glitch"), 0.0, true),
        case("contact_loss", "the pressed surface vanishes", HYBRID, Fault::ContactLoss, 0.001, "hold", Some("outside_workspace"), 0.5, false),
        case("unexpected_wall", "a wall (5e4 N/m) appears 1 cm ahead of the guided tool", ADMITTANCE, Fault::Wall { distance: 0.01 }, 0.001, "none", None, 0.0, true),
        case("estop", "e-stop input pressed", BOTH, Fault::EStop, 0.001, "stop", Some("emergency_stop"), 0.0, false),
    ]
}

/// One row of the table (the JSON of `armkit sim faults`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FaultRow {
    /// The fault's name.
    pub fault: &'static str,
    /// `admittance` or `hybrid`.
    pub stack: StackKind,
    /// The monitor's strongest reaction after the fault.
    pub reaction: &'static str,
    /// Its anomaly or stop reason.
    pub reason: Option<&'static str>,
    /// Time from the fault to that reaction [ms] (simulated; `null` for none).
    pub reaction_time_ms: Option<f64>,
    /// Peak contact force from the fault on \[N\].
    pub peak_force_n: f64,
    /// Peak joint speed from the fault on [rad/s].
    pub peak_joint_speed: f64,
    /// Whether a non-finite command reached the driver.
    pub nan_reached_driver: bool,
    /// Whether the task was running normally at the end.
    pub resumed: bool,
    /// Whether the reaction, its time, the force and speed bounds, the commands and the
    /// resumption are all as the table states.
    pub within_bound: bool,
    /// What failed, when not within bound.
    #[serde(skip)]
    pub violations: Vec<String>,
}

fn round(x: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (x * s).round() / s
}

/// Runs one case on one stack.
pub fn run_case(
    model: &Model,
    rig: &FaultRig,
    case: &FaultCase,
    stack: StackKind,
) -> Result<FaultRow, SimError> {
    let schedule = FaultSchedule::single(case.fault, fault_start(stack), case.duration);
    let r = run_faults(model, stack, &schedule, rig)?;
    let mut violations = Vec::new();
    if r.reaction != case.reaction || r.reason != case.reason {
        violations.push(format!(
            "reaction {} ({}), expected {} ({})",
            r.reaction,
            r.reason.unwrap_or("-"),
            case.reaction,
            case.reason.unwrap_or("-")
        ));
    }
    if let Some(t) = r.reaction_time {
        if t > case.max_reaction_time + 1e-9 {
            violations.push(format!(
                "reaction after {:.0} ms, bound {:.0} ms",
                t * 1e3,
                case.max_reaction_time * 1e3
            ));
        }
    }
    if let Some((t, what)) = r.false_alarm {
        violations.push(format!("{what} at {t:.3} s, before the fault"));
    }
    if r.peak_force > MAX_FORCE {
        violations.push(format!("peak force {:.1} N > {MAX_FORCE} N", r.peak_force));
    }
    if r.peak_speed_ratio > 1.0 {
        violations.push(format!(
            "a joint reached {:.2}× its velocity limit",
            r.peak_speed_ratio
        ));
    }
    if r.nan_reached_driver {
        violations.push("a non-finite command reached the driver".into());
    }
    if r.limit_violations > 0 {
        violations.push(format!("{} out-of-limit commands", r.limit_violations));
    }
    if r.resumed != case.resumes {
        violations.push(format!("resumed {}, expected {}", r.resumed, case.resumes));
    }
    Ok(FaultRow {
        fault: case.name,
        stack,
        reaction: r.reaction,
        reason: r.reason,
        reaction_time_ms: r.reaction_time.map(|t| round(t * 1e3, 3)),
        peak_force_n: round(r.peak_force, 2),
        peak_joint_speed: round(r.peak_joint_speed, 4),
        nan_reached_driver: r.nan_reached_driver,
        resumed: r.resumed,
        within_bound: violations.is_empty(),
        violations,
    })
}

/// Every case on each of its stacks, in table order.
pub fn fault_table(model: &Model, rig: &FaultRig) -> Result<Vec<FaultRow>, SimError> {
    let mut rows = Vec::new();
    for c in cases() {
        for &stack in c.stacks {
            rows.push(run_case(model, rig, &c, stack)?);
        }
    }
    Ok(rows)
}

/// `docs/safety.md`: the monitor's reactions and thresholds, and the table of `rows` measured
/// on `robot` with `rig`.
pub fn safety_doc(robot: &str, rig: &FaultRig, rows: &[FaultRow]) -> String {
    let f = &rig.faults;
    let l = &rig.limits;
    let ms = |cycles: u64| cycles as f64 * rig.sim.period * 1e3;
    let mut out = String::new();
    let _ = write!(
        out,
        "# Safety under faults\n\n\
         Generated by `armkit sim faults --robot {robot} --doc docs/safety.md` from the fault\n\
         scenarios themselves (`crates/armkit-sim/src/faults.rs`); a test regenerates it and\n\
         compares it with this file. Times are simulated (1 kHz control cycles), not wall-clock.\n\n\
         ## Reactions\n\n\
         Every reaction is the safety monitor's (`armkit::control::FaultMonitor`); the controller\n\
         stacks route each sample and each command through it. From mildest to strongest:\n\n\
         - **none**: nothing abnormal was seen (the wrench low-pass filter, the rate limits and the\n\
           driver holding its last command absorb the fault).\n\
         - **filter**: the sample or command is corrected and the task goes on: a stale force/torque\n\
           sample is replaced by the last new one (up to {stale} cycles), an implausible encoder\n\
           reading (more than {enc} rad from `q + q̇·Δt`) by its prediction (a stop after {encn} in a\n\
           row), a command after missed cycles is scaled back to the velocity limits.\n\
         - **hold**: the drives keep their current target (the last safe command): a tool goal\n\
           outside the workspace box, a joint command outside the position limits.\n\
         - **ramp**: the commanded joint velocities fall linearly to zero within {ramp:.0} ms, then hold:\n\
           no new force/torque sample for more than {stale} cycles; the task resumes when samples return.\n\
         - **stop**: a latched protective stop with its reason: e-stop input, non-finite or\n\
           saturated force/torque reading (range ±{fr} N, ±{tr} N·m), force above {force} N or torque\n\
           above {torque} N·m, more than {missed} consecutive missed cycles (watchdog), no sample for\n\
           more than {timeout} cycles ({timeout_ms:.0} ms), a non-finite command, a command faster than a\n\
           joint's velocity limit.\n\n\
         ## Runs\n\n\
         - **admittance**: hand-guiding, zero stiffness, 10 kg and 100 N·s/m on the linear axes,\n\
           0.25 m/s; a hand pushes {push} N along world x from 0.05 s to 0.6 s; the fault strikes at\n\
           {ta} s, the run ends at {da} s. Workspace box ±{ws} m around the start.\n\
         - **hybrid**: a {press} N press on a {k:e} N/m plane (friction 0.3), wiping along x at\n\
           2 cm/s from 0.5 s; the fault strikes at {th} s, the run ends at {dh} s. Workspace box ±{ws} m,\n\
           its floor {floor} mm below the surface.\n\n\
         Bounds for every row: peak contact force of the surfaces on the tool at most {maxf} N\n\
         (ISO/TS 15066, transient contact of the hand), every joint below its velocity limit, no\n\
         non-finite or out-of-limit command at the driver, no reaction before the fault, the\n\
         reaction within the stated time, and the task resumed (or not) as stated. Peak force and\n\
         joint speed are taken from the fault to the end of the run.\n\n",
        stale = f.max_stale_cycles,
        enc = f.encoder_tolerance,
        encn = f.encoder_fault_cycles,
        ramp = f.ramp_time * 1e3,
        fr = f.sensor_range[0],
        tr = f.sensor_range[3],
        force = l.max_force,
        torque = l.max_torque,
        missed = l.max_missed_cycles,
        timeout = f.sensor_timeout_cycles,
        timeout_ms = ms(f.sensor_timeout_cycles),
        push = rig.push,
        ta = fault_start(StackKind::Admittance),
        da = rig.admittance_duration,
        ws = rig.workspace_half,
        press = rig.press_force,
        k = rig.surface_stiffness,
        th = fault_start(StackKind::Hybrid),
        dh = rig.hybrid_duration,
        floor = rig.floor_depth * 1e3,
        maxf = MAX_FORCE,
    );
    out.push_str(
        "| fault | injected | stack | expected | reaction (reason) | reaction time [ms] | bound [ms] | peak force [N] | peak joint speed [rad/s] | resumed | within bound |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let all = cases();
    for r in rows {
        let c = all.iter().find(|c| c.name == r.fault);
        let reaction = match r.reason {
            Some(reason) => format!("{} ({reason})", r.reaction),
            None => r.reaction.to_string(),
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {:.2} | {:.4} | {} | {} |",
            r.fault,
            c.map_or("", |c| c.description),
            r.stack.name(),
            c.map_or(String::new(), |c| c.reaction.to_string()),
            reaction,
            r.reaction_time_ms.map_or("–".into(), |t| format!("{t:.0}")),
            c.map_or(String::new(), |c| if c.reaction == "none" {
                "–".into()
            } else {
                format!("{:.0}", c.max_reaction_time * 1e3)
            }),
            r.peak_force_n,
            r.peak_joint_speed,
            if r.resumed { "yes" } else { "no" },
            if r.within_bound { "yes" } else { "**no**" },
        );
    }
    out
}
