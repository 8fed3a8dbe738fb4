//! The `rm65` and `panda` presets (modified DH with inertias re-expressed by
//! `tools/refgen/preset_inertias.py`) against the vendors' URDFs loaded by armkit: link frames,
//! RNEA and the CRBA mass matrix at 100 seeded random states each.
//!
//! The RM65 URDF (`tests/fixtures/robots/rm65/.../rm_65.urdf`, RealMan's file verbatim) writes
//! π/2 as 1.5708; the preset is exact DH, so the comparison is against that URDF with its six
//! `1.5708` literals replaced by π/2 in the XML text here (`snapped`). Both URDFs place their
//! joints exactly where the DH tables do, so URDF `q` is preset `q` (no offset to map). The Panda
//! preset ends at the flange (`panda_link8`): the URDF is cut there with `tip`, which drops the
//! hand and the mimic finger joint.

use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

use armkit::dynamics::{crba, rnea};
use armkit::kinematics::{forward_kinematics, frame_placement};
use armkit::model::presets;
use armkit::{Data, Model};
use armkit_urdf::{load_urdf, parse_urdf, UrdfOptions};
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

fn rm65_urdf_path() -> PathBuf {
    fixtures().join("robots/rm65/rm_description/urdf/rm_65.urdf")
}

/// RealMan's URDF as published (joint rotations of 1.5708 rad).
fn rm65_vendor() -> Model {
    load_urdf(&rm65_urdf_path(), &UrdfOptions::default())
        .unwrap()
        .model
}

/// RealMan's URDF with its `1.5708` literals read as π/2.
fn rm65_snapped() -> Model {
    let xml = std::fs::read_to_string(rm65_urdf_path()).unwrap();
    assert_eq!(xml.matches("1.5708").count(), 6);
    let exact = xml.replace("1.5708", &format!("{FRAC_PI_2:?}"));
    parse_urdf(&exact, Path::new("."), &UrdfOptions::default())
        .unwrap()
        .model
}

/// example-robot-data's Panda up to the flange, `panda_link8`.
fn panda_arm() -> Model {
    let path = fixtures().join("robots/panda/panda_description/urdf/panda.urdf");
    let options = UrdfOptions {
        tip: Some("panda_link8".into()),
        ..Default::default()
    };
    load_urdf(&path, &options).unwrap().model
}

/// ‖got − expected‖∞ / ‖expected‖∞.
fn rel(got: &[f64], expected: &[f64]) -> f64 {
    assert_eq!(got.len(), expected.len());
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = got
        .iter()
        .zip(expected)
        .fold(0.0f64, |m, (g, e)| m.max((g - e).abs()));
    diff / scale
}

/// Worst relative deviation of RNEA and of the mass matrix, preset against URDF, over 100 random
/// states (q within the preset's limits, v and a in [−2, 2]).
fn worst(preset: &Model, urdf: &Model, seed: u64) -> (f64, f64) {
    assert_eq!(preset.nv(), urdf.nv());
    assert!(preset.has_inertias && urdf.has_inertias);
    assert_eq!(preset.gravity, urdf.gravity);
    let (mut dp, mut du) = (Data::new(preset), Data::new(urdf));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut w_tau, mut w_m) = (0.0f64, 0.0f64);
    for _ in 0..100 {
        let q: Vec<f64> = preset
            .joints
            .iter()
            .map(|j| rng.random_range(j.limits.lower..j.limits.upper))
            .collect();
        let v: Vec<f64> = (0..preset.nv())
            .map(|_| rng.random_range(-2.0..2.0))
            .collect();
        let a: Vec<f64> = (0..preset.nv())
            .map(|_| rng.random_range(-2.0..2.0))
            .collect();
        let tau: DVector<f64> = rnea(preset, &mut dp, &q, &v, &a).unwrap().clone();
        let tau_urdf = rnea(urdf, &mut du, &q, &v, &a).unwrap();
        w_tau = w_tau.max(rel(tau.as_slice(), tau_urdf.as_slice()));
        let m = crba(preset, &mut dp, &q).unwrap().clone();
        let m_urdf = crba(urdf, &mut du, &q).unwrap();
        w_m = w_m.max(rel(m.as_slice(), m_urdf.as_slice()));
    }
    (w_tau, w_m)
}

/// DH link frame `link{i}` of the preset against URDF link `urdf_links[i]`, world poses at
/// random `q`: the frames the inertias were re-expressed in.
fn link_frames_agree(preset: &Model, urdf: &Model, urdf_links: &[&str], seed: u64) -> f64 {
    let (mut dp, mut du) = (Data::new(preset), Data::new(urdf));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut worst = 0.0f64;
    for _ in 0..100 {
        let q: Vec<f64> = preset
            .joints
            .iter()
            .map(|j| rng.random_range(j.limits.lower..j.limits.upper))
            .collect();
        forward_kinematics(preset, &mut dp, &q).unwrap();
        forward_kinematics(urdf, &mut du, &q).unwrap();
        for (i, name) in urdf_links.iter().enumerate() {
            let a = frame_placement(
                preset,
                &dp,
                preset.frame_id(&format!("link{}", i + 1)).unwrap(),
            )
            .to_rows();
            let b = frame_placement(urdf, &du, urdf.frame_id(name).unwrap()).to_rows();
            for (ra, rb) in a.iter().zip(&b) {
                for (x, y) in ra.iter().zip(rb) {
                    worst = worst.max((x - y).abs());
                }
            }
        }
    }
    worst
}

#[test]
fn rm65_preset_matches_snapped_realman_urdf() {
    let preset = presets::preset("rm65").unwrap();
    let urdf = rm65_snapped();
    let links = ["Link1", "Link2", "Link3", "Link4", "Link5", "Link6"];
    let frames = link_frames_agree(&preset, &urdf, &links, 21);
    assert!(frames < 1e-12, "link frames differ by {frames:e}");
    let (tau, m) = worst(&preset, &urdf, 23);
    println!("rm65 vs snapped URDF: rnea {tau:.2e}, crba {m:.2e}");
    assert!(tau < 1e-9, "rnea relative deviation {tau:e}");
    assert!(m < 1e-9, "crba relative deviation {m:e}");
    // Against the vendor's file as published (1.5708 rad): reported, not asserted.
    let (tau, m) = worst(&preset, &rm65_vendor(), 23);
    println!("rm65 vs unsnapped URDF: rnea {tau:.2e}, crba {m:.2e}");
}

#[test]
fn panda_preset_matches_franka_urdf_arm() {
    let preset = presets::preset("panda").unwrap();
    let urdf = panda_arm();
    let links: Vec<String> = (1..=8).map(|i| format!("panda_link{i}")).collect();
    let names: Vec<&str> = links.iter().map(String::as_str).collect();
    // link1..link7 are the DH frames; the flange is panda_link8.
    let frames = link_frames_agree(&preset, &urdf, &names[..7], 31);
    assert!(frames < 1e-12, "link frames differ by {frames:e}");
    let mut dp = Data::new(&preset);
    let mut du = Data::new(&urdf);
    let q = [0.3, -0.5, 0.7, -1.9, 0.4, 1.6, -0.8];
    forward_kinematics(&preset, &mut dp, &q).unwrap();
    forward_kinematics(&urdf, &mut du, &q).unwrap();
    let flange = frame_placement(&preset, &dp, preset.frame_id("flange").unwrap());
    let link8 = frame_placement(&urdf, &du, urdf.frame_id("panda_link8").unwrap());
    assert!((flange.translation - link8.translation).norm() < 1e-12);
    assert!((flange.rotation - link8.rotation).norm() < 1e-12);
    let (tau, m) = worst(&preset, &urdf, 33);
    println!("panda vs URDF (to panda_link8): rnea {tau:.2e}, crba {m:.2e}");
    assert!(tau < 1e-9, "rnea relative deviation {tau:e}");
    assert!(m < 1e-9, "crba relative deviation {m:e}");
}
