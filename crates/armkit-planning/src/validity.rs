//! State validity: the [`StateValidityChecker`] trait every planner goes through, and the
//! robot–scene plus self-collision checkers built on armkit-collision with forward kinematics
//! from armkit: link pose = `world_t_joint · joint_t_link`.
//!
//! * [`SphereChecker`]: robots whose collision geometry is all spheres (e.g. the spherized
//!   UR5 of MotionBenchMaker) against boxes, cylinders, capsules and spheres, with the
//!   structure-of-arrays [`SphereRobot`]; a few hundred nanoseconds per configuration.
//! * [`GeometryChecker`]: any geometry (meshes included) with parry-based narrow phase; slower,
//!   and independent of the sphere checker, so tests use it to re-check planned paths.

use armkit::kinematics::forward_kinematics;
use armkit::model::{FrameKind, Shape};
use armkit::spatial::Se3;
use armkit::{Data, Model};
use armkit_collision::robot::RobotState;
use armkit_collision::{
    CollisionElement, GeometrySpec, RobotGeometry, Scene, SphereRobot, SphereScene,
};
use nalgebra::{Isometry3, Vector3};

use crate::error::{PlanningError, Result};
use crate::lanes::{LaneBatch, LaneChain};
use crate::state_space::{JointSpace, Sampler};
use crate::table_cache::TableCache;

/// Decides whether one configuration is collision-free. Joint limits are checked by the
/// [`crate::MotionValidator`], not here.
pub trait StateValidityChecker {
    /// Whether configuration `q` (of the space's dimension, finite) is free.
    fn is_valid(&mut self, q: &[f64]) -> bool;

    /// How many configurations [`Self::all_valid`] checks for the price of one: 1 unless the
    /// checker works on several at once.
    fn batch_size(&self) -> usize {
        1
    }

    /// Whether every configuration in `qs` (stored one after another, `dim` values each) is
    /// free. A batched checker may answer conservatively: it never calls a colliding batch free.
    fn all_valid(&mut self, qs: &[f64], dim: usize) -> bool {
        qs.chunks_exact(dim).all(|q| self.is_valid(q))
    }

    /// Whether every configuration `a + t·d` for `t` in `ts` is free (`d` the joint
    /// displacement of a segment; the configurations are not wrapped, so continuous joints may
    /// leave [−π, π)). `None` when the checker has no such path (the caller then interpolates
    /// and calls [`Self::all_valid`]). Batched checkers build the batch in place.
    fn all_valid_along(&mut self, _a: &[f64], _d: &[f64], _ts: &[f64]) -> Option<bool> {
        None
    }

    /// Swept check of pieces of one straight segment of displacement `dq`: whether, for every
    /// configuration `qs[l]` (the middle of a piece of half-width `half[l]` in the segment
    /// parameter), the robot stays free over the whole piece. `None` when the checker cannot
    /// bound the motion of its geometry (then edges are checked at samples only).
    fn all_valid_swept(
        &mut self,
        _qs: &[f64],
        _dim: usize,
        _dq: &[f64],
        _half: &[f64],
    ) -> Option<bool> {
        None
    }
}

impl<F: FnMut(&[f64]) -> bool> StateValidityChecker for F {
    #[inline]
    fn is_valid(&mut self, q: &[f64]) -> bool {
        self(q)
    }
}

/// Number of random configurations used to find link pairs that always touch.
const ALWAYS_COLLIDING_SAMPLES: usize = 500;

/// A model's collision geometry arranged for checking: one geometry link per URDF link (the
/// model's [`FrameKind::Link`] frames), elements expressed in the frame of the joint the link
/// moves with, and the self-collision exclusions (links rigidly attached to the same joint, the
/// SRDF's `disable_collisions` pairs, and pairs touching in every one of 500 seeded random
/// configurations, as MoveIt's setup assistant marks them).
#[derive(Clone, Debug)]
pub struct ArmGeometry {
    geometry: RobotGeometry,
    /// Per geometry link: the joint whose frame it moves with (`None`: the base).
    link_joint: Vec<Option<usize>>,
}

impl ArmGeometry {
    /// Builds the geometry of `model.collisions`; `srdf` is the text of an SRDF file.
    pub fn from_model(model: &Model, srdf: Option<&str>) -> Result<Self> {
        let Self {
            mut geometry,
            link_joint,
        } = Self::without_exclusions(model)?;
        for a in 0..link_joint.len() {
            for b in a + 1..link_joint.len() {
                if link_joint[a] == link_joint[b] {
                    geometry.exclude_pair(a, b)?;
                }
            }
        }
        if let Some(srdf) = srdf {
            geometry.exclude_srdf(srdf)?;
        }
        let space = JointSpace::from_model(model)?;
        let mut data = Data::new(model);
        let mut sampler = Sampler::new(0x5eed);
        let mut q = vec![0.0; space.dim()];
        let mut fk_error = None;
        geometry.exclude_always_colliding(ALWAYS_COLLIDING_SAMPLES, |_, poses| {
            sampler.sample(&space, &mut q);
            match forward_kinematics(model, &mut data, &q) {
                Ok(placements) => {
                    for (pose, joint) in poses.iter_mut().zip(&link_joint) {
                        *pose =
                            joint.map_or(Isometry3::identity(), |j| placements[j].to_isometry());
                    }
                }
                Err(e) => fk_error = Some(e),
            }
        })?;
        if let Some(e) = fk_error {
            return Err(e.into());
        }
        Ok(Self {
            geometry,
            link_joint,
        })
    }

    /// The geometry of `model.collisions` with no pair excluded (only each link against
    /// itself): the input of [`crate::srdf::compute_disabled_collisions`].
    pub(crate) fn without_exclusions(model: &Model) -> Result<Self> {
        let links: Vec<&armkit::model::Frame> = model
            .frames
            .iter()
            .filter(|f| f.kind == FrameKind::Link)
            .collect();
        let names: Vec<String> = links.iter().map(|f| f.name.clone()).collect();
        let link_joint: Vec<Option<usize>> = links.iter().map(|f| f.parent).collect();
        let mut elements = Vec::with_capacity(model.collisions.len());
        for g in &model.collisions {
            let link =
                names
                    .iter()
                    .position(|n| *n == g.link)
                    .ok_or_else(|| PlanningError::Geometry {
                        reason: format!("collision element on unknown link {:?}", g.link),
                    })?;
            if link_joint[link] != g.parent {
                return Err(PlanningError::Geometry {
                    reason: format!(
                        "link {:?} and its collision element move with different joints",
                        g.link
                    ),
                });
            }
            let geometry = match &g.shape {
                Shape::Box { size } => GeometrySpec::Box {
                    half_extents: size / 2.0,
                },
                Shape::Cylinder { radius, length } => GeometrySpec::Cylinder {
                    radius: *radius,
                    length: *length,
                },
                Shape::Capsule { radius, length } => GeometrySpec::Capsule {
                    radius: *radius,
                    length: *length,
                },
                Shape::Sphere { radius } => GeometrySpec::Sphere { radius: *radius },
                Shape::Mesh { path, scale } => GeometrySpec::Mesh {
                    path: path.into(),
                    scale: *scale,
                },
            };
            elements.push(CollisionElement {
                link,
                origin: g.placement.to_isometry(),
                geometry,
            });
        }
        Ok(Self {
            geometry: RobotGeometry::from_elements(names, &elements)?,
            link_joint,
        })
    }

    /// Writes the link world poses (`poses[i]`: geometry link `i`'s joint frame in the world)
    /// from the joint placements of forward kinematics.
    pub(crate) fn link_poses(&self, placements: &[Se3], poses: &mut [Isometry3<f64>]) {
        for (pose, joint) in poses.iter_mut().zip(&self.link_joint) {
            *pose = joint.map_or(Isometry3::identity(), |j| placements[j].to_isometry());
        }
    }

    /// The collision geometry (links in joint frames, exclusions applied).
    pub fn geometry(&self) -> &RobotGeometry {
        &self.geometry
    }

    /// Mutable access, e.g. to attach a grasped object or exclude more pairs.
    pub fn geometry_mut(&mut self) -> &mut RobotGeometry {
        &mut self.geometry
    }

    /// Per geometry link, the model joint it moves with (`None`: fixed to the base).
    pub fn link_joints(&self) -> &[Option<usize>] {
        &self.link_joint
    }

    /// Whether every element is a sphere (then [`SphereChecker`] applies).
    pub fn is_spherized(&self) -> bool {
        self.geometry
            .elements()
            .iter()
            .all(|e| matches!(e.shape.kind(), armkit_collision::ShapeKind::Sphere { .. }))
    }
}

/// Robot–scene and self-collision checking for sphere robots (structure-of-arrays layout).
/// One configuration is checked in `f64` ([`StateValidityChecker::is_valid`]); batches are
/// checked at once in padded single precision ([`crate::lanes`]), which is what edge checks
/// use: eight configurations at a time (VAMP's width), or sixteen
/// ([`Self::with_batch_width`]). Allocation-free per configuration.
#[derive(Clone, Debug)]
pub struct SphereChecker {
    model: Model,
    data: Data,
    robot: SphereRobot,
    scene: SphereScene,
    /// (geometry link, joint) of every link with spheres that moves.
    moving: Vec<(usize, usize)>,
    chain: LaneChain,
    lanes: Lanes,
}

/// The batch checker, at its width.
#[derive(Clone, Debug)]
enum Lanes {
    Eight(LaneBatch<8>),
    Sixteen(LaneBatch<16>),
}

/// Runs `$e` with `$b` bound to the batch checker of `$lanes`, whatever its width.
macro_rules! with_batch {
    ($lanes:expr, $b:ident => $e:expr) => {
        match $lanes {
            Lanes::Eight($b) => $e,
            Lanes::Sixteen($b) => $e,
        }
    };
}

impl SphereChecker {
    /// A checker for `arm` (all spheres) of `model` in `scene` (boxes, cylinders, capsules,
    /// spheres), checking eight configurations at a time (VAMP's width).
    pub fn new(model: &Model, arm: &ArmGeometry, scene: &Scene) -> Result<Self> {
        Self::with_batch_width(model, arm, scene, 8)
    }

    /// [`Self::new`] checking `width` configurations at a time, 8 or 16. Sixteen, on a CPU
    /// with AVX-512 (elsewhere two AVX2 instructions per lane vector, slower than eight),
    /// plans the MotionBenchMaker UR5 problems of open scenes 5–20 % faster and those of
    /// narrow passages (cage) 10–30 % slower than eight, with a higher p95.
    pub fn with_batch_width(
        model: &Model,
        arm: &ArmGeometry,
        scene: &Scene,
        width: usize,
    ) -> Result<Self> {
        Self::with_cache(model, arm, scene, width, None)
    }

    /// [`Self::with_batch_width`], reading the robot's self-collision tables from `cache`
    /// when it holds them (and storing them there when built): the tables depend on the robot
    /// alone and take most of the construction time.
    pub fn with_cache(
        model: &Model,
        arm: &ArmGeometry,
        scene: &Scene,
        width: usize,
        cache: Option<&dyn TableCache>,
    ) -> Result<Self> {
        if width != 8 && width != 16 {
            return Err(PlanningError::InvalidParameter {
                name: "batch width",
                value: width as f64,
                expected: "8 or 16",
            });
        }
        let mut robot = SphereRobot::from_robot(&arm.geometry)?;
        let sphere_scene = SphereScene::from_scene(scene)?;
        let mut moving = Vec::new();
        for (link, joint) in arm.link_joint.iter().enumerate() {
            match joint {
                Some(j) => moving.push((link, *j)),
                None => robot.set_link_transform(
                    link,
                    &nalgebra::Matrix3::identity(),
                    &Vector3::zeros(),
                ),
            }
        }
        let chain = LaneChain::new(model);
        let (geometry, link_joint) = (&arm.geometry, &arm.link_joint);
        let lanes = if width == 16 {
            Lanes::Sixteen(LaneBatch::new(&chain, geometry, link_joint, scene, cache)?)
        } else {
            Lanes::Eight(LaneBatch::new(&chain, geometry, link_joint, scene, cache)?)
        };
        Ok(Self {
            model: model.clone(),
            data: Data::new(model),
            robot,
            scene: sphere_scene,
            moving,
            chain,
            lanes,
        })
    }

    /// The same robot in another scene (boxes, cylinders, capsules, spheres), reusing the
    /// robot's precomputed self-collision tables: cheaper than [`Self::new`] when one robot
    /// plans in many scenes.
    pub fn with_scene(&self, scene: &Scene) -> Result<Self> {
        let lanes = match &self.lanes {
            Lanes::Eight(b) => Lanes::Eight(b.with_scene(&self.chain, scene)?),
            Lanes::Sixteen(b) => Lanes::Sixteen(b.with_scene(&self.chain, scene)?),
        };
        Ok(Self {
            scene: SphereScene::from_scene(scene)?,
            lanes,
            ..self.clone()
        })
    }

    /// The posed sphere robot (after the last check).
    pub fn robot(&self) -> &SphereRobot {
        &self.robot
    }
}

impl StateValidityChecker for SphereChecker {
    #[inline]
    fn is_valid(&mut self, q: &[f64]) -> bool {
        let Ok(placements) = forward_kinematics(&self.model, &mut self.data, q) else {
            return false;
        };
        for &(link, joint) in &self.moving {
            let p: &Se3 = &placements[joint];
            self.robot
                .set_link_transform(link, &p.rotation, &p.translation);
        }
        !self.robot.in_collision(&self.scene)
    }

    fn batch_size(&self) -> usize {
        match self.lanes {
            Lanes::Eight(_) => 8,
            Lanes::Sixteen(_) => 16,
        }
    }

    fn all_valid(&mut self, qs: &[f64], dim: usize) -> bool {
        if dim != self.chain.dof() || !qs.len().is_multiple_of(dim) {
            return false;
        }
        let chain = &self.chain;
        match with_batch!(&mut self.lanes, b => b.all_valid(chain, qs, dim)) {
            Some(free) => free,
            None => qs.chunks_exact(dim).all(|q| self.is_valid(q)),
        }
    }

    fn all_valid_along(&mut self, a: &[f64], d: &[f64], ts: &[f64]) -> Option<bool> {
        let dim = self.chain.dof();
        if a.len() != dim || d.len() != dim || ts.is_empty() {
            return Some(false);
        }
        let chain = &self.chain;
        with_batch!(&mut self.lanes, b => b.all_valid_along(chain, a, d, ts))
    }

    fn all_valid_swept(
        &mut self,
        qs: &[f64],
        dim: usize,
        dq: &[f64],
        half: &[f64],
    ) -> Option<bool> {
        let count = qs.len() / dim.max(1);
        if dim != self.chain.dof() || !qs.len().is_multiple_of(dim) || half.len() != count {
            return Some(false);
        }
        if dq.len() != dim {
            return None;
        }
        let chain = &self.chain;
        with_batch!(&mut self.lanes, b => b.all_valid_swept(chain, qs, dim, dq, half))
    }
}

/// Robot–scene and self-collision checking for any geometry (parry narrow phase).
#[derive(Clone, Debug)]
pub struct GeometryChecker {
    model: Model,
    data: Data,
    geometry: RobotGeometry,
    link_joint: Vec<Option<usize>>,
    state: RobotState,
    scene: Scene,
    poses: Vec<Isometry3<f64>>,
}

impl GeometryChecker {
    /// A checker for `arm` of `model` in `scene`.
    pub fn new(model: &Model, arm: &ArmGeometry, scene: &Scene) -> Self {
        Self {
            model: model.clone(),
            data: Data::new(model),
            geometry: arm.geometry.clone(),
            link_joint: arm.link_joint.clone(),
            state: RobotState::new(&arm.geometry),
            scene: scene.clone(),
            poses: vec![Isometry3::identity(); arm.link_joint.len()],
        }
    }
}

impl StateValidityChecker for GeometryChecker {
    fn is_valid(&mut self, q: &[f64]) -> bool {
        let Ok(placements) = forward_kinematics(&self.model, &mut self.data, q) else {
            return false;
        };
        for (pose, joint) in self.poses.iter_mut().zip(&self.link_joint) {
            *pose = joint.map_or(Isometry3::identity(), |j| placements[j].to_isometry());
        }
        self.state.update(&self.geometry, &self.poses).is_ok()
            && matches!(
                self.state.in_collision(&self.geometry, &self.scene),
                Ok(false)
            )
    }
}

/// The fastest checker for the geometry: [`SphereChecker`] when the robot is all spheres and the
/// scene all primitives, else [`GeometryChecker`].
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum ArmChecker {
    /// Sphere robot, primitive scene.
    Spheres(Box<SphereChecker>),
    /// General geometry.
    General(Box<GeometryChecker>),
}

impl ArmChecker {
    /// Picks the checker for `arm` in `scene`.
    pub fn new(model: &Model, arm: &ArmGeometry, scene: &Scene) -> Self {
        if arm.is_spherized() {
            if let Ok(c) = SphereChecker::new(model, arm, scene) {
                return Self::Spheres(Box::new(c));
            }
        }
        Self::General(Box::new(GeometryChecker::new(model, arm, scene)))
    }
}

impl StateValidityChecker for ArmChecker {
    #[inline]
    fn is_valid(&mut self, q: &[f64]) -> bool {
        match self {
            Self::Spheres(c) => c.is_valid(q),
            Self::General(c) => c.is_valid(q),
        }
    }

    fn batch_size(&self) -> usize {
        match self {
            Self::Spheres(c) => c.batch_size(),
            Self::General(c) => c.batch_size(),
        }
    }

    fn all_valid(&mut self, qs: &[f64], dim: usize) -> bool {
        match self {
            Self::Spheres(c) => c.all_valid(qs, dim),
            Self::General(c) => c.all_valid(qs, dim),
        }
    }

    fn all_valid_along(&mut self, a: &[f64], d: &[f64], ts: &[f64]) -> Option<bool> {
        match self {
            Self::Spheres(c) => c.all_valid_along(a, d, ts),
            Self::General(c) => c.all_valid_along(a, d, ts),
        }
    }

    fn all_valid_swept(
        &mut self,
        qs: &[f64],
        dim: usize,
        dq: &[f64],
        half: &[f64],
    ) -> Option<bool> {
        match self {
            Self::Spheres(c) => c.all_valid_swept(qs, dim, dq, half),
            Self::General(c) => c.all_valid_swept(qs, dim, dq, half),
        }
    }
}
