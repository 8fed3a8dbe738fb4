//! Admittance control: the tool behaves as a mass–damper–spring driven by the measured wrench,
//! `F = M·ẍ + D·ẋ + K·x`, with `M`, `D`, `K` diagonal 6 × 6 and `x` the displacement of the
//! goal pose from its equilibrium (position [m] and rotation vector [rad], linear first).
//!
//! Each cycle the second-order system of every selected axis is advanced by the exact
//! zero-order-hold discretisation over the period `T` (the wrench held constant over the
//! cycle), `[x; ẋ]ₖ₊₁ = Φ·[x; ẋ]ₖ + Γ·Fₖ` with `Φ = e^{A·T}`, `Γ = ∫₀ᵀ e^{A·s}·B ds`,
//! `A = [[0, 1], [−K/M, −D/M]]`, `B = [0; 1/M]`, computed once per parameter set (see e.g.
//! Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, §4.3). It reproduces the
//! continuous response at the sample instants for any `M > 0`, `D ≥ 0`, `K ≥ 0` and any
//! period, so it is stable wherever the continuous system is (unlike explicit Euler, which
//! goes unstable once `T·√(K/M)` or `T·D/M` is large).
//!
//! The goal pose follows the seed's update: `P_goal = P_current + Δ`, where `Δ` is this cycle's
//! increment of `x` and `P_current` is the previous goal (measured poses lag the command).
//! Rotations compose by the rotation-vector increment: `R ← exp(Δθ)·R` in base axes, or
//! `R ← R·exp(Δθ)` in tool axes. Velocity and acceleration limits clamp the state (norms of the
//! linear and angular parts); a workspace box clamps the goal position in the base frame.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3, Vector6};

use super::{check_finite, check_positive, ControlError, ControlFrame};
use crate::spatial::{so3, Se3};

/// Parameters of an [`AdmittanceController`]. Axes are `[x, y, z, rx, ry, rz]` of the control
/// frame.
#[derive(Clone, Debug, PartialEq)]
pub struct AdmittanceParams {
    /// Virtual mass \[kg\] (linear axes) and rotational inertia [kg·m²] (angular axes); > 0.
    pub mass: [f64; 6],
    /// Damping [N·s/m] and [N·m·s/rad]; ≥ 0.
    pub damping: [f64; 6],
    /// Stiffness [N/m] and [N·m/rad]; ≥ 0 (0: the tool drifts at `F/D`).
    pub stiffness: [f64; 6],
    /// Which axes are compliant; the others hold the equilibrium pose.
    pub selected: [bool; 6],
    /// Frame of the wrench and of the displacement.
    pub frame: ControlFrame,
    /// Maximum speed of the tool point [m/s].
    pub max_linear_velocity: f64,
    /// Maximum angular speed [rad/s].
    pub max_angular_velocity: f64,
    /// Maximum linear acceleration [m/s²].
    pub max_linear_acceleration: f64,
    /// Maximum angular acceleration [rad/s²].
    pub max_angular_acceleration: f64,
    /// Workspace box `(min, max)` of the goal position in the base frame \[m\].
    pub workspace: Option<(Vector3<f64>, Vector3<f64>)>,
}

impl AdmittanceParams {
    /// All axes selected, base frame, no limits.
    pub fn new(mass: [f64; 6], damping: [f64; 6], stiffness: [f64; 6]) -> Self {
        Self {
            mass,
            damping,
            stiffness,
            selected: [true; 6],
            frame: ControlFrame::Base,
            max_linear_velocity: f64::INFINITY,
            max_angular_velocity: f64::INFINITY,
            max_linear_acceleration: f64::INFINITY,
            max_angular_acceleration: f64::INFINITY,
            workspace: None,
        }
    }

    /// Damping from damping ratios `ζ`: `D = 2·ζ·√(M·K)`. Axes with `K = 0` need another
    /// damping and fail here.
    pub fn with_damping_ratio(
        mass: [f64; 6],
        stiffness: [f64; 6],
        ratio: [f64; 6],
    ) -> Result<Self, ControlError> {
        let mut damping = [0.0; 6];
        for i in 0..6 {
            check_positive("mass", Some(i), mass[i], false)?;
            check_positive("stiffness", Some(i), stiffness[i], false)?;
            check_positive("damping_ratio", Some(i), ratio[i], true)?;
            damping[i] = 2.0 * ratio[i] * (mass[i] * stiffness[i]).sqrt();
        }
        Ok(Self::new(mass, damping, stiffness))
    }

    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), ControlError> {
        for i in 0..6 {
            check_positive("mass", Some(i), self.mass[i], false)?;
            check_positive("damping", Some(i), self.damping[i], true)?;
            check_positive("stiffness", Some(i), self.stiffness[i], true)?;
        }
        for (name, v) in [
            ("max_linear_velocity", self.max_linear_velocity),
            ("max_angular_velocity", self.max_angular_velocity),
            ("max_linear_acceleration", self.max_linear_acceleration),
            ("max_angular_acceleration", self.max_angular_acceleration),
        ] {
            if v.is_nan() || v <= 0.0 {
                return Err(ControlError::InvalidParameter {
                    name,
                    axis: None,
                    value: v,
                    reason: "must be positive (infinity: no limit)",
                });
            }
        }
        if let Some((lo, hi)) = &self.workspace {
            check_finite("workspace", lo.iter().chain(hi.iter()))?;
            for i in 0..3 {
                if lo[i] > hi[i] {
                    return Err(ControlError::InvalidParameter {
                        name: "workspace",
                        axis: Some(i),
                        value: lo[i],
                        reason: "lower bound above upper bound",
                    });
                }
            }
        }
        Ok(())
    }
}

/// The admittance controller. Allocation-free after [`AdmittanceController::new`].
#[derive(Clone, Debug)]
pub struct AdmittanceController {
    params: AdmittanceParams,
    period: f64,
    phi: [Matrix2<f64>; 6],
    gamma: [Vector2<f64>; 6],
    displacement: Vector6<f64>,
    velocity: Vector6<f64>,
    acceleration: Vector6<f64>,
    world_t_goal: Se3,
}

/// Exact zero-order-hold discretisation of `m·ẍ + d·ẋ + k·x = f` over `period`.
fn discretise(m: f64, d: f64, k: f64, period: f64) -> (Matrix2<f64>, Vector2<f64>) {
    #[rustfmt::skip]
    let augmented = Matrix3::new(
        0.0, 1.0, 0.0,
        -k / m, -d / m, 1.0 / m,
        0.0, 0.0, 0.0,
    ) * period;
    let e = augmented.exp();
    (
        e.fixed_view::<2, 2>(0, 0).into_owned(),
        e.fixed_view::<2, 1>(0, 2).into_owned(),
    )
}

/// Scales the 3-vector `v` down to norm `max`, returning whether it did.
fn clamp_norm(v: &mut Vector3<f64>, max: f64) -> bool {
    let n = v.norm();
    if n > max {
        *v *= max / n;
        true
    } else {
        false
    }
}

impl AdmittanceController {
    /// A controller for cycles of `period` \[s\], at rest at the identity pose; call
    /// [`AdmittanceController::reset`] with the tool pose before the first step.
    pub fn new(params: AdmittanceParams, period: f64) -> Result<Self, ControlError> {
        check_positive("period", None, period, false)?;
        params.validate()?;
        let mut phi = [Matrix2::identity(); 6];
        let mut gamma = [Vector2::zeros(); 6];
        for i in 0..6 {
            (phi[i], gamma[i]) = discretise(
                params.mass[i],
                params.damping[i],
                params.stiffness[i],
                period,
            );
            check_finite(
                "discretised admittance",
                phi[i].iter().chain(gamma[i].iter()),
            )?;
        }
        Ok(Self {
            params,
            period,
            phi,
            gamma,
            displacement: Vector6::zeros(),
            velocity: Vector6::zeros(),
            acceleration: Vector6::zeros(),
            world_t_goal: Se3::identity(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &AdmittanceParams {
        &self.params
    }

    /// The cycle period \[s\].
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Puts the controller at rest with the equilibrium and the goal at `world_t_tool`.
    pub fn reset(&mut self, world_t_tool: &Se3) -> Result<(), ControlError> {
        check_finite(
            "world_t_tool",
            world_t_tool
                .rotation
                .iter()
                .chain(world_t_tool.translation.iter()),
        )?;
        self.world_t_goal = *world_t_tool;
        self.displacement.fill(0.0);
        self.velocity.fill(0.0);
        self.acceleration.fill(0.0);
        Ok(())
    }

    /// One cycle: advances the mass–damper–spring with `wrench` (the external wrench on the
    /// tool in the control frame, at the tool point [N, N·m]) and returns the new goal pose of
    /// the tool, `world_t_goal`.
    pub fn step(&mut self, wrench: &Vector6<f64>) -> Result<&Se3, ControlError> {
        check_finite("wrench", wrench.iter())?;
        let x_old = self.displacement;
        let v_old = self.velocity;
        let mut x = Vector6::zeros();
        let mut v = Vector6::zeros();
        for i in 0..6 {
            if self.params.selected[i] {
                let s = self.phi[i] * Vector2::new(x_old[i], v_old[i]) + self.gamma[i] * wrench[i];
                x[i] = s[0];
                v[i] = s[1];
            }
        }
        // Acceleration and velocity limits: clamp the mean acceleration over the cycle, then the
        // velocity, and integrate the displacement by the trapezoidal rule when either is active.
        let h = self.period;
        let p = &self.params;
        for (offset, a_max, v_max) in [
            (0, p.max_linear_acceleration, p.max_linear_velocity),
            (3, p.max_angular_acceleration, p.max_angular_velocity),
        ] {
            let v0: Vector3<f64> = v_old.fixed_rows::<3>(offset).into();
            let mut dv: Vector3<f64> = v.fixed_rows::<3>(offset) - v0;
            let mut v1 = v0 + dv;
            let mut c = clamp_norm(&mut dv, a_max * h);
            if c {
                v1 = v0 + dv;
            }
            c |= clamp_norm(&mut v1, v_max);
            if c {
                let x1 = x_old.fixed_rows::<3>(offset) + (v0 + v1) * (0.5 * h);
                for k in 0..3 {
                    if p.selected[offset + k] {
                        v[offset + k] = v1[k];
                        x[offset + k] = x1[k];
                    }
                }
            }
        }
        for i in 0..6 {
            self.acceleration[i] = (v[i] - v_old[i]) / h;
        }
        let delta = x - x_old;
        let dp: Vector3<f64> = delta.fixed_rows::<3>(0).into();
        let dtheta: Vector3<f64> = delta.fixed_rows::<3>(3).into();
        let goal = &mut self.world_t_goal;
        match p.frame {
            ControlFrame::Base => {
                goal.translation += dp;
                goal.rotation = so3::exp(&dtheta) * goal.rotation;
            }
            ControlFrame::Tool => {
                goal.translation += goal.rotation * dp;
                goal.rotation *= so3::exp(&dtheta);
            }
        }
        // Workspace box: clamp the goal and take the clamped part out of the state.
        if let Some((lo, hi)) = &p.workspace {
            let wanted = goal.translation;
            let inside = wanted.zip_zip_map(lo, hi, |w, l, u| w.clamp(l, u));
            let excess = wanted - inside;
            if excess.norm_squared() > 0.0 {
                goal.translation = inside;
                let excess_frame = match p.frame {
                    ControlFrame::Base => excess,
                    ControlFrame::Tool => goal.rotation.transpose() * excess,
                };
                for k in 0..3 {
                    x[k] -= excess_frame[k];
                    v[k] = 0.0;
                }
            }
        }
        self.displacement = x;
        self.velocity = v;
        Ok(&self.world_t_goal)
    }

    /// Anti-windup: the goal the arm was actually commanded after this cycle's step,
    /// `world_t_commanded` (rate-limited downstream), reached from `world_t_previous` (last
    /// cycle's command) in one period. When it falls short of the controller's goal, the goal
    /// moves back to it, the shortfall leaves the displacement, and the velocity becomes the
    /// commanded one, so the controller's state cannot run ahead of the arm and the arm stops
    /// within the damped response of the commanded velocity once the push ends (not at a goal
    /// that kept integrating while the command was clamped).
    pub fn follow_commanded(
        &mut self,
        world_t_previous: &Se3,
        world_t_commanded: &Se3,
    ) -> Result<(), ControlError> {
        check_finite(
            "world_t_commanded",
            world_t_commanded
                .rotation
                .iter()
                .chain(world_t_commanded.translation.iter()),
        )?;
        let goal = &self.world_t_goal;
        let linear: Vector3<f64> = goal.translation - world_t_commanded.translation;
        let angular = so3::log(&(goal.rotation * world_t_commanded.rotation.transpose()));
        if linear.norm_squared() + angular.norm_squared() == 0.0 {
            return Ok(());
        }
        let h = self.period;
        let v_linear = (world_t_commanded.translation - world_t_previous.translation) / h;
        let v_angular =
            so3::log(&(world_t_commanded.rotation * world_t_previous.rotation.transpose())) / h;
        // Base-frame quantities into the control frame.
        let (linear, angular, v_linear, v_angular) = match self.params.frame {
            ControlFrame::Base => (linear, angular, v_linear, v_angular),
            ControlFrame::Tool => {
                let r = world_t_commanded.rotation.transpose();
                (r * linear, r * angular, r * v_linear, r * v_angular)
            }
        };
        for k in 0..3 {
            if self.params.selected[k] {
                self.displacement[k] -= linear[k];
                self.velocity[k] = v_linear[k];
            }
            if self.params.selected[3 + k] {
                self.displacement[3 + k] -= angular[k];
                self.velocity[3 + k] = v_angular[k];
            }
        }
        self.world_t_goal = *world_t_commanded;
        Ok(())
    }

    /// The goal pose of the tool, `world_t_goal`.
    pub fn world_t_goal(&self) -> &Se3 {
        &self.world_t_goal
    }

    /// Displacement from the equilibrium, control frame [m, rad].
    pub fn displacement(&self) -> &Vector6<f64> {
        &self.displacement
    }

    /// Velocity of the goal, control frame [m/s, rad/s].
    pub fn velocity(&self) -> &Vector6<f64> {
        &self.velocity
    }

    /// Mean acceleration over the last cycle, control frame [m/s², rad/s²].
    pub fn acceleration(&self) -> &Vector6<f64> {
        &self.acceleration
    }
}
