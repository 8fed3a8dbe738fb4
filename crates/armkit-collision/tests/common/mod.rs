//! Shared by this crate's tests, benchmarks and examples: a test-only URDF reader and forward
//! kinematics (joint origins xyz/rpy, revolute axes, fixed joints; the crate does not depend on
//! armkit's own), and loaders for the fixtures (the MotionBenchMaker scene and base placement,
//! the mesh pairs of `collision_cases.json`).
#![allow(dead_code)]

use std::collections::HashMap;
use std::path::Path;

use armkit_collision::{CollisionElement, GeometrySpec, RobotGeometry};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

/// The six actuated joints of the UR5 fixture.
pub const UR5_JOINTS: [&str; 6] = [
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
];

/// The fixtures folder (`tests/fixtures` of the workspace).
pub fn fixtures() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

/// The mesh UR5 of `tests/fixtures/ur5` (example-robot-data collision STLs).
pub fn ur5() -> Urdf {
    load(&fixtures().join("ur5/ur5_robot.urdf"), &UR5_JOINTS)
}

pub struct Joint {
    pub parent: usize,
    pub child: usize,
    pub origin: Isometry3<f64>,
    pub axis: Unit<Vector3<f64>>,
    /// Index among the actuated joints, `None` for fixed joints.
    pub index: Option<usize>,
}

pub struct Urdf {
    pub links: Vec<String>,
    pub joints: Vec<Joint>,
    /// Joints in an order where parents come before children.
    pub order: Vec<usize>,
    pub root: usize,
    pub elements: Vec<CollisionElement>,
    pub parent_of: Vec<Option<usize>>,
    pub joint_of_link: Vec<Option<usize>>,
    pub origin_distance: Vec<f64>,
}

fn floats(s: Option<&str>, default: [f64; 3]) -> [f64; 3] {
    match s {
        None => default,
        Some(s) => {
            let v: Vec<f64> = s.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        }
    }
}

fn origin(node: Option<roxmltree::Node>) -> Isometry3<f64> {
    let xyz = floats(node.and_then(|n| n.attribute("xyz")), [0.0; 3]);
    let rpy = floats(node.and_then(|n| n.attribute("rpy")), [0.0; 3]);
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// Reads links, joints and collision elements; `actuated` names the joints of q in order.
pub fn load(path: &Path, actuated: &[&str]) -> Urdf {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let robot = doc.root_element();
    let links: Vec<String> = robot
        .children()
        .filter(|n| n.has_tag_name("link"))
        .map(|n| n.attribute("name").unwrap().to_owned())
        .collect();
    let index: HashMap<&str, usize> = links
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i))
        .collect();
    let mut elements = Vec::new();
    for (li, l) in robot
        .children()
        .filter(|n| n.has_tag_name("link"))
        .enumerate()
    {
        for c in l.children().filter(|n| n.has_tag_name("collision")) {
            let g = c.children().find(|n| n.has_tag_name("geometry")).unwrap();
            let o = origin(c.children().find(|n| n.has_tag_name("origin")));
            for shape in g.children().filter(|n| n.is_element()) {
                let f = |k: &str| shape.attribute(k).unwrap().parse::<f64>().unwrap();
                let geometry = match shape.tag_name().name() {
                    "sphere" => GeometrySpec::Sphere {
                        radius: f("radius"),
                    },
                    "box" => {
                        let s = floats(shape.attribute("size"), [0.0; 3]);
                        GeometrySpec::Box {
                            half_extents: Vector3::from(s) / 2.0,
                        }
                    }
                    "cylinder" => GeometrySpec::Cylinder {
                        radius: f("radius"),
                        length: f("length"),
                    },
                    "capsule" => GeometrySpec::Capsule {
                        radius: f("radius"),
                        length: f("length"),
                    },
                    "mesh" => {
                        let file = shape.attribute("filename").unwrap();
                        let file = file.trim_start_matches("package://");
                        GeometrySpec::Mesh {
                            path: path.parent().unwrap().join(file),
                            scale: Vector3::from(floats(shape.attribute("scale"), [1.0; 3])),
                        }
                    }
                    other => panic!("unsupported geometry {other}"),
                };
                elements.push(CollisionElement {
                    link: li,
                    origin: o,
                    geometry,
                });
            }
        }
    }
    let mut joints = Vec::new();
    for j in robot.children().filter(|n| n.has_tag_name("joint")) {
        let child_of = |tag: &str| {
            let n = j.children().find(|n| n.has_tag_name(tag)).unwrap();
            index[n.attribute("link").unwrap()]
        };
        let kind = j.attribute("type").unwrap();
        let name = j.attribute("name").unwrap();
        let idx = if kind == "fixed" {
            None
        } else {
            assert!(kind == "revolute" || kind == "continuous", "{kind}");
            actuated.iter().position(|a| *a == name)
        };
        let axis = floats(
            j.children()
                .find(|n| n.has_tag_name("axis"))
                .and_then(|a| a.attribute("xyz")),
            [1.0, 0.0, 0.0],
        );
        joints.push(Joint {
            parent: child_of("parent"),
            child: child_of("child"),
            origin: origin(j.children().find(|n| n.has_tag_name("origin"))),
            axis: Unit::new_normalize(Vector3::from(axis)),
            index: idx,
        });
    }
    let mut parent_of = vec![None; links.len()];
    let mut joint_of_link = vec![None; links.len()];
    let mut origin_distance = vec![0.0; links.len()];
    for j in &joints {
        parent_of[j.child] = Some(j.parent);
        joint_of_link[j.child] = j.index;
        origin_distance[j.child] = j.origin.translation.vector.norm();
    }
    let root = (0..links.len()).find(|&l| parent_of[l].is_none()).unwrap();
    let mut order = Vec::new();
    let mut frontier = vec![root];
    while let Some(l) = frontier.pop() {
        for (k, j) in joints.iter().enumerate() {
            if j.parent == l {
                order.push(k);
                frontier.push(j.child);
            }
        }
    }
    Urdf {
        links,
        joints,
        order,
        root,
        elements,
        parent_of,
        joint_of_link,
        origin_distance,
    }
}

impl Urdf {
    /// Link world poses for joint vector `q` (root at the identity).
    pub fn fk(&self, q: &[f64], poses: &mut [Isometry3<f64>]) {
        self.fk_from(&Isometry3::identity(), q, poses)
    }

    /// Link world poses for joint vector `q` with the root link at `base`.
    pub fn fk_from(&self, base: &Isometry3<f64>, q: &[f64], poses: &mut [Isometry3<f64>]) {
        poses[self.root] = *base;
        for &k in &self.order {
            let j = &self.joints[k];
            let motion = match j.index {
                Some(i) => Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&j.axis, q[i]),
                ),
                None => Isometry3::identity(),
            };
            poses[j.child] = poses[j.parent] * j.origin * motion;
        }
    }

    pub fn robot(&self, srdf: Option<&str>) -> RobotGeometry {
        let mut r = RobotGeometry::from_elements(self.links.clone(), &self.elements).unwrap();
        r.exclude_adjacent(&self.parent_of).unwrap();
        if let Some(s) = srdf {
            r.exclude_srdf(s).unwrap();
        }
        // Pairs touching in every configuration (the F/T sensor sphere spins on the wrist_3
        // axis next to wrist_2), as MoveIt's setup assistant marks them.
        let mut q = [0.0; 6];
        let always = r
            .exclude_always_colliding(500, |i, poses| {
                let mut x = (i as u64 + 1).wrapping_mul(0x9E3779B97F4A7C15);
                for v in q.iter_mut() {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    *v = (x % 10_000) as f64 / 10_000.0 * 2.0 * std::f64::consts::PI
                        - std::f64::consts::PI;
                }
                self.fk(&q, poses)
            })
            .unwrap();
        let names: Vec<_> = always
            .iter()
            .map(|&(a, b)| format!("{}/{}", self.links[a], self.links[b]))
            .collect();
        println!("always-colliding pairs excluded: {names:?}");
        r
    }
}

/// Where the MotionBenchMaker scenes put the UR5's base: 0.9144 m up, yawed 1.57 rad (the
/// fixed `offset_joint` of `mbm/ur5_spherized.urdf`).
pub fn mbm_base() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.9144),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 1.57),
    )
}

/// The scene of the first `table_pick` problem of `mbm/ur5_problems.json`.
pub fn table_pick_scene() -> armkit_collision::Scene {
    let fix = fixtures();
    let problems: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fix.join("mbm/ur5_problems.json")).unwrap())
            .unwrap();
    armkit_collision::Scene::from_mbm_value(
        &problems["problems"]["table_pick"][0],
        &fix.join("mbm"),
    )
    .unwrap()
}

/// The two meshes and world poses of case `case` of `collision_cases.json` (`cases`: the
/// whole file).
pub fn case_pair(
    cases: &serde_json::Value,
    case: &serde_json::Value,
) -> (
    armkit_collision::Shape,
    armkit_collision::Shape,
    Isometry3<f64>,
    Isometry3<f64>,
) {
    let fix = fixtures();
    let mesh = |k: &str| {
        let file = cases["meshes"][case[k].as_str().unwrap()]["file"]
            .as_str()
            .unwrap();
        armkit_collision::Shape::mesh(std::sync::Arc::new(
            armkit_collision::TriangleMesh::load(&fix.join(file), Vector3::repeat(1.0)).unwrap(),
        ))
    };
    let pose = |k: &str| {
        let flat: Vec<f64> = case[k]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
            .collect();
        armkit_collision::wire::isometry_from_row_major(&flat).unwrap()
    };
    (mesh("A"), mesh("B"), pose("pose_A"), pose("pose_B"))
}

impl Urdf {
    /// Link poses of `n` configurations spread deterministically over [−3, 3.2] rad per joint,
    /// base at the origin.
    pub fn sweep_poses(&self, n: usize) -> Vec<Vec<Isometry3<f64>>> {
        (0..n)
            .map(|i| {
                let q: Vec<f64> = (0..UR5_JOINTS.len())
                    .map(|j| ((i * 7 + j * 13) % 31) as f64 * 0.2 - 3.0)
                    .collect();
                let mut poses = vec![Isometry3::identity(); self.links.len()];
                self.fk(&q, &mut poses);
                poses
            })
            .collect()
    }
}
