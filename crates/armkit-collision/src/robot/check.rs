//! Robot–scene and self collision and distance for one configuration, given the link world
//! poses. After [`RobotState::new`], updating and querying never allocate (except to write
//! the pairs that [`RobotState::colliding_pairs`] is asked for).

use nalgebra::Isometry3;

use super::RobotGeometry;
use crate::bvh::Aabb;
use crate::error::{check_pose, CollisionError, Result};
use crate::query::collision::visit;
use crate::query::distance::distance_below;
use crate::scene::Scene;

/// What a link collides with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum PairTarget {
    /// A scene object, by index into [`Scene::objects`].
    Object(usize),
    /// Another link of the robot.
    Link(usize),
}

/// A colliding (link, something) pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CollisionPair {
    /// The robot link.
    pub link: usize,
    /// What it collides with.
    pub other: PairTarget,
}

/// The robot's geometry posed in the world (preallocated workspace, one per thread).
#[derive(Clone, Debug)]
pub struct RobotState {
    element_pose: Vec<Isometry3<f64>>,
    element_aabb: Vec<Aabb>,
    link_aabb: Vec<Aabb>,
}

impl RobotState {
    /// Workspace sized for `robot`.
    pub fn new(robot: &RobotGeometry) -> Self {
        let e = robot.elements().len();
        Self {
            element_pose: vec![Isometry3::identity(); e],
            element_aabb: vec![Aabb::empty(); e],
            link_aabb: vec![Aabb::empty(); robot.link_count()],
        }
    }

    /// Poses every element from the link world poses (`link_poses[i]` is link `i`'s frame in
    /// the world, from forward kinematics).
    pub fn update(&mut self, robot: &RobotGeometry, link_poses: &[Isometry3<f64>]) -> Result<()> {
        if link_poses.len() != robot.link_count() {
            return Err(CollisionError::LengthMismatch {
                what: "link poses",
                expected: robot.link_count(),
                got: link_poses.len(),
            });
        }
        if self.element_pose.len() != robot.elements().len()
            || self.link_aabb.len() != robot.link_count()
        {
            *self = Self::new(robot);
        }
        for (link, pose) in link_poses.iter().enumerate() {
            if robot.link_elements(link).is_empty() {
                continue;
            }
            if check_pose(pose, "").is_err() {
                return Err(CollisionError::NonFinitePose {
                    what: format!("pose of link {link}"),
                });
            }
            let mut aabb = Aabb::empty();
            for i in robot.link_elements(link) {
                let e = &robot.elements()[i];
                let p = pose * e.origin;
                let b = e.shape.local_aabb().transformed(&p);
                self.element_pose[i] = p;
                self.element_aabb[i] = b;
                aabb = aabb.merged(&b);
            }
            self.link_aabb[link] = aabb;
        }
        Ok(())
    }

    /// Whether any link touches a scene object or a non-excluded link (stops at the first).
    pub fn in_collision(&self, robot: &RobotGeometry, scene: &Scene) -> Result<bool> {
        Ok(self.scene_collision(robot, scene)? || self.self_collision(robot)?)
    }

    /// Whether any link touches a scene object.
    pub fn scene_collision(&self, robot: &RobotGeometry, scene: &Scene) -> Result<bool> {
        for link in 0..robot.link_count() {
            if self.link_scene_hit(robot, scene, link, &mut |_| true)? {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Whether any non-excluded pair of links touches.
    pub fn self_collision(&self, robot: &RobotGeometry) -> Result<bool> {
        Ok(robot
            .self_pairs()
            .iter()
            .any(|&(a, b)| self.link_pair_collides(robot, a, b)))
    }

    /// Every colliding (link, object) and (link, link) pair, written into `out` (cleared
    /// first); returns whether there is any.
    pub fn colliding_pairs(
        &self,
        robot: &RobotGeometry,
        scene: &Scene,
        out: &mut Vec<CollisionPair>,
    ) -> Result<bool> {
        out.clear();
        for link in 0..robot.link_count() {
            self.link_scene_hit(robot, scene, link, &mut |o| {
                out.push(CollisionPair {
                    link,
                    other: PairTarget::Object(o),
                });
                false
            })?;
        }
        for &(a, b) in robot.self_pairs() {
            if self.link_pair_collides(robot, a, b) {
                out.push(CollisionPair {
                    link: a,
                    other: PairTarget::Link(b),
                });
            }
        }
        Ok(!out.is_empty())
    }

    /// Minimum distance \[m\] between the robot and the scene and between non-excluded link pairs
    /// (negative penetration for overlapping convex shapes; infinite if there is nothing).
    pub fn min_distance(&self, robot: &RobotGeometry, scene: &Scene) -> Result<f64> {
        let mut best = f64::INFINITY;
        for link in 0..robot.link_count() {
            best = best.min(self.link_scene_distance(robot, scene, link, best)?);
        }
        for &(a, b) in robot.self_pairs() {
            best = best.min(self.link_pair_distance(robot, a, b, best)?);
        }
        Ok(best)
    }

    /// Calls `f(object)` for each scene object touching `link` (one call per object, even if
    /// several elements touch it); stops and returns `true` once `f` does.
    fn link_scene_hit(
        &self,
        robot: &RobotGeometry,
        scene: &Scene,
        link: usize,
        f: &mut dyn FnMut(usize) -> bool,
    ) -> Result<bool> {
        let range = robot.link_elements(link);
        if range.is_empty() {
            return Ok(false);
        }
        let objects = scene.objects();
        let mut err = None;
        let stopped = scene.bvh().any_overlap(&self.link_aabb[link], |o| {
            let obj = &objects[o as usize];
            for i in range.clone() {
                if !self.element_aabb[i].intersects(&obj.aabb) {
                    continue;
                }
                let e = &robot.elements()[i];
                match visit(
                    &e.shape,
                    &self.element_pose[i],
                    &obj.shape,
                    &obj.pose,
                    &mut |_| true,
                ) {
                    Ok(true) => return f(o as usize),
                    Ok(false) => {}
                    Err(x) => {
                        err = Some(x);
                        return true;
                    }
                }
            }
            false
        });
        match err {
            Some(e) => Err(e),
            None => Ok(stopped),
        }
    }

    /// Whether links `a` and `b` touch (ignores exclusions): link AABBs, then element AABBs,
    /// then the narrow phase of each element pair, stopping at the first contact.
    pub fn link_pair_collides(&self, robot: &RobotGeometry, a: usize, b: usize) -> bool {
        if !self.link_aabb[a].intersects(&self.link_aabb[b]) {
            return false;
        }
        for i in robot.link_elements(a) {
            for j in robot.link_elements(b) {
                if !self.element_aabb[i].intersects(&self.element_aabb[j]) {
                    continue;
                }
                let (ea, eb) = (&robot.elements()[i], &robot.elements()[j]);
                if visit(
                    &ea.shape,
                    &self.element_pose[i],
                    &eb.shape,
                    &self.element_pose[j],
                    &mut |_| true,
                )
                .unwrap_or(false)
                {
                    return true;
                }
            }
        }
        false
    }

    /// Distance \[m\] from `link` to the nearest scene object if below `upper`, else `upper`.
    pub(crate) fn link_scene_distance(
        &self,
        robot: &RobotGeometry,
        scene: &Scene,
        link: usize,
        upper: f64,
    ) -> Result<f64> {
        let range = robot.link_elements(link);
        if range.is_empty() {
            return Ok(upper);
        }
        let objects = scene.objects();
        let mut err = None;
        let best = scene.bvh().min_distance(
            &self.link_aabb[link],
            upper,
            f64::NEG_INFINITY,
            |o, mut best| {
                let obj = &objects[o as usize];
                for i in range.clone() {
                    if self.element_aabb[i].distance(&obj.aabb) >= best {
                        continue;
                    }
                    let e = &robot.elements()[i];
                    match distance_below(
                        &e.shape,
                        &self.element_pose[i],
                        &obj.shape,
                        &obj.pose,
                        best,
                        f64::NEG_INFINITY,
                    ) {
                        Ok(Some(r)) => best = best.min(r.distance),
                        Ok(None) => {}
                        Err(x) => err = Some(x),
                    }
                }
                best
            },
        );
        match err {
            Some(e) => Err(e),
            None => Ok(best),
        }
    }

    /// Distance \[m\] between links `a` and `b` if below `upper`, else `upper`.
    pub(crate) fn link_pair_distance(
        &self,
        robot: &RobotGeometry,
        a: usize,
        b: usize,
        upper: f64,
    ) -> Result<f64> {
        let mut best = upper;
        if self.link_aabb[a].distance(&self.link_aabb[b]) >= best {
            return Ok(best);
        }
        for i in robot.link_elements(a) {
            for j in robot.link_elements(b) {
                if self.element_aabb[i].distance(&self.element_aabb[j]) >= best {
                    continue;
                }
                let (ea, eb) = (&robot.elements()[i], &robot.elements()[j]);
                if let Some(r) = distance_below(
                    &ea.shape,
                    &self.element_pose[i],
                    &eb.shape,
                    &self.element_pose[j],
                    best,
                    f64::NEG_INFINITY,
                )? {
                    best = best.min(r.distance);
                }
            }
        }
        Ok(best)
    }
}

/// The answer of `armkit check`: {"collision", "min_distance", "pairs": [[link, object], ...]}.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CheckReport {
    /// Whether the robot touches the scene or itself.
    pub collision: bool,
    /// Minimum robot–scene / self distance \[m\] (negative when convex shapes penetrate; `null`
    /// in JSON when there is nothing to measure).
    pub min_distance: f64,
    /// Colliding pairs by name: [link, scene object] or [link, link].
    pub pairs: Vec<[String; 2]>,
}

/// Runs the full check of one configuration given its link world poses (allocates; for the
/// CLI and reports, not for planners).
pub fn check_report(
    robot: &RobotGeometry,
    scene: &Scene,
    link_poses: &[Isometry3<f64>],
) -> Result<CheckReport> {
    let mut state = RobotState::new(robot);
    state.update(robot, link_poses)?;
    let mut pairs = Vec::new();
    let collision = state.colliding_pairs(robot, scene, &mut pairs)?;
    let names = robot.link_names();
    Ok(CheckReport {
        collision,
        min_distance: state.min_distance(robot, scene)?,
        pairs: pairs
            .iter()
            .map(|p| {
                let other = match p.other {
                    PairTarget::Object(o) => scene.objects()[o].name.clone(),
                    PairTarget::Link(l) => names[l].clone(),
                };
                [names[p.link].clone(), other]
            })
            .collect(),
    })
}
