//! armkit's analytic IK side by side with the Rust crates `ik-geo` (UR5, all solutions) and
//! `rs-opw-kinematics` (an ABB IRB 2400-like spherical-wrist arm in OPW parameters), on the
//! same targets in one run. `cargo bench -p armkit-bench --features peers`.

use std::f64::consts::PI;
use std::hint::black_box;

use armkit::ik::{Solutions, SphericalWristSolver, UrSolver};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::model::presets::preset;
use armkit::model::{FrameKind, JointKind, JointLimits, ModelBuilder};
use armkit::spatial::Se3;
use armkit::{Data, Model};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use ik_geo::inverse_kinematics::auxiliary::{Kinematics, Matrix3x7};
use ik_geo::nalgebra as ikn;
use ik_geo::robot::{IKSolver, Robot};
use rs_opw_kinematics::glam::{DMat3, DQuat, DVec3};
use rs_opw_kinematics::kinematic_traits::Kinematics as _;
use rs_opw_kinematics::kinematics_impl::OPWKinematics;
use rs_opw_kinematics::parameters::opw_kinematics::Parameters;
use rs_opw_kinematics::pose::Pose;

const N: usize = 1000;

fn targets(model: &Model, frame: usize) -> Vec<Se3> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut data = Data::new(model);
    (0..N)
        .map(|_| {
            let q: Vec<f64> = model
                .joints
                .iter()
                .map(|j| rng.random_range(j.limits.lower.max(-PI)..j.limits.upper.min(PI)))
                .collect();
            forward_kinematics(model, &mut data, &q).unwrap();
            frame_placement(model, &data, frame)
        })
        .collect()
}

/// IK-Geo's description of the chain: axes, offsets between the joint origins (the UR joint 6
/// origin is the intersection of axes 5 and 6), and the tool rotation at zero.
fn ik_geo_robot(model: &Model, frame: usize) -> (Robot, nalgebra::Matrix3<f64>) {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &[0.0; 6]).unwrap();
    let mut h = ikn::Matrix3x6::zeros();
    let mut p = Matrix3x7::zeros();
    let o: Vec<Vector3<f64>> = (0..6)
        .map(|i| {
            if i == 4 {
                data.joint_placements[5].translation
            } else {
                data.joint_placements[i].translation
            }
        })
        .collect();
    for i in 0..6 {
        let a = data.joint_placements[i].rotation * model.joints[i].axis.vector();
        let d = if i == 0 { o[0] } else { o[i] - o[i - 1] };
        for r in 0..3 {
            h[(r, i)] = a[r];
            p[(r, i)] = d[r];
        }
    }
    let tool = frame_placement(model, &data, frame);
    let d = tool.translation - o[5];
    for r in 0..3 {
        p[(r, 6)] = d[r];
    }
    (
        Robot::three_parallel_two_intersecting(Kinematics { h, p }),
        tool.rotation,
    )
}

fn to_ikn(m: &nalgebra::Matrix3<f64>) -> ikn::Matrix3<f64> {
    ikn::Matrix3::from_fn(|r, c| m[(r, c)])
}

/// OPW parameters (offsets 0, signs +1) of an IRB 2400-like arm, and the same arm as an
/// armkit model built from rs-opw-kinematics' forward-kinematics chain.
fn opw_arm() -> (Parameters, Model) {
    let p = Parameters {
        a1: 0.100,
        a2: -0.135,
        b: 0.0,
        c1: 0.615,
        c2: 0.705,
        c3: 0.755,
        c4: 0.085,
        offsets: [0.0; 6],
        sign_corrections: [1; 6],
        dof: 6,
    };
    let mut b = ModelBuilder::new("opw_irb2400");
    let limits = JointLimits::position(-PI, PI);
    let rows = [
        ((0.0, 0.0, p.c1), Vector3::z()),
        ((p.a1, p.b, 0.0), Vector3::y()),
        ((0.0, 0.0, p.c2), Vector3::y()),
        ((p.a2, 0.0, 0.0), Vector3::z()),
        ((0.0, 0.0, p.c3), Vector3::y()),
        ((0.0, 0.0, p.c4), Vector3::z()),
    ];
    let mut parent = None;
    for (i, ((x, y, z), axis)) in rows.iter().enumerate() {
        let id = b
            .add_joint(
                &format!("j{}", i + 1),
                parent,
                Se3::from_translation(*x, *y, *z),
                JointKind::Revolute,
                *axis,
                limits,
            )
            .unwrap();
        parent = Some(id);
    }
    b.add_frame("tool", parent, Se3::identity(), FrameKind::Operational)
        .unwrap();
    b.tip("tool");
    (p, b.build().unwrap())
}

fn to_pose(t: &Se3) -> Pose {
    let r = &t.rotation;
    let m = DMat3::from_cols(
        DVec3::new(r[(0, 0)], r[(1, 0)], r[(2, 0)]),
        DVec3::new(r[(0, 1)], r[(1, 1)], r[(2, 1)]),
        DVec3::new(r[(0, 2)], r[(1, 2)], r[(2, 2)]),
    );
    Pose::from_parts(
        DVec3::new(t.translation.x, t.translation.y, t.translation.z),
        DQuat::from_mat3(&m).normalize(),
    )
}

fn bench(c: &mut Criterion) {
    // UR5: armkit vs ik-geo, all solutions.
    let ur5 = preset("ur5").unwrap();
    let frame = ur5.tip_frame;
    let ts = targets(&ur5, frame);
    let solver = UrSolver::new(&ur5, frame).unwrap();
    let (robot, r6t) = ik_geo_robot(&ur5, frame);
    let geo_targets: Vec<(ikn::Matrix3<f64>, ikn::Vector3<f64>)> = ts
        .iter()
        .map(|t| {
            let r06 = t.rotation * r6t.transpose();
            (
                to_ikn(&r06),
                ikn::Vector3::new(t.translation.x, t.translation.y, t.translation.z),
            )
        })
        .collect();
    // Same solution counts on the benchmark targets (sanity check of the setup).
    let mut out = Solutions::new();
    let (mut ours, mut theirs) = (0, 0);
    for (t, (r, p)) in ts.iter().zip(&geo_targets) {
        solver.solve(&ur5, t, None, &mut out).unwrap();
        ours += out.len();
        theirs += robot.ik(*r, *p).iter().filter(|(_, ls)| !ls).count();
    }
    eprintln!("ur5: armkit {ours} solutions, ik-geo {theirs} exact solutions on {N} targets");
    let mut g = c.benchmark_group("ur5_all_solutions");
    g.bench_function("armkit", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            solver.solve(&ur5, black_box(&ts[i]), None, &mut out).ok();
            black_box(out.len())
        })
    });
    g.bench_function("ik-geo", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            let (r, p) = &geo_targets[i];
            black_box(robot.ik(black_box(*r), black_box(*p)).len())
        })
    });
    g.finish();

    // Spherical wrist: armkit vs rs-opw-kinematics.
    let (params, arm) = opw_arm();
    let frame = arm.tip_frame;
    let ts = targets(&arm, frame);
    let solver = SphericalWristSolver::new(&arm, frame).unwrap();
    let opw = OPWKinematics::new(params);
    let poses: Vec<Pose> = ts.iter().map(to_pose).collect();
    let (mut ours, mut theirs) = (0, 0);
    for (t, p) in ts.iter().zip(&poses) {
        solver.solve(&arm, t, None, &mut out).unwrap();
        ours += out.len();
        theirs += opw.inverse(p).len();
    }
    eprintln!(
        "spherical wrist: armkit {ours} solutions, rs-opw-kinematics {theirs} on {N} targets"
    );
    let mut g = c.benchmark_group("spherical_wrist_all_solutions");
    g.bench_function("armkit", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            solver.solve(&arm, black_box(&ts[i]), None, &mut out).ok();
            black_box(out.len())
        })
    });
    g.bench_function("rs-opw-kinematics", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(opw.inverse(black_box(&poses[i])).len())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
