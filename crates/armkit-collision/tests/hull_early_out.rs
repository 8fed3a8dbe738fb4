//! The convex-hull early-out of meshes built with `Shape::mesh_with_hull` never changes an
//! answer: collision, colliding features and tolerance verification agree with the plain mesh
//! on random poses around contact (torus against ball mesh, capsule mesh and box primitive).

use std::path::PathBuf;
use std::sync::Arc;

use armkit_collision::{colliding_features, intersects, within_distance, Shape, TriangleMesh};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};

fn mesh(name: &str) -> Arc<TriangleMesh> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/meshes");
    Arc::new(TriangleMesh::load(&dir.join(name), Vector3::repeat(1.0)).unwrap())
}

#[test]
fn hull_early_out_keeps_answers() {
    let torus = mesh("torus1k.stl");
    let (plain, hulled) = (Shape::mesh(torus.clone()), Shape::mesh_with_hull(torus));
    assert!(hulled.has_hull() && !plain.has_hull());
    let others = [
        Shape::mesh_with_hull(mesh("ball80.stl")),
        Shape::mesh(mesh("capsule.stl")),
        Shape::cuboid(Vector3::new(0.04, 0.05, 0.06)).unwrap(),
    ];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let (mut fa, mut fb) = (Vec::new(), Vec::new());
    let mut hits = 0;
    for k in 0..600 {
        let other = &others[k % others.len()];
        // Around the tube (radius 0.3 ± 0.06) and through the hole.
        let pose_b = Isometry3::from_parts(
            Translation3::new(
                rng.random_range(-0.45..0.45),
                rng.random_range(-0.45..0.45),
                rng.random_range(-0.15..0.15),
            ),
            UnitQuaternion::from_euler_angles(
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
            ),
        );
        let pose_a = Isometry3::identity();
        let hit = intersects(&plain, &pose_a, other, &pose_b).unwrap();
        hits += hit as usize;
        assert_eq!(hit, intersects(&hulled, &pose_a, other, &pose_b).unwrap());
        assert_eq!(hit, intersects(other, &pose_b, &hulled, &pose_a).unwrap());
        colliding_features(&plain, &pose_a, other, &pose_b, &mut fa).unwrap();
        colliding_features(&hulled, &pose_a, other, &pose_b, &mut fb).unwrap();
        assert_eq!(fa, fb);
        for tol in [1e-4, 0.01, 0.05] {
            assert_eq!(
                within_distance(&plain, &pose_a, other, &pose_b, tol).unwrap(),
                within_distance(&hulled, &pose_a, other, &pose_b, tol).unwrap(),
            );
        }
    }
    assert!(
        hits > 30 && hits < 570,
        "poses should mix contact and free: {hits}"
    );
}

mod common;

/// The convex cover of the UR5's link meshes (`RobotGeometry::from_elements` builds one per
/// link mesh) never changes an answer: on 400 random configurations in MotionBenchMaker's
/// table_pick scene, the robot checks (collision, colliding pairs, minimum distance) and every
/// pair's collision and tolerance queries agree with the same robot whose meshes carry only
/// their hull, and with plain meshes. The cover must also prove some pairs apart whose hulls
/// overlap (or are within the tolerance), else it would be doing nothing.
#[test]
fn ur5_cover_keeps_answers() {
    use armkit_collision::query::early_out::proves_apart;
    use armkit_collision::robot::RobotState;
    use armkit_collision::{LinkShape, RobotGeometry, ShapeKind};

    let urdf = common::ur5();
    let mut covered =
        RobotGeometry::from_elements_with_covers(urdf.links.clone(), &urdf.elements).unwrap();
    covered.exclude_adjacent(&urdf.parent_of).unwrap();
    let covers = covered
        .elements()
        .iter()
        .filter_map(|e| e.shape.cover())
        .map(|c| c.len())
        .collect::<Vec<_>>();
    assert!(
        covers.len() >= 4 && covers.iter().all(|&n| n > 1),
        "{covers:?}"
    );
    // The same robot with hull-only and with plain meshes.
    let variant = |f: &dyn Fn(Arc<TriangleMesh>) -> Shape| {
        let elements = covered
            .elements()
            .iter()
            .map(|e| LinkShape {
                shape: match e.shape.kind() {
                    ShapeKind::Mesh(m) => Arc::new(f(m.clone())),
                    _ => e.shape.clone(),
                },
                ..e.clone()
            })
            .collect();
        let mut r = RobotGeometry::new(urdf.links.clone(), elements).unwrap();
        r.exclude_adjacent(&urdf.parent_of).unwrap();
        r
    };
    let hulled = variant(&Shape::mesh_with_hull);
    let plain = variant(&Shape::mesh);
    assert!(hulled.elements().iter().all(|e| e.shape.cover().is_none()));
    // Each element's hull as a convex shape (scene objects are convex already).
    let hulls: Vec<Shape> = covered
        .elements()
        .iter()
        .map(|e| match e.shape.kind() {
            ShapeKind::Mesh(m) => Shape::convex_hull_of(m).unwrap(),
            _ => (*e.shape).clone(),
        })
        .collect();
    let scene = common::table_pick_scene();
    let base = common::mbm_base();
    let robots = [&covered, &hulled, &plain];
    let mut states: Vec<RobotState> = robots.iter().map(|r| RobotState::new(r)).collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut poses = vec![Isometry3::identity(); covered.link_count()];
    let (mut out, mut want) = (Vec::new(), Vec::new());
    let (mut colliding, mut proved, mut proved_tol) = (0, 0, 0);
    for _ in 0..400 {
        let q: Vec<f64> = (0..6)
            .map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
            .collect();
        urdf.fk_from(&base, &q, &mut poses);
        for (s, r) in states.iter_mut().zip(robots) {
            s.update(r, &poses).unwrap();
        }
        let hit = states[0].in_collision(&covered, &scene).unwrap();
        colliding += hit as usize;
        let d = states[0].min_distance(&covered, &scene).unwrap();
        states[0]
            .colliding_pairs(&covered, &scene, &mut out)
            .unwrap();
        for k in 1..3 {
            assert_eq!(hit, states[k].in_collision(robots[k], &scene).unwrap());
            assert_eq!(d, states[k].min_distance(robots[k], &scene).unwrap());
            states[k]
                .colliding_pairs(robots[k], &scene, &mut want)
                .unwrap();
            assert_eq!(out, want);
        }
        // Every link element against every other link's and every scene object.
        let placed = |r: &RobotGeometry| -> Vec<(Isometry3<f64>, Shape)> {
            r.elements()
                .iter()
                .map(|e| (poses[e.link] * e.origin, (*e.shape).clone()))
                .collect()
        };
        let (pc, ph) = (placed(&covered), placed(&hulled));
        let links: Vec<usize> = covered.elements().iter().map(|e| e.link).collect();
        for (i, (pa, sa)) in pc.iter().enumerate() {
            // (pose, covered shape, hull-only shape, hull as a convex shape)
            let mut targets: Vec<(Isometry3<f64>, &Shape, &Shape, &Shape)> = scene
                .objects()
                .iter()
                .map(|o| (o.pose, &*o.shape, &*o.shape, &*o.shape))
                .collect();
            for (j, (pb, sb)) in pc.iter().enumerate() {
                if links[j] != links[i] && !covered.is_excluded(links[i], links[j]) {
                    targets.push((*pb, sb, &ph[j].1, &hulls[j]));
                }
            }
            for (pb, sb, hb, hull_b) in targets {
                let (ha, hull_a) = (&ph[i].1, &hulls[i]);
                let got = intersects(sa, pa, sb, &pb).unwrap();
                assert_eq!(got, intersects(ha, pa, hb, &pb).unwrap());
                let apart = proves_apart(sa, pa, sb, &pb, 0.0);
                assert!(!(apart && got), "cover proved apart a colliding pair");
                if apart && intersects(hull_a, pa, hull_b, &pb).unwrap() {
                    proved += 1;
                }
                for tol in [1e-3, 0.01, 0.05] {
                    let near = within_distance(sa, pa, sb, &pb, tol).unwrap();
                    assert_eq!(near, within_distance(ha, pa, hb, &pb, tol).unwrap());
                    let apart = proves_apart(sa, pa, sb, &pb, tol);
                    assert!(!(apart && near), "cover proved a near pair apart");
                    if apart && within_distance(hull_a, pa, hull_b, &pb, tol).unwrap() {
                        proved_tol += 1;
                    }
                }
            }
        }
    }
    assert!(
        colliding > 40 && colliding < 360,
        "mix of poses: {colliding}"
    );
    assert!(
        proved > 0 && proved_tol > 0,
        "cover never beat the hull: {proved} {proved_tol}"
    );
    println!("{colliding} colliding configurations; cover beat the hull on {proved} pairs (collision) and {proved_tol} (tolerance)");
}
