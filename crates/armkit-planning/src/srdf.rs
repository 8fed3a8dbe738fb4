//! The self-collision matrix of a robot, computed as MoveIt's Setup Assistant computes it
//! (`collision_detection::computeDefaultCollisions` in `moveit_setup_assistant`): the link
//! pairs whose self-collision checks can be disabled, each with its reason, written as the
//! `disable_collisions` entries of an SRDF.
//!
//! Only links with collision geometry take part. Pairs are decided in this order, each pair
//! by the first rule that applies:
//!
//! 1. **Adjacent**: fixed joints are folded when the model is built, so a *body* is the set of
//!    URDF links moving with one joint (or with the base). Links of the same body, and links
//!    of a body and of its parent body (the body of the joint's parent joint; a body without
//!    geometry is skipped over, as MoveIt connects the parent and children of a link without
//!    geometry) are adjacent. This is MoveIt's connection graph seen through the folded
//!    model; where a body holds several links it pairs more links across a joint than the
//!    URDF tree does (every link of the parent body with every link of the child body).
//! 2. **Always**: the pair touches in at least [`ALWAYS_FRACTION`] of the first
//!    [`ALWAYS_SAMPLES`] (or fewer, if fewer are asked for) random configurations (MoveIt's
//!    95 % threshold).
//! 3. **Never**: the pair touches in none of the `samples` random configurations (uniform
//!    within the joint limits, seeded; the first ones are those of rule 2) and not in the
//!    default configuration (q = 0 per joint, the middle of the limits where 0 lies outside
//!    them).
//!
//! MoveIt also disables the pairs that touch in the default configuration ("Default"). Here
//! they stay checked unless they touch always, and are listed in
//! [`CollisionMatrix::default_contacts`]: at q = 0 the Panda's hand rests on link 5, a contact
//! of 8.5 % of its random configurations, which a disabled pair would let the planner pass
//! through.
//!
//! Every other pair stays checked. After rule 3 a pair that touches once is decided (it stays
//! checked), so a sample only tests the pairs still without a collision. Contacts are those
//! of [`RobotState::link_pair_collides`]: link and element bounding boxes, then the narrow
//! phase of the URDF's own geometry (meshes with their convex hulls first).

use std::fmt::Write;

use armkit::kinematics::forward_kinematics;
use armkit::{Data, Model};
use armkit_collision::robot::RobotState;
use nalgebra::Isometry3;

use crate::error::{PlanningError, Result};
use crate::state_space::{JointSpace, Sampler};
use crate::validity::ArmGeometry;

/// Fraction of the sampled configurations in which a pair must touch to be disabled as
/// "Always" (MoveIt's Setup Assistant uses 95 %).
pub const ALWAYS_FRACTION: f64 = 0.95;

/// Number of random configurations (the first ones of the run) over which the "Always"
/// fraction is counted.
pub const ALWAYS_SAMPLES: usize = 1000;

/// Why a pair's self-collision check is disabled (the SRDF `reason` attribute).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[non_exhaustive]
pub enum DisableReason {
    /// The links are on the same body or on bodies joined by one joint.
    Adjacent,
    /// The links touch in (almost) every sampled configuration.
    Always,
    /// The links touch in none of the sampled configurations.
    Never,
}

impl DisableReason {
    /// The three reasons, in the order they are decided.
    pub const ALL: [Self; 3] = [Self::Adjacent, Self::Always, Self::Never];

    /// The SRDF spelling: `Adjacent`, `Always`, `Never`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Adjacent => "Adjacent",
            Self::Always => "Always",
            Self::Never => "Never",
        }
    }
}

/// A link pair whose self-collision check can be disabled.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DisabledCollision {
    /// First link (URDF name; the one earlier in the model's link order).
    pub link1: String,
    /// Second link.
    pub link2: String,
    /// Why.
    pub reason: DisableReason,
}

/// The result of [`compute_disabled_collisions`].
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionMatrix {
    /// Robot name (the SRDF's `<robot name>`).
    pub robot: String,
    /// Disabled pairs, by reason in the order of [`DisableReason::ALL`], then by link order.
    pub disabled: Vec<DisabledCollision>,
    /// Pairs of links with geometry that stay checked.
    pub checked: Vec<[String; 2]>,
    /// Of the checked pairs, those touching in the default configuration (MoveIt would
    /// disable them as "Default"; see the module documentation).
    pub default_contacts: Vec<[String; 2]>,
    /// Random configurations sampled.
    pub samples: usize,
    /// Of those, the ones over which "Always" was counted.
    pub always_samples: usize,
}

impl CollisionMatrix {
    /// Disabled pairs with one reason.
    pub fn with_reason(&self, reason: DisableReason) -> impl Iterator<Item = &DisabledCollision> {
        self.disabled.iter().filter(move |d| d.reason == reason)
    }

    /// The SRDF document: `<robot name=..>` holding one `disable_collisions` element per pair.
    pub fn to_srdf(&self) -> String {
        let mut out = String::from("<?xml version=\"1.0\" ?>\n");
        let _ = writeln!(
            out,
            "<!-- Generated by armkit srdf: {} random configurations, \"Always\" = touching in >= {}% of the first {}. -->",
            self.samples,
            ALWAYS_FRACTION * 100.0,
            self.always_samples
        );
        let _ = writeln!(out, "<robot name=\"{}\">", xml_escape(&self.robot));
        for d in &self.disabled {
            let _ = writeln!(
                out,
                "  <disable_collisions link1=\"{}\" link2=\"{}\" reason=\"{}\"/>",
                xml_escape(&d.link1),
                xml_escape(&d.link2),
                d.reason.as_str()
            );
        }
        out.push_str("</robot>\n");
        out
    }
}

/// Escapes the five XML special characters of an attribute value.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A model's unexcluded collision geometry, posed one configuration at a time.
struct PairProbe<'m> {
    model: &'m Model,
    arm: ArmGeometry,
    space: JointSpace,
    data: Data,
    state: RobotState,
    poses: Vec<Isometry3<f64>>,
    q: Vec<f64>,
}

impl<'m> PairProbe<'m> {
    fn new(model: &'m Model) -> Result<Self> {
        let arm = ArmGeometry::without_exclusions(model)?;
        let state = RobotState::new(arm.geometry());
        Ok(Self {
            model,
            space: JointSpace::from_model(model)?,
            data: Data::new(model),
            state,
            poses: vec![Isometry3::identity(); arm.geometry().link_count()],
            q: vec![0.0; model.nv()],
            arm,
        })
    }

    /// Poses the geometry at `self.q`.
    fn pose(&mut self) -> Result<()> {
        let placements = forward_kinematics(self.model, &mut self.data, &self.q)?;
        self.arm.link_poses(placements, &mut self.poses);
        self.state.update(self.arm.geometry(), &self.poses)?;
        Ok(())
    }

    /// Poses the geometry at the next random configuration of `sampler`.
    fn pose_random(&mut self, sampler: &mut Sampler) -> Result<()> {
        sampler.sample(&self.space, &mut self.q);
        self.pose()
    }

    fn collides(&self, a: usize, b: usize) -> bool {
        self.state.link_pair_collides(self.arm.geometry(), a, b)
    }

    fn has_geometry(&self, link: usize) -> bool {
        self.arm
            .geometry()
            .elements()
            .iter()
            .any(|e| e.link == link)
    }

    fn name(&self, link: usize) -> &str {
        &self.arm.geometry().link_names()[link]
    }

    fn index(&self, name: &str) -> Result<usize> {
        Ok(self.arm.geometry().link_index(name)?)
    }
}

/// Computes the pairs of links whose self-collision checks can be disabled, with `samples`
/// random configurations drawn from a [`Sampler`] seeded with `seed` (MoveIt's default is
/// 10 000; a pair that touches rarely may be called "Never" with too few). See the module
/// documentation for the rules.
pub fn compute_disabled_collisions(
    model: &Model,
    samples: usize,
    seed: u64,
) -> Result<CollisionMatrix> {
    if samples == 0 {
        return Err(PlanningError::InvalidParameter {
            name: "samples",
            value: 0.0,
            expected: "at least 1",
        });
    }
    let mut probe = PairProbe::new(model)?;
    let n = probe.arm.geometry().link_count();
    let links: Vec<usize> = (0..n).filter(|&l| probe.has_geometry(l)).collect();
    let link_joint = probe.arm.link_joints().to_vec();
    let body_has_geometry = |joint: Option<usize>| links.iter().any(|&l| link_joint[l] == joint);
    // The nearest ancestor body with geometry (`Some(None)`: the base; `None`: no such body).
    let geometric_parent = |joint: usize| {
        let mut parent = model.joints[joint].parent;
        loop {
            if body_has_geometry(parent) {
                return Some(parent);
            }
            parent = model.joints[parent?].parent;
        }
    };
    let adjacent = |a: usize, b: usize| {
        let (ja, jb) = (link_joint[a], link_joint[b]);
        ja == jb
            || ja.is_some_and(|j| geometric_parent(j) == Some(jb))
            || jb.is_some_and(|j| geometric_parent(j) == Some(ja))
    };

    let mut decided: Vec<((usize, usize), DisableReason)> = Vec::new();
    let mut open: Vec<(usize, usize)> = Vec::new();
    for (i, &a) in links.iter().enumerate() {
        for &b in &links[i + 1..] {
            if adjacent(a, b) {
                decided.push(((a, b), DisableReason::Adjacent));
            } else {
                open.push((a, b));
            }
        }
    }

    for (j, q) in probe.q.iter_mut().enumerate() {
        let (lo, hi) = (probe.space.lower()[j], probe.space.upper()[j]);
        *q = if (lo..=hi).contains(&0.0) {
            0.0
        } else {
            0.5 * (lo + hi)
        };
    }
    probe.pose()?;
    let mut default_contacts: Vec<(usize, usize)> = open
        .iter()
        .copied()
        .filter(|&(a, b)| probe.collides(a, b))
        .collect();

    let mut sampler = Sampler::new(seed);
    let always_samples = samples.min(ALWAYS_SAMPLES);
    let mut hits = vec![0usize; open.len()];
    for _ in 0..always_samples {
        probe.pose_random(&mut sampler)?;
        for (h, &(a, b)) in hits.iter_mut().zip(&open) {
            if probe.collides(a, b) {
                *h += 1;
            }
        }
    }
    let mut checked = Vec::new();
    let mut never = Vec::new();
    for (&pair, &h) in open.iter().zip(&hits) {
        if h as f64 >= ALWAYS_FRACTION * always_samples as f64 {
            decided.push((pair, DisableReason::Always));
        } else if h > 0 || default_contacts.contains(&pair) {
            checked.push(pair);
        } else {
            never.push(pair);
        }
    }
    for _ in always_samples..samples {
        if never.is_empty() {
            break;
        }
        probe.pose_random(&mut sampler)?;
        never.retain(|&(a, b)| {
            let hit = probe.collides(a, b);
            if hit {
                checked.push((a, b));
            }
            !hit
        });
    }
    decided.extend(never.into_iter().map(|p| (p, DisableReason::Never)));
    decided.sort_by_key(|&(pair, reason)| (reason, pair));
    checked.sort_unstable();
    default_contacts.retain(|p| checked.contains(p));
    let names = |pairs: Vec<(usize, usize)>| -> Vec<[String; 2]> {
        pairs
            .into_iter()
            .map(|(a, b)| [probe.name(a).to_owned(), probe.name(b).to_owned()])
            .collect()
    };
    Ok(CollisionMatrix {
        robot: model.name.clone(),
        disabled: decided
            .into_iter()
            .map(|((a, b), reason)| DisabledCollision {
                link1: probe.name(a).to_owned(),
                link2: probe.name(b).to_owned(),
                reason,
            })
            .collect(),
        checked: names(checked),
        default_contacts: names(default_contacts),
        samples,
        always_samples,
    })
}

/// For each named link pair, in how many of `samples` random configurations (uniform within
/// the joint limits, a [`Sampler`] seeded with `seed`) the two links touch: the soundness
/// check of a list of disabled pairs. A pair naming a link the model does not have is an
/// error.
pub fn count_pair_collisions(
    model: &Model,
    pairs: &[(&str, &str)],
    samples: usize,
    seed: u64,
) -> Result<Vec<usize>> {
    let mut probe = PairProbe::new(model)?;
    let indices = pairs
        .iter()
        .map(|&(a, b)| Ok((probe.index(a)?, probe.index(b)?)))
        .collect::<Result<Vec<_>>>()?;
    let mut sampler = Sampler::new(seed);
    let mut hits = vec![0; pairs.len()];
    for _ in 0..samples {
        probe.pose_random(&mut sampler)?;
        for (h, &(a, b)) in hits.iter_mut().zip(&indices) {
            if probe.collides(a, b) {
                *h += 1;
            }
        }
    }
    Ok(hits)
}
