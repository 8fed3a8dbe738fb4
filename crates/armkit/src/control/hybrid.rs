//! Hybrid force/position control (Raibert & Craig 1981) for a position-controlled arm, in the
//! explicit form of Mason's task-frame formalism: a task frame and a diagonal selection matrix
//! `S` split the six task axes into force axes (`S_ii = 1`) and position axes (`S_ii = 0`).
//! Position axes take the Cartesian reference; force axes move at the velocity of a PI force
//! law with feed-forward,
//! `v = K_p·e + K_i·∫e dt + C_ff·dF_d/dt`, `e = F_d − F_applied`,
//! integrated into the goal. The goal combines both parts,
//! `x_goal = (I − S)·x_ref + S·x_force`, in task coordinates (position and rotation vector).
//! Since the arm is position-controlled, the force loop is an integrator through the contact:
//! its crossover is `K_p·k_contact`, so one gain serves a wide range of surface stiffness
//! (stable from soft to stiff, faster on stiff surfaces).
//!
//! Contact: force axes first approach at a fixed speed along the target force until the
//! applied force reaches `contact_force`; in contact, a force below `loss_force` for
//! `loss_cycles` cycles is a loss of contact, and the controller approaches again.

use nalgebra::{Matrix6, Vector3, Vector6};

use super::{check_finite, check_positive, ControlError};
use crate::spatial::{so3, Se3};

/// A diagonal 0/1 selection matrix: `true` marks a force-controlled task axis
/// `[x, y, z, rx, ry, rz]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Selection([bool; 6]);

impl Selection {
    /// From the force-axis flags.
    pub fn new(force_axes: [bool; 6]) -> Self {
        Self(force_axes)
    }

    /// From the diagonal of `S`; every entry must be exactly 0 or 1.
    pub fn from_diagonal(diagonal: [f64; 6]) -> Result<Self, ControlError> {
        let mut axes = [false; 6];
        for (i, &d) in diagonal.iter().enumerate() {
            axes[i] = match d {
                0.0 => false,
                1.0 => true,
                _ => {
                    return Err(ControlError::InvalidSelection {
                        row: i,
                        col: i,
                        value: d,
                    })
                }
            };
        }
        Ok(Self(axes))
    }

    /// From the full matrix `S`, which must be diagonal with 0/1 entries.
    pub fn from_matrix(s: &Matrix6<f64>) -> Result<Self, ControlError> {
        for row in 0..6 {
            for col in 0..6 {
                let value = s[(row, col)];
                if row != col && value != 0.0 {
                    return Err(ControlError::InvalidSelection { row, col, value });
                }
            }
        }
        Self::from_diagonal([
            s[(0, 0)],
            s[(1, 1)],
            s[(2, 2)],
            s[(3, 3)],
            s[(4, 4)],
            s[(5, 5)],
        ])
    }

    /// Whether task axis `i` is force-controlled.
    pub fn is_force(&self, i: usize) -> bool {
        self.0[i]
    }

    /// The force-axis flags.
    pub fn force_axes(&self) -> [bool; 6] {
        self.0
    }
}

/// Parameters of a [`HybridController`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HybridParams {
    /// Force axes of the task frame.
    pub selection: Selection,
    /// Proportional force gain `K_p` [m/(N·s)] (linear) and [rad/(N·m·s)] (angular); ≥ 0.
    pub force_gain: [f64; 6],
    /// Integral force gain `K_i` [m/(N·s²)] and [rad/(N·m·s²)]; ≥ 0.
    pub force_integral_gain: [f64; 6],
    /// Feed-forward compliance `C_ff` [m/N] and [rad/(N·m)]: velocity per rate of change of the
    /// target wrench (the expected compliance of the contact); ≥ 0.
    pub feedforward_compliance: [f64; 6],
    /// Approach speed along the linear force axes before contact [m/s].
    pub approach_speed: f64,
    /// Applied force along the target force at which contact counts as established \[N\].
    pub contact_force: f64,
    /// Applied force below which contact counts as lost \[N\].
    pub loss_force: f64,
    /// Consecutive cycles below `loss_force` that make a loss of contact.
    pub loss_cycles: u32,
    /// Maximum speed of the force axes [m/s] (linear) and [rad/s] (angular).
    pub max_force_axis_speed: [f64; 2],
}

impl HybridParams {
    /// Defaults for pressing along `selection`: `K_p` = 2.5e-4 m/(N·s) (crossover 25 rad/s on
    /// a 1e5 N/m contact, 2.5 rad/s on 1e4 N/m), `K_i = 0` (the loop through a position-
    /// controlled arm is already an integrator, so a constant target force has no steady-state
    /// error; an integral term helps against ramps, e.g. an inclined surface, at the cost of a
    /// slow tail), no feed-forward, approach at 1 cm/s, contact at
    /// 2 N, loss below 0.5 N for 20 cycles, force axes at most 5 cm/s and 0.5 rad/s.
    pub fn new(selection: Selection) -> Self {
        Self {
            selection,
            force_gain: [2.5e-4, 2.5e-4, 2.5e-4, 2.5e-3, 2.5e-3, 2.5e-3],
            force_integral_gain: [0.0; 6],
            feedforward_compliance: [0.0; 6],
            approach_speed: 0.01,
            contact_force: 2.0,
            loss_force: 0.5,
            loss_cycles: 20,
            max_force_axis_speed: [0.05, 0.5],
        }
    }

    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), ControlError> {
        for i in 0..6 {
            check_positive("force_gain", Some(i), self.force_gain[i], true)?;
            check_positive(
                "force_integral_gain",
                Some(i),
                self.force_integral_gain[i],
                true,
            )?;
            check_positive(
                "feedforward_compliance",
                Some(i),
                self.feedforward_compliance[i],
                true,
            )?;
        }
        check_positive("approach_speed", None, self.approach_speed, false)?;
        check_positive("contact_force", None, self.contact_force, false)?;
        check_positive("loss_force", None, self.loss_force, true)?;
        if self.loss_force >= self.contact_force {
            return Err(ControlError::InvalidParameter {
                name: "loss_force",
                axis: None,
                value: self.loss_force,
                reason: "must be below contact_force",
            });
        }
        check_positive(
            "max_force_axis_speed",
            Some(0),
            self.max_force_axis_speed[0],
            false,
        )?;
        check_positive(
            "max_force_axis_speed",
            Some(1),
            self.max_force_axis_speed[1],
            false,
        )?;
        Ok(())
    }
}

/// Contact phase of a [`HybridController`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ContactState {
    /// Moving along the target force until contact.
    Approach,
    /// In contact: force control on the force axes.
    Contact,
}

/// The reference of one cycle, in the task frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HybridTarget {
    /// Reference pose of the tool in the task frame (followed on the position axes) \[m\].
    pub task_t_reference: Se3,
    /// Target wrench the tool applies to the environment, task frame [N, N·m].
    pub wrench: Vector6<f64>,
    /// Rate of change of `wrench` [N/s, N·m/s] (feed-forward).
    pub wrench_rate: Vector6<f64>,
}

/// The hybrid force/position controller. Allocation-free after construction.
#[derive(Clone, Debug)]
pub struct HybridController {
    params: HybridParams,
    period: f64,
    world_t_task: Se3,
    state: ContactState,
    /// Goal in task coordinates `[p; θ]` [m, rad].
    coordinates: Vector6<f64>,
    integral: Vector6<f64>,
    force_error: Vector6<f64>,
    below: u32,
    contact_losses: u32,
    world_t_goal: Se3,
}

fn coordinates_of(t: &Se3) -> Vector6<f64> {
    let r = so3::log(&t.rotation);
    Vector6::new(
        t.translation.x,
        t.translation.y,
        t.translation.z,
        r.x,
        r.y,
        r.z,
    )
}

impl HybridController {
    /// A controller for cycles of `period` \[s\]; call [`HybridController::reset`] before the
    /// first step.
    pub fn new(params: HybridParams, period: f64) -> Result<Self, ControlError> {
        check_positive("period", None, period, false)?;
        params.validate()?;
        Ok(Self {
            params,
            period,
            world_t_task: Se3::identity(),
            state: ContactState::Approach,
            coordinates: Vector6::zeros(),
            integral: Vector6::zeros(),
            force_error: Vector6::zeros(),
            below: 0,
            contact_losses: 0,
            world_t_goal: Se3::identity(),
        })
    }

    /// Starts over in the approach phase with the task frame `world_t_task` and the goal at
    /// the tool pose `world_t_tool`.
    pub fn reset(&mut self, world_t_task: &Se3, world_t_tool: &Se3) -> Result<(), ControlError> {
        for (what, t) in [
            ("world_t_task", world_t_task),
            ("world_t_tool", world_t_tool),
        ] {
            check_finite(what, t.rotation.iter().chain(t.translation.iter()))?;
        }
        self.world_t_task = *world_t_task;
        self.coordinates = coordinates_of(&world_t_task.inv_mul(world_t_tool));
        self.world_t_goal = *world_t_tool;
        self.state = ContactState::Approach;
        self.integral.fill(0.0);
        self.force_error.fill(0.0);
        self.below = 0;
        self.contact_losses = 0;
        Ok(())
    }

    /// One cycle. `wrench` is the measured external wrench on the tool (the environment on
    /// the tool) at the tool point, in task axes [N, N·m]. Returns the goal pose of the tool.
    pub fn step(
        &mut self,
        target: &HybridTarget,
        wrench: &Vector6<f64>,
    ) -> Result<&Se3, ControlError> {
        check_finite("wrench", wrench.iter())?;
        check_finite("target wrench", target.wrench.iter())?;
        check_finite("target wrench rate", target.wrench_rate.iter())?;
        let t = &target.task_t_reference;
        check_finite(
            "task_t_reference",
            t.rotation.iter().chain(t.translation.iter()),
        )?;
        let p = &self.params;
        let h = self.period;
        let applied = -wrench;
        self.force_error = target.wrench - applied;
        // Applied force along the direction of the target force on the linear force axes.
        let mut target_lin = Vector3::zeros();
        let mut applied_lin = Vector3::zeros();
        for i in 0..3 {
            if p.selection.is_force(i) {
                target_lin[i] = target.wrench[i];
                applied_lin[i] = applied[i];
            }
        }
        let target_norm = target_lin.norm();
        let direction = if target_norm > 0.0 {
            target_lin / target_norm
        } else {
            Vector3::zeros()
        };
        let pressing = applied_lin.dot(&direction);
        match self.state {
            ContactState::Approach => {
                if target_norm == 0.0 || pressing >= p.contact_force {
                    self.state = ContactState::Contact;
                    self.below = 0;
                }
            }
            ContactState::Contact => {
                if target_norm > 0.0 && pressing < p.loss_force {
                    self.below += 1;
                    if self.below >= p.loss_cycles {
                        self.state = ContactState::Approach;
                        self.integral.fill(0.0);
                        self.contact_losses += 1;
                    }
                } else {
                    self.below = 0;
                }
            }
        }
        let reference = coordinates_of(t);
        for i in 0..6 {
            if !p.selection.is_force(i) {
                self.coordinates[i] = reference[i];
                continue;
            }
            let max = p.max_force_axis_speed[i / 3];
            let v = match self.state {
                ContactState::Approach if i < 3 => p.approach_speed * direction[i],
                _ => {
                    let e = self.force_error[i];
                    let v = p.force_gain[i] * e
                        + p.force_integral_gain[i] * self.integral[i]
                        + p.feedforward_compliance[i] * target.wrench_rate[i];
                    // Conditional integration (anti-windup): stop integrating while saturated.
                    if v.abs() < max {
                        self.integral[i] += e * h;
                    }
                    v
                }
            };
            self.coordinates[i] += v.clamp(-max, max) * h;
        }
        let c = &self.coordinates;
        let task_t_goal = Se3::new(
            so3::exp(&Vector3::new(c[3], c[4], c[5])),
            Vector3::new(c[0], c[1], c[2]),
        );
        self.world_t_goal = self.world_t_task * task_t_goal;
        Ok(&self.world_t_goal)
    }

    /// The contact phase.
    pub fn state(&self) -> ContactState {
        self.state
    }

    /// Target minus applied wrench of the last step, task frame [N, N·m].
    pub fn force_error(&self) -> &Vector6<f64> {
        &self.force_error
    }

    /// Losses of contact since the last reset.
    pub fn contact_losses(&self) -> u32 {
        self.contact_losses
    }

    /// The task frame, `world_t_task`.
    pub fn world_t_task(&self) -> &Se3 {
        &self.world_t_task
    }

    /// The goal pose of the tool, `world_t_goal`.
    pub fn world_t_goal(&self) -> &Se3 {
        &self.world_t_goal
    }

    /// The parameters.
    pub fn params(&self) -> &HybridParams {
        &self.params
    }
}
