//! `armkit plan` and `armkit bench plan` end to end on a MotionBenchMaker UR5 problem, and their
//! bad-input exits.

mod common;

use common::armkit;
use serde_json::Value;

fn fixtures() -> String {
    format!("{}/../../tests/fixtures/mbm", env!("CARGO_MANIFEST_DIR"))
}

/// Writes problem `index` of `scene` as a scene file; returns its path, start and first goal.
fn problem(scene: &str, index: usize, dir: &std::path::Path) -> (String, String, String) {
    let all: Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{}/ur5_problems.json", fixtures())).unwrap(),
    )
    .unwrap();
    let p = &all["problems"][scene][index];
    let path = dir.join(format!("{scene}_{index}.json"));
    std::fs::write(&path, p.to_string()).unwrap();
    let q = |v: &Value| {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    (
        path.to_string_lossy().into_owned(),
        q(&p["start"]),
        q(&p["goals"][0]),
    )
}

#[test]
fn plan_writes_a_path_and_rejects_bad_input() {
    let dir = std::env::temp_dir().join(format!("armkit-plan-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (scene, start, goal) = problem("table_pick", 0, &dir);
    let robot = format!("{}/ur5_spherized.urdf", fixtures());
    let srdf = format!("{}/ur5.srdf", fixtures());
    let out = dir.join("path.json");
    let base = [
        "plan", "--robot", &robot, "--srdf", &srdf, "--scene", &scene, "--start", &start,
    ];
    let mut args = base.to_vec();
    args.extend(["--goal", &goal, "--simplify", "--seed", "3", "-o"]);
    let out_s = out.to_string_lossy().into_owned();
    args.push(&out_s);
    let (code, stdout, stderr) = armkit(&args);
    assert_eq!(code, 0, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["status"], "exact");
    assert!(v["path"].as_array().unwrap().len() >= 2);
    assert!(
        v["path_length"].as_f64().unwrap() <= v["path_length_initial"].as_f64().unwrap() + 1e-9
    );
    for key in ["planning_time_us", "collision_checks"] {
        assert!(v[key].is_number(), "{key}");
    }
    let written: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(written, v);
    // Same seed, same path.
    let (_, again, _) = armkit(&args);
    let again: Value = serde_json::from_str(&again).unwrap();
    assert_eq!(again["path"], v["path"]);

    // Bad input: wrong length (usage, 2), NaN (2), unknown planner (2), empty scene file (1),
    // a goal pose of three numbers (2). Start or goal in collision
    // give a status (the planning crate's conformance suite).
    let mut a = base.to_vec();
    a.extend(["--goal", "0,0,0"]);
    assert_eq!(armkit(&a).0, 2);
    let mut a = base.to_vec();
    a.extend(["--goal", "nan,0,0,0,0,0"]);
    let (code, _, stderr) = armkit(&a);
    assert_eq!(code, 2);
    assert!(stderr.contains("not finite"), "{stderr}");
    let mut a = base.to_vec();
    a.extend(["--goal", &goal, "--planner", "prm"]);
    assert_eq!(armkit(&a).0, 2);
    let mut a = base.to_vec();
    a.extend(["--goal-pose", "0.5,0,0.5"]);
    assert_eq!(armkit(&a).0, 2);
    let empty = dir.join("empty.json");
    std::fs::write(&empty, "").unwrap();
    let empty_s = empty.to_string_lossy().into_owned();
    let (code, _, stderr) = armkit(&[
        "plan", "--robot", &robot, "--scene", &empty_s, "--start", &start, "--goal", &goal,
    ]);
    assert_eq!(code, 1);
    assert!(stderr.contains("scene"), "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bench_plan_prints_one_line_per_problem_and_a_summary() {
    let dir = std::env::temp_dir().join(format!("armkit-bench-plan-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut all: Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{}/ur5_problems.json", fixtures())).unwrap(),
    )
    .unwrap();
    let few: Vec<Value> = all["problems"]["box"].as_array().unwrap()[..3].to_vec();
    all["problems"] = serde_json::json!({ "box": few });
    let file = dir.join("few.json");
    std::fs::write(&file, all.to_string()).unwrap();
    let robot = format!("{}/ur5_spherized.urdf", fixtures());
    let srdf = format!("{}/ur5.srdf", fixtures());
    let (code, stdout, stderr) = armkit(&[
        "bench",
        "plan",
        "--robot",
        &robot,
        "--srdf",
        &srdf,
        "--problems",
        &file.to_string_lossy(),
        "--simplify",
        "--json",
        "--batch-width",
        "16",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let (lines, summary) = stdout.split_at(stdout.find("\n{\n").unwrap());
    let rows: Vec<Value> = lines
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 3);
    for r in &rows {
        assert_eq!(r["solved"], true, "{r}");
        assert_eq!(r["path_valid"], true, "{r}");
        for key in [
            "scene",
            "index",
            "planning_time_us",
            "simplify_time_us",
            "path_length_initial",
            "path_length_simplified",
            "collision_checks",
        ] {
            assert!(!r[key].is_null(), "{key}");
        }
    }
    let summary: Value = serde_json::from_str(summary).unwrap();
    assert_eq!(summary["scenes"]["box"]["solved"], 3);
    assert!(summary["scenes"]["all"]["planning_time_us_p95"].is_number());
    assert_eq!(summary["batch_width"], 16);
    let (code, _, stderr) = armkit(&[
        "bench",
        "plan",
        "--robot",
        &robot,
        "--problems",
        &file.to_string_lossy(),
        "--batch-width",
        "12",
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("8 or 16"), "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `armkit bench collision` times both checkers on an MBM scene; about half of the random
/// configurations collide with the table_pick scene, and the sphere checker is the cheap one.
#[test]
fn bench_collision_reports_both_checkers() {
    let m = fixtures();
    let (code, out, err) = armkit(&[
        "bench",
        "collision",
        "--robot",
        &format!("{m}/ur5_spherized.urdf"),
        "--srdf",
        &format!("{m}/ur5.srdf"),
        "--problems",
        &format!("{m}/ur5_problems.json"),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let fraction = v["colliding_fraction"].as_f64().unwrap();
    assert!(fraction > 0.05 && fraction < 0.95, "{fraction}");
    // Timings are reported, not compared (speed targets live in the benchmarks).
    for key in [
        "sphere_check_ns",
        "sphere_batch_ns_per_configuration",
        "geometry_check_ns",
    ] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}");
    }
    let (code, _, err) = armkit(&[
        "bench",
        "collision",
        "--robot",
        &format!("{m}/ur5_spherized.urdf"),
        "--problems",
        "/nonexistent.json",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot read"), "{err}");
}

/// `x,y,z,qw,qx,qy,qz` of the tool frame at configuration `q` (comma-separated), from
/// `armkit fk`.
fn tool_pose(robot: &str, q: &str) -> (String, Vec<f64>) {
    let (code, stdout, stderr) = armkit(&["fk", "--robot", robot, "--q", q]);
    assert_eq!(code, 0, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    let mut pose: Vec<f64> = Vec::new();
    for key in ["position", "quaternion_wxyz"] {
        pose.extend(
            v[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap()),
        );
    }
    let text = pose
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(",");
    (text, pose)
}

/// Distance between two poses `[x, y, z, qw, qx, qy, qz]`: position \[m\] plus rotation angle
/// \[rad\].
fn pose_distance(a: &[f64], b: &[f64]) -> f64 {
    let dp = (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
    let dot = (3..7).map(|i| a[i] * b[i]).sum::<f64>().abs().min(1.0);
    dp + 2.0 * dot.acos()
}

#[test]
fn plan_to_a_goal_pose() {
    let dir = std::env::temp_dir().join(format!("armkit-goal-pose-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let robot = format!("{}/ur5_spherized.urdf", fixtures());
    let srdf = format!("{}/ur5.srdf", fixtures());
    // MotionBenchMaker problems given as the tool pose of their goal configuration.
    for (scene_name, index) in [
        ("table_pick", 0),
        ("box", 2),
        ("bookshelf_small", 4),
        ("table_under_pick", 1),
    ] {
        let (scene, start, goal) = problem(scene_name, index, &dir);
        let (pose, target) = tool_pose(&robot, &goal);
        let (code, stdout, stderr) = armkit(&[
            "plan",
            "--robot",
            &robot,
            "--srdf",
            &srdf,
            "--scene",
            &scene,
            "--start",
            &start,
            "--goal-pose",
            &pose,
            "--simplify",
            "--goal-frame",
            "tool0",
        ]);
        assert_eq!(code, 0, "{scene_name} {index}: {stderr}");
        let v: Value = serde_json::from_str(&stdout).unwrap();
        assert_eq!(v["status"], "exact", "{scene_name} {index}");
        assert!(v["goals"].as_u64().unwrap() >= 1);
        let path = v["path"].as_array().unwrap();
        let last: Vec<String> = path
            .last()
            .unwrap()
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.to_string())
            .collect();
        assert_eq!(
            path.last(),
            Some(&v["goal"]),
            "the path ends at the goal it names"
        );
        let (_, reached) = tool_pose(&robot, &last.join(","));
        assert!(
            pose_distance(&reached, &target) < 1e-6,
            "{scene_name} {index}: {reached:?} vs {target:?}"
        );
        // The reached goal is collision-free under `armkit check`.
        let (code, stdout, _) = armkit(&[
            "check",
            "--robot",
            &robot,
            "--srdf",
            &srdf,
            "--scene",
            &scene,
            "--q",
            &last.join(","),
        ]);
        assert_eq!(code, 0);
        assert_eq!(
            serde_json::from_str::<Value>(&stdout).unwrap()["collision"],
            false
        );
    }
    // Unreachable: 3 m away.
    let (scene, start, goal) = problem("table_pick", 0, &dir);
    let (code, stdout, stderr) = armkit(&[
        "plan",
        "--robot",
        &robot,
        "--srdf",
        &srdf,
        "--scene",
        &scene,
        "--start",
        &start,
        "--goal-pose",
        "3,0,0.9,1,0,0,0",
    ]);
    assert_eq!(code, 1, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["status"], "invalid_goal");
    assert!(v["reason"].as_str().unwrap().contains("unreachable"), "{v}");
    // Reachable, but a box around the tool makes every IK solution collide.
    let (pose, target) = tool_pose(&robot, &goal);
    let boxed = dir.join("boxed.json");
    std::fs::write(
        &boxed,
        serde_json::json!({"box": [{"name": "b", "half_extents": [0.05, 0.05, 0.05],
            "position": [target[0], target[1], target[2]],
            "orientation_quat_xyzw": [0.0, 0.0, 0.0, 1.0]}]})
        .to_string(),
    )
    .unwrap();
    let boxed = boxed.to_string_lossy().into_owned();
    let (code, stdout, stderr) = armkit(&[
        "plan",
        "--robot",
        &robot,
        "--srdf",
        &srdf,
        "--scene",
        &boxed,
        "--start",
        &start,
        "--goal-pose",
        &pose,
    ]);
    assert_eq!(code, 1, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["status"], "invalid_goal");
    let reason = v["reason"].as_str().unwrap();
    assert!(
        reason.contains("IK solutions") && reason.contains("collision"),
        "{reason}"
    );
    assert!(v["goals"].as_u64().unwrap() >= 2, "{v}");
    std::fs::remove_dir_all(&dir).ok();
}
