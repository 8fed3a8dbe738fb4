//! A SIMD-friendly checker for robots whose collision geometry is spheres (e.g. a spherized
//! UR5) against scenes of boxes, cylinders, capsules and spheres: structure-of-arrays sphere
//! centres and radii, per-link bounding spheres for culling, branch-light inner loops.
//! Planners call it once per configuration; it never allocates after construction.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::error::{CollisionError, Result};
use crate::primitive::Primitive;
use crate::robot::RobotGeometry;
use crate::scene::Scene;
use crate::shape::ShapeKind;

/// Scene primitives in structure-of-arrays form, world frame \[m\].
#[derive(Clone, Debug, Default)]
pub struct SphereScene {
    // Bounding spheres of every obstacle (all kinds), for culling; their centres are the
    // obstacles' centres.
    bx: Vec<f64>,
    by: Vec<f64>,
    bz: Vec<f64>,
    br: Vec<f64>,
    /// Per obstacle: its shape about its centre.
    shape: Vec<Primitive<f64>>,
}

impl SphereScene {
    /// Converts a scene of boxes, spheres, cylinders and capsules (meshes and convex hulls are
    /// refused with [`CollisionError::Unsupported`]).
    pub fn from_scene(scene: &Scene) -> Result<Self> {
        let mut s = Self::default();
        for o in scene.objects() {
            let shape = Primitive::from_shape(o.shape.kind(), &o.pose).ok_or(
                CollisionError::Unsupported {
                    query: "sphere-robot scene (mesh or hull)",
                },
            )?;
            let c = o.pose.translation.vector;
            s.bx.push(c.x);
            s.by.push(c.y);
            s.bz.push(c.z);
            s.br.push(o.shape.bounding_radius());
            s.shape.push(shape);
        }
        Ok(s)
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.shape.len()
    }

    /// Whether there is no obstacle.
    pub fn is_empty(&self) -> bool {
        self.shape.is_empty()
    }

    /// Whether the sphere (centre `p`, radius `r`) touches obstacle `o`.
    #[inline(always)]
    fn touches(&self, o: usize, p: Vector3<f64>, r: f64) -> bool {
        let d = [p.x - self.bx[o], p.y - self.by[o], p.z - self.bz[o]];
        let (d2, reach) = self.shape[o].sphere_reach::<f64, false>(&d, r);
        d2 <= reach * reach
    }
}

/// A robot made of spheres, posed per configuration; structure-of-arrays storage.
#[derive(Clone, Debug)]
pub struct SphereRobot {
    link_count: usize,
    /// Per sphere: owning link, local centre \[m\], radius \[m\]; sorted by link.
    link: Vec<u32>,
    lx: Vec<f64>,
    ly: Vec<f64>,
    lz: Vec<f64>,
    r: Vec<f64>,
    link_range: Vec<(u32, u32)>,
    /// Per link bounding sphere: local centre and radius.
    link_c: Vec<Vector3<f64>>,
    link_r: Vec<f64>,
    /// Link pairs checked for self-collision.
    self_pairs: Vec<(u32, u32)>,
    // World-frame posed data.
    wx: Vec<f64>,
    wy: Vec<f64>,
    wz: Vec<f64>,
    wlink: Vec<Vector3<f64>>,
    /// Links that own spheres, and their world bounding-sphere centres and radii (SoA).
    active: Vec<u32>,
    alx: Vec<f64>,
    aly: Vec<f64>,
    alz: Vec<f64>,
    alr: Vec<f64>,
}

impl SphereRobot {
    /// From a robot whose every element is a sphere; keeps its self-collision exclusions.
    pub fn from_robot(robot: &RobotGeometry) -> Result<Self> {
        let mut spheres = Vec::with_capacity(robot.elements().len());
        for e in robot.elements() {
            match e.shape.kind() {
                ShapeKind::Sphere { radius } => {
                    spheres.push((e.link, Point3::from(e.origin.translation.vector), *radius))
                }
                _ => {
                    return Err(CollisionError::Unsupported {
                        query: "sphere robot (non-sphere element)",
                    })
                }
            }
        }
        Self::new(robot.link_count(), &spheres, robot.self_pairs())
    }

    /// From spheres `(link, centre in the link frame \[m\], radius \[m\])` and the link pairs to
    /// check for self-collision.
    pub fn new(
        link_count: usize,
        spheres: &[(usize, Point3<f64>, f64)],
        self_pairs: &[(usize, usize)],
    ) -> Result<Self> {
        let mut sorted = spheres.to_vec();
        sorted.sort_by_key(|s| s.0);
        for &(link, c, r) in &sorted {
            if link >= link_count {
                return Err(CollisionError::LinkOutOfRange { link, link_count });
            }
            crate::error::check_positive(r, "sphere radius")?;
            if !c.coords.iter().all(|v| v.is_finite()) {
                return Err(CollisionError::NonFinitePose {
                    what: "sphere centre".to_owned(),
                });
            }
        }
        let n = sorted.len();
        let mut link_range = vec![(0u32, 0u32); link_count];
        let mut link_c = vec![Vector3::zeros(); link_count];
        let mut link_r = vec![0.0; link_count];
        let mut i = 0;
        for l in 0..link_count {
            let s = i;
            while i < n && sorted[i].0 == l {
                i += 1;
            }
            link_range[l] = (s as u32, i as u32);
            if i > s {
                let c = sorted[s..i]
                    .iter()
                    .map(|x| x.1.coords)
                    .sum::<Vector3<f64>>()
                    / (i - s) as f64;
                link_c[l] = c;
                link_r[l] = sorted[s..i]
                    .iter()
                    .map(|x| (x.1.coords - c).norm() + x.2)
                    .fold(0.0, f64::max);
            }
        }
        let active: Vec<u32> = (0..link_count as u32)
            .filter(|&l| link_range[l as usize].0 < link_range[l as usize].1)
            .collect();
        for &(a, b) in self_pairs {
            if a.max(b) >= link_count {
                return Err(CollisionError::LinkOutOfRange {
                    link: a.max(b),
                    link_count,
                });
            }
        }
        let alr = active.iter().map(|&l| link_r[l as usize]).collect();
        Ok(Self {
            link_count,
            link: sorted.iter().map(|s| s.0 as u32).collect(),
            lx: sorted.iter().map(|s| s.1.x).collect(),
            ly: sorted.iter().map(|s| s.1.y).collect(),
            lz: sorted.iter().map(|s| s.1.z).collect(),
            r: sorted.iter().map(|s| s.2).collect(),
            link_range,
            link_c,
            link_r,
            self_pairs: self_pairs
                .iter()
                .map(|&(a, b)| (a as u32, b as u32))
                .collect(),
            wx: vec![0.0; n],
            wy: vec![0.0; n],
            wz: vec![0.0; n],
            wlink: vec![Vector3::zeros(); link_count],
            alx: vec![0.0; active.len()],
            aly: vec![0.0; active.len()],
            alz: vec![0.0; active.len()],
            alr,
            active,
        })
    }

    /// Number of spheres.
    pub fn sphere_count(&self) -> usize {
        self.r.len()
    }

    /// Poses the spheres from the link world poses (`link_poses[i]` is link `i` in the world).
    /// Poses are trusted to be finite (this is the planner's inner loop; validate upstream).
    pub fn set_link_poses(&mut self, link_poses: &[Isometry3<f64>]) -> Result<()> {
        if link_poses.len() != self.link_count {
            return Err(CollisionError::LengthMismatch {
                what: "link poses",
                expected: self.link_count,
                got: link_poses.len(),
            });
        }
        for (l, pose) in link_poses.iter().enumerate() {
            let m = pose.rotation.to_rotation_matrix().into_inner();
            self.set_link_transform(l, &m, &pose.translation.vector);
        }
        for (k, &l) in self.active.iter().enumerate() {
            let c = self.wlink[l as usize];
            self.alx[k] = c.x;
            self.aly[k] = c.y;
            self.alz[k] = c.z;
        }
        Ok(())
    }

    /// Poses the spheres of one link from its world rotation matrix and translation \[m\]
    /// (`world_t_link`), without a quaternion round trip; planners call it straight from forward
    /// kinematics. `link` must be below the link count and the transform finite (inner loop:
    /// validate upstream); an out-of-range link is ignored.
    #[inline]
    pub fn set_link_transform(
        &mut self,
        link: usize,
        m: &nalgebra::Matrix3<f64>,
        t: &Vector3<f64>,
    ) {
        let Some(&(s, e)) = self.link_range.get(link) else {
            return;
        };
        if s == e {
            return;
        }
        let centre = m * self.link_c[link] + t;
        self.wlink[link] = centre;
        // Keep the bounding-sphere cull of `scene_collision` in step with the link.
        if let Ok(k) = self.active.binary_search(&(link as u32)) {
            self.alx[k] = centre.x;
            self.aly[k] = centre.y;
            self.alz[k] = centre.z;
        }
        for i in s as usize..e as usize {
            let (x, y, z) = (self.lx[i], self.ly[i], self.lz[i]);
            self.wx[i] = m[(0, 0)] * x + m[(0, 1)] * y + m[(0, 2)] * z + t.x;
            self.wy[i] = m[(1, 0)] * x + m[(1, 1)] * y + m[(1, 2)] * z + t.y;
            self.wz[i] = m[(2, 0)] * x + m[(2, 1)] * y + m[(2, 2)] * z + t.z;
        }
    }

    /// Whether the posed robot touches the scene or itself.
    #[inline]
    pub fn in_collision(&self, scene: &SphereScene) -> bool {
        self.scene_collision(scene) || self.self_collision()
    }

    /// Whether any sphere touches a scene obstacle.
    pub fn scene_collision(&self, scene: &SphereScene) -> bool {
        for o in 0..scene.len() {
            let (ox, oy, oz, or) = (scene.bx[o], scene.by[o], scene.bz[o], scene.br[o]);
            // Branch-free (vectorisable) pass: does any link's bounding sphere reach the
            // obstacle's bounding sphere?
            let mut any = false;
            for k in 0..self.alx.len() {
                let (dx, dy, dz) = (self.alx[k] - ox, self.aly[k] - oy, self.alz[k] - oz);
                let rr = self.alr[k] + or;
                any |= dx * dx + dy * dy + dz * dz <= rr * rr;
            }
            if !any {
                continue;
            }
            for (k, &l) in self.active.iter().enumerate() {
                let (dx, dy, dz) = (self.alx[k] - ox, self.aly[k] - oy, self.alz[k] - oz);
                let rr = self.alr[k] + or;
                if dx * dx + dy * dy + dz * dz > rr * rr
                    || !scene.touches(
                        o,
                        Vector3::new(self.alx[k], self.aly[k], self.alz[k]),
                        self.alr[k],
                    )
                {
                    continue;
                }
                let (s, e) = self.link_range[l as usize];
                for i in s as usize..e as usize {
                    if scene.touches(
                        o,
                        Vector3::new(self.wx[i], self.wy[i], self.wz[i]),
                        self.r[i],
                    ) {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// Whether any checked pair of links has touching spheres.
    pub fn self_collision(&self) -> bool {
        for &(a, b) in &self.self_pairs {
            let (a, b) = (a as usize, b as usize);
            let rr = self.link_r[a] + self.link_r[b];
            if (self.wlink[a] - self.wlink[b]).norm_squared() > rr * rr {
                continue;
            }
            let (sa, ea) = self.link_range[a];
            let (sb, eb) = self.link_range[b];
            for i in sa as usize..ea as usize {
                let mut hit = false;
                for j in sb as usize..eb as usize {
                    let (dx, dy, dz) = (
                        self.wx[i] - self.wx[j],
                        self.wy[i] - self.wy[j],
                        self.wz[i] - self.wz[j],
                    );
                    let rr = self.r[i] + self.r[j];
                    hit |= dx * dx + dy * dy + dz * dz <= rr * rr;
                }
                if hit {
                    return true;
                }
            }
        }
        false
    }

    /// Link of each sphere (for diagnostics).
    pub fn sphere_links(&self) -> &[u32] {
        &self.link
    }
}
