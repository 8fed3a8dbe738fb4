//! `armkit srdf`: the self-collision matrix of a robot (MoveIt Setup Assistant's "collision
//! matrix"), written as an SRDF of `disable_collisions` pairs, with an optional comparison
//! against another SRDF and a soundness check of the disabled pairs on fresh samples.

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use armkit_collision::robot::parse_disable_collisions;
use armkit_planning::srdf::ALWAYS_FRACTION;
use armkit_planning::{compute_disabled_collisions, count_pair_collisions, DisableReason};
use serde_json::{json, Value};

use crate::output::write_atomic;
use crate::robot::RobotArgs;

/// Arguments of `armkit srdf`.
#[derive(clap::Args)]
pub struct SrdfArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Where to write the SRDF (atomically); without it only the JSON summary is printed.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Random configurations sampled for "Always" and "Never" (MoveIt's default: 10 000).
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(1..))]
    samples: u64,
    /// Seed of the random configurations.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// A reference SRDF (e.g. hand-made) to compare the disabled pairs with.
    #[arg(long)]
    compare: Option<PathBuf>,
    /// Soundness check: count, over this many further random configurations, the collisions of
    /// every disabled pair (and of the reference's pairs with `--compare`).
    #[arg(long, default_value_t = 0)]
    check_samples: u64,
    /// Seed of the soundness check's configurations (use one other than `--seed`).
    #[arg(long, default_value_t = 2)]
    check_seed: u64,
}

/// Disabled pairs (unordered, see [`key`]) with their reasons.
type Pairs = BTreeMap<(String, String), String>;

/// The pairs of `from` that `other` lacks, as `[link1, link2, reason]`.
fn only_in(from: &Pairs, other: &Pairs) -> Vec<Value> {
    from.iter()
        .filter(|(k, _)| !other.contains_key(*k))
        .map(|((a, b), r)| json!([a, b, r]))
        .collect()
}

/// An unordered link pair, smaller name first.
fn key(a: &str, b: &str) -> (String, String) {
    if a <= b {
        (a.to_owned(), b.to_owned())
    } else {
        (b.to_owned(), a.to_owned())
    }
}

/// Runs `armkit srdf`.
pub fn run(args: &SrdfArgs) -> anyhow::Result<Value> {
    let model = args.robot.load_with_collision_meshes()?;
    if model.collisions.is_empty() {
        anyhow::bail!("robot '{}' has no collision geometry", args.robot.robot);
    }
    let samples = usize::try_from(args.samples).context("--samples is too large")?;
    let start = Instant::now();
    let matrix = compute_disabled_collisions(&model, samples, args.seed)?;
    let time_s = start.elapsed().as_secs_f64();
    if let Some(path) = &args.output {
        write_atomic(path, matrix.to_srdf().as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let mut disabled = serde_json::Map::new();
    let mut counts = serde_json::Map::new();
    for reason in DisableReason::ALL {
        let pairs: Vec<[&str; 2]> = matrix
            .with_reason(reason)
            .map(|d| [d.link1.as_str(), d.link2.as_str()])
            .collect();
        counts.insert(reason.as_str().into(), pairs.len().into());
        disabled.insert(reason.as_str().into(), json!(pairs));
    }
    counts.insert("checked".into(), matrix.checked.len().into());
    let mut out = json!({
        "robot": matrix.robot,
        "output": args.output.as_ref().map(|p| p.display().to_string()),
        "samples": matrix.samples,
        "seed": args.seed,
        "always_fraction": ALWAYS_FRACTION,
        "always_samples": matrix.always_samples,
        "time_s": time_s,
        "counts": counts,
        "disabled": disabled,
        "checked": matrix.checked,
        "default_contacts": matrix.default_contacts,
    });

    let generated: Pairs = matrix
        .disabled
        .iter()
        .map(|d| (key(&d.link1, &d.link2), d.reason.as_str().to_owned()))
        .collect();
    let check_samples = usize::try_from(args.check_samples).context("--check-samples")?;
    if check_samples > 0 {
        out["check"] = soundness(&model, &generated, check_samples, args.check_seed)?;
    }
    if let Some(path) = &args.compare {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let links: BTreeSet<&str> = model.collisions.iter().map(|g| g.link.as_str()).collect();
        let mut reference = Pairs::new();
        let mut foreign = 0;
        for p in parse_disable_collisions(&text)
            .with_context(|| format!("reading SRDF {}", path.display()))?
        {
            if links.contains(p.link1.as_str()) && links.contains(p.link2.as_str()) {
                reference.insert(key(&p.link1, &p.link2), p.reason);
            } else {
                foreign += 1;
            }
        }
        let common = generated
            .keys()
            .filter(|k| reference.contains_key(*k))
            .count();
        let mut comparison = json!({
            "reference": path.display().to_string(),
            "reference_pairs": reference.len() + foreign,
            "reference_pairs_on_other_links": foreign,
            "common": common,
            "only_generated": only_in(&generated, &reference),
            "only_reference": only_in(&reference, &generated),
        });
        if check_samples > 0 {
            comparison["check"] = soundness(&model, &reference, check_samples, args.check_seed)?;
        }
        out["compare"] = comparison;
    }
    Ok(out)
}

/// The disabled pairs that touch in some of `samples` random configurations (seed `seed`):
/// `{"samples", "seed", "colliding_pairs", "colliding": [[link1, link2, reason, hits]]}`.
fn soundness(
    model: &armkit::Model,
    pairs: &Pairs,
    samples: usize,
    seed: u64,
) -> anyhow::Result<Value> {
    let names: Vec<(&str, &str)> = pairs
        .keys()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    let hits = count_pair_collisions(model, &names, samples, seed)?;
    let colliding: Vec<Value> = pairs
        .iter()
        .zip(&hits)
        .filter(|(_, &h)| h > 0)
        .map(|(((a, b), r), h)| json!([a, b, r, h]))
        .collect();
    Ok(json!({
        "samples": samples,
        "seed": seed,
        "colliding_pairs": colliding.len(),
        "colliding": colliding,
    }))
}
