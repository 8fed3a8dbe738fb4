//! Contact of the tool point with environment surfaces: a linear spring–damper normal force
//! (no adhesion) and Coulomb friction regularised near zero slip (Karnopp-free smooth model,
//! `f_t = −μ·f_n·v_t / √(|v_t|² + v_s²)`), so that the explicit integrator stays stable.

use nalgebra::Vector3;

use armkit::spatial::Se3;

/// Geometry of a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Shape {
    /// Half-space below a plane: points with `(p − point)·normal < 0` are inside.
    Plane {
        /// A point of the plane, world \[m\].
        point: Vector3<f64>,
        /// Outward unit normal, world.
        normal: Vector3<f64>,
    },
    /// A solid box.
    Box {
        /// Pose of the box centre, `world_t_box` \[m\].
        world_t_box: Se3,
        /// Half side lengths along the box axes \[m\].
        half_extents: Vector3<f64>,
    },
}

/// A surface the tool point can touch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// Its geometry.
    pub shape: Shape,
    /// Normal stiffness [N/m].
    pub stiffness: f64,
    /// Normal damping [N·s/m].
    pub damping: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Slip speed below which friction fades linearly to zero [m/s].
    pub slip_speed: f64,
}

impl Surface {
    /// A plane through `point` with outward `normal` (normalised here).
    pub fn plane(point: Vector3<f64>, normal: Vector3<f64>, stiffness: f64, damping: f64) -> Self {
        Self {
            shape: Shape::Plane {
                point,
                normal: normal.normalize(),
            },
            stiffness,
            damping,
            friction: 0.0,
            slip_speed: 1e-3,
        }
    }

    /// A box at `world_t_box` with half side lengths `half_extents` \[m\].
    pub fn cuboid(
        world_t_box: Se3,
        half_extents: Vector3<f64>,
        stiffness: f64,
        damping: f64,
    ) -> Self {
        Self {
            shape: Shape::Box {
                world_t_box,
                half_extents,
            },
            stiffness,
            damping,
            friction: 0.0,
            slip_speed: 1e-3,
        }
    }

    /// Penetration depth \[m\] and outward normal (world) of point `p`, if inside.
    pub fn penetration(&self, p: &Vector3<f64>) -> Option<(f64, Vector3<f64>)> {
        match &self.shape {
            Shape::Plane { point, normal } => {
                let depth = (point - p).dot(normal);
                (depth > 0.0).then_some((depth, *normal))
            }
            Shape::Box {
                world_t_box,
                half_extents,
            } => {
                let local = world_t_box.rotation.transpose() * (p - world_t_box.translation);
                let mut best = (f64::INFINITY, 0);
                for i in 0..3 {
                    let depth = half_extents[i] - local[i].abs();
                    if depth <= 0.0 {
                        return None;
                    }
                    if depth < best.0 {
                        best = (depth, i);
                    }
                }
                let mut n = Vector3::zeros();
                n[best.1] = local[best.1].signum();
                Some((best.0, world_t_box.rotation * n))
            }
        }
    }

    /// Force on the tool point at `p` moving at `v` (world \[m\], [m/s]) [N, world].
    pub fn force(&self, p: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let Some((depth, n)) = self.penetration(p) else {
            return Vector3::zeros();
        };
        let vn = v.dot(&n);
        let fn_ = (self.stiffness * depth - self.damping * vn).max(0.0);
        let vt = v - n * vn;
        let friction =
            -vt * (self.friction * fn_ / (vt.norm_squared() + self.slip_speed.powi(2)).sqrt());
        n * fn_ + friction
    }
}
