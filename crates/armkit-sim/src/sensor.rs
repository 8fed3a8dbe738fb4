//! The flange force/torque sensor model: bias and white Gaussian noise from a seeded RNG
//! (Box–Muller), added to the true wrench (the tool's weight included by the simulator).

use nalgebra::Vector6;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Sensor imperfections.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorConfig {
    /// Constant offset, sensor frame [N, N·m].
    pub bias: Vector6<f64>,
    /// Standard deviation of the force noise per axis \[N\].
    pub force_noise: f64,
    /// Standard deviation of the torque noise per axis [N·m].
    pub torque_noise: f64,
    /// RNG seed.
    pub seed: u64,
}

impl Default for SensorConfig {
    /// A few newtons of bias and the noise of a typical 6-axis sensor (0.05 N, 0.002 N·m).
    fn default() -> Self {
        Self {
            bias: Vector6::new(1.5, -2.0, 3.0, 0.05, -0.08, 0.02),
            force_noise: 0.05,
            torque_noise: 0.002,
            seed: 7,
        }
    }
}

/// The sensor's state: its RNG.
#[derive(Clone, Debug)]
pub(crate) struct Sensor {
    config: SensorConfig,
    rng: ChaCha8Rng,
}

impl Sensor {
    pub fn new(config: SensorConfig) -> Self {
        Self {
            config,
            rng: ChaCha8Rng::seed_from_u64(config.seed),
        }
    }

    fn gaussian(&mut self) -> f64 {
        let u1: f64 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// A reading of the true wrench `w` (sensor frame).
    pub fn read(&mut self, w: &Vector6<f64>) -> Vector6<f64> {
        let mut out = w + self.config.bias;
        for i in 0..6 {
            let s = if i < 3 {
                self.config.force_noise
            } else {
                self.config.torque_noise
            };
            if s > 0.0 {
                out[i] += s * self.gaussian();
            }
        }
        out
    }
}
