//! Robot spheres against scene primitives for [`LANES`] configurations at once.
//!
//! Three levels of bounding spheres: a body (the links that move with one joint), a link, and
//! the link's spheres. Per obstacle, a body's bounding sphere is tested first (against the
//! obstacle's bounding sphere, then its exact shape), then each link's, then the spheres.
//! Self-collision goes the same way over the checked link pairs, grouped by body pair. Every
//! test yields a mask of the lanes where it holds, and a level is entered only for the lanes
//! its parent passed, so eight configurations cost little more than one when they are far
//! apart. Spheres are posed only when a test needs them. Every radius is inflated by
//! [`PADDING`], so the answer is conservative with respect to the `f64` checker.

use armkit_collision::{RobotGeometry, Scene, ShapeKind};
use nalgebra::Vector3;

use super::chain::{LaneChain, LaneFrame, LaneFrames};
use super::f8::{F8, M8};
use super::PADDING;
use crate::error::{PlanningError, Result};

/// A scene primitive in single precision, world frame [m].
#[derive(Clone, Copy, Debug)]
enum Obstacle {
    Sphere {
        radius: f32,
    },
    /// Rows of the world-to-box rotation, half extents.
    Box {
        rows: [f32; 9],
        half: [f32; 3],
    },
    /// Unit axis, half length, radius; a capsule when `capsule`.
    Cylinder {
        axis: [f32; 3],
        half_length: f32,
        radius: f32,
        capsule: bool,
    },
}

#[derive(Clone, Copy, Debug)]
struct LaneObstacle {
    centre: [f32; 3],
    bounding_radius: f32,
    shape: Obstacle,
}

impl LaneObstacle {
    /// The lanes where a sphere at `p` of radius `r` touches the obstacle.
    #[inline(always)]
    fn touches(&self, p: &[F8; 3], r: f32) -> M8 {
        let c = self.centre;
        let d = [
            p[0] - F8::splat(c[0]),
            p[1] - F8::splat(c[1]),
            p[2] - F8::splat(c[2]),
        ];
        match self.shape {
            Obstacle::Sphere { radius } => {
                let rr = r + radius;
                (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).lt(F8::splat(rr * rr))
            }
            Obstacle::Box { rows, half } => {
                let mut e2 = F8::splat(0.0);
                for k in 0..3 {
                    let l = d[0] * rows[3 * k] + d[1] * rows[3 * k + 1] + d[2] * rows[3 * k + 2];
                    let e = (l.abs() - F8::splat(half[k])).max(F8::splat(0.0));
                    e2 = e2 + e * e;
                }
                e2.lt(F8::splat(r * r))
            }
            Obstacle::Cylinder {
                axis,
                half_length,
                radius,
                capsule,
            } => {
                let axial = d[0] * axis[0] + d[1] * axis[1] + d[2] * axis[2];
                let radial2 =
                    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - axial * axial).max(F8::splat(0.0));
                let dz = (axial.abs() - F8::splat(half_length)).max(F8::splat(0.0));
                if capsule {
                    let rr = r + radius;
                    return (radial2 + dz * dz).lt(F8::splat(rr * rr));
                }
                let dr = (radial2.sqrt() - F8::splat(radius)).max(F8::splat(0.0));
                (dz * dz + dr * dr).lt(F8::splat(r * r))
            }
        }
    }

    /// The lanes where the bounding spheres of the obstacle and of a sphere at `p`, radius
    /// `r`, meet.
    #[inline(always)]
    fn near(&self, p: &[F8; 3], r: f32) -> M8 {
        let c = self.centre;
        let (dx, dy, dz) = (
            p[0] - F8::splat(c[0]),
            p[1] - F8::splat(c[1]),
            p[2] - F8::splat(c[2]),
        );
        let rr = r + self.bounding_radius;
        (dx * dx + dy * dy + dz * dz).lt(F8::splat(rr * rr))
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

/// The checked link pairs between two bodies: `first..end` in [`LaneSpheres::link_pairs`].
#[derive(Clone, Copy, Debug)]
struct BodyPair {
    a: usize,
    b: usize,
    first: usize,
    end: usize,
}

/// Sphere robot and primitive scene for lane-wise checking.
#[derive(Clone, Debug)]
pub struct LaneSpheres {
    bodies: Vec<Body>,
    links: Vec<LaneLink>,
    /// Sphere centres in their body's turned frame and padded radii.
    centres: Vec<[f32; 3]>,
    radii: Vec<f32>,
    /// Self-collision pairs grouped by body pair; link pairs as indices into `links`.
    body_pairs: Vec<BodyPair>,
    link_pairs: Vec<(usize, usize)>,
    obstacles: Vec<LaneObstacle>,
    // Scratch: posed body and link centres and spheres, and what has been posed.
    body_world: Vec<[F8; 3]>,
    link_world: Vec<[F8; 3]>,
    world: Vec<[F8; 3]>,
    /// Per sphere, the lanes where it reaches the bounding sphere of the other body of the body
    /// pair being checked.
    reach: Vec<M8>,
    links_posed: Vec<bool>,
    spheres_posed: Vec<bool>,
}

/// Body pairs with at least this many link pairs first cull the first body's spheres against
/// the second body's bounding sphere, once for all its link pairs.
const SHARED_CULL: usize = 3;

/// A sphere: centre [m] and radius [m].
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

impl LaneSpheres {
    /// From a robot whose elements are all spheres (`link_joint[link]`: the joint its frame
    /// moves with) and a scene of spheres, boxes, cylinders and capsules.
    pub fn new(
        chain: &LaneChain,
        robot: &RobotGeometry,
        link_joint: &[Option<usize>],
        scene: &Scene,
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
        let mut body_pairs: Vec<BodyPair> = Vec::new();
        for (k, &(a, b)) in pairs.iter().enumerate() {
            let (ba, bb) = (links[a].body, links[b].body);
            match body_pairs.last_mut() {
                Some(p) if p.a == ba && p.b == bb => p.end = k + 1,
                _ => body_pairs.push(BodyPair {
                    a: ba,
                    b: bb,
                    first: k,
                    end: k + 1,
                }),
            }
        }
        let mut obstacles = Vec::with_capacity(scene.objects().len());
        for o in scene.objects() {
            let rot = o.pose.rotation.to_rotation_matrix().into_inner();
            let shape = match o.shape.kind() {
                ShapeKind::Sphere { radius } => Obstacle::Sphere {
                    radius: *radius as f32,
                },
                ShapeKind::Box { half_extents } => Obstacle::Box {
                    rows: std::array::from_fn(|k| rot[(k % 3, k / 3)] as f32),
                    half: to_f32(half_extents),
                },
                ShapeKind::Cylinder {
                    radius,
                    half_length,
                } => Obstacle::Cylinder {
                    axis: to_f32(&rot.column(2).into_owned()),
                    half_length: *half_length as f32,
                    radius: *radius as f32,
                    capsule: false,
                },
                ShapeKind::Capsule {
                    radius,
                    half_length,
                } => Obstacle::Cylinder {
                    axis: to_f32(&rot.column(2).into_owned()),
                    half_length: *half_length as f32,
                    radius: *radius as f32,
                    capsule: true,
                },
                _ => return Err(unsupported("meshes or convex hulls in the scene")),
            };
            obstacles.push(LaneObstacle {
                centre: to_f32(&o.pose.translation.vector),
                bounding_radius: o.shape.bounding_radius() as f32 + PADDING,
                shape,
            });
        }
        Ok(Self {
            body_world: vec![[F8::default(); 3]; bodies.len()],
            link_world: vec![[F8::default(); 3]; links.len()],
            world: vec![[F8::default(); 3]; centres.len()],
            reach: vec![M8([-1; 8]); centres.len()],
            links_posed: vec![false; bodies.len()],
            spheres_posed: vec![false; links.len()],
            bodies,
            links,
            centres,
            radii,
            body_pairs,
            link_pairs: pairs,
            obstacles,
        })
    }

    /// Whether any lane's robot, posed by `frames`, touches the scene or itself.
    /// Allocation-free.
    #[inline(always)]
    pub fn any_collision(&mut self, frames: &LaneFrames) -> bool {
        self.links_posed.iter_mut().for_each(|p| *p = false);
        self.spheres_posed.iter_mut().for_each(|p| *p = false);
        for b in 0..self.bodies.len() {
            let body = self.bodies[b];
            let centre = frame_of(frames, &body).point(&body.centre);
            self.body_world[b] = centre;
            for o in 0..self.obstacles.len() {
                let obstacle = self.obstacles[o];
                let near = obstacle.near(&centre, body.radius);
                if !near.any() {
                    continue;
                }
                let lanes = near & obstacle.touches(&centre, body.radius);
                if !lanes.any() {
                    continue;
                }
                self.pose_links(frames, b);
                for l in body.first..body.end {
                    let link = self.links[l];
                    let lanes = lanes & obstacle.touches(&self.link_world[l], link.radius);
                    if !lanes.any() {
                        continue;
                    }
                    self.pose_spheres(frames, l);
                    for s in link.first..link.end {
                        if (lanes & obstacle.touches(&self.world[s], self.radii[s])).any() {
                            return true;
                        }
                    }
                }
            }
        }
        for p in 0..self.body_pairs.len() {
            let pair = self.body_pairs[p];
            let (ba, bb) = (self.bodies[pair.a], self.bodies[pair.b]);
            let lanes = overlap(
                &self.body_world[pair.a],
                &self.body_world[pair.b],
                ba.radius + bb.radius,
            );
            if !lanes.any() {
                continue;
            }
            self.pose_links(frames, pair.a);
            self.pose_links(frames, pair.b);
            let shared = pair.end - pair.first >= SHARED_CULL;
            if shared {
                let cb = self.body_world[pair.b];
                for l in ba.first..ba.end {
                    self.pose_spheres(frames, l);
                    let link = self.links[l];
                    for s in link.first..link.end {
                        self.reach[s] = overlap(&self.world[s], &cb, self.radii[s] + bb.radius);
                    }
                }
            }
            for k in pair.first..pair.end {
                let (a, b) = self.link_pairs[k];
                if self.links_collide(frames, a, b, lanes, shared) {
                    return true;
                }
            }
        }
        false
    }

    /// Poses the link bounding spheres of body `b` (once per batch).
    #[inline(always)]
    fn pose_links(&mut self, frames: &LaneFrames, b: usize) {
        if self.links_posed[b] {
            return;
        }
        let body = self.bodies[b];
        let frame = frame_of(frames, &body);
        for l in body.first..body.end {
            self.link_world[l] = frame.point(&self.links[l].centre);
        }
        self.links_posed[b] = true;
    }

    /// Poses the spheres of link `l` (once per batch).
    #[inline(always)]
    fn pose_spheres(&mut self, frames: &LaneFrames, l: usize) {
        if self.spheres_posed[l] {
            return;
        }
        let link = self.links[l];
        let frame = frame_of(frames, &self.bodies[link.body]);
        for s in link.first..link.end {
            self.world[s] = frame.point(&self.centres[s]);
        }
        self.spheres_posed[l] = true;
    }

    /// Whether links `a` and `b` (link centres posed) touch in any of `lanes`; with `shared`,
    /// only the spheres of `a` whose [`Self::reach`] is set are tested.
    #[inline(always)]
    fn links_collide(
        &mut self,
        frames: &LaneFrames,
        a: usize,
        b: usize,
        lanes: M8,
        shared: bool,
    ) -> bool {
        let (la, lb) = (self.links[a], self.links[b]);
        let cb = self.link_world[b];
        let lanes = lanes & overlap(&self.link_world[a], &cb, la.radius + lb.radius);
        if !lanes.any() {
            return false;
        }
        self.pose_spheres(frames, a);
        self.pose_spheres(frames, b);
        for i in la.first..la.end {
            let lanes = if shared { lanes & self.reach[i] } else { lanes };
            if !lanes.any() {
                continue;
            }
            let p = self.world[i];
            // Cull by link b's bounding sphere before testing its spheres.
            let lanes = lanes & overlap(&p, &cb, self.radii[i] + lb.radius);
            if !lanes.any() {
                continue;
            }
            for j in lb.first..lb.end {
                if (lanes & overlap(&p, &self.world[j], self.radii[i] + self.radii[j])).any() {
                    return true;
                }
            }
        }
        false
    }
}

/// The turned frame a body moves with (the world frame for a fixed body).
#[inline(always)]
fn frame_of<'a>(frames: &'a LaneFrames, body: &Body) -> &'a LaneFrame {
    const WORLD: LaneFrame = LaneFrame {
        r: [
            F8([1.0; 8]),
            F8([0.0; 8]),
            F8([0.0; 8]),
            F8([0.0; 8]),
            F8([1.0; 8]),
            F8([0.0; 8]),
            F8([0.0; 8]),
            F8([0.0; 8]),
            F8([1.0; 8]),
        ],
        t: [F8([0.0; 8]); 3],
    };
    body.joint.map_or(&WORLD, |j| frames.joint(j))
}

/// The lanes where spheres at `p` and `q` whose radii sum to `rr` overlap.
#[inline(always)]
fn overlap(p: &[F8; 3], q: &[F8; 3], rr: f32) -> M8 {
    let (dx, dy, dz) = (p[0] - q[0], p[1] - q[1], p[2] - q[2]);
    (dx * dx + dy * dy + dz * dz).lt(F8::splat(rr * rr))
}
