//! The exit status of every command, through the binary: 0 the job was done, 1 it could not be
//! done (with the JSON result still on stdout where the command got that far), 2 a usage
//! error (nothing on stdout).

mod common;

use std::path::{Path, PathBuf};

use common::{armkit, path};
use serde_json::Value;

/// Asserts the status; for 0 and for a 1 with `json_on_failure`, that stdout is JSON (returned);
/// for 2 that stdout is empty and stderr says something.
fn expect(status: i32, args: &[&str], json_on_failure: bool) -> Value {
    let (code, stdout, stderr) = armkit(args);
    assert_eq!(code, status, "{args:?}\nstdout: {stdout}\nstderr: {stderr}");
    match status {
        2 => {
            assert!(stdout.is_empty(), "{args:?}: usage error printed {stdout}");
            assert!(!stderr.trim().is_empty(), "{args:?}: no message");
            Value::Null
        }
        1 if !json_on_failure => {
            assert!(stderr.contains("error"), "{args:?}: {stderr}");
            Value::Null
        }
        _ => serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{args:?}: {e}: {stdout}")),
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("armkit-exit-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn robots_fk_jacobian() {
    expect(0, &["robots"], false);
    expect(2, &["robots", "--bogus"], false);
    expect(0, &["fk", "--robot", "ur5e", "--q", "0,0,0,0,0,0"], false);
    expect(2, &["fk", "--robot", "ur5e", "--q", "0,0"], false);
    expect(2, &["fk", "--robot", "ur5e", "--q", "0,a,0,0,0,0"], false);
    expect(1, &["fk", "--robot", "no_such_robot", "--q", "0"], false);
    expect(
        1,
        &[
            "fk",
            "--robot",
            "ur5e",
            "--q",
            "0,0,0,0,0,0",
            "--frame",
            "nope",
        ],
        false,
    );
    let dir = scratch("fk");
    let cases = write(&dir, "cases.json", r#"[{"q": [0,0,0,0,0,0]}, {"q": [1]}]"#);
    // One case fails: both answers printed, status 1.
    let v = expect(1, &["fk", "--robot", "ur5e", "--cases", &cases], true);
    assert!(
        v[0]["position"].is_array() && v[1]["error"].is_string(),
        "{v}"
    );
    expect(
        0,
        &["jacobian", "--robot", "panda", "--q", "0,0,0,-1.5,0,1.5,0"],
        false,
    );
    expect(2, &["jacobian", "--robot", "panda", "--q", "0,0,0"], false);
    expect(
        2,
        &[
            "jacobian",
            "--robot",
            "panda",
            "--q",
            "0,0,0,0,0,0,0",
            "--reference",
            "x",
        ],
        false,
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn ik_and_dynamics() {
    expect(
        0,
        &["ik", "--robot", "ur5e", "--pose", "-0.45,0.4,0.2,0,1,0,0"],
        false,
    );
    let v = expect(
        1,
        &["ik", "--robot", "ur5e", "--pose", "3,0,0,1,0,0,0"],
        true,
    );
    assert_eq!(v["status"], "unreachable");
    assert!(v["least_squares"].is_array());
    expect(2, &["ik", "--robot", "ur5e", "--pose", "0.4,0.1"], false);
    expect(
        2,
        &["ik", "--robot", "ur5e", "--pose", "0.4,0.1,0.2,0,0,0,0"],
        false,
    );
    expect(
        2,
        &[
            "ik",
            "--robot",
            "ur5e",
            "--pose",
            "-0.45,0.4,0.2,0,1,0,0",
            "--seed",
            "0,1",
        ],
        false,
    );
    expect(2, &["ik", "--robot", "ur5e"], false);
    expect(
        0,
        &["dynamics", "rnea", "--robot", "ur5e", "--q", "0,-1,1,0,0,0"],
        false,
    );
    expect(
        2,
        &[
            "dynamics",
            "rnea",
            "--robot",
            "ur5e",
            "--q",
            "0,-1,1,0,0,0",
            "--v",
            "1",
        ],
        false,
    );
    expect(
        2,
        &["dynamics", "nope", "--robot", "ur5e", "--q", "0,-1,1,0,0,0"],
        false,
    );
    let dh = path("examples/rm65.toml");
    // A DH file without inertias: the dynamics cannot be computed.
    expect(
        1,
        &["dynamics", "rnea", "--robot", &dh, "--q", "0,0,0,0,0,0"],
        false,
    );
}

#[test]
fn traj_and_calibrate() {
    let dir = scratch("traj");
    let wp = write(
        &dir,
        "wp.json",
        r#"{"waypoints": [[0, 0], [1, 0.5]], "v_max": [1, 1], "a_max": [2, 2]}"#,
    );
    expect(
        0,
        &["traj", "--method", "optimal", "--waypoints", &wp],
        false,
    );
    expect(
        2,
        &[
            "traj",
            "--method",
            "optimal",
            "--waypoints",
            &wp,
            "--vmax",
            "1",
        ],
        false,
    );
    expect(
        2,
        &["traj", "--method", "teleport", "--waypoints", &wp],
        false,
    );
    let bad = write(&dir, "bad.json", r#"{"waypoints": [[0, 0], [1]]}"#);
    expect(
        1,
        &["traj", "--method", "natural", "--waypoints", &bad],
        false,
    );
    let poses = path("examples/hand_eye_poses.csv");
    expect(0, &["calibrate", "hand-eye", "--input", &poses], false);
    expect(
        2,
        &[
            "calibrate",
            "hand-eye",
            "--input",
            &poses,
            "--method",
            "magic",
        ],
        false,
    );
    // Degenerate data: the same motion over and over.
    let row = "0.1,0.2,0.3,1,0,0,0,0.4,0.5,0.6,1,0,0,0\n";
    let same = write(&dir, "same.csv", &row.repeat(6));
    expect(1, &["calibrate", "hand-eye", "--input", &same], false);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn check_collide_plan_view() {
    let robot = path("tests/fixtures/mbm/ur5_spherized.urdf");
    let srdf = path("tests/fixtures/mbm/ur5.srdf");
    let scene = path("examples/mbm_table_pick_0.json");
    let start = "1.57,-1.5707,0,-1.5707,-1.57,3.14";
    let goal = "1.438775553350176,-0.6875404909857841,1.43409606187095,-0.7445397051423589,1.589182367635896,-3.14159265";
    let base = ["--robot", &robot, "--srdf", &srdf, "--scene", &scene];
    let args = |head: &[&'static str], tail: &[&str]| -> Vec<String> {
        head.iter()
            .map(|s| s.to_string())
            .chain(base.iter().map(|s| s.to_string()))
            .chain(tail.iter().map(|s| s.to_string()))
            .collect()
    };
    let run = |status: i32, a: Vec<String>, json: bool| {
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        expect(status, &a, json)
    };
    // A collision is an answer, not a failure.
    run(0, args(&["check"], &["--q", start]), false);
    run(0, args(&["check"], &["--q", "0,0,0,0,0,0"]), false);
    run(2, args(&["check"], &["--q", "0,0"]), false);
    run(
        1,
        vec![
            "check".into(),
            "--robot".into(),
            robot.clone(),
            "--scene".into(),
            "/no/such.json".into(),
            "--q".into(),
            start.into(),
        ],
        false,
    );
    let dir = scratch("plan");
    let out = dir.join("path.json").to_string_lossy().into_owned();
    let v = run(
        0,
        args(&["plan"], &["--start", start, "--goal", goal, "-o", &out]),
        false,
    );
    assert_eq!(v["status"], "exact");
    // A start in collision (the elbow folded back onto the arm): a result, status 1.
    let v = run(
        1,
        args(&["plan"], &["--start", "0,0,3,0,0,0", "--goal", goal]),
        true,
    );
    assert_eq!(v["status"], "invalid_start");
    assert!(v["reason"].is_string());
    // No path within a microsecond.
    let v = run(
        1,
        args(
            &["plan"],
            &["--start", start, "--goal", goal, "--time-limit", "1e-6"],
        ),
        true,
    );
    assert!(
        v["status"] == "timeout" || v["status"] == "approximate",
        "{v}"
    );
    run(2, args(&["plan"], &["--start", start]), false);
    run(
        2,
        args(&["plan"], &["--start", start, "--goal", "0,0,0"]),
        false,
    );
    run(
        2,
        args(&["plan"], &["--start", start, "--goal", "nan,0,0,0,0,0"]),
        false,
    );
    run(
        2,
        args(
            &["plan"],
            &["--start", start, "--goal", goal, "--planner", "prm"],
        ),
        false,
    );
    let html = dir.join("view.html").to_string_lossy().into_owned();
    expect(
        0,
        &[
            "view", "--robot", &robot, "--path", &out, "--scene", &scene, "-o", &html,
        ],
        false,
    );
    assert!(std::fs::read_to_string(&html).unwrap().contains("<html"));
    expect(
        1,
        &[
            "view",
            "--robot",
            &robot,
            "--path",
            "/no/such/path.json",
            "-o",
            &html,
        ],
        false,
    );
    expect(2, &["view", "--robot", &robot, "--fps", "fast"], false);
    let cases = path("tests/fixtures/collision_cases.json");
    expect(0, &["collide", "--cases", &cases], false);
    expect(1, &["collide", "--cases", "/no/such/cases.json"], false);
    expect(
        2,
        &["collide", "--cases", &cases, "--pose-a", "1,0,0"],
        false,
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bench_sim_demo() {
    expect(
        0,
        &["bench", "kinematics", "--robot", "ur5e", "--json"],
        false,
    );
    expect(2, &["bench", "everything", "--robot", "ur5e"], false);
    expect(
        1,
        &[
            "bench",
            "plan",
            "--robot",
            "ur5e",
            "--problems",
            "/no/such.json",
        ],
        false,
    );
    expect(
        0,
        &["sim", "hybrid", "--robot", "ur5e", "--duration", "0.3"],
        false,
    );
    expect(
        2,
        &["sim", "admittance", "--robot", "ur5e", "--mass", "-1"],
        false,
    );
    expect(
        2,
        &["sim", "admittance", "--robot", "ur5e", "--mass", "heavy"],
        false,
    );
    expect(1, &["sim", "admittance", "--robot", "no_such_robot"], false);
    expect(2, &["demo", "--seed", "-1"], false);
    expect(1, &["demo", "--robot", "no_such_robot", "--json"], false);
}
