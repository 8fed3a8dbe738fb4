//! Agreement with FCL and coal on the fixtures made by tools/refgen/collision.py.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use armkit_collision::wire::isometry_from_row_major;
use armkit_collision::{
    colliding_features, contacts, distance, intersects, time_of_contact, within_distance,
    ContinuousOptions, PoseMotion, Shape, TriangleMesh,
};
use nalgebra::{Isometry3, Vector3};
use serde_json::Value;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

fn load() -> (Value, HashMap<String, Arc<Shape>>) {
    let dir = fixtures();
    let text = std::fs::read_to_string(dir.join("collision_cases.json")).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    let mut shapes = HashMap::new();
    for (name, m) in v["meshes"].as_object().unwrap() {
        let mesh = TriangleMesh::load(&dir.join(m["file"].as_str().unwrap()), Vector3::repeat(1.0))
            .unwrap();
        assert_eq!(
            mesh.triangles().len() as u64,
            m["triangles"].as_u64().unwrap(),
            "{name}"
        );
        shapes.insert(name.clone(), Arc::new(Shape::mesh(Arc::new(mesh))));
    }
    (v, shapes)
}

fn pose(v: &Value) -> Isometry3<f64> {
    let flat: Vec<f64> = v
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
        .collect();
    isometry_from_row_major(&flat).unwrap()
}

fn primitive(v: &Value) -> Shape {
    let f = |k: &str| v[k].as_f64().unwrap();
    match v["type"].as_str().unwrap() {
        "box" => {
            let h: Vec<f64> = v["half_extents"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            Shape::cuboid(Vector3::new(h[0], h[1], h[2])).unwrap()
        }
        "sphere" => Shape::sphere(f("radius")).unwrap(),
        "cylinder" => Shape::cylinder(f("radius"), f("length")).unwrap(),
        "capsule" => Shape::capsule(f("radius"), f("length")).unwrap(),
        other => panic!("unknown primitive {other}"),
    }
}

#[test]
fn mesh_pairs_match_fcl_and_coal() {
    let (v, shapes) = load();
    let cases = v["discrete"].as_array().unwrap();
    assert!(cases.len() >= 20);
    let mut features = Vec::new();
    let mut contact_out = Vec::new();
    let mut points_close = 0;
    let mut separated = 0;
    for c in cases {
        let name = c["name"].as_str().unwrap();
        let a = &shapes[c["A"].as_str().unwrap()];
        let b = &shapes[c["B"].as_str().unwrap()];
        let (pa, pb) = (pose(&c["pose_A"]), pose(&c["pose_B"]));
        let expected = c["collision"].as_bool().unwrap();
        assert_eq!(
            intersects(a, &pa, b, &pb).unwrap(),
            expected,
            "{name}: collision"
        );
        assert_eq!(
            colliding_features(a, &pa, b, &pb, &mut features).unwrap(),
            expected,
            "{name}"
        );
        assert!(features
            .iter()
            .all(|f| f.triangle_a.is_some() && f.triangle_b.is_some()));
        assert_eq!(
            contacts(a, &pa, b, &pb, &mut contact_out).unwrap(),
            expected,
            "{name}: contacts"
        );
        let d = distance(a, &pa, b, &pb).unwrap();
        if expected {
            assert!(
                d.distance.abs() < 1e-12,
                "{name}: distance {} on contact",
                d.distance
            );
            assert!(within_distance(a, &pa, b, &pb, 1e-9).unwrap());
            continue;
        }
        separated += 1;
        let want = c["distance"].as_f64().unwrap();
        assert!(
            (d.distance - want).abs() < 1e-6,
            "{name}: distance {} vs FCL {want}",
            d.distance
        );
        assert!(
            (c["coal_distance"].as_f64().unwrap() - d.distance).abs() < 1e-6,
            "{name}: coal"
        );
        // Closest points: consistent with the distance, and FCL's pair when it is unique.
        assert!(
            ((d.point_a - d.point_b).norm() - d.distance).abs() < 1e-9,
            "{name}: points"
        );
        let fp: Vec<Vec<f64>> = c["closest_points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                p.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            })
            .collect();
        let near = |p: &nalgebra::Point3<f64>, q: &[f64]| {
            (p.coords - Vector3::new(q[0], q[1], q[2])).norm() < 1e-5
        };
        if near(&d.point_a, &fp[0]) && near(&d.point_b, &fp[1]) {
            points_close += 1;
        }
        assert!(
            within_distance(a, &pa, b, &pb, want * 1.001 + 1e-9).unwrap(),
            "{name}: tolerance above"
        );
        assert!(
            !within_distance(a, &pa, b, &pb, want * 0.999).unwrap(),
            "{name}: tolerance below"
        );
    }
    println!("closest points equal to FCL's on {points_close}/{separated} separated cases");
}

#[test]
fn primitive_pairs_match_coal_signed_distance() {
    let (v, _) = load();
    for c in v["primitives"].as_array().unwrap() {
        let name = c["name"].as_str().unwrap();
        let (a, b) = (primitive(&c["A"]), primitive(&c["B"]));
        let (pa, pb) = (pose(&c["pose_A"]), pose(&c["pose_B"]));
        assert_eq!(
            intersects(&a, &pa, &b, &pb).unwrap(),
            c["collision"].as_bool().unwrap(),
            "{name}"
        );
        let d = distance(&a, &pa, &b, &pb).unwrap();
        let want = c["distance"].as_f64().unwrap();
        // coal's GJK on cylinders converges to ~1e-7; EPA depths agree to ~1e-6.
        assert!(
            (d.distance - want).abs() < 2e-6,
            "{name}: signed distance {} vs coal {want}",
            d.distance
        );
        let mut out = Vec::new();
        let touching = contacts(&a, &pa, &b, &pb, &mut out).unwrap();
        if touching {
            assert!(
                (out[0].depth + want).abs() < 2e-6,
                "{name}: depth {} vs coal {}",
                out[0].depth,
                -want
            );
            assert!((out[0].normal.norm() - 1.0).abs() < 1e-9);
        }
    }
}

#[test]
fn continuous_matches_conservative_advancement_reference() {
    let (v, shapes) = load();
    let options = ContinuousOptions {
        tolerance: 1e-7,
        ..Default::default()
    };
    for c in v["continuous"].as_array().unwrap() {
        let name = c["name"].as_str().unwrap();
        let a = &shapes[c["A"].as_str().unwrap()];
        let b = &shapes[c["B"].as_str().unwrap()];
        let motion = PoseMotion {
            start: pose(&c["A_start"]),
            end: pose(&c["A_end"]),
        };
        let pb = pose(&c["pose_B"]);
        // Both end poses are collision-free: a discrete check alone would miss the contact.
        assert!(
            !intersects(a, &motion.start, b, &pb).unwrap(),
            "{name}: start"
        );
        assert!(!intersects(a, &motion.end, b, &pb).unwrap(), "{name}: end");
        let got = time_of_contact(a, &motion, b, &pb, &options).unwrap();
        match (got, c["time_of_contact"].as_f64()) {
            (None, None) => {}
            (Some(t), Some(r)) => {
                assert!(
                    t <= r + 1e-6,
                    "{name}: {t} after reference {r} (not conservative)"
                );
                assert!(r - t < 1e-4, "{name}: {t} much earlier than reference {r}");
            }
            (g, r) => panic!("{name}: got {g:?}, reference {r:?}"),
        }
    }
}
