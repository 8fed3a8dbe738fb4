//! Scenes: named obstacles that can be added, moved and removed, with a BVH broad phase over
//! their world boxes; loaded from MotionBenchMaker JSON (boxes, cylinders, spheres, meshes).

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

use crate::bvh::{Aabb, Bvh};
use crate::error::{check_pose, CollisionError, Result};
use crate::mesh::TriangleMesh;
use crate::shape::Shape;

/// One obstacle of a scene.
#[derive(Clone, Debug)]
pub struct SceneObject {
    /// Unique name.
    pub name: String,
    /// Geometry in the object frame.
    pub shape: Arc<Shape>,
    /// Pose of the object frame in the world frame.
    pub pose: Isometry3<f64>,
    /// World-frame bounding box \[m\].
    pub aabb: Aabb,
}

/// A set of named obstacles in the world frame.
#[derive(Clone, Debug)]
pub struct Scene {
    objects: Vec<SceneObject>,
    by_name: HashMap<String, usize>,
    bvh: Bvh,
}

impl Default for Scene {
    fn default() -> Self {
        Self::new()
    }
}

impl Scene {
    /// An empty scene.
    pub fn new() -> Self {
        Self {
            objects: Vec::new(),
            by_name: HashMap::new(),
            bvh: Bvh::build(&[]),
        }
    }

    /// Adds an object; its name must be new and its pose finite.
    pub fn add(
        &mut self,
        name: impl Into<String>,
        shape: Arc<Shape>,
        pose: Isometry3<f64>,
    ) -> Result<()> {
        let name = name.into();
        check_pose(&pose, &format!("pose of scene object {name:?}"))?;
        if self.by_name.contains_key(&name) {
            return Err(CollisionError::DuplicateObject { name });
        }
        let aabb = shape.local_aabb().transformed(&pose);
        self.by_name.insert(name.clone(), self.objects.len());
        self.objects.push(SceneObject {
            name,
            shape,
            pose,
            aabb,
        });
        self.rebuild();
        Ok(())
    }

    /// Moves an object to a new world pose.
    pub fn set_pose(&mut self, name: &str, pose: Isometry3<f64>) -> Result<()> {
        check_pose(&pose, &format!("pose of scene object {name:?}"))?;
        let i = self.index_of(name)?;
        let o = &mut self.objects[i];
        o.pose = pose;
        o.aabb = o.shape.local_aabb().transformed(&pose);
        self.rebuild();
        Ok(())
    }

    /// Removes an object and returns it. Indices of other objects may change.
    pub fn remove(&mut self, name: &str) -> Result<SceneObject> {
        let i = self.index_of(name)?;
        self.by_name.remove(name);
        let removed = self.objects.swap_remove(i);
        if let Some(moved) = self.objects.get(i) {
            self.by_name.insert(moved.name.clone(), i);
        }
        self.rebuild();
        Ok(removed)
    }

    /// The object with this name.
    pub fn get(&self, name: &str) -> Option<&SceneObject> {
        self.by_name.get(name).map(|&i| &self.objects[i])
    }

    /// All objects; query results refer to objects by index into this slice.
    pub fn objects(&self) -> &[SceneObject] {
        &self.objects
    }

    /// Loads a MotionBenchMaker problem or scene: `box` (`half_extents`), `cylinder` (`radius`,
    /// `length` along local z), `sphere` (`radius`) and `mesh` (`file` relative to `mesh_dir`,
    /// optional `scale`) arrays, each entry with `position` \[m\] and (except spheres, optional)
    /// `orientation_quat_xyzw`. Other fields are ignored; missing names become `box_0` etc.
    pub fn from_mbm_json(json: &str, mesh_dir: &Path) -> Result<Self> {
        let v: serde_json::Value =
            serde_json::from_str(json).map_err(|source| CollisionError::SceneJson { source })?;
        Self::from_mbm_value(&v, mesh_dir)
    }

    /// [`Scene::from_mbm_json`] from an already parsed JSON value.
    pub fn from_mbm_value(value: &serde_json::Value, mesh_dir: &Path) -> Result<Self> {
        let m =
            MbmScene::deserialize(value).map_err(|source| CollisionError::SceneJson { source })?;
        let mut scene = Scene::new();
        let name =
            |n: &Option<String>, kind: &str, i: usize| n.clone().unwrap_or(format!("{kind}_{i}"));
        for (i, b) in m.r#box.iter().enumerate() {
            let shape = Shape::cuboid(Vector3::from(b.half_extents))?;
            scene.push(
                name(&b.name, "box", i),
                shape,
                pose(b.position, b.orientation_quat_xyzw)?,
            )?;
        }
        for (i, c) in m.cylinder.iter().enumerate() {
            let shape = Shape::cylinder(c.radius, c.length)?;
            scene.push(
                name(&c.name, "cylinder", i),
                shape,
                pose(c.position, c.orientation_quat_xyzw)?,
            )?;
        }
        for (i, s) in m.sphere.iter().enumerate() {
            let shape = Shape::sphere(s.radius)?;
            scene.push(
                name(&s.name, "sphere", i),
                shape,
                pose(s.position, [0.0, 0.0, 0.0, 1.0])?,
            )?;
        }
        for (i, k) in m.mesh.iter().enumerate() {
            let scale = match k.scale {
                None => Vector3::repeat(1.0),
                Some(MbmScale::Uniform(s)) => Vector3::repeat(s),
                Some(MbmScale::PerAxis(s)) => Vector3::from(s),
            };
            let mesh = TriangleMesh::load(&mesh_dir.join(&k.file), scale)?;
            let shape = Shape::mesh(Arc::new(mesh));
            scene.push(
                name(&k.name, "mesh", i),
                shape,
                pose(k.position, k.orientation_quat_xyzw)?,
            )?;
        }
        scene.rebuild();
        Ok(scene)
    }

    /// Adds without rebuilding the tree (for bulk loading).
    fn push(&mut self, name: String, shape: Shape, pose: Isometry3<f64>) -> Result<()> {
        check_pose(&pose, &format!("pose of scene object {name:?}"))?;
        if self.by_name.contains_key(&name) {
            return Err(CollisionError::DuplicateObject { name });
        }
        let aabb = shape.local_aabb().transformed(&pose);
        self.by_name.insert(name.clone(), self.objects.len());
        self.objects.push(SceneObject {
            name,
            shape: Arc::new(shape),
            pose,
            aabb,
        });
        Ok(())
    }

    fn index_of(&self, name: &str) -> Result<usize> {
        self.by_name
            .get(name)
            .copied()
            .ok_or_else(|| CollisionError::UnknownObject {
                name: name.to_owned(),
            })
    }

    fn rebuild(&mut self) {
        let boxes: Vec<Aabb> = self.objects.iter().map(|o| o.aabb).collect();
        self.bvh = Bvh::build(&boxes);
    }

    pub(crate) fn bvh(&self) -> &Bvh {
        &self.bvh
    }
}

/// Pose from a position \[m\] and a quaternion [x, y, z, w] (normalised here).
pub(crate) fn pose(position: [f64; 3], xyzw: [f64; 4]) -> Result<Isometry3<f64>> {
    let q = Quaternion::new(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
    let n = q.norm();
    if !(n.is_finite() && n > 0.0 && position.iter().all(|v| v.is_finite())) {
        return Err(CollisionError::NonFinitePose {
            what: "scene object pose".to_owned(),
        });
    }
    Ok(Isometry3::from_parts(
        Translation3::new(position[0], position[1], position[2]),
        UnitQuaternion::from_quaternion(q),
    ))
}

#[derive(Deserialize)]
struct MbmScene {
    #[serde(default)]
    r#box: Vec<MbmBox>,
    #[serde(default)]
    cylinder: Vec<MbmCylinder>,
    #[serde(default)]
    sphere: Vec<MbmSphere>,
    #[serde(default)]
    mesh: Vec<MbmMesh>,
}

#[derive(Deserialize)]
struct MbmBox {
    name: Option<String>,
    half_extents: [f64; 3],
    position: [f64; 3],
    #[serde(default = "identity_xyzw")]
    orientation_quat_xyzw: [f64; 4],
}

#[derive(Deserialize)]
struct MbmCylinder {
    name: Option<String>,
    radius: f64,
    length: f64,
    position: [f64; 3],
    #[serde(default = "identity_xyzw")]
    orientation_quat_xyzw: [f64; 4],
}

#[derive(Deserialize)]
struct MbmSphere {
    name: Option<String>,
    radius: f64,
    position: [f64; 3],
}

#[derive(Deserialize)]
#[serde(untagged)]
enum MbmScale {
    Uniform(f64),
    PerAxis([f64; 3]),
}

#[derive(Deserialize)]
struct MbmMesh {
    name: Option<String>,
    file: std::path::PathBuf,
    scale: Option<MbmScale>,
    position: [f64; 3],
    #[serde(default = "identity_xyzw")]
    orientation_quat_xyzw: [f64; 4],
}

fn identity_xyzw() -> [f64; 4] {
    [0.0, 0.0, 0.0, 1.0]
}
