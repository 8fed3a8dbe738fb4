//! A tree URDF (example-robot-data's Solo quadruped) against pinocchio 4.1: the joints in q order
//! and every link's pose (fixture from `tools/refgen/urdf_tree.py`). Its meshes are not in the
//! repository, so this also checks that kinematics loads without them.

use std::path::PathBuf;

use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::model::FrameKind;
use armkit::Data;
use armkit_urdf::{load_urdf, UrdfOptions};
use serde_json::Value;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

fn strings(v: &Value) -> Vec<&str> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect()
}

#[test]
fn solo_joint_order_and_link_poses_match_pinocchio() {
    let text = std::fs::read_to_string(fixtures().join("urdf_tree_solo.json")).unwrap();
    let fx: Value = serde_json::from_str(&text).unwrap();
    let model = load_urdf(
        &fixtures().join("robots/solo/solo.urdf"),
        &UrdfOptions::default(),
    )
    .unwrap()
    .model;

    let joints: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(joints, strings(&fx["joints"]));
    // Depth first: each leg's knee follows its hip (file order and name order agree here).
    assert_eq!(&joints[..4], ["FL_HFE", "FL_KFE", "FR_HFE", "FR_KFE"]);

    let links = strings(&fx["links"]);
    let model_links: Vec<&str> = model
        .frames
        .iter()
        .filter(|f| f.kind == FrameKind::Link)
        .map(|f| f.name.as_str())
        .collect();
    assert_eq!(model_links, links);

    let mut data = Data::new(&model);
    let cases = fx["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 10);
    let mut worst = 0.0f64;
    for case in cases {
        let q: Vec<f64> = case["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        forward_kinematics(&model, &mut data, &q).unwrap();
        for link in &links {
            let got = frame_placement(&model, &data, model.frame_id(link).unwrap()).to_rows();
            let expected = &case["world_t_link"][*link];
            for (r, row) in expected.as_array().unwrap().iter().enumerate() {
                for (c, v) in row.as_array().unwrap().iter().enumerate() {
                    worst = worst.max((got[r][c] - v.as_f64().unwrap()).abs());
                }
            }
        }
    }
    assert!(worst < 1e-9, "worst deviation {worst:e}");
}

/// urdfdom keeps joints in a map sorted by name and pinocchio visits a link's children in that
/// order (checked against pinocchio on example-robot-data by `tests/urdf_corpus.rs`): here the
/// `b_*` leg comes first in the file, the `a_*` leg first in q.
#[test]
fn children_are_visited_in_joint_name_order() {
    let xml = r#"<robot name="r"><link name="base"/>
      <link name="b1"/><link name="b2"/><link name="a1"/><link name="a2"/>
      <joint name="b_hip" type="continuous"><parent link="base"/><child link="b1"/></joint>
      <joint name="b_knee" type="continuous"><parent link="b1"/><child link="b2"/></joint>
      <joint name="a_hip" type="continuous"><parent link="base"/><child link="a1"/></joint>
      <joint name="a_knee" type="continuous"><parent link="a1"/><child link="a2"/></joint>
    </robot>"#;
    let model = armkit_urdf::parse_urdf(xml, std::path::Path::new("."), &UrdfOptions::default())
        .unwrap()
        .model;
    let joints: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(joints, ["a_hip", "a_knee", "b_hip", "b_knee"]);
    assert_eq!(model.joints[1].parent, Some(0));
    assert_eq!(model.joints[3].parent, Some(2));
}
