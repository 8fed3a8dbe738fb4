//! Loader parity with pinocchio 4.1 on every URDF of example-robot-data 6.0.0: what pinocchio
//! loads, armkit loads, with the same joints in the same order and the same link poses
//! (fixture from `tools/refgen/urdf_corpus.py`; the URDFs are read from the reference venv,
//! `ARMKIT_ERD_DIR` or `~/.cache/armkit-pinbench/venv/...`, and the test says so when they are
//! absent).

use std::io::Write;
use std::path::PathBuf;

use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::Data;
use armkit_urdf::{load_urdf, UrdfOptions};
use serde_json::Value;

/// example-robot-data's `robots/` directory, if present.
fn robots_dir() -> Option<PathBuf> {
    let dir = match std::env::var_os("ARMKIT_ERD_DIR") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(std::env::var_os("HOME")?).join(
            ".cache/armkit-pinbench/venv/lib/python3.11/site-packages/cmeel.prefix/share/\
             example-robot-data/robots",
        ),
    };
    dir.is_dir().then_some(dir)
}

/// Printed past the test harness's capture, so that a skip is seen.
fn say(line: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// Why `entry` does not match pinocchio, if it does not.
fn compare(entry: &Value, robots: &std::path::Path) -> Result<(), String> {
    let rel = entry["urdf"].as_str().unwrap();
    let options = UrdfOptions {
        // `package://example-robot-data/robots/...` resolves against `share/`.
        package_dirs: robots
            .parent()
            .and_then(|p| p.parent())
            .map(Into::into)
            .into_iter()
            .collect(),
        ..Default::default()
    };
    let loaded = load_urdf(&robots.join(rel), &options);
    if !entry["loads"].as_bool().unwrap() {
        return match loaded {
            Err(_) => Ok(()),
            Ok(_) => Err("pinocchio refuses it, armkit loads it".into()),
        };
    }
    let model = loaded.map_err(|e| e.to_string())?.model;
    let names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    let expected: Vec<&str> = entry["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    if names != expected {
        return Err(format!("joints {names:?}, pinocchio {expected:?}"));
    }
    let mut data = Data::new(&model);
    let mut worst = (0.0f64, String::new());
    for case in entry["cases"].as_array().unwrap() {
        let q: Vec<f64> = case["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        forward_kinematics(&model, &mut data, &q).map_err(|e| e.to_string())?;
        for (link, expected) in case["world_t_link"].as_object().unwrap() {
            let frame = model
                .frames
                .iter()
                .position(|f| f.name == *link && f.kind == armkit::model::FrameKind::Link)
                .ok_or_else(|| format!("no body frame '{link}'"))?;
            let got = frame_placement(&model, &data, frame).to_rows();
            for (k, v) in expected.as_array().unwrap().iter().enumerate() {
                let d = (got[k / 4][k % 4] - v.as_f64().unwrap()).abs();
                if d > worst.0 {
                    worst = (d, link.clone());
                }
            }
        }
    }
    if worst.0 > 1e-9 {
        return Err(format!("link '{}' off by {:e}", worst.1, worst.0));
    }
    Ok(())
}

#[test]
fn example_robot_data_loads_as_in_pinocchio() {
    let Some(robots) = robots_dir() else {
        say("urdf_corpus: SKIPPED, example-robot-data not found (set ARMKIT_ERD_DIR or run /work/shared/bench/pinocchio/setup.sh)");
        return;
    };
    let fixture =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/urdf_corpus.json");
    let fx: Value = serde_json::from_str(&std::fs::read_to_string(fixture).unwrap()).unwrap();
    let entries = fx["urdfs"].as_array().unwrap();
    let mut failures = Vec::new();
    let mut pinocchio_loads = 0;
    for entry in entries {
        pinocchio_loads += usize::from(entry["loads"].as_bool().unwrap());
        if let Err(why) = compare(entry, &robots) {
            failures.push(format!("{}: {why}", entry["urdf"].as_str().unwrap()));
        }
    }
    say(&format!(
        "urdf_corpus: {} URDFs, pinocchio loads {pinocchio_loads}, armkit disagrees on {}",
        entries.len(),
        failures.len()
    ));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
