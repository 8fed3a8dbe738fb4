//! Force/torque sensor processing: bias zeroing, tool gravity compensation (tool mass and
//! centre of mass), a first-order low-pass filter, a deadband, and the transform of the wrench
//! to the control frame.
//!
//! Model of a raw reading in the sensor frame `s`:
//! `w_raw = w_ext + w_tool(world_R_s) + bias + noise`, where `w_ext` is the wrench the
//! environment applies to the tool (at the sensor origin, sensor axes) and `w_tool` is the
//! weight of the tool, `f = world_R_sᵀ·m·g`, `τ = c × f` for a tool of mass `m` [kg] with its
//! centre of mass at `c` [m] in the sensor frame. This is the static payload model of
//! UR's and Franka's force estimation; the tool's inertial forces are neglected.

use nalgebra::{Matrix3, Vector3, Vector6};

use super::{check_finite, check_positive, ControlError, ControlFrame};
use crate::spatial::{Force, Se3};

/// Configuration of a [`WrenchProcessor`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrenchConfig {
    /// Tool mass carried by the sensor \[kg\].
    pub tool_mass: f64,
    /// Tool centre of mass in the sensor frame \[m\].
    pub tool_com: Vector3<f64>,
    /// Gravity in the world (base) frame [m/s²].
    pub gravity: Vector3<f64>,
    /// Cut-off frequency of the first-order low-pass filter \[Hz\]; `f64::INFINITY` disables it.
    pub cutoff_frequency: f64,
    /// Force deadband \[N\]: a force whose norm is below it reads as zero.
    pub force_deadband: f64,
    /// Torque deadband [N·m]: a torque whose norm is below it reads as zero.
    pub torque_deadband: f64,
}

impl Default for WrenchConfig {
    /// No tool, standard gravity along −z, 100 Hz low-pass, no deadband.
    fn default() -> Self {
        Self {
            tool_mass: 0.0,
            tool_com: Vector3::zeros(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            cutoff_frequency: 100.0,
            force_deadband: 0.0,
            torque_deadband: 0.0,
        }
    }
}

/// Turns raw sensor readings into the external wrench. Allocation-free after construction.
#[derive(Clone, Debug)]
pub struct WrenchProcessor {
    config: WrenchConfig,
    /// Filter coefficient `α = 1 − exp(−2π·f_c·T)` (exact discretisation of the first-order
    /// filter for a sample-and-hold input).
    alpha: f64,
    bias: Vector6<f64>,
    compensated: Vector6<f64>,
    filtered: Vector6<f64>,
    primed: bool,
}

impl WrenchProcessor {
    /// A processor for samples every `period` \[s\].
    pub fn new(config: WrenchConfig, period: f64) -> Result<Self, ControlError> {
        check_positive("period", None, period, false)?;
        check_positive("tool_mass", None, config.tool_mass, true)?;
        check_finite("tool_com", config.tool_com.iter())?;
        check_finite("gravity", config.gravity.iter())?;
        check_positive("force_deadband", None, config.force_deadband, true)?;
        check_positive("torque_deadband", None, config.torque_deadband, true)?;
        let fc = config.cutoff_frequency;
        if fc.is_nan() || fc <= 0.0 {
            return Err(ControlError::InvalidParameter {
                name: "cutoff_frequency",
                axis: None,
                value: fc,
                reason: "must be positive (infinity disables the filter)",
            });
        }
        let alpha = if fc.is_infinite() {
            1.0
        } else {
            1.0 - (-2.0 * std::f64::consts::PI * fc * period).exp()
        };
        Ok(Self {
            config,
            alpha,
            bias: Vector6::zeros(),
            compensated: Vector6::zeros(),
            filtered: Vector6::zeros(),
            primed: false,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &WrenchConfig {
        &self.config
    }

    /// The weight of the tool in the sensor frame, `[f; τ]` [N, N·m], for the sensor
    /// orientation `world_r_sensor`.
    pub fn tool_gravity(&self, world_r_sensor: &Matrix3<f64>) -> Vector6<f64> {
        let f = world_r_sensor.transpose() * (self.config.gravity * self.config.tool_mass);
        let t = self.config.tool_com.cross(&f);
        Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
    }

    /// Bias zeroing: takes `raw` as a reading with no external load and stores
    /// `bias = raw − tool_gravity`. Resets the filter.
    pub fn zero_bias(
        &mut self,
        raw: &Vector6<f64>,
        world_r_sensor: &Matrix3<f64>,
    ) -> Result<(), ControlError> {
        check_finite("raw wrench", raw.iter())?;
        check_finite("world_r_sensor", world_r_sensor.iter())?;
        self.bias = raw - self.tool_gravity(world_r_sensor);
        self.primed = false;
        Ok(())
    }

    /// The stored bias, sensor frame [N, N·m].
    pub fn bias(&self) -> &Vector6<f64> {
        &self.bias
    }

    /// Processes one raw reading (sensor frame): subtracts bias and tool weight, low-pass
    /// filters and applies the deadband. Returns the external wrench in the sensor frame.
    pub fn process(
        &mut self,
        raw: &Vector6<f64>,
        world_r_sensor: &Matrix3<f64>,
    ) -> Result<Vector6<f64>, ControlError> {
        check_finite("raw wrench", raw.iter())?;
        check_finite("world_r_sensor", world_r_sensor.iter())?;
        self.compensated = raw - self.bias - self.tool_gravity(world_r_sensor);
        if self.primed {
            self.filtered += (self.compensated - self.filtered) * self.alpha;
        } else {
            self.filtered = self.compensated;
            self.primed = true;
        }
        let mut out = self.filtered;
        if out.fixed_rows::<3>(0).norm() < self.config.force_deadband {
            out.fixed_rows_mut::<3>(0).fill(0.0);
        }
        if out.fixed_rows::<3>(3).norm() < self.config.torque_deadband {
            out.fixed_rows_mut::<3>(3).fill(0.0);
        }
        Ok(out)
    }

    /// The last compensated wrench before filtering and deadband (what safety checks use, so
    /// that a spike is seen in the cycle it happens), sensor frame [N, N·m].
    pub fn compensated(&self) -> &Vector6<f64> {
        &self.compensated
    }

    /// Expresses a wrench given at the sensor origin in sensor axes in the control `frame`:
    /// at the tool point, in base axes ([`ControlFrame::Base`]) or tool axes
    /// ([`ControlFrame::Tool`]).
    pub fn to_control_frame(
        wrench_sensor: &Vector6<f64>,
        world_t_sensor: &Se3,
        world_t_tool: &Se3,
        frame: ControlFrame,
    ) -> Vector6<f64> {
        let control_t_sensor = match frame {
            ControlFrame::Base => Se3::new(
                world_t_sensor.rotation,
                world_t_sensor.translation - world_t_tool.translation,
            ),
            ControlFrame::Tool => world_t_tool.inv_mul(world_t_sensor),
        };
        control_t_sensor
            .act_force(&Force::from_vector(wrench_sensor))
            .to_vector()
    }
}
