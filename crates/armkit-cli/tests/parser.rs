//! Every number flag takes a leading minus, through the real parser (`Cli::try_parse_from`)
//! and, for each command, through `run` with the parsed values: a negative first value is a
//! number, never an unknown flag.

use armkit_cli::{run, Cli};
use clap::Parser;
use serde_json::Value;

fn fixtures() -> String {
    format!("{}/../../tests/fixtures", env!("CARGO_MANIFEST_DIR"))
}

/// Parses `args` (after `armkit`); panics with clap's message when it refuses them.
fn parse(args: &[&str]) -> Cli {
    let argv = std::iter::once("armkit").chain(args.iter().copied());
    Cli::try_parse_from(argv).unwrap_or_else(|e| panic!("{args:?}: {e}"))
}

/// Parses and runs `args`; the command's JSON, or the JSON of a job not done.
fn answer(args: &[&str]) -> Value {
    match run(parse(args)) {
        Ok(v) => v,
        Err(e) => match e.downcast::<armkit_cli::NotDone>() {
            Ok(n) => n.value,
            Err(e) => panic!("{args:?}: {e:#}"),
        },
    }
}

/// The error of `args` (parsed: clap took the numbers) and its exit status.
fn error(args: &[&str]) -> (u8, String) {
    let err = run(parse(args)).expect_err("an error");
    (armkit_cli::exit_status(&err), format!("{err:#}"))
}

/// The usage error of `args` (exit status 2).
fn usage_error(args: &[&str]) -> String {
    let (status, message) = error(args);
    assert_eq!(status, 2, "{message}");
    message
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn fk_and_jacobian_take_a_negative_first_joint() {
    let v = answer(&["fk", "--robot", "ur5e", "--q", "-1.2,-1,1,0,0,0"]);
    let w = answer(&["fk", "--robot", "ur5e", "--q", "1.2,-1,1,0,0,0"]);
    // The base joint turns the tool about the base z axis: from +1.2 to −1.2 by −2.4 rad.
    let (p, r) = (numbers(&v["position"]), numbers(&w["position"]));
    let turn = (p[1].atan2(p[0]) - r[1].atan2(r[0]) + 2.4).rem_euclid(std::f64::consts::TAU);
    assert!(
        !(1e-9..=std::f64::consts::TAU - 1e-9).contains(&turn),
        "{p:?} {r:?}"
    );
    assert!((p[0].hypot(p[1]) - r[0].hypot(r[1])).abs() < 1e-12 && (p[2] - r[2]).abs() < 1e-12);
    let j = answer(&["jacobian", "--robot", "ur5e", "--q", "-0.5,0,0,0,0,0"]);
    assert_eq!(j["jacobian"].as_array().unwrap().len(), 6);
}

#[test]
fn ik_takes_negative_pose_seed_and_matrix() {
    let v = answer(&[
        "ik",
        "--robot",
        "ur5e",
        "--pose",
        "-0.45,0.4,0.2,0,1,0,0",
        "--seed",
        "-0.1,-1.57,1.57,-1.57,-1.57,0",
    ]);
    assert_eq!(v["status"], "ok");
    let first = numbers(&v["solutions"][0]);
    assert!(
        (first[1] + 1.57).abs() < 1.5,
        "nearest the seed first: {first:?}"
    );
    let m = answer(&[
        "ik",
        "--robot",
        "ur5e",
        "--matrix",
        "-1,0,0,-0.45, 0,1,0,0.4, 0,0,-1,0.2, 0,0,0,1",
    ]);
    assert_eq!(m["status"], "ok");
}

#[test]
fn dynamics_takes_negative_vectors_and_wrenches() {
    let base = [
        "dynamics",
        "rnea",
        "--robot",
        "ur5e",
        "--q",
        "-1,-1,1,0,0,0",
    ];
    let mut args = base.to_vec();
    args.extend(["--v", "-0.1,0,0,0,0,0", "--a", "-1,0,0,0,0,0"]);
    let tau = numbers(&answer(&args)["tau"]);
    let mut flipped = base.to_vec();
    flipped.extend(["--v", "0.1,0,0,0,0,0", "--a", "1,0,0,0,0,0"]);
    let tau_flipped = numbers(&answer(&flipped)["tau"]);
    // The base joint's torque is odd in (v, a) about the gravity torque, which is zero for it.
    assert!(
        (tau[0] + tau_flipped[0]).abs() < 1e-9,
        "{tau:?} {tau_flipped:?}"
    );
    let mut w = base.to_vec();
    w.extend(["--wrench", "-10,0,0,0,0,0", "--wrench-frame", "tool"]);
    assert!(answer(&w)["tau"].is_array());
    // A negative torque on the base joint: ddq changes by −M⁻¹·e₀, whose first entry is
    // negative (M⁻¹ is positive definite).
    let aba = |tau: &str| {
        numbers(
            &answer(&[
                "dynamics",
                "aba",
                "--robot",
                "ur5e",
                "--q",
                "-1,-1,1,0,0,0",
                "--tau",
                tau,
            ])["ddq"],
        )
    };
    assert!(aba("-1,0,0,0,0,0")[0] - aba("0,0,0,0,0,0")[0] < 0.0);
}

#[test]
fn check_collide_and_plan_take_negative_configurations_and_poses() {
    let mbm = format!("{}/mbm", fixtures());
    let robot = format!("{mbm}/ur5_spherized.urdf");
    let srdf = format!("{mbm}/ur5.srdf");
    let dir = std::env::temp_dir().join(format!("armkit-parser-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("empty_scene.json");
    std::fs::write(&scene, "{}").unwrap();
    let scene = scene.to_string_lossy().into_owned();
    let v = answer(&[
        "check",
        "--robot",
        &robot,
        "--srdf",
        &srdf,
        "--scene",
        &scene,
        "--q",
        "-1.57,-1.57,0,-1.57,-1.57,3.14",
    ]);
    assert_eq!(v["collision"], false);
    let mesh = format!("{}/meshes/box12.stl", fixtures());
    let far = answer(&[
        "collide",
        "--a",
        &mesh,
        "--b",
        &mesh,
        "--pose-b",
        "-1,0,0,-5, 0,-1,0,0, 0,0,1,0, 0,0,0,1",
        "--distance",
    ]);
    assert_eq!(far["collision"], false);
    let near = answer(&[
        "collide",
        "--a",
        &mesh,
        "--b",
        &mesh,
        "--pose-a",
        "-1,0,0,-0.01, 0,-1,0,0, 0,0,1,0, 0,0,0,1",
    ]);
    assert_eq!(near["collision"], true);
    let p = answer(&[
        "plan",
        "--robot",
        &robot,
        "--srdf",
        &srdf,
        "--scene",
        &scene,
        "--start",
        "-1.57,-1.57,0,-1.57,-1.57,0",
        "--goal",
        "-1.2,-1.2,0.3,-1.57,-1.57,0",
        "--time-limit",
        "1",
    ]);
    assert_eq!(p["status"], "exact");
    assert_eq!(numbers(&p["path"][0])[0], -1.57);
    // A goal pose whose first number is negative (x of the tool with the base turned by 2.5).
    let tool = answer(&["fk", "--robot", &robot, "--q", "2.5,-1.2,0.3,-1.57,-1.57,0"]);
    let mut pose = numbers(&tool["position"]);
    pose.extend(numbers(&tool["quaternion_wxyz"]));
    assert!(pose[0] < 0.0, "{pose:?}");
    let pose: Vec<String> = pose.iter().map(|x| x.to_string()).collect();
    let g = answer(&[
        "plan",
        "--robot",
        &robot,
        "--srdf",
        &srdf,
        "--scene",
        &scene,
        "--start",
        "-1.57,-1.57,0,-1.57,-1.57,0",
        "--goal-pose",
        &pose.join(","),
    ]);
    assert_eq!(g["status"], "exact", "{g}");
    // A negative time limit is a number (refused by the command, not by the parser).
    let e = usage_error(&[
        "plan",
        "--robot",
        &robot,
        "--scene",
        &scene,
        "--start",
        "-1,0,0,0,0,0",
        "--goal",
        "1,0,0,0,0,0",
        "--time-limit",
        "-1",
    ]);
    assert!(e.contains("--time-limit"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn traj_and_sim_take_negative_numbers() {
    let dir = std::env::temp_dir().join(format!("armkit-parser-traj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let wp = dir.join("wp.json");
    std::fs::write(&wp, r#"{"waypoints": [[0, 0], [-1, 0.5], [-2, 1]]}"#).unwrap();
    let wp = wp.to_string_lossy().into_owned();
    let v = answer(&[
        "traj",
        "--method",
        "natural",
        "--waypoints",
        &wp,
        "--times",
        "0,1,2",
    ]);
    assert!(v.is_object());
    // A negative velocity limit is a number, refused by the trajectory module.
    let (status, e) = error(&[
        "traj",
        "--method",
        "optimal",
        "--waypoints",
        &wp,
        "--vmax",
        "-1,1",
        "--amax",
        "1,1",
    ]);
    assert_eq!(status, 1, "{e}");
    assert!(e.contains("must be positive"), "{e}");
    for (amax, jmax) in [("-1,1", "1,1"), ("1,1", "-1,1")] {
        let (status, e) = error(&[
            "traj",
            "--method",
            "scurve",
            "--waypoints",
            &wp,
            "--vmax",
            "1,1",
            "--amax",
            amax,
            "--jmax",
            jmax,
        ]);
        assert_eq!(status, 1, "{amax} {jmax}: {e}");
        assert!(e.contains("must be positive"), "{amax} {jmax}: {e}");
    }
    let e = usage_error(&[
        "traj",
        "--method",
        "natural",
        "--waypoints",
        &wp,
        "--times",
        "-1,0",
    ]);
    assert!(e.contains("--times has 2 values, expected 3"), "{e}");
    let s = answer(&[
        "sim",
        "admittance",
        "--robot",
        "ur5e",
        "--scenario",
        "step",
        "--force",
        "-5",
        "--duration",
        "0.2",
    ]);
    assert!(s.is_object());
    let e = usage_error(&["sim", "hybrid", "--robot", "ur5e", "--force", "-5"]);
    assert!(e.contains("--force"), "{e}");
    let e = usage_error(&["sim", "admittance", "--robot", "ur5e", "--mass", "-1"]);
    assert!(e.contains("--mass"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}
