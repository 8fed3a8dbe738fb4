//! `armkit model`: what armkit made of a robot description, as JSON.
//!
//! Output: `joints` in q order (`name`, `type`, `axis` in the joint frame, `limits` {`lower`,
//! `upper` [rad or m], `velocity` [rad/s or m/s], `effort` [N·m or N]} with unbounded limits as
//! `null`, `mimic`: always `null`, mimic joints being loaded as independent joints with a warning);
//! `frames` (`name`, `kind`: `body` / `joint` / `fixed_joint` / `user`, `parent_joint`: the moving
//! joint the frame moves with, `null` on the base); `total_mass` \[kg\] of the moving bodies
//! (links fixed to the base are not part of the model's dynamics); `inertials`, one per moving
//! body (`joint`, its child `link`, `mass` \[kg\], `com` \[m\] and `inertia` about the CoM
//! [kg·m²], both in the joint frame; links attached by fixed joints are merged in); `ik_family`
//! of the chain to the tip frame; `srdf_disabled_pairs` with `--srdf`; `warnings` of the loader.

use std::path::PathBuf;

use anyhow::Context;
use armkit::ik::detect::{detect, DEFAULT_TOLERANCE};
use armkit::model::{FrameKind, JointKind};
use armkit_collision::robot::parse_disable_collisions;
use serde_json::{json, Value};

use crate::output::rows;
use crate::robot::RobotArgs;

/// Arguments of `armkit model`.
#[derive(clap::Args)]
pub struct ModelArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// SRDF whose `disable_collisions` pairs are listed.
    #[arg(long)]
    srdf: Option<PathBuf>,
}

/// A limit as JSON: `null` when unbounded.
fn limit(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// Runs `armkit model`.
pub fn run(args: &ModelArgs) -> anyhow::Result<Value> {
    let loaded = args.robot.load_with_warnings()?;
    let model = &loaded.model;
    let joints: Vec<Value> = model
        .joints
        .iter()
        .map(|j| {
            let kind = match j.kind {
                JointKind::Revolute => "revolute",
                JointKind::Continuous => "continuous",
                JointKind::Prismatic => "prismatic",
            };
            let axis = j.axis.vector();
            json!({
                "name": j.name,
                "type": kind,
                "axis": [axis.x, axis.y, axis.z],
                "limits": {
                    "lower": limit(j.limits.lower),
                    "upper": limit(j.limits.upper),
                    "velocity": limit(j.limits.velocity),
                    "effort": limit(j.limits.effort),
                },
                "mimic": Value::Null,
            })
        })
        .collect();
    let joint_name = |p: Option<usize>| p.map(|j| model.joints[j].name.clone());
    let frames: Vec<Value> = model
        .frames
        .iter()
        .map(|f| {
            let kind = match f.kind {
                FrameKind::Link => "body",
                FrameKind::Joint => "joint",
                FrameKind::Fixed => "fixed_joint",
                FrameKind::Operational => "user",
            };
            json!({ "name": f.name, "kind": kind, "parent_joint": joint_name(f.parent) })
        })
        .collect();
    let inertials: Vec<Value> = model
        .joints
        .iter()
        .zip(&model.inertias)
        .enumerate()
        .map(|(id, (j, inertia))| {
            // The child link of a moving joint is the body frame at the joint's origin.
            let link = model
                .frames
                .iter()
                .find(|f| {
                    f.kind == FrameKind::Link
                        && f.parent == Some(id)
                        && f.placement.rotation == nalgebra::Matrix3::identity()
                        && f.placement.translation == nalgebra::Vector3::zeros()
                })
                .map(|f| f.name.clone());
            json!({
                "joint": j.name,
                "link": link,
                "mass": inertia.mass,
                "com": [inertia.com.x, inertia.com.y, inertia.com.z],
                "inertia": rows(&inertia.inertia_com),
            })
        })
        .collect();
    let total_mass: f64 = model.inertias.iter().map(|i| i.mass).sum();
    let family = detect(model, model.tip_frame, DEFAULT_TOLERANCE)?;
    let mut out = json!({
        "name": model.name,
        "nq": model.nv(),
        "joints": joints,
        "frames": frames,
        "tip_frame": model.frames[model.tip_frame].name,
        "total_mass": total_mass,
        "inertials": inertials,
        "ik_family": family.name(),
        "warnings": loaded.warnings.iter().map(ToString::to_string).collect::<Vec<_>>(),
    });
    if let Some(path) = &args.srdf {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read SRDF {}", path.display()))?;
        let pairs =
            parse_disable_collisions(&text).with_context(|| format!("SRDF {}", path.display()))?;
        out["srdf_disabled_pairs"] = pairs
            .iter()
            .map(|p| json!({ "link1": p.link1, "link2": p.link2, "reason": p.reason }))
            .collect();
    }
    Ok(out)
}
