//! `armkit ik` through `ik::run` of the CLI library.

use armkit_cli::ik;

use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::model::presets::preset;
use armkit::spatial::so3;
use armkit::Data;
use serde_json::json;

/// One case through `--cases`.
fn run_case(model: &armkit::Model, case: &serde_json::Value) -> anyhow::Result<serde_json::Value> {
    static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let path = std::env::temp_dir().join(format!("armkit_ik_case_{}_{n}.json", std::process::id()));
    std::fs::write(&path, serde_json::to_string(&json!([case])).unwrap()).unwrap();
    let args = ik::IkArgs {
        cases: Some(path.clone()),
        ..Default::default()
    };
    // A target that is not solved is a printed result with exit status 1 (`NotDone`).
    let out =
        ik::run(model, &args).or_else(|e| e.downcast::<armkit_cli::NotDone>().map(|n| n.value));
    std::fs::remove_file(&path).unwrap();
    Ok(out?[0].clone())
}

fn pose_string(model: &armkit::Model, q: &[f64]) -> String {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    let t = frame_placement(model, &data, model.tip_frame);
    let w = so3::quaternion_to_wxyz(&t.quaternion());
    format!(
        "{},{},{},{},{},{},{}",
        t.translation.x, t.translation.y, t.translation.z, w[0], w[1], w[2], w[3]
    )
}

#[test]
fn ur5_pose_seed_and_all() {
    let model = preset("ur5").unwrap();
    let q = [0.5, -1.0, 1.5, -0.3, 1.0, 2.0];
    let mut args = ik::IkArgs {
        pose: Some(pose_string(&model, &q)),
        ..Default::default()
    };
    let v = ik::run(&model, &args).unwrap();
    assert_eq!(v["solver"], "ur");
    assert_eq!(v["solutions"].as_array().unwrap().len(), 8);
    assert_eq!(v["singular"].as_array().unwrap().len(), 8);
    args.seed = Some("0.5,-1,1.5,-0.3,1,2".into());
    let v = ik::run(&model, &args).unwrap();
    let first: Vec<f64> = serde_json::from_value(v["solutions"][0].clone()).unwrap();
    assert!(
        first.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9),
        "{first:?}"
    );
    args.all = true;
    let v = ik::run(&model, &args).unwrap();
    assert_eq!(v["solutions"].as_array().unwrap().len(), 8 * 64);
}

#[test]
fn matrix_cases_numeric_and_errors() {
    let rm65 = preset("rm65").unwrap();
    let case = json!({"matrix": [[1, 0, 0, 0.3], [0, -1, 0, 0.1], [0, 0, -1, 0.3], [0, 0, 0, 1]]});
    let v = run_case(&rm65, &case).unwrap();
    assert_eq!(v["solver"], "spherical_wrist");
    assert!(!v["solutions"].as_array().unwrap().is_empty());
    let far = json!({"pose": [3.0, 0.0, 0.3, 1, 0, 0, 0]});
    let v = run_case(&rm65, &far).unwrap();
    assert_eq!(v["status"], "unreachable");
    assert!(v["least_squares"].is_array());
    let panda = preset("panda").unwrap();
    let v = run_case(&panda, &json!({"pose": [0.4, 0.1, 0.3, 0, 1, 0, 0]})).unwrap();
    assert_eq!(v["solver"], "numeric");
    assert_eq!(v["status"], "ok");
    assert!(run_case(&panda, &json!({"pose": [1, 2]})).is_err());
    assert!(run_case(&panda, &json!({"matrix": [[1, 0], [0, 1]]})).is_err());
    let path =
        std::env::temp_dir().join(format!("armkit_ik_cli_cases_{}.json", std::process::id()));
    std::fs::write(&path, serde_json::to_string(&json!([case, far])).unwrap()).unwrap();
    let args = ik::IkArgs {
        cases: Some(path.clone()),
        ..Default::default()
    };
    let v = ik::run(&rm65, &args);
    std::fs::remove_file(&path).unwrap();
    // One of the two targets is unreachable: both answers are kept, and the job is not done.
    let not_done = v.unwrap_err().downcast::<armkit_cli::NotDone>().unwrap();
    assert_eq!(not_done.value.as_array().unwrap().len(), 2);
    assert_eq!(not_done.value[1]["status"], "unreachable");
    assert!(not_done.reason.contains("1 of 2"), "{}", not_done.reason);
}

#[test]
fn bench_reports_a_median() {
    let v = ik::bench(&preset("ur5").unwrap()).unwrap();
    assert_eq!(v["solver"], "ur");
    assert!(v["median_ns"].as_f64().unwrap() > 0.0);
}
