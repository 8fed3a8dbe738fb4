//! Built-in robot models, from the manufacturers' published DH tables.
//!
//! Universal Robots: standard DH ("DH parameters for calculations of kinematics and dynamics",
//! Universal Robots support article), joint limits ±2π, speed and torque limits from the
//! e-Series and CB3 data sheets. The UR5e carries UR's published link masses, centres of mass
//! and inertia tensors, and collision spheres along its links; the other UR presets are kinematics only. RealMan RM65-B and Franka Emika Panda:
//! modified DH from their manuals; neither publishes link inertias, so those presets are
//! massless ([`Model::has_inertias`] is false) and the dynamics refuse them.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Matrix3, Vector3};

use super::dh::{Convention, DhJoint, DhTable};
use super::{JointLimits, Model};
use crate::spatial::{Inertia, Se3};
use crate::Error;

/// Names of the built-in robots.
pub const NAMES: [&str; 7] = ["ur3e", "ur5e", "ur10e", "ur5", "ur10", "rm65", "panda"];

/// One-line description of a preset.
pub fn describe(name: &str) -> Option<&'static str> {
    Some(match name {
        "ur3e" => "Universal Robots UR3e, 6 DOF, standard DH, kinematics only",
        "ur5e" => "Universal Robots UR5e, 6 DOF, standard DH, published link masses, centres of mass and inertias",
        "ur10e" => "Universal Robots UR10e, 6 DOF, standard DH, kinematics only",
        "ur5" => "Universal Robots UR5 (CB3), 6 DOF, standard DH, kinematics only",
        "ur10" => "Universal Robots UR10 (CB3), 6 DOF, standard DH, kinematics only",
        "rm65" => "RealMan RM65-B, 6 DOF, modified DH, spherical wrist, kinematics only",
        "panda" => "Franka Emika Panda, 7 DOF, modified DH, kinematics only",
        _ => return None,
    })
}

/// The preset called `name`.
pub fn preset(name: &str) -> Result<Model, Error> {
    table(name)?.build()
}

/// The DH table of the preset called `name`.
pub fn table(name: &str) -> Result<DhTable, Error> {
    match name {
        "ur3e" => Ok(ur(
            name,
            [0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921],
            [PI, PI, PI, 2.0 * PI, 2.0 * PI, 2.0 * PI],
            [56.0, 56.0, 28.0, 12.0, 12.0, 12.0],
            None,
        )),
        "ur5e" => {
            let mut t = ur(
                name,
                [0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996],
                [PI; 6],
                [150.0, 150.0, 150.0, 28.0, 28.0, 28.0],
                Some(&UR5E_LINKS),
            );
            // Collision spheres sized to the UR5e's link housings (shoulder Ø 0.15 m, upper arm
            // and forearm tubes, wrist housings Ø 0.09 m).
            for (row, r) in t.joints.iter_mut().zip(UR5E_LINK_RADII) {
                row.link_radius = Some(r);
            }
            Ok(t)
        }
        "ur10e" => Ok(ur(
            name,
            [0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655],
            [2.0 * PI / 3.0, 2.0 * PI / 3.0, PI, PI, PI, PI],
            [330.0, 330.0, 150.0, 56.0, 56.0, 56.0],
            None,
        )),
        "ur5" => Ok(ur(
            name,
            [0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823],
            [PI; 6],
            [150.0, 150.0, 150.0, 28.0, 28.0, 28.0],
            None,
        )),
        "ur10" => Ok(ur(
            name,
            [0.1273, -0.612, -0.5723, 0.163941, 0.1157, 0.0922],
            [2.0 * PI / 3.0, 2.0 * PI / 3.0, PI, PI, PI, PI],
            [330.0, 330.0, 150.0, 56.0, 56.0, 56.0],
            None,
        )),
        "rm65" => Ok(rm65()),
        "panda" => Ok(panda()),
        _ => Err(Error::InvalidModel {
            reason: format!("unknown preset '{name}' (available: {})", NAMES.join(", ")),
        }),
    }
}

/// Published link data of a UR e-Series arm: mass [kg], centre of mass in DH link frame `i` [m]
/// and the inertia tensor about the centre of mass in DH link frame `i` axes [kg·m²].
struct UrLink {
    mass: f64,
    com: [f64; 3],
    inertia: [[f64; 3]; 3],
}

/// UR5e link data: Universal Robots' `physical_parameters.yaml` (Universal_Robots_ROS2_Description,
/// commit 3426d674), whose centres of mass match UR's published DH-frame values and whose inertia
/// axes are parallel to the DH link frames (checked by `tools/refgen/ur5e_physical.py`).
const UR5E_LINKS: [UrLink; 6] = [
    UrLink {
        mass: 3.761,
        com: [0.0, -0.02561, 0.00193],
        inertia: [
            [0.0070021, 7.3e-07, -1.053e-05],
            [7.3e-07, 0.00648091, 0.00049994],
            [-1.053e-05, 0.00049994, 0.00657286],
        ],
    },
    UrLink {
        mass: 8.058,
        com: [0.2125, 0.0, 0.11336],
        inertia: [
            [0.01505885, -5.4e-05, 5.63e-06],
            [-5.4e-05, 0.33388086, -1.81e-06],
            [5.63e-06, -1.81e-06, 0.33247207],
        ],
    },
    UrLink {
        mass: 2.846,
        com: [0.15, 0.0, 0.0265],
        inertia: [
            [0.00399632, -1.365e-05, 0.00137272],
            [-1.365e-05, 0.07879254, -6.6e-06],
            [0.00137272, -6.6e-06, 0.0784851],
        ],
    },
    UrLink {
        mass: 1.37,
        com: [0.0, -0.0018, 0.01634],
        inertia: [
            [0.00165491, -2.82e-06, -4.38e-06],
            [-2.82e-06, 0.00135962, 0.00010157],
            [-4.38e-06, 0.00010157, 0.00126279],
        ],
    },
    UrLink {
        mass: 1.3,
        com: [0.0, 0.0018, 0.01634],
        inertia: [
            [0.00135617, -2.74e-06, 4.44e-06],
            [-2.74e-06, 0.00127827, -5.048e-05],
            [4.44e-06, -5.048e-05, 0.00096614],
        ],
    },
    UrLink {
        mass: 0.365,
        com: [0.0, 0.0, -0.001159],
        inertia: [
            [0.00018694, 6e-08, -1.7e-07],
            [6e-08, 0.00018908, -9.2e-07],
            [-1.7e-07, -9.2e-07, 0.00025756],
        ],
    },
];

/// Collision radii of the UR5e links [m].
const UR5E_LINK_RADII: [f64; 6] = [0.075, 0.06, 0.05, 0.045, 0.045, 0.045];

/// A Universal Robots arm: `[d1, a2, a3, d4, d5, d6]` [m], speed limits [rad/s], torque limits
/// [N·m], and optional link data.
fn ur(
    name: &str,
    p: [f64; 6],
    velocity: [f64; 6],
    effort: [f64; 6],
    links: Option<&[UrLink; 6]>,
) -> DhTable {
    let [d1, a2, a3, d4, d5, d6] = p;
    let a = [0.0, a2, a3, 0.0, 0.0, 0.0];
    let d = [d1, 0.0, 0.0, d4, d5, d6];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let joints = (0..6)
        .map(|i| {
            let mut row = DhJoint::revolute(a[i], alpha[i], d[i], 0.0, -2.0 * PI, 2.0 * PI);
            row.limits.velocity = velocity[i];
            row.limits.effort = effort[i];
            row.inertia = links.map(|l| {
                let l = &l[i];
                Inertia::new(
                    l.mass,
                    Vector3::from(l.com),
                    Matrix3::from_row_iterator(l.inertia.iter().flatten().copied()),
                )
            });
            row
        })
        .collect();
    DhTable {
        name: name.into(),
        convention: Convention::Standard,
        joints,
        flange: Se3::identity(),
        tool: Se3::identity(),
    }
}

/// RealMan RM65-B (modified DH). At zero the arm stands straight up, flange at z = 0.8505 m.
fn rm65() -> DhTable {
    let deg = PI / 180.0;
    let rows = [
        (0.0, 0.0, 0.2405, 0.0, 178.0),
        (0.0, 90.0, 0.0, 90.0, 130.0),
        (0.256, 0.0, 0.0, 90.0, 135.0),
        (0.0, 90.0, 0.210, 0.0, 178.0),
        (0.0, -90.0, 0.0, 0.0, 128.0),
        (0.0, 90.0, 0.144, 0.0, 360.0),
    ];
    let joints = rows
        .iter()
        .map(|&(a, alpha, d, offset, lim)| {
            let mut row = DhJoint::revolute(a, alpha * deg, d, offset * deg, -lim * deg, lim * deg);
            row.limits.velocity = PI;
            row
        })
        .collect();
    DhTable {
        name: "rm65".into(),
        convention: Convention::Modified,
        joints,
        flange: Se3::identity(),
        tool: Se3::identity(),
    }
}

/// Franka Emika Panda (modified DH, flange 0.107 m beyond joint 7).
fn panda() -> DhTable {
    let rows = [
        (0.0, 0.333, 0.0, -2.8973, 2.8973, 2.175, 87.0),
        (0.0, 0.0, -FRAC_PI_2, -1.7628, 1.7628, 2.175, 87.0),
        (0.0, 0.316, FRAC_PI_2, -2.8973, 2.8973, 2.175, 87.0),
        (0.0825, 0.0, FRAC_PI_2, -3.0718, -0.0698, 2.175, 87.0),
        (-0.0825, 0.384, -FRAC_PI_2, -2.8973, 2.8973, 2.61, 12.0),
        (0.0, 0.0, FRAC_PI_2, -0.0175, 3.7525, 2.61, 12.0),
        (0.088, 0.0, FRAC_PI_2, -2.8973, 2.8973, 2.61, 12.0),
    ];
    let joints = rows
        .iter()
        .map(|&(a, d, alpha, lo, hi, vel, eff)| DhJoint {
            limits: JointLimits {
                lower: lo,
                upper: hi,
                velocity: vel,
                effort: eff,
            },
            ..DhJoint::revolute(a, alpha, d, 0.0, lo, hi)
        })
        .collect();
    DhTable {
        name: "panda".into(),
        convention: Convention::Modified,
        joints,
        flange: Se3::from_translation(0.0, 0.0, 0.107),
        tool: Se3::identity(),
    }
}
