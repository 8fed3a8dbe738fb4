//! Built-in robot models, from the manufacturers' published DH tables.
//!
//! Universal Robots: standard DH ("DH parameters for calculations of kinematics and dynamics",
//! Universal Robots support article), joint limits ±2π, speed and torque limits from the
//! e-Series and CB3 data sheets. The UR5e carries UR's published link masses, centres of mass
//! and inertia tensors, and collision spheres along its links; the other UR presets are
//! kinematics only ([`Model::has_inertias`] is false, the dynamics refuse them).
//!
//! RealMan RM65-B and Franka Emika Panda: modified DH from their manuals, with the link masses,
//! centres of mass and inertias of the vendors' URDFs (RealMan's `rm_65.urdf`, example-robot-data's
//! `panda.urdf`) re-expressed in the DH link frames by `tools/refgen/preset_inertias.py`. Both
//! URDFs place their joints exactly as the DH tables do (joint `q` is the same, no zero offset),
//! so URDF link frame `i` is DH link frame `i`; RealMan writes π/2 as 1.5708, and the presets keep
//! the exact DH geometry. The Panda preset ends at its flange (the URDF's `panda_link8`): the
//! hand and fingers are not part of it.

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
        "rm65" => "RealMan RM65-B, 6 DOF, modified DH, spherical wrist, RealMan's URDF link masses, centres of mass and inertias",
        "panda" => "Franka Emika Panda, 7 DOF, modified DH, link masses, centres of mass and inertias of the arm without hand (franka_ros URDF)",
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

/// Published data of one link: mass \[kg\], centre of mass in DH link frame `i` \[m\] and the
/// inertia tensor about the centre of mass in DH link frame `i` axes \[kg·m²\].
struct LinkInertial {
    mass: f64,
    com: [f64; 3],
    inertia: [[f64; 3]; 3],
}

impl LinkInertial {
    /// The link's spatial inertia in DH link frame `i`.
    fn inertia(&self) -> Inertia {
        Inertia::new(
            self.mass,
            Vector3::from(self.com),
            Matrix3::from_row_iterator(self.inertia.iter().flatten().copied()),
        )
    }
}

/// UR5e link data: Universal Robots' `physical_parameters.yaml` (Universal_Robots_ROS2_Description,
/// commit 3426d674), whose centres of mass match UR's published DH-frame values and whose inertia
/// axes are parallel to the DH link frames (checked by `tools/refgen/ur5e_physical.py`).
const UR5E_LINKS: [LinkInertial; 6] = [
    LinkInertial {
        mass: 3.761,
        com: [0.0, -0.02561, 0.00193],
        inertia: [
            [0.0070021, 7.3e-07, -1.053e-05],
            [7.3e-07, 0.00648091, 0.00049994],
            [-1.053e-05, 0.00049994, 0.00657286],
        ],
    },
    LinkInertial {
        mass: 8.058,
        com: [0.2125, 0.0, 0.11336],
        inertia: [
            [0.01505885, -5.4e-05, 5.63e-06],
            [-5.4e-05, 0.33388086, -1.81e-06],
            [5.63e-06, -1.81e-06, 0.33247207],
        ],
    },
    LinkInertial {
        mass: 2.846,
        com: [0.15, 0.0, 0.0265],
        inertia: [
            [0.00399632, -1.365e-05, 0.00137272],
            [-1.365e-05, 0.07879254, -6.6e-06],
            [0.00137272, -6.6e-06, 0.0784851],
        ],
    },
    LinkInertial {
        mass: 1.37,
        com: [0.0, -0.0018, 0.01634],
        inertia: [
            [0.00165491, -2.82e-06, -4.38e-06],
            [-2.82e-06, 0.00135962, 0.00010157],
            [-4.38e-06, 0.00010157, 0.00126279],
        ],
    },
    LinkInertial {
        mass: 1.3,
        com: [0.0, 0.0018, 0.01634],
        inertia: [
            [0.00135617, -2.74e-06, 4.44e-06],
            [-2.74e-06, 0.00127827, -5.048e-05],
            [4.44e-06, -5.048e-05, 0.00096614],
        ],
    },
    LinkInertial {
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
    links: Option<&[LinkInertial; 6]>,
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
            row.inertia = links.map(|l| l[i].inertia());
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

/// RM65-B link inertials: RealMan's `rm_65.urdf` (ros2_rm_robot `rm_description`, Apache-2.0),
/// Link1..Link6, in modified-DH link frames 1..6 (the URDF link frames once its 1.5708 are read
/// as π/2). Generated by `tools/refgen/preset_inertias.py`.
#[rustfmt::skip]
const RM65_LINKS: [LinkInertial; 6] = [
    // joint1: Link1
    LinkInertial {
        mass: 0.593563443690403,
        com: [1.2226305431569e-08, 0.0211079974844683, -0.0251854220842269],
        inertia: [
            [0.00126614120341847, -1.294980943835e-08, -9.80120923066996e-09],
            [-1.294980943835e-08, 0.00118168178300364, -0.00021121727444415],
            [-9.80120923066996e-09, -0.00021121727444415, 0.00056135241627747],
        ],
    },
    // joint2: Link2
    LinkInertial {
        mass: 0.864175046869043,
        com: [0.152256463426163, 4.75383656106654e-07, -0.00620260383607792],
        inertia: [
            [0.00089150298478414, -2.23268489334765e-08, 0.00156246461035015],
            [-2.23268489334765e-08, 0.00733754343083901, 6.28110889329165e-09],
            [0.00156246461035015, 6.28110889329165e-09, 0.00697869103915473],
        ],
    },
    // joint3: Link3
    LinkInertial {
        mass: 0.289633681624654,
        com: [5.05312670989961e-06, -0.0595925663694732, 0.010569069212336],
        inertia: [
            [0.00063737100450158, -7.05261293649751e-08, -3.86643272239426e-08],
            [-7.05261293649751e-08, 0.00015648388095025, -0.00014461035994916],
            [-3.86643272239426e-08, -0.00014461035994916, 0.000614178164773085],
        ],
    },
    // joint4: Link4
    LinkInertial {
        mass: 0.239419768320061,
        com: [1.15516617405898e-06, -0.0180424468598241, -0.0215394748352687],
        inertia: [
            [0.000285938919722783, 3.07101359163101e-09, -2.21994118981953e-09],
            [3.07101359163101e-09, 0.000262727540304212, 4.4236583260078e-05],
            [-2.21994118981953e-09, 4.4236583260078e-05, 0.000119888082791859],
        ],
    },
    // joint5: Link5
    LinkInertial {
        mass: 0.218799761431678,
        com: [3.19794786262152e-06, -0.0593808368101458, 0.00736804250989326],
        inertia: [
            [0.000350540363914072, -3.41781619975602e-08, -1.77056457224373e-08],
            [-3.41781619975602e-08, 0.000104927867487581, -7.82431228461971e-05],
            [-1.77056457224373e-08, -7.82431228461971e-05, 0.000334482418423629],
        ],
    },
    // joint6: Link6
    LinkInertial {
        mass: 0.0649018034311231,
        com: [0.000714234511756999, -0.000396718732824521, -0.0126723660946126],
        inertia: [
            [2.02766547502765e-05, -1.32505200276849e-06, -2.5845091522508e-08],
            [-1.32505200276849e-06, 1.87986725225022e-05, 3.39471452125439e-09],
            [-2.5845091522508e-08, 3.39471452125439e-09, 3.17885459163081e-05],
        ],
    },
];

/// Panda link inertials: example-robot-data's `panda.urdf` (franka_ros, Apache-2.0),
/// panda_link1..panda_link7 (panda_link8 is massless; the hand beyond the flange is not
/// included), in modified-DH link frames 1..7 (the URDF link frames). Generated by
/// `tools/refgen/preset_inertias.py`.
#[rustfmt::skip]
const PANDA_LINKS: [LinkInertial; 7] = [
    // panda_joint1: panda_link1
    LinkInertial {
        mass: 4.970684,
        com: [0.003875, 0.002081, -0.04762],
        inertia: [
            [0.70337, -0.000139, 0.006772],
            [-0.000139, 0.70661, 0.019169],
            [0.006772, 0.019169, 0.009117],
        ],
    },
    // panda_joint2: panda_link2
    LinkInertial {
        mass: 0.646926,
        com: [-0.003141, -0.02872, 0.003495],
        inertia: [
            [0.007962, -0.003925, 0.010254],
            [-0.003925, 0.02811, 0.000704],
            [0.010254, 0.000704, 0.025995],
        ],
    },
    // panda_joint3: panda_link3
    LinkInertial {
        mass: 3.228604,
        com: [0.027518, 0.039252, -0.066502],
        inertia: [
            [0.037242, -0.004761, -0.011396],
            [-0.004761, 0.036155, -0.012805],
            [-0.011396, -0.012805, 0.01083],
        ],
    },
    // panda_joint4: panda_link4
    LinkInertial {
        mass: 3.587895,
        com: [-0.05317, 0.104419, 0.027454],
        inertia: [
            [0.025853, 0.007796, -0.001332],
            [0.007796, 0.019552, 0.008641],
            [-0.001332, 0.008641, 0.028323],
        ],
    },
    // panda_joint5: panda_link5
    LinkInertial {
        mass: 1.225946,
        com: [-0.011953, 0.041065, -0.038437],
        inertia: [
            [0.035549, -0.002117, -0.004037],
            [-0.002117, 0.029474, 0.000229],
            [-0.004037, 0.000229, 0.008627],
        ],
    },
    // panda_joint6: panda_link6
    LinkInertial {
        mass: 1.666555,
        com: [0.060149, -0.014117, -0.010517],
        inertia: [
            [0.001964, 0.000109, -0.001158],
            [0.000109, 0.004354, 0.000341],
            [-0.001158, 0.000341, 0.005433],
        ],
    },
    // panda_joint7: panda_link7, panda_link8
    LinkInertial {
        mass: 0.735522,
        com: [0.010517, -0.004252, 0.061597],
        inertia: [
            [0.012516, -0.000428, -0.001196],
            [-0.000428, 0.010027, -0.000741],
            [-0.001196, -0.000741, 0.004815],
        ],
    },
];

/// RealMan RM65-B (modified DH) with [`RM65_LINKS`]. At zero the arm stands straight up, flange
/// at z = 0.8505 m.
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
        .zip(&RM65_LINKS)
        .map(|(&(a, alpha, d, offset, lim), link)| {
            let mut row = DhJoint::revolute(a, alpha * deg, d, offset * deg, -lim * deg, lim * deg);
            row.limits.velocity = PI;
            row.inertia = Some(link.inertia());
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

/// Franka Emika Panda (modified DH, flange 0.107 m beyond joint 7) with [`PANDA_LINKS`].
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
        .zip(&PANDA_LINKS)
        .map(|(&(a, d, alpha, lo, hi, vel, eff), link)| DhJoint {
            limits: JointLimits {
                lower: lo,
                upper: hi,
                velocity: vel,
                effort: eff,
            },
            inertia: Some(link.inertia()),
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
