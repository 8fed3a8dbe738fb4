//! Fault injection: a schedule of faults on the force/torque sensor, the loop's timing, the
//! commands and the encoders, the environment and the e-stop input, applied by an
//! [`Injector`] to a closed loop against the [`Simulator`]. Everything is counted in control
//! cycles (a fault starting at `t` acts from cycle `round(t / T)`), and random choices (noise,
//! jitter, random schedules) come from a seeded ChaCha8 RNG, so a schedule replays exactly.

use nalgebra::{Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use armkit::control::RobotState;

use crate::{SensorConfig, SimError, Simulator, Surface};

/// One fault.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Fault {
    /// The reading's sensor-x force is raised by `force` \[N\].
    Spike {
        /// Added force \[N\].
        force: f64,
    },
    /// The reading's sensor-z force is offset by `force` \[N\].
    Bias {
        /// Offset \[N\].
        force: f64,
    },
    /// The sensor-x force reads at the sensor's full scale.
    Saturation,
    /// The sensor-x force reads NaN.
    NotANumber,
    /// The sensor-x force reads +∞.
    Infinite,
    /// The sensor repeats its last sample (value and time).
    Stale,
    /// The sensor noise is `factor` times its standard deviation.
    Noise {
        /// Factor on the noise's standard deviation.
        factor: f64,
    },
    /// The loop computes for `factor` periods: the driver runs `factor − 1` cycles without a
    /// command.
    Late {
        /// Length of the cycle in periods.
        factor: u32,
    },
    /// Commands are lost on the way to the driver.
    Missed,
    /// Each cycle's computation takes a uniform random time in `[0.2, max_factor]·T`; one
    /// longer than a period misses the driver's tick.
    Jitter {
        /// Longest computation in periods.
        max_factor: f64,
    },
    /// The command of `joint` is `beyond` \[rad\] past its upper position limit.
    JointTarget {
        /// The joint.
        joint: usize,
        /// Distance beyond the limit \[rad\].
        beyond: f64,
    },
    /// The command moves `joint` at `factor` times its velocity limit.
    Velocity {
        /// The joint.
        joint: usize,
        /// Factor on the velocity limit.
        factor: f64,
    },
    /// The command of `joint` is NaN.
    CommandNan {
        /// The joint.
        joint: usize,
    },
    /// The measured position of `joint` is off by `jump` \[rad\].
    EncoderGlitch {
        /// The joint.
        joint: usize,
        /// Offset \[rad\].
        jump: f64,
    },
    /// The task's reference moves by `offset` \[m\] (world; hybrid position axes).
    TargetOffset {
        /// Offset, world \[m\].
        offset: [f64; 3],
    },
    /// Every surface disappears (the contact is lost) for good.
    ContactLoss,
    /// A wall appears `distance` \[m\] ahead of the tool along world +x, for good.
    Wall {
        /// Distance from the tool point \[m\].
        distance: f64,
    },
    /// The emergency-stop input is pressed.
    EStop,
}

/// A fault acting over a time window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FaultEvent {
    /// Start \[s\].
    pub start: f64,
    /// Duration \[s\] (at least one cycle acts).
    pub duration: f64,
    /// The fault.
    pub fault: Fault,
}

/// A schedule of faults and the seed of its random choices.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FaultSchedule {
    /// The faults.
    pub events: Vec<FaultEvent>,
    /// Seed of the noise and jitter.
    pub seed: u64,
}

impl FaultSchedule {
    /// One fault from `start` \[s\] for `duration` \[s\].
    pub fn single(fault: Fault, start: f64, duration: f64) -> Self {
        Self {
            events: vec![FaultEvent {
                start,
                duration,
                fault,
            }],
            seed: 1,
        }
    }

    /// `count` faults drawn by `seed`, each starting in `[0.05, horizon]` \[s\] and lasting 1 to
    /// 60 ms, of every kind except the environment changes (which end a task for good), on a
    /// `dof`-joint arm.
    pub fn random(seed: u64, count: usize, horizon: f64, dof: usize) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let events = (0..count)
            .map(|_| {
                let joint = rng.random_range(0..dof);
                let fault = match rng.random_range(0..16) {
                    0 => Fault::Spike {
                        force: rng.random_range(50.0..400.0),
                    },
                    1 => Fault::Bias {
                        force: rng.random_range(-30.0..30.0),
                    },
                    2 => Fault::Saturation,
                    3 => Fault::NotANumber,
                    4 => Fault::Infinite,
                    5 => Fault::Stale,
                    6 => Fault::Noise {
                        factor: rng.random_range(1.0..20.0),
                    },
                    7 => Fault::Late {
                        factor: rng.random_range(2..8),
                    },
                    8 => Fault::Missed,
                    9 => Fault::Jitter {
                        max_factor: rng.random_range(1.0..2.0),
                    },
                    10 => Fault::JointTarget {
                        joint,
                        beyond: rng.random_range(0.01..1.0),
                    },
                    11 => Fault::Velocity {
                        joint,
                        factor: rng.random_range(1.1..5.0),
                    },
                    12 => Fault::CommandNan { joint },
                    13 => Fault::EncoderGlitch {
                        joint,
                        jump: rng.random_range(-0.2..0.2),
                    },
                    14 => Fault::TargetOffset {
                        offset: [
                            rng.random_range(-1.0..1.0),
                            rng.random_range(-1.0..1.0),
                            0.0,
                        ],
                    },
                    _ => Fault::EStop,
                };
                FaultEvent {
                    start: rng.random_range(0.05..horizon),
                    duration: rng.random_range(0.001..0.06),
                    fault,
                }
            })
            .collect();
        Self {
            events,
            seed: rng.random(),
        }
    }
}

/// A change of the joint command between the controller and the monitor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum CommandCorruption {
    /// `joint`'s command beyond its upper limit by the amount \[rad\].
    Beyond {
        joint: usize,
        beyond: f64,
        upper: f64,
    },
    /// `joint` moves from the drives' target at `factor` times its velocity limit.
    Velocity { joint: usize, factor: f64 },
    /// `joint`'s command is NaN.
    Nan { joint: usize },
}

impl CommandCorruption {
    /// Applies the corruption to `command`, given the drives' target and velocity limits.
    pub(crate) fn apply(
        &self,
        q_target: &[f64],
        max_velocity: &[f64],
        period: f64,
        command: &mut [f64],
    ) {
        match *self {
            Self::Beyond {
                joint,
                beyond,
                upper,
            } => command[joint] = upper + beyond,
            Self::Velocity { joint, factor } => {
                command[joint] = q_target[joint] + factor * max_velocity[joint] * period
            }
            Self::Nan { joint } => command[joint] = f64::NAN,
        }
    }
}

/// Applies a [`FaultSchedule`] cycle by cycle.
#[derive(Clone, Debug)]
pub struct Injector {
    events: Vec<(u64, u64, Fault)>,
    rng: ChaCha8Rng,
    sensor: SensorConfig,
    sensor_range: [f64; 6],
    upper: Vec<f64>,
    held: Option<(Vector6<f64>, f64)>,
}

impl Injector {
    /// An injector of `schedule` for cycles of `period` \[s\], on a sensor with the noise of
    /// `sensor` and full scale `sensor_range` [N, N·m], an arm with upper position limits
    /// `upper` \[rad\].
    pub fn new(
        schedule: &FaultSchedule,
        period: f64,
        sensor: SensorConfig,
        sensor_range: [f64; 6],
        upper: Vec<f64>,
    ) -> Self {
        let events = schedule
            .events
            .iter()
            .map(|e| {
                let start = (e.start / period).round().max(0.0) as u64;
                let cycles = ((e.duration / period).round() as u64).max(1);
                (start, start + cycles, e.fault)
            })
            .collect();
        Self {
            events,
            rng: ChaCha8Rng::seed_from_u64(schedule.seed),
            sensor,
            sensor_range,
            upper,
            held: None,
        }
    }

    fn active(&self, cycle: u64) -> impl Iterator<Item = Fault> + '_ {
        self.events
            .iter()
            .filter(move |(a, b, _)| (*a..*b).contains(&cycle))
            .map(|e| e.2)
    }

    fn starts(&self, cycle: u64) -> impl Iterator<Item = Fault> + '_ {
        self.events
            .iter()
            .filter(move |e| e.0 == cycle)
            .map(|e| e.2)
    }

    fn gaussian(&mut self) -> f64 {
        let u1: f64 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Corrupts the sample of `cycle` that the driver just read into `state`.
    pub fn corrupt_sample(&mut self, cycle: u64, state: &mut RobotState) {
        let mut stale = false;
        for k in 0..self.events.len() {
            let (first, end, fault) = self.events[k];
            if !(first..end).contains(&cycle) {
                continue;
            }
            let w = &mut state.flange_wrench;
            match fault {
                Fault::Spike { force } => w[0] += force,
                Fault::Bias { force } => w[2] += force,
                Fault::Saturation => w[0] = self.sensor_range[0],
                Fault::NotANumber => w[0] = f64::NAN,
                Fault::Infinite => w[0] = f64::INFINITY,
                Fault::Stale => stale = true,
                Fault::Noise { factor } => {
                    let extra = (factor * factor - 1.0).max(0.0).sqrt();
                    for i in 0..6 {
                        let s = if i < 3 {
                            self.sensor.force_noise
                        } else {
                            self.sensor.torque_noise
                        };
                        state.flange_wrench[i] += extra * s * self.gaussian();
                    }
                }
                Fault::EncoderGlitch { joint, jump } => {
                    if let Some(q) = state.q.get_mut(joint) {
                        *q += jump;
                    }
                }
                Fault::EStop => state.estop = true,
                _ => {}
            }
        }
        match (stale, self.held) {
            (true, Some((w, t))) => {
                state.flange_wrench = w;
                state.wrench_time = t;
            }
            _ => self.held = Some((state.flange_wrench, state.wrench_time)),
        }
    }

    /// Periods the driver runs without a command after the computation of `cycle` (late
    /// cycles and jitter).
    pub fn stall(&mut self, cycle: u64) -> u32 {
        let mut stall = 0;
        for k in 0..self.events.len() {
            let (first, end, fault) = self.events[k];
            if !(first..end).contains(&cycle) {
                continue;
            }
            match fault {
                Fault::Late { factor } if cycle == first => {
                    stall = stall.max(factor.saturating_sub(1))
                }
                Fault::Jitter { max_factor } => {
                    let compute = self.rng.random_range(0.2..max_factor.max(0.2 + 1e-9));
                    if compute > 1.0 {
                        stall = stall.max(1);
                    }
                }
                _ => {}
            }
        }
        stall
    }

    /// Whether the command of `cycle` is lost on its way to the driver.
    pub fn command_lost(&self, cycle: u64) -> bool {
        self.active(cycle).any(|f| f == Fault::Missed)
    }

    /// The corruption of the command of `cycle`, if any.
    pub(crate) fn corruption(&self, cycle: u64) -> Option<CommandCorruption> {
        self.active(cycle).find_map(|f| match f {
            Fault::JointTarget { joint, beyond } => {
                self.upper
                    .get(joint)
                    .map(|&upper| CommandCorruption::Beyond {
                        joint,
                        beyond,
                        upper,
                    })
            }
            Fault::Velocity { joint, factor } => {
                Some(CommandCorruption::Velocity { joint, factor })
            }
            Fault::CommandNan { joint } => Some(CommandCorruption::Nan { joint }),
            _ => None,
        })
    }

    /// The offset of the task's reference in `cycle`, world \[m\].
    pub fn target_offset(&self, cycle: u64) -> Vector3<f64> {
        self.active(cycle)
            .map(|f| match f {
                Fault::TargetOffset { offset } => Vector3::from(offset),
                _ => Vector3::zeros(),
            })
            .sum()
    }

    /// Applies the environment changes that start in `cycle` to `sim`: surfaces removed (loss
    /// of contact) or a wall in front of the tool, with `wall` its stiffness and damping.
    pub fn change_environment(
        &self,
        cycle: u64,
        sim: &mut Simulator,
        wall: (f64, f64),
    ) -> Result<(), SimError> {
        for fault in self.starts(cycle) {
            match fault {
                Fault::ContactLoss => sim.surfaces_mut().clear(),
                Fault::Wall { distance } => {
                    let p = sim.world_t_tool()?.translation + Vector3::new(distance, 0.0, 0.0);
                    sim.surfaces_mut()
                        .push(Surface::plane(p, -Vector3::x(), wall.0, wall.1));
                }
                _ => {}
            }
        }
        Ok(())
    }
}
