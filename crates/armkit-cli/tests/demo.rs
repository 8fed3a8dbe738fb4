//! `armkit demo --json` end to end: every stage meets the thresholds of its capability issue,
//! and `--report` writes a complete report directory.

use std::process::Command;

use serde_json::Value;

fn armkit(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_armkit"))
        .args(args)
        .output()
        .expect("armkit runs")
}

fn stage<'a>(doc: &'a Value, name: &str) -> &'a Value {
    doc["stages"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["stage"] == name)
        .unwrap_or_else(|| panic!("no stage {name}"))
}

#[test]
fn demo_json_meets_every_stage_threshold() {
    let dir = std::env::temp_dir().join(format!("armkit-demo-test-{}", std::process::id()));
    let out = armkit(&["demo", "--json", "--report", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["summary"]["all_ok"], true);

    let ik = stage(&doc, "ik");
    assert!(ik["pick_solutions"].as_array().unwrap().len() >= 2);
    assert!(ik["place_solutions"].as_array().unwrap().len() >= 2);

    let plan = stage(&doc, "plan");
    assert_eq!(plan["status"], "exact");
    assert_eq!(plan["collision_free"], true);
    assert!(plan["path"].as_array().unwrap().len() >= 2);

    let timing = stage(&doc, "timing");
    assert!(timing["max_velocity_ratio"].as_f64().unwrap() <= 1.0 + 1e-9);
    assert!(timing["max_acceleration_ratio"].as_f64().unwrap() <= 1.0 + 1e-9);
    assert_eq!(timing["collision_free"], true);

    let execute = stage(&doc, "execute");
    assert!(execute["max_tool_error"].as_f64().unwrap() < 5e-3);

    let wipe = stage(&doc, "wipe");
    assert!(wipe["force_rms_error"].as_f64().unwrap() <= 0.2);
    assert!(wipe["path_max_error"].as_f64().unwrap() <= 5e-4);

    let guide = stage(&doc, "handguide");
    assert!(guide["max_deviation"].as_f64().unwrap() < 2e-3);

    // Synthetic data with 0.05° / 0.5 mm noise: well below a tenth of a degree and 2 mm.
    let he = stage(&doc, "hand-eye");
    assert!(he["rotation_error_deg"].as_f64().unwrap() < 0.2);
    assert!(he["translation_error_mm"].as_f64().unwrap() < 2.0);

    for file in [
        "index.html",
        "viewer.html",
        "positions.png",
        "force.png",
        "admittance.png",
    ] {
        assert!(dir.join(file).is_file(), "{file} missing");
    }
    let index = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(index.contains("hand-eye") && index.contains("viewer.html"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn new_user_paths_give_clear_answers() {
    let help = armkit(&["--help"]);
    assert!(help.status.success());
    let text = String::from_utf8_lossy(&help.stdout);
    for command in [
        "fk", "ik", "dynamics", "plan", "traj", "sim", "demo", "view",
    ] {
        assert!(text.contains(command), "--help lacks {command}");
    }
    let wrong = armkit(&["demo", "--no-such-flag"]);
    assert_eq!(wrong.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&wrong.stderr).contains("--no-such-flag"));
    let bad_q = armkit(&["fk", "--robot", "ur5e", "--q", "1,2,x"]);
    assert_eq!(bad_q.status.code(), Some(2));
    // A vector of the wrong length is a usage error too.
    let short_q = armkit(&["fk", "--robot", "ur5e", "--q", "1,2"]);
    assert_eq!(short_q.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&short_q.stderr).contains("expected 6"));
}

/// The RM65 (spherical wrist, analytic IK) and the 7-DOF Panda (numeric IK) run the whole demo
/// with the inertias of their vendors' URDFs, in the scene scaled to their reach.
#[test]
fn demo_runs_on_rm65_and_panda() {
    for robot in ["rm65", "panda"] {
        let out = armkit(&["demo", "--robot", robot, "--json", "--quiet"]);
        assert!(
            out.status.success(),
            "{robot}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(doc["robot"], robot);
        assert_eq!(doc["summary"]["all_ok"], true, "{robot}");
        let stages = doc["stages"].as_array().unwrap();
        let names: Vec<&str> = stages
            .iter()
            .map(|s| s["stage"].as_str().unwrap())
            .collect();
        assert_eq!(
            names,
            [
                "ik",
                "plan",
                "timing",
                "execute",
                "wipe",
                "handguide",
                "hand-eye"
            ],
            "{robot}"
        );
        for s in stages {
            assert_eq!(s["ok"], true, "{robot}: stage {}", s["stage"]);
        }
        let ik = stage(&doc, "ik");
        assert!(!ik["pick_solutions"].as_array().unwrap().is_empty());
        assert_eq!(stage(&doc, "plan")["collision_free"], true, "{robot}");
        assert!(stage(&doc, "execute")["max_tool_error"].as_f64().unwrap() < 5e-3);
        assert!(stage(&doc, "wipe")["force_rms_error"].as_f64().unwrap() <= 0.2);
        assert!(stage(&doc, "handguide")["max_deviation"].as_f64().unwrap() < 2e-3);
    }
}
