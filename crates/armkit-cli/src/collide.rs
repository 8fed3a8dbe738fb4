//! `armkit collide`: the five collision queries between two meshes, or a file of cases.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{bail, Context};
use armkit_collision::wire::isometry_from_row_major;
use armkit_collision::{
    contacts, distance, intersects, time_of_contact, within_distance, ContinuousOptions,
    PoseMotion, Shape, TriangleMesh,
};
use nalgebra::{Isometry3, Point3, Vector3};
use serde_json::{json, Value};

use crate::input::UsageError;

/// Arguments of `armkit collide`.
#[derive(clap::Args, Debug, Clone)]
pub struct CollideArgs {
    /// Mesh file of object A (STL, OBJ or DAE).
    #[arg(long, required_unless_present = "cases")]
    pub a: Option<PathBuf>,
    /// Pose of A: 16 numbers of a 4×4 matrix, row-major (default identity).
    #[arg(long = "pose-a", allow_hyphen_values = true, conflicts_with = "cases")]
    pub pose_a: Option<String>,
    /// Mesh file of object B.
    #[arg(long, required_unless_present = "cases")]
    pub b: Option<PathBuf>,
    /// Pose of B: 16 numbers, row-major (default identity).
    #[arg(long = "pose-b", allow_hyphen_values = true, conflicts_with = "cases")]
    pub pose_b: Option<String>,
    /// Also compute the minimum distance and closest points.
    #[arg(long)]
    pub distance: bool,
    /// Also compute contact points, normals and depths.
    #[arg(long)]
    pub contacts: bool,
    /// Also report whether A and B are closer than this \[m\].
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// JSON file of cases: {"meshes": {name: {"file"}}, "discrete": [...], "continuous": [...]}.
    #[arg(long, conflicts_with_all = ["a", "b"])]
    pub cases: Option<PathBuf>,
}

/// Runs `armkit collide` and returns the JSON it prints.
pub fn run(args: &CollideArgs) -> anyhow::Result<Value> {
    if let Some(cases) = &args.cases {
        return run_cases(cases);
    }
    let (Some(a), Some(b)) = (&args.a, &args.b) else {
        bail!("--a and --b are required without --cases")
    };
    let sa = load(a)?;
    let sb = load(b)?;
    let pa = parse_pose("pose-a", args.pose_a.as_deref())?;
    let pb = parse_pose("pose-b", args.pose_b.as_deref())?;
    let mut out = json!({ "collision": intersects(&sa, &pa, &sb, &pb)? });
    if args.distance {
        let d = distance(&sa, &pa, &sb, &pb)?;
        out["distance"] = json!(d.distance);
        out["closest_points"] = json!([point(&d.point_a), point(&d.point_b)]);
    }
    if args.contacts {
        out["contacts"] = contacts_json(&sa, &pa, &sb, &pb)?;
    }
    if let Some(t) = args.tolerance {
        out["within_tolerance"] = json!(within_distance(&sa, &pa, &sb, &pb, t)?);
    }
    Ok(out)
}

fn run_cases(path: &Path) -> anyhow::Result<Value> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let v: Value =
        serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut meshes: HashMap<String, Arc<Shape>> = HashMap::new();
    for (name, m) in v["meshes"]
        .as_object()
        .context("\"meshes\" must be an object")?
    {
        let file = m["file"]
            .as_str()
            .with_context(|| format!("mesh {name}: \"file\" missing"))?;
        meshes.insert(name.clone(), Arc::new(load(&dir.join(file))?));
    }
    let get = |c: &Value, key: &str| -> anyhow::Result<Arc<Shape>> {
        let n = c[key]
            .as_str()
            .with_context(|| format!("case field {key:?} missing"))?;
        meshes
            .get(n)
            .cloned()
            .with_context(|| format!("unknown mesh {n:?}"))
    };
    let mut results = Vec::new();
    for c in v["discrete"]
        .as_array()
        .map(Vec::as_slice)
        .unwrap_or_default()
    {
        let name = c["name"].as_str().unwrap_or_default();
        let (a, b) = (get(c, "A")?, get(c, "B")?);
        let pa = pose_value(&c["pose_A"]).with_context(|| format!("{name}: pose_A"))?;
        let pb = pose_value(&c["pose_B"]).with_context(|| format!("{name}: pose_B"))?;
        let d = distance(&a, &pa, &b, &pb)?;
        results.push(json!({
            "name": name,
            "collision": intersects(&a, &pa, &b, &pb)?,
            "distance": d.distance,
            "closest_points": [point(&d.point_a), point(&d.point_b)],
            "contacts": contacts_json(&a, &pa, &b, &pb)?,
            "time_of_contact": null,
        }));
    }
    for c in v["continuous"]
        .as_array()
        .map(Vec::as_slice)
        .unwrap_or_default()
    {
        let name = c["name"].as_str().unwrap_or_default();
        let (a, b) = (get(c, "A")?, get(c, "B")?);
        let motion = PoseMotion {
            start: pose_value(&c["A_start"]).with_context(|| format!("{name}: A_start"))?,
            end: pose_value(&c["A_end"]).with_context(|| format!("{name}: A_end"))?,
        };
        let pb = pose_value(&c["pose_B"]).with_context(|| format!("{name}: pose_B"))?;
        let toc = time_of_contact(&a, &motion, &b, &pb, &ContinuousOptions::default())?;
        let d = distance(&a, &motion.start, &b, &pb)?;
        results.push(json!({
            "name": name,
            "collision": toc.is_some(),
            "distance": d.distance,
            "closest_points": [point(&d.point_a), point(&d.point_b)],
            "contacts": [],
            "time_of_contact": toc,
        }));
    }
    Ok(Value::Array(results))
}

fn load(path: &Path) -> anyhow::Result<Shape> {
    Ok(Shape::mesh(Arc::new(TriangleMesh::load(
        path,
        Vector3::repeat(1.0),
    )?)))
}

fn contacts_json(
    a: &Shape,
    pa: &Isometry3<f64>,
    b: &Shape,
    pb: &Isometry3<f64>,
) -> anyhow::Result<Value> {
    let mut out = Vec::new();
    contacts(a, pa, b, pb, &mut out)?;
    Ok(out
        .iter()
        .map(|c| json!({"point": point(&c.point), "normal": [c.normal.x, c.normal.y, c.normal.z], "depth": c.depth}))
        .collect())
}

fn point(p: &Point3<f64>) -> Value {
    json!([p.x, p.y, p.z])
}

/// Pose from "16 numbers, row-major" separated by spaces or commas; identity when absent.
fn parse_pose(what: &str, s: Option<&str>) -> anyhow::Result<Isometry3<f64>> {
    let Some(s) = s else {
        return Ok(Isometry3::identity());
    };
    let nums = crate::input::numbers_n(what, s, 16)?;
    isometry_from_row_major(&nums).map_err(|e| UsageError(format!("--{what}: {e}")).into())
}

/// Pose from JSON: 16 numbers or 4 rows of 4, row-major.
fn pose_value(v: &Value) -> anyhow::Result<Isometry3<f64>> {
    let rows = v.as_array().context("pose must be an array")?;
    let mut nums = Vec::with_capacity(16);
    for r in rows {
        match r {
            Value::Array(cols) => {
                for x in cols {
                    nums.push(x.as_f64().context("pose entries must be numbers")?);
                }
            }
            x => nums.push(x.as_f64().context("pose entries must be numbers")?),
        }
    }
    Ok(isometry_from_row_major(&nums)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixtures() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
    }

    #[test]
    fn cases_file_runs_and_matches_fcl_collision_flags() {
        let path = fixtures().join("collision_cases.json");
        let out = run(&CollideArgs {
            a: None,
            pose_a: None,
            b: None,
            pose_b: None,
            distance: false,
            contacts: false,
            tolerance: None,
            cases: Some(path.clone()),
        })
        .unwrap();
        let reference: Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let by_name: HashMap<&str, &Value> = out
            .as_array()
            .unwrap()
            .iter()
            .map(|c| (c["name"].as_str().unwrap(), c))
            .collect();
        for c in reference["discrete"].as_array().unwrap() {
            let got = by_name[c["name"].as_str().unwrap()];
            assert_eq!(got["collision"], c["collision"], "{}", c["name"]);
        }
        for c in reference["continuous"].as_array().unwrap() {
            let got = by_name[c["name"].as_str().unwrap()];
            assert_eq!(
                got["time_of_contact"].is_null(),
                c["time_of_contact"].is_null(),
                "{}",
                c["name"]
            );
        }
    }

    #[test]
    fn single_pair_and_bad_input() {
        let m = fixtures().join("meshes/box12.stl");
        let mut args = CollideArgs {
            a: Some(m.clone()),
            pose_a: None,
            b: Some(m),
            pose_b: Some("1 0 0 0.5  0 1 0 0  0 0 1 0  0 0 0 1".into()),
            distance: true,
            contacts: true,
            tolerance: Some(0.31),
            cases: None,
        };
        let out = run(&args).unwrap();
        assert_eq!(out["collision"], false);
        assert!((out["distance"].as_f64().unwrap() - 0.3).abs() < 1e-6);
        assert_eq!(out["within_tolerance"], true);
        args.pose_b = Some("1 0 0 nan 0 1 0 0 0 0 1 0 0 0 0 1".into());
        assert!(run(&args).is_err());
        args.pose_b = Some("1 2 3".into());
        assert!(run(&args).is_err());
        args.a = Some(PathBuf::from("/nonexistent.stl"));
        assert!(run(&args).is_err());
    }
}
