//! `armkit srdf` through the binary: the SRDF file, the JSON summary, determinism and errors.

mod common;

use armkit_collision::robot::parse_disable_collisions;
use common::{armkit, path};
use serde_json::Value;

const UR5: &str = "tests/fixtures/robots/ur5/ur_description/urdf/ur5_robot.urdf";

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("armkit-srdf-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn boxes_reasons_in_json_and_file() {
    let out = tmp("boxes.srdf");
    let (code, stdout, stderr) = armkit(&[
        "srdf",
        "--robot",
        &path("tests/fixtures/robots/boxes/boxes.urdf"),
        "--samples",
        "2000",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["robot"], "boxes");
    assert_eq!(v["counts"]["Adjacent"], 7);
    assert!(v["disabled"].get("Default").is_none());
    assert_eq!(
        v["default_contacts"],
        serde_json::json!([["base", "link2"]])
    );
    assert_eq!(
        v["disabled"]["Never"],
        serde_json::json!([["far", "link2"]])
    );
    assert_eq!(
        v["checked"],
        serde_json::json!([["base", "link2"], ["link2", "post"]])
    );
    assert!(v["time_s"].as_f64().unwrap() >= 0.0);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("<robot name=\"boxes\">"));
    let parsed = parse_disable_collisions(&text).unwrap();
    assert_eq!(parsed.len(), 8, "7 Adjacent and 1 Never");
    assert!(parsed
        .iter()
        .any(|p| p.link1 == "far" && p.link2 == "link2" && p.reason == "Never"));
}

#[test]
fn ur5_is_deterministic_compares_and_checks() {
    let run = |out: &std::path::Path| {
        let (code, stdout, stderr) = armkit(&[
            "srdf",
            "--robot",
            &path(UR5),
            "--package-dir",
            &path("tests/fixtures/robots/ur5"),
            "--samples",
            "1000",
            "--seed",
            "5",
            "-o",
            out.to_str().unwrap(),
            "--compare",
            &path("tests/fixtures/mbm/ur5.srdf"),
            "--check-samples",
            "500",
        ]);
        assert_eq!(code, 0, "{stderr}");
        let v: Value = serde_json::from_str(&stdout).unwrap();
        (v, std::fs::read_to_string(out).unwrap())
    };
    let (a, text_a) = run(&tmp("ur5-a.srdf"));
    let (b, text_b) = run(&tmp("ur5-b.srdf"));
    assert_eq!(text_a, text_b);
    assert_eq!(a["disabled"], b["disabled"]);
    let parsed = parse_disable_collisions(&text_a).unwrap();
    assert_eq!(parsed.iter().filter(|p| p.reason == "Adjacent").count(), 8);
    let compare = &a["compare"];
    let common = compare["common"].as_u64().unwrap();
    let only_generated = compare["only_generated"].as_array().unwrap().len() as u64;
    assert_eq!(common + only_generated, parsed.len() as u64);
    // Only adjacent pairs, which touch at their joints, may collide on fresh samples.
    for c in a["check"]["colliding"].as_array().unwrap() {
        assert_eq!(c[2], "Adjacent", "{c}");
    }
}

#[test]
fn bad_input_exits_with_clear_errors() {
    let (code, _, stderr) = armkit(&["srdf", "--robot", "nope/missing.urdf"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("missing.urdf"), "{stderr}");
    let (code, _, stderr) = armkit(&["srdf", "--robot", &path(UR5), "--samples", "0"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("--samples"), "{stderr}");
}
