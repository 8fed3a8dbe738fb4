//! Robot spheres against scene primitives for `N` configurations at once.
//!
//! Three levels of bounding spheres. Per obstacle, a body's (the links that move with one
//! joint) is tested first (against the obstacle's bounding sphere, then its exact shape), then
//! those of its clusters (four consecutive spheres), then the spheres. Self-collision goes
//! body, link, sphere over the checked link pairs, grouped by body pair. Every
//! test yields a mask of the lanes where it holds, and a level is entered only for the lanes
//! its parent passed, so a batch costs little more than one configuration when its
//! configurations keep clear of the obstacles. Spheres are posed only when a test needs them. Every radius is inflated by
//! [`PADDING`], so the answer is conservative with respect to the `f64` checker.

use armkit_collision::primitive::Primitive;
use armkit_collision::{RobotGeometry, Scene, ShapeKind};
use nalgebra::Vector3;

use std::sync::Arc;

use super::chain::{LaneChain, LaneFrame, LaneFrames};
use super::self_table::{
    self as table_set, cells_of, PairTable, SelfTable, Sweep, TableSphere, MARGIN, MAX_JOINTS,
};
use super::vector::{LaneF32, LaneMask};
use super::PADDING;
use crate::error::{PlanningError, Result};
use crate::table_cache::{Digest, TableCache};

#[derive(Clone, Copy, Debug)]
struct LaneObstacle {
    centre: [f32; 3],
    bounding_radius: f32,
    /// In a body's copy ([`LaneSpheres::reachable`]): that body's bounding radius plus
    /// `bounding_radius`, and its square (the unswept bounding-sphere test).
    near_radius: f32,
    near_radius2: f32,
    shape: Primitive<f32>,
}

impl LaneObstacle {
    /// The lanes where a sphere at `p` of radius `r` touches the obstacle.
    #[inline(always)]
    fn touches<const N: usize, const FUSED: bool>(
        &self,
        p: &[LaneF32<N>; 3],
        r: LaneF32<N>,
    ) -> LaneMask<N> {
        let c = self.centre;
        let d = [
            p[0] - LaneF32::splat(c[0]),
            p[1] - LaneF32::splat(c[1]),
            p[2] - LaneF32::splat(c[2]),
        ];
        let (d2, reach) = self.shape.sphere_reach::<LaneF32<N>, FUSED>(&d, r);
        d2.lt(reach * reach)
    }

    /// The lanes where a point `p` is closer than `sqrt(rr2)` to the obstacle's centre.
    #[inline(always)]
    fn near<const N: usize, const FUSED: bool>(
        &self,
        p: &[LaneF32<N>; 3],
        rr2: LaneF32<N>,
    ) -> LaneMask<N> {
        let c = self.centre;
        let d = [
            p[0] - LaneF32::splat(c[0]),
            p[1] - LaneF32::splat(c[1]),
            p[2] - LaneF32::splat(c[2]),
        ];
        LaneF32::norm2::<FUSED>(&d).lt(rr2)
    }
}

/// The links that move with one joint (or with the world): one frame, one bounding sphere.
#[derive(Clone, Copy, Debug)]
struct Body {
    /// Joint whose turned frame the body moves with; `None`: fixed in the world.
    joint: Option<usize>,
    /// Bounding sphere in that frame, radius padded.
    centre: [f32; 3],
    radius: f32,
    /// Its links: `first..end` in [`LaneSpheres::links`].
    first: usize,
    end: usize,
}

/// One robot link with spheres.
#[derive(Clone, Copy, Debug)]
struct LaneLink {
    /// Index of its body.
    body: usize,
    /// Bounding sphere in the body's frame, radius padded.
    centre: [f32; 3],
    radius: f32,
    /// Its spheres: `first..end` in [`LaneSpheres`]'s arrays.
    first: usize,
    end: usize,
}

/// A few consecutive spheres of one body, the middle level of the scene test (finer than the
/// body, coarser than its spheres, and blind to link boundaries).
#[derive(Clone, Copy, Debug)]
struct Cluster {
    /// Bounding sphere in the body's frame, radius padded.
    centre: [f32; 3],
    radius: f32,
    /// Its spheres: `first..end` in [`LaneSpheres`]'s arrays.
    first: usize,
    end: usize,
}

/// Spheres per [`Cluster`].
const CLUSTER: usize = 4;

/// The checked link pairs between two bodies: `first..end` in [`LaneSpheres::link_pairs`].
#[derive(Clone, Copy, Debug)]
struct BodyPair {
    a: usize,
    b: usize,
    first: usize,
    end: usize,
    /// Sum of the two bodies' bounding radii, and its square.
    radius_sum: f32,
    radius_sum2: f32,
    /// Whether the pair is one pair of links whose bounding spheres are the bodies' (merged
    /// links, or bodies of one link): the body test is then their link test.
    whole: bool,
    /// Its table of free cells in [`LaneSpheres::tables`], when the bodies' relative pose
    /// depends on few enough joints.
    table: Option<usize>,
    /// Whether its table found it free in every configuration (then it is dropped).
    never: bool,
}

/// Sphere robot and primitive scene for lane-wise checking.
#[derive(Clone, Debug)]
pub struct LaneSpheres<const N: usize> {
    bodies: Vec<Body>,
    links: Vec<LaneLink>,
    /// Sphere centres in their body's turned frame and padded radii.
    centres: Vec<[f32; 3]>,
    radii: Vec<f32>,
    /// Self-collision pairs grouped by body pair; link pairs as indices into `links`.
    body_pairs: Vec<BodyPair>,
    link_pairs: Vec<(usize, usize)>,
    /// Self-collision tables of body pairs (shared between copies), the joints they read, and
    /// the scratch of each lane's cell per joint (computed once per batch, when a table is
    /// first read).
    tables: Arc<[SelfTable]>,
    table_joints: Vec<usize>,
    cells: Vec<[u32; N]>,
    cells_posed: u32,
    /// Whole bodies taken as one link for self-collision: `(link index, body)`, the links
    /// appended after the real ones.
    merged: Vec<(usize, usize)>,
    /// Clusters of every body (`clusters[first..end]` for `body_clusters[b] = (first, end)`).
    clusters: Vec<Cluster>,
    body_clusters: Vec<(usize, usize)>,
    /// Per body, copies of the obstacles it can reach in some configuration
    /// (`reachable[first..end]` for `body_obstacles[b] = (first, end)`, contiguous so the scene
    /// test walks one slice); the others are never tested against it.
    reachable: Vec<LaneObstacle>,
    body_obstacles: Vec<(usize, usize)>,
    // Scratch: posed body and link centres and spheres, and what has been posed.
    body_world: Vec<[LaneF32<N>; 3]>,
    link_world: Vec<[LaneF32<N>; 3]>,
    cluster_world: Vec<[LaneF32<N>; 3]>,
    clusters_posed: Vec<u32>,
    cluster_spheres_posed: Vec<u32>,
    world: Vec<[LaneF32<N>; 3]>,
    /// Per sphere, the lanes where it reaches the bounding sphere of the other body of the body
    /// pair being checked.
    reach: Vec<LaneMask<N>>,
    links_posed: Vec<u32>,
    spheres_posed: Vec<u32>,
    /// Stamp of the batch being checked: an entry of a `*_posed` array equal to it was posed
    /// in this batch (no clearing between batches).
    epoch: u32,
    /// Joint count, and per sphere its lever arms (`dof` values, see
    /// [`LaneChain::lever_arms`]).
    dof: usize,
    lever: Vec<f64>,
    // Swept checks: speed bounds [m per unit parameter] per sphere, link and body, and the
    // half-width of each lane's parameter interval.
    speed: Vec<f32>,
    link_speed: Vec<f32>,
    cluster_speed: Vec<f32>,
    body_speed: Vec<f32>,
    half: LaneF32<N>,
    /// The displacement the speeds were computed for, and whether they are all finite.
    sweep_dq: Vec<f64>,
    sweep_finite: bool,
}

/// Body pairs with at least this many link pairs first cull the first body's spheres against
/// the second body's bounding sphere, once for all its link pairs.
const SHARED_CULL: usize = 3;

/// Smallest fraction of free cells for which a body pair keeps its self-collision table.
const MIN_FREE_FRACTION: f64 = 0.25;

/// Obstacle copies per body, and each body's range `(first, end)` of them.
type ObstacleLists = (Vec<LaneObstacle>, Vec<(usize, usize)>);

/// Two indices (links, or a link and its body).
type IndexPair = (usize, usize);

/// A sphere: centre \[m\] and radius \[m\].
type Sphere = (Vector3<f64>, f64);

/// The sphere about the mean centre that holds every sphere of `spheres`.
fn bound(spheres: &[Sphere]) -> Sphere {
    let mid = spheres.iter().map(|s| s.0).sum::<Vector3<f64>>() / spheres.len() as f64;
    let reach = spheres
        .iter()
        .map(|s| (s.0 - mid).norm() + s.1)
        .fold(0.0, f64::max);
    (mid, reach)
}

fn to_f32(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

impl<const N: usize> LaneSpheres<N> {
    /// From a robot whose elements are all spheres (`link_joint[link]`: the joint its frame
    /// moves with) and a scene of spheres, boxes, cylinders and capsules; the self-collision
    /// tables are read from `cache` when it holds them for this robot, else built (and stored).
    pub fn new(
        chain: &LaneChain,
        robot: &RobotGeometry,
        link_joint: &[Option<usize>],
        scene: &Scene,
        cache: Option<&dyn TableCache>,
    ) -> Result<Self> {
        let unsupported = |what: &str| PlanningError::Geometry {
            reason: format!("lane-wise sphere checking does not take {what}"),
        };
        // Spheres per link, in the turned frame of the joint the link moves with.
        let mut per_link: Vec<(usize, Vec<Sphere>)> = Vec::new();
        for e in robot.elements() {
            let ShapeKind::Sphere { radius } = e.shape.kind() else {
                return Err(unsupported("non-sphere robot geometry"));
            };
            let c = e.origin.translation.vector;
            let c = link_joint[e.link].map_or(c, |j| chain.to_turned(j, &c));
            match per_link.last_mut() {
                Some((l, spheres)) if *l == e.link => spheres.push((c, *radius)),
                _ => per_link.push((e.link, vec![(c, *radius)])),
            }
        }
        // Bodies in order of their joint (the world first), links in order within them.
        per_link.sort_by_key(|(l, _)| (link_joint[*l].map_or(0, |j| j + 1), *l));
        let mut bodies: Vec<Body> = Vec::new();
        let mut links = Vec::with_capacity(per_link.len());
        let mut index_of = vec![None; robot.link_count()];
        let (mut centres, mut radii) = (Vec::new(), Vec::new());
        let dof = chain.dof();
        let mut lever = Vec::new();
        let mut arms = vec![0.0; dof];
        for (k, (link, spheres)) in per_link.iter().enumerate() {
            let joint = link_joint[*link];
            if bodies.last().is_none_or(|b| b.joint != joint) {
                let all: Vec<Sphere> = per_link[k..]
                    .iter()
                    .take_while(|(l, _)| link_joint[*l] == joint)
                    .flat_map(|(_, s)| s.iter().copied())
                    .collect();
                let (c, r) = bound(&all);
                bodies.push(Body {
                    joint,
                    centre: to_f32(&c),
                    radius: r as f32 + 2.0 * PADDING,
                    first: links.len(),
                    end: links.len(),
                });
            }
            let body = bodies.len() - 1;
            let (c, r) = bound(spheres);
            index_of[*link] = Some(links.len());
            links.push(LaneLink {
                body,
                centre: to_f32(&c),
                radius: r as f32 + 2.0 * PADDING,
                first: centres.len(),
                end: centres.len() + spheres.len(),
            });
            bodies[body].end = links.len();
            for (c, r) in spheres {
                centres.push(to_f32(c));
                radii.push(*r as f32 + PADDING);
                match joint {
                    Some(j) => chain.lever_arms(j, c, &mut arms),
                    None => arms.iter_mut().for_each(|a| *a = 0.0),
                }
                lever.extend_from_slice(&arms);
            }
        }
        let mut pairs: Vec<(usize, usize)> = robot
            .self_pairs()
            .iter()
            .filter_map(|&(a, b)| {
                let (a, b) = (index_of[a]?, index_of[b]?);
                Some(if links[a].body <= links[b].body {
                    (a, b)
                } else {
                    (b, a)
                })
            })
            .collect();
        pairs.sort_by_key(|&(a, b)| (links[a].body, links[b].body, a, b));
        let (mut body_pairs, pairs, merged) = group_pairs(&bodies, &mut links, &pairs);
        let inputs = TableInputs {
            chain,
            bodies: &bodies,
            links: &links,
            link_pairs: &pairs,
            centres: &centres,
            radii: &radii,
            lever: &lever,
        };
        let tables = self_tables(&inputs, &mut body_pairs, cache);
        body_pairs.retain(|p| !p.never);
        let mut table_joints: Vec<usize> =
            tables.iter().flat_map(|t| t.joints().to_vec()).collect();
        table_joints.sort_unstable();
        table_joints.dedup();
        let mut clusters = Vec::new();
        let mut body_clusters = Vec::with_capacity(bodies.len());
        for body in &bodies {
            let first_cluster = clusters.len();
            if body.first < body.end {
                let (start, stop) = (links[body.first].first, links[body.end - 1].end);
                let mut i = start;
                while i < stop {
                    let end = (i + CLUSTER).min(stop);
                    let group: Vec<Sphere> = (i..end)
                        .map(|k| {
                            let c = centres[k];
                            (
                                Vector3::new(c[0] as f64, c[1] as f64, c[2] as f64),
                                radii[k] as f64,
                            )
                        })
                        .collect();
                    let (c, r) = bound(&group);
                    clusters.push(Cluster {
                        centre: to_f32(&c),
                        radius: r as f32 + PADDING,
                        first: i,
                        end,
                    });
                    i = end;
                }
            }
            body_clusters.push((first_cluster, clusters.len()));
        }
        let (reachable, body_obstacles) = reachable_obstacles(chain, &bodies, scene)?;
        Ok(Self {
            cluster_world: vec![[LaneF32::default(); 3]; clusters.len()],
            clusters_posed: vec![0; bodies.len()],
            cluster_spheres_posed: vec![0; clusters.len()],
            cluster_speed: vec![0.0; clusters.len()],
            clusters,
            body_clusters,
            reachable,
            body_obstacles,
            body_world: vec![[LaneF32::default(); 3]; bodies.len()],
            link_world: vec![[LaneF32::default(); 3]; links.len()],
            world: vec![[LaneF32::default(); 3]; centres.len()],
            reach: vec![LaneMask([-1; N]); centres.len()],
            dof,
            lever,
            speed: vec![0.0; centres.len()],
            link_speed: vec![0.0; links.len()],
            body_speed: vec![0.0; bodies.len()],
            half: LaneF32::splat(0.0),
            sweep_dq: Vec::with_capacity(dof),
            sweep_finite: false,
            links_posed: vec![0; links.len()],
            spheres_posed: vec![0; links.len()],
            epoch: 0,
            tables: tables.into(),
            table_joints,
            cells: vec![[0; N]; dof],
            cells_posed: 0,
            bodies,
            links,
            centres,
            radii,
            body_pairs,
            link_pairs: pairs,
            merged,
        })
    }

    /// The same robot (`chain` the one it was built with) in another scene: only the obstacle
    /// lists are rebuilt; the self-collision tables are shared.
    pub fn with_scene(&self, chain: &LaneChain, scene: &Scene) -> Result<Self> {
        let (reachable, body_obstacles) = reachable_obstacles(chain, &self.bodies, scene)?;
        Ok(Self {
            reachable,
            body_obstacles,
            ..self.clone()
        })
    }

    /// Whether any lane's robot, posed by `frames` (the configurations `q[j][l]`, joint `j` of
    /// lane `l`), touches the scene or itself. Allocation-free.
    #[inline(always)]
    pub fn any_collision<const FUSED: bool>(
        &mut self,
        q: &[[f64; N]],
        frames: &LaneFrames<N>,
    ) -> bool {
        self.collide::<false, FUSED>(q, frames)
    }

    /// Sets up [`Self::any_collision_swept`] for a straight joint-space segment of displacement
    /// `dq` [rad or m per unit parameter]: every sphere's speed bound `Σⱼ leverⱼ·|dqⱼ|` \[m\].
    /// Returns `false` when a bound is not finite (an unbounded prismatic joint).
    pub fn set_sweep(&mut self, dq: &[f64]) -> bool {
        // Every batch of one segment comes with the same displacement.
        if self.sweep_dq.as_slice() == dq {
            return self.sweep_finite;
        }
        self.sweep_dq.clear();
        self.sweep_dq.extend_from_slice(dq);
        let dof = self.dof;
        for (s, speed) in self.speed.iter_mut().enumerate() {
            let lever = &self.lever[s * dof..(s + 1) * dof];
            *speed = lever.iter().zip(dq).map(|(l, d)| l * d.abs()).sum::<f64>() as f32;
        }
        for (link, speed) in self.links.iter().zip(self.link_speed.iter_mut()) {
            *speed = self.speed[link.first..link.end]
                .iter()
                .fold(0.0f32, |m, &v| m.max(v));
        }
        for (cluster, speed) in self.clusters.iter().zip(self.cluster_speed.iter_mut()) {
            *speed = self.speed[cluster.first..cluster.end]
                .iter()
                .fold(0.0f32, |m, &v| m.max(v));
        }
        for (body, speed) in self.bodies.iter().zip(self.body_speed.iter_mut()) {
            *speed = self.link_speed[body.first..body.end]
                .iter()
                .fold(0.0f32, |m, &v| m.max(v));
        }
        for &(l, body) in &self.merged {
            self.link_speed[l] = self.body_speed[body];
        }
        self.sweep_finite = self.speed.iter().all(|v| v.is_finite());
        self.sweep_finite
    }

    /// Whether, in any lane, the robot posed by `frames` with every sphere grown by its speed
    /// bound (from [`Self::set_sweep`]) times `half[l]` touches the scene or itself. When the
    /// lane holds the middle of a parameter interval of half-width `half[l]`, a free answer
    /// covers the whole interval: no point of the robot moves farther than its growth (the
    /// swept-volume bound of F. Schwarzer, M. Saha and J.-C. Latombe, "Adaptive dynamic
    /// collision checking for single and multiple articulated robots in complex
    /// environments", IEEE T-RO 2005).
    #[inline(always)]
    pub fn any_collision_swept<const FUSED: bool>(
        &mut self,
        frames: &LaneFrames<N>,
        half: LaneF32<N>,
    ) -> bool {
        self.half = half;
        self.collide::<true, FUSED>(&[], frames)
    }

    /// Radius `r` grown, when `SWEPT`, by `speed` times each lane's half-width.
    #[inline(always)]
    fn grown<const SWEPT: bool>(&self, r: f32, speed: f32) -> LaneF32<N> {
        if SWEPT {
            LaneF32::splat(r) + self.half * speed
        } else {
            LaneF32::splat(r)
        }
    }

    /// Radius of sphere `s`, grown when `SWEPT`.
    #[inline(always)]
    fn sphere_radius<const SWEPT: bool>(&self, s: usize) -> LaneF32<N> {
        self.grown::<SWEPT>(self.radii[s], self.speed[s])
    }

    /// Bounding radius of link `l`, grown when `SWEPT`.
    #[inline(always)]
    fn link_radius<const SWEPT: bool>(&self, l: usize) -> LaneF32<N> {
        self.grown::<SWEPT>(self.links[l].radius, self.link_speed[l])
    }

    /// Bounding radius of body `b`, grown when `SWEPT`.
    #[inline(always)]
    fn body_radius<const SWEPT: bool>(&self, b: usize) -> LaneF32<N> {
        self.grown::<SWEPT>(self.bodies[b].radius, self.body_speed[b])
    }

    #[inline(always)]
    fn collide<const SWEPT: bool, const FUSED: bool>(
        &mut self,
        q: &[[f64; N]],
        frames: &LaneFrames<N>,
    ) -> bool {
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            // After 2³² batches: clear the stamps once.
            for stamps in [
                &mut self.links_posed,
                &mut self.spheres_posed,
                &mut self.clusters_posed,
                &mut self.cluster_spheres_posed,
            ] {
                stamps.iter_mut().for_each(|p| *p = 0);
            }
            self.cells_posed = 0;
            self.epoch = 1;
        }
        // The obstacle and pair lists are moved out for the walk, so it can borrow them while
        // posing into the scratch arrays.
        let reachable = std::mem::take(&mut self.reachable);
        let hit = self.scene_hit::<SWEPT, FUSED>(frames, &reachable);
        self.reachable = reachable;
        if hit {
            return true;
        }
        let body_pairs = std::mem::take(&mut self.body_pairs);
        let hit = self.self_hit::<SWEPT, FUSED>(q, frames, &body_pairs);
        self.body_pairs = body_pairs;
        hit
    }

    /// Whether any lane's robot touches the scene (`reachable`: [`Self::reachable`]).
    #[inline(always)]
    fn scene_hit<const SWEPT: bool, const FUSED: bool>(
        &mut self,
        frames: &LaneFrames<N>,
        reachable: &[LaneObstacle],
    ) -> bool {
        for b in (0..self.bodies.len()).rev() {
            let body = self.bodies[b];
            let centre = frame_of(frames, &body).point::<FUSED>(&body.centre);
            self.body_world[b] = centre;
            let body_radius = self.body_radius::<SWEPT>(b);
            let grow = if SWEPT {
                self.half * self.body_speed[b]
            } else {
                LaneF32::splat(0.0)
            };
            let (first, end) = self.body_obstacles[b];
            for obstacle in &reachable[first..end] {
                let rr2 = if SWEPT {
                    let rr = LaneF32::splat(obstacle.near_radius) + grow;
                    rr * rr
                } else {
                    LaneF32::splat(obstacle.near_radius2)
                };
                let near = obstacle.near::<N, FUSED>(&centre, rr2);
                if !near.any() {
                    continue;
                }
                let lanes = near & obstacle.touches::<N, FUSED>(&centre, body_radius);
                if !lanes.any() {
                    continue;
                }
                self.pose_clusters::<FUSED>(frames, b);
                let (cf, ce) = self.body_clusters[b];
                for c in cf..ce {
                    let cluster = self.clusters[c];
                    let radius = self.grown::<SWEPT>(cluster.radius, self.cluster_speed[c]);
                    let lanes =
                        lanes & obstacle.touches::<N, FUSED>(&self.cluster_world[c], radius);
                    if !lanes.any() {
                        continue;
                    }
                    self.pose_cluster_spheres::<FUSED>(frames, b, c);
                    for s in cluster.first..cluster.end {
                        let radius = self.sphere_radius::<SWEPT>(s);
                        if (lanes & obstacle.touches::<N, FUSED>(&self.world[s], radius)).any() {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }

    /// Whether any lane's robot touches itself (`body_pairs`: [`Self::body_pairs`]; bodies
    /// posed by [`Self::scene_hit`]).
    #[inline(always)]
    fn self_hit<const SWEPT: bool, const FUSED: bool>(
        &mut self,
        q: &[[f64; N]],
        frames: &LaneFrames<N>,
        body_pairs: &[BodyPair],
    ) -> bool {
        for pair in body_pairs {
            let rr2 = if SWEPT {
                let grow = self.half * (self.body_speed[pair.a] + self.body_speed[pair.b]);
                let rr = LaneF32::splat(pair.radius_sum) + grow;
                rr * rr
            } else {
                LaneF32::splat(pair.radius_sum2)
            };
            let (wa, wb) = (&self.body_world[pair.a], &self.body_world[pair.b]);
            let mut lanes =
                LaneF32::norm2::<FUSED>(&[wa[0] - wb[0], wa[1] - wb[1], wa[2] - wb[2]]).lt(rr2);
            if !lanes.any() {
                continue;
            }
            // Unswept lanes are single configurations: their cells answer when free.
            if let (false, Some(t)) = (SWEPT, pair.table) {
                if self.cells_posed != self.epoch {
                    for &j in &self.table_joints {
                        cells_of(&q[j], &mut self.cells[j]);
                    }
                    self.cells_posed = self.epoch;
                }
                lanes = lanes & self.tables[t].unknown(&self.cells);
                if !lanes.any() {
                    continue;
                }
            }
            let (ba, rb) = (self.bodies[pair.a], self.body_radius::<SWEPT>(pair.b));
            if pair.whole {
                if self.bodies_collide::<SWEPT, FUSED>(frames, pair.a, pair.b, lanes) {
                    return true;
                }
                continue;
            }
            let shared = pair.end - pair.first >= SHARED_CULL;
            if shared {
                let cb = self.body_world[pair.b];
                for l in ba.first..ba.end {
                    self.pose_spheres::<FUSED>(frames, l);
                    let link = self.links[l];
                    for s in link.first..link.end {
                        let rr = self.sphere_radius::<SWEPT>(s) + rb;
                        self.reach[s] = overlap::<N, FUSED>(&self.world[s], &cb, rr);
                        one_at_a_time(&self.reach[s]);
                    }
                }
            }
            for k in pair.first..pair.end {
                let (a, b) = self.link_pairs[k];
                if self.links_collide::<SWEPT, FUSED>(frames, a, b, lanes, shared) {
                    return true;
                }
            }
        }
        false
    }

    /// Poses the cluster bounding spheres of body `b` (once per batch).
    #[inline(always)]
    fn pose_clusters<const FUSED: bool>(&mut self, frames: &LaneFrames<N>, b: usize) {
        if self.clusters_posed[b] == self.epoch {
            return;
        }
        let frame = frame_of(frames, &self.bodies[b]);
        let (first, end) = self.body_clusters[b];
        for (w, c) in self.cluster_world[first..end]
            .iter_mut()
            .zip(&self.clusters[first..end])
        {
            *w = frame.point::<FUSED>(&c.centre);
            one_at_a_time(w);
        }
        self.clusters_posed[b] = self.epoch;
    }

    /// Poses the spheres of cluster `c` of body `b` (once per batch).
    #[inline(always)]
    fn pose_cluster_spheres<const FUSED: bool>(
        &mut self,
        frames: &LaneFrames<N>,
        b: usize,
        c: usize,
    ) {
        if self.cluster_spheres_posed[c] == self.epoch {
            return;
        }
        let (first, end) = (self.clusters[c].first, self.clusters[c].end);
        pose::<N, FUSED>(
            frame_of(frames, &self.bodies[b]),
            &self.centres[first..end],
            &mut self.world[first..end],
        );
        self.cluster_spheres_posed[c] = self.epoch;
    }

    /// Whether bodies `a` and `b` touch in any of `lanes` (their bounding spheres overlapping
    /// there), all of their spheres against each other: each cluster of `a` against the body
    /// `b`, its spheres against `b`, then against `b`'s clusters, then their spheres.
    #[inline(always)]
    fn bodies_collide<const SWEPT: bool, const FUSED: bool>(
        &mut self,
        frames: &LaneFrames<N>,
        a: usize,
        b: usize,
        lanes: LaneMask<N>,
    ) -> bool {
        let (rb, cb) = (self.body_radius::<SWEPT>(b), self.body_world[b]);
        let (bf, be) = self.body_clusters[b];
        let (af, ae) = self.body_clusters[a];
        self.pose_clusters::<FUSED>(frames, a);
        for ca in af..ae {
            let ra = self.grown::<SWEPT>(self.clusters[ca].radius, self.cluster_speed[ca]);
            let lanes = lanes & overlap::<N, FUSED>(&self.cluster_world[ca], &cb, ra + rb);
            if !lanes.any() {
                continue;
            }
            self.pose_cluster_spheres::<FUSED>(frames, a, ca);
            let c1 = self.clusters[ca];
            for i in c1.first..c1.end {
                let (p, ri) = (self.world[i], self.sphere_radius::<SWEPT>(i));
                let lanes = lanes & overlap::<N, FUSED>(&p, &cb, ri + rb);
                if !lanes.any() {
                    continue;
                }
                self.pose_clusters::<FUSED>(frames, b);
                for cc in bf..be {
                    let rc = self.grown::<SWEPT>(self.clusters[cc].radius, self.cluster_speed[cc]);
                    let lanes = lanes & overlap::<N, FUSED>(&p, &self.cluster_world[cc], ri + rc);
                    if !lanes.any() {
                        continue;
                    }
                    self.pose_cluster_spheres::<FUSED>(frames, b, cc);
                    let c2 = self.clusters[cc];
                    for j in c2.first..c2.end {
                        let rr = ri + self.sphere_radius::<SWEPT>(j);
                        if (lanes & overlap::<N, FUSED>(&p, &self.world[j], rr)).any() {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }

    /// The posed centre of link `l`'s bounding sphere (posed once per batch).
    #[inline(always)]
    fn link_centre<const FUSED: bool>(
        &mut self,
        frames: &LaneFrames<N>,
        l: usize,
    ) -> [LaneF32<N>; 3] {
        if self.links_posed[l] != self.epoch {
            let link = self.links[l];
            self.link_world[l] =
                frame_of(frames, &self.bodies[link.body]).point::<FUSED>(&link.centre);
            self.links_posed[l] = self.epoch;
        }
        self.link_world[l]
    }

    /// Poses the spheres of link `l` (once per batch).
    #[inline(always)]
    fn pose_spheres<const FUSED: bool>(&mut self, frames: &LaneFrames<N>, l: usize) {
        if self.spheres_posed[l] == self.epoch {
            return;
        }
        let link = self.links[l];
        pose::<N, FUSED>(
            frame_of(frames, &self.bodies[link.body]),
            &self.centres[link.first..link.end],
            &mut self.world[link.first..link.end],
        );
        self.spheres_posed[l] = self.epoch;
    }

    /// Whether links `a` and `b` touch in any of `lanes`: their bounding spheres, then their
    /// spheres; with `shared`, only the spheres of `a` whose [`Self::reach`] is set are tested.
    #[inline(always)]
    fn links_collide<const SWEPT: bool, const FUSED: bool>(
        &mut self,
        frames: &LaneFrames<N>,
        a: usize,
        b: usize,
        lanes: LaneMask<N>,
        shared: bool,
    ) -> bool {
        let ca = self.link_centre::<FUSED>(frames, a);
        let cb = self.link_centre::<FUSED>(frames, b);
        let rb = self.link_radius::<SWEPT>(b);
        let lanes = lanes & overlap::<N, FUSED>(&ca, &cb, self.link_radius::<SWEPT>(a) + rb);
        if !lanes.any() {
            return false;
        }
        self.spheres_collide::<SWEPT, FUSED>(frames, a, b, lanes, &cb, rb, shared)
    }

    /// Whether the spheres of links `a` and `b` touch in any of `lanes`, link `b`'s bounding
    /// sphere being at `cb` with radius `rb`; with `shared`, only the spheres of `a` whose
    /// [`Self::reach`] is set are tested.
    #[allow(clippy::too_many_arguments)] // the link test's results, passed on
    #[inline(always)]
    fn spheres_collide<const SWEPT: bool, const FUSED: bool>(
        &mut self,
        frames: &LaneFrames<N>,
        a: usize,
        b: usize,
        lanes: LaneMask<N>,
        cb: &[LaneF32<N>; 3],
        rb: LaneF32<N>,
        shared: bool,
    ) -> bool {
        let (la, lb) = (self.links[a], self.links[b]);
        self.pose_spheres::<FUSED>(frames, a);
        for i in la.first..la.end {
            let lanes = if shared { lanes & self.reach[i] } else { lanes };
            if !lanes.any() {
                continue;
            }
            let p = self.world[i];
            // Cull by link b's bounding sphere before testing its spheres.
            let ri = self.sphere_radius::<SWEPT>(i);
            let lanes = lanes & overlap::<N, FUSED>(&p, cb, ri + rb);
            if !lanes.any() {
                continue;
            }
            // Link b's spheres only once one of a's comes near.
            self.pose_spheres::<FUSED>(frames, b);
            for j in lb.first..lb.end {
                let rr = ri + self.sphere_radius::<SWEPT>(j);
                if (lanes & overlap::<N, FUSED>(&p, &self.world[j], rr)).any() {
                    return true;
                }
            }
        }
        false
    }
}

/// Groups the self-collision link pairs `(a, b)` (link `a` in the lower body) by body pair.
/// When a body pair checks every link of one body against every link of the other, a body with
/// several links is replaced by one merged link (all its spheres, the body's bounding sphere,
/// appended to `links`), so the pair costs one link test instead of one per link pair.
/// Returns the body pairs, their link pairs and the merged links.
fn group_pairs(
    bodies: &[Body],
    links: &mut Vec<LaneLink>,
    pairs: &[(usize, usize)],
) -> (Vec<BodyPair>, Vec<IndexPair>, Vec<IndexPair>) {
    let mut body_pairs: Vec<BodyPair> = Vec::new();
    let mut grouped: Vec<IndexPair> = Vec::with_capacity(pairs.len());
    let mut merged: Vec<IndexPair> = Vec::new();
    let mut merged_link = |body: usize, links: &mut Vec<LaneLink>| -> usize {
        if let Some(&(l, _)) = merged.iter().find(|m| m.1 == body) {
            return l;
        }
        let b = &bodies[body];
        let (first, end) = if b.first == b.end {
            (0, 0)
        } else {
            (links[b.first].first, links[b.end - 1].end)
        };
        links.push(LaneLink {
            body,
            centre: b.centre,
            radius: b.radius,
            first,
            end,
        });
        merged.push((links.len() - 1, body));
        links.len() - 1
    };
    let mut k = 0;
    while k < pairs.len() {
        let (ba, bb) = (links[pairs[k].0].body, links[pairs[k].1].body);
        let mut end = k;
        while end < pairs.len() && (links[pairs[end].0].body, links[pairs[end].1].body) == (ba, bb)
        {
            end += 1;
        }
        let (na, nb) = (
            bodies[ba].end - bodies[ba].first,
            bodies[bb].end - bodies[bb].first,
        );
        let first = grouped.len();
        if end - k == na * nb && na * nb > 1 {
            let mut unit = |body: usize, n: usize, links: &mut Vec<LaneLink>| {
                if n == 1 {
                    bodies[body].first
                } else {
                    merged_link(body, links)
                }
            };
            let a = unit(ba, na, links);
            let b = unit(bb, nb, links);
            grouped.push((a, b));
        } else {
            grouped.extend_from_slice(&pairs[k..end]);
        }
        let radius_sum = bodies[ba].radius + bodies[bb].radius;
        body_pairs.push(BodyPair {
            a: ba,
            b: bb,
            first,
            end: grouped.len(),
            radius_sum,
            radius_sum2: radius_sum * radius_sum,
            whole: end - k == na * nb,
            table: None,
            never: false,
        });
        k = end;
    }
    (body_pairs, grouped, merged)
}

/// Per body, copies of the scene's obstacles it can reach in some configuration (tested against
/// the sphere holding all its positions), with the body's near radii folded in: the obstacles
/// and each body's range of them.
fn reachable_obstacles(chain: &LaneChain, bodies: &[Body], scene: &Scene) -> Result<ObstacleLists> {
    let unsupported = |what: &str| PlanningError::Geometry {
        reason: format!("lane-wise sphere checking does not take {what}"),
    };
    let mut obstacles = Vec::with_capacity(scene.objects().len());
    for o in scene.objects() {
        let shape = Primitive::from_shape(o.shape.kind(), &o.pose)
            .ok_or_else(|| unsupported("meshes or convex hulls in the scene"))?
            .to_f32();
        obstacles.push(LaneObstacle {
            centre: to_f32(&o.pose.translation.vector),
            bounding_radius: o.shape.bounding_radius() as f32 + PADDING,
            near_radius: 0.0,
            near_radius2: 0.0,
            shape,
        });
    }
    let mut reachable = Vec::new();
    let mut body_obstacles = Vec::with_capacity(bodies.len());
    for body in bodies {
        let c = Vector3::new(
            body.centre[0] as f64,
            body.centre[1] as f64,
            body.centre[2] as f64,
        );
        let (centre, reach) = match body.joint {
            Some(j) => chain.reach(j, &c),
            None => (c, 0.0),
        };
        let centre = to_f32(&centre).map(LaneF32::<1>::splat);
        let radius = LaneF32::<1>::splat((reach + body.radius as f64) as f32 + PADDING);
        let first = reachable.len();
        for obstacle in &obstacles {
            if !reach.is_finite() || obstacle.touches::<1, false>(&centre, radius).any() {
                let near_radius = obstacle.bounding_radius + body.radius;
                reachable.push(LaneObstacle {
                    near_radius,
                    near_radius2: near_radius * near_radius,
                    ..*obstacle
                });
            }
        }
        body_obstacles.push((first, reachable.len()));
    }
    Ok((reachable, body_obstacles))
}

/// The inputs of [`self_tables`], borrowed from [`LaneSpheres::new`].
struct TableInputs<'a> {
    chain: &'a LaneChain,
    bodies: &'a [Body],
    links: &'a [LaneLink],
    link_pairs: &'a [IndexPair],
    centres: &'a [[f32; 3]],
    radii: &'a [f32],
    lever: &'a [f64],
}

impl TableInputs<'_> {
    /// Digest of everything the tables are computed from: the chain (its structure and its
    /// frames at probe configurations), the bodies, links, checked pairs and spheres, and the
    /// constants of the table build.
    fn digest(&self, body_pairs: &[BodyPair]) -> Digest {
        const PROBE: usize = 4;
        let mut d = Digest::new();
        let dof = self.chain.dof();
        d.u64(dof as u64);
        for j in 0..dof {
            d.u64(self.chain.parent(j).map_or(u64::MAX, |p| p as u64));
            d.u64(self.chain.is_prismatic(j) as u64);
        }
        let q: Vec<[f64; PROBE]> = (0..dof)
            .map(|j| std::array::from_fn(|l| 0.37 * (l + 1) as f64 - 0.11 * j as f64))
            .collect();
        let mut frames = self.chain.frames::<PROBE>();
        self.chain.forward::<PROBE, false>(&q, &mut frames);
        for j in 0..dof {
            let f = frames.joint(j);
            for v in f.r.iter().chain(&f.t) {
                v.0.iter().for_each(|&x| d.f32(x));
            }
        }
        for b in self.bodies {
            d.u64(b.joint.map_or(u64::MAX, |j| j as u64));
        }
        for l in self.links {
            d.u64(l.body as u64);
            d.u64(l.first as u64);
            d.u64(l.end as u64);
        }
        for p in body_pairs {
            [p.a, p.b, p.first, p.end]
                .iter()
                .for_each(|&x| d.u64(x as u64));
        }
        for &(a, b) in self.link_pairs {
            d.u64(a as u64);
            d.u64(b as u64);
        }
        self.centres.iter().flatten().for_each(|&x| d.f32(x));
        self.radii.iter().for_each(|&x| d.f32(x));
        self.lever.iter().for_each(|&x| d.f64(x));
        d.f32(MARGIN);
        d.f64(MIN_FREE_FRACTION);
        d.u64(MAX_JOINTS as u64);
        d
    }

    /// What the table search decides for `pair`: the table over every joint between the
    /// bodies, or those over all but the joint at either end with its body's spheres swept
    /// about it; the one with the most free cells serves (one joint less: finer cells, or a
    /// table at all).
    fn decide(&self, pair: &BodyPair) -> PairTable {
        let chain = self.chain;
        let (a_joint, Some(b_joint)) = (self.bodies[pair.a].joint, self.bodies[pair.b].joint)
        else {
            return PairTable::None;
        };
        // The joints from the second body's up to (not including) the first body's.
        let mut joints = Vec::new();
        let mut j = Some(b_joint);
        while let Some(i) = j.filter(|&i| Some(i) != a_joint) {
            joints.push(i);
            j = chain.parent(i);
        }
        if j != a_joint || joints.is_empty() || joints.iter().any(|&i| chain.is_prismatic(i)) {
            return PairTable::None;
        }
        let n = joints.len();
        let full = (n <= MAX_JOINTS).then(|| (joints.clone(), Sweep::None));
        let (second, first) = if (2..=MAX_JOINTS + 1).contains(&n) {
            (
                Some((joints[1..].to_vec(), Sweep::Second)),
                Some((joints[..n - 1].to_vec(), Sweep::First(joints[n - 1]))),
            )
        } else {
            (None, None)
        };
        let spheres = PairSpheres {
            links: self.links,
            link_pairs: &self.link_pairs[pair.first..pair.end],
            centres: self.centres,
            radii: self.radii,
            lever: self.lever,
        };
        let Some((free, table)) = [full, second, first]
            .into_iter()
            .flatten()
            .map(|(joints, sweep)| {
                let table = spheres.table(chain, (a_joint, b_joint), joints, sweep);
                (table.free_fraction(), table)
            })
            .max_by(|x, y| x.0.total_cmp(&y.0))
        else {
            return PairTable::None;
        };
        // A pair free in every cell never touches: no test at all. A table that rarely
        // answers costs more lookups than it saves.
        if free == 1.0 {
            PairTable::Never
        } else if free >= MIN_FREE_FRACTION {
            PairTable::Table(table)
        } else {
            PairTable::None
        }
    }
}

/// Builds the self-collision tables of the body pairs whose relative pose depends on at most
/// [`MAX_JOINTS`] revolute joints, or one more when the body at either end of the chain is
/// swept about its joint (the second body a descendant of the first), and records each in its
/// pair's `table` (or marks the pair `never`). With a `cache`, the decisions are read from the
/// entry of the inputs' digest when it decodes, and stored there when built.
fn self_tables(
    inputs: &TableInputs<'_>,
    body_pairs: &mut [BodyPair],
    cache: Option<&dyn TableCache>,
) -> Vec<SelfTable> {
    let digest = inputs.digest(body_pairs);
    let key = digest.hex();
    let dof = inputs.chain.dof();
    let cached = cache.and_then(|c| {
        let bytes = c.load(&key)?;
        match table_set::decode(&bytes, digest.value(), body_pairs.len(), dof) {
            Ok(decided) => Some(decided),
            Err(reason) => {
                c.rejected(&key, &reason);
                None
            }
        }
    });
    let decided = match cached {
        Some(decided) => decided,
        None => {
            let decided: Vec<PairTable> = body_pairs.iter().map(|p| inputs.decide(p)).collect();
            if let Some(c) = cache {
                c.store(&key, &table_set::encode(digest.value(), &decided));
            }
            decided
        }
    };
    let mut tables = Vec::new();
    for (pair, decision) in body_pairs.iter_mut().zip(decided) {
        match decision {
            PairTable::None => {}
            PairTable::Never => pair.never = true,
            PairTable::Table(table) => {
                pair.table = Some(tables.len());
                tables.push(table);
            }
        }
    }
    tables
}

/// The spheres of one body pair's checked link pairs.
struct PairSpheres<'a> {
    links: &'a [LaneLink],
    link_pairs: &'a [IndexPair],
    centres: &'a [[f32; 3]],
    radii: &'a [f32],
    /// Lever arms of every sphere ([`LaneSpheres::lever`]).
    lever: &'a [f64],
}

impl PairSpheres<'_> {
    /// The pair's table over `joints` (`sweep`: see [`SelfTable::build`]); `moving` holds the
    /// joints the two bodies move with.
    fn table(
        &self,
        chain: &LaneChain,
        moving: (Option<usize>, usize),
        joints: Vec<usize>,
        sweep: Sweep,
    ) -> SelfTable {
        let dof = chain.dof();
        let table_sphere = |s: usize| TableSphere {
            centre: self.centres[s],
            radius: self.radii[s],
            arm: joints.iter().map(|&k| self.lever[s * dof + k]).sum::<f64>() as f32,
        };
        let (mut on_a, mut on_b) = (Vec::new(), Vec::new());
        let mut sphere_pairs = Vec::new();
        for &(la, lb) in self.link_pairs {
            let (la, lb) = (self.links[la], self.links[lb]);
            let (ia, ib) = (on_a.len(), on_b.len());
            on_a.extend((la.first..la.end).map(table_sphere));
            on_b.extend((lb.first..lb.end).map(table_sphere));
            for i in ia..on_a.len() {
                sphere_pairs.extend((ib..on_b.len()).map(|j| (i, j)));
            }
        }
        SelfTable::build(
            chain,
            joints,
            (moving.0, &on_a),
            (moving.1, &on_b),
            &sphere_pairs,
            sweep,
        )
    }
}

/// The turned frame a body moves with (the world frame for a fixed body).
#[inline(always)]
fn frame_of<'a, const N: usize>(frames: &'a LaneFrames<N>, body: &Body) -> &'a LaneFrame<N> {
    body.joint.map_or(&LaneFrame::IDENTITY, |j| frames.joint(j))
}

/// Poses the points `local` of `frame` into `world`.
#[inline(always)]
fn pose<const N: usize, const FUSED: bool>(
    frame: &LaneFrame<N>,
    local: &[[f32; 3]],
    world: &mut [[LaneF32<N>; 3]],
) {
    for (w, c) in world.iter_mut().zip(local) {
        *w = frame.point::<FUSED>(c);
        one_at_a_time(w);
    }
}

/// Keeps the compiler from vectorising a loop over spheres or links across its iterations:
/// each iteration is already a whole lane vector wide, and the cross-iteration version (gathers and
/// shuffles sized for long loops) costs several times more on these loops of one to ten
/// items. An opaque use of the item just written, which costs no instruction of its own.
#[inline(always)]
fn one_at_a_time<T>(item: &T) {
    std::hint::black_box(item);
}

/// The lanes where spheres at `p` and `q` whose radii sum to `rr` overlap.
#[inline(always)]
fn overlap<const N: usize, const FUSED: bool>(
    p: &[LaneF32<N>; 3],
    q: &[LaneF32<N>; 3],
    rr: LaneF32<N>,
) -> LaneMask<N> {
    LaneF32::norm2::<FUSED>(&[p[0] - q[0], p[1] - q[1], p[2] - q[2]]).lt(rr * rr)
}
