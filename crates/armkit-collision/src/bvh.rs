//! Axis-aligned bounding boxes and a balanced AABB tree with allocation-free traversals
//! against one box: the broad phase over scene objects and the mesh–convex queries. Mesh–mesh
//! queries use the OBB trees of the `obb` module instead.

use nalgebra::{Isometry3, Point3, Vector3};

/// An axis-aligned box \[m\], in whatever frame its owner states.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Minimum corner \[m\].
    pub min: Point3<f64>,
    /// Maximum corner \[m\].
    pub max: Point3<f64>,
}

impl Aabb {
    /// The empty box (merging anything into it gives that thing).
    pub fn empty() -> Self {
        Self {
            min: Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
            max: Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
        }
    }

    /// Box from a centre and half extents \[m\].
    pub fn from_center(center: Point3<f64>, half: Vector3<f64>) -> Self {
        Self {
            min: center - half,
            max: center + half,
        }
    }

    /// Smallest box holding both.
    #[inline]
    pub fn merged(&self, other: &Aabb) -> Aabb {
        Aabb {
            min: self.min.inf(&other.min),
            max: self.max.sup(&other.max),
        }
    }

    /// Grows the box to hold `p`.
    #[inline]
    pub fn include(&mut self, p: &Point3<f64>) {
        self.min = self.min.inf(p);
        self.max = self.max.sup(p);
    }

    /// Centre \[m\].
    #[inline]
    pub fn center(&self) -> Point3<f64> {
        nalgebra::center(&self.min, &self.max)
    }

    /// Half extents \[m\].
    #[inline]
    pub fn half_extents(&self) -> Vector3<f64> {
        (self.max - self.min) * 0.5
    }

    /// Box grown by `margin` \[m\] on every side.
    #[inline]
    pub fn loosened(&self, margin: f64) -> Aabb {
        let m = Vector3::repeat(margin);
        Aabb {
            min: self.min - m,
            max: self.max + m,
        }
    }

    /// Whether the boxes overlap (touching counts).
    #[inline]
    pub fn intersects(&self, o: &Aabb) -> bool {
        self.min.x <= o.max.x
            && o.min.x <= self.max.x
            && self.min.y <= o.max.y
            && o.min.y <= self.max.y
            && self.min.z <= o.max.z
            && o.min.z <= self.max.z
    }

    /// Euclidean distance between the boxes \[m\] (0 when they overlap).
    #[inline]
    pub fn distance(&self, o: &Aabb) -> f64 {
        let dx = (o.min.x - self.max.x).max(self.min.x - o.max.x).max(0.0);
        let dy = (o.min.y - self.max.y).max(self.min.y - o.max.y).max(0.0);
        let dz = (o.min.z - self.max.z).max(self.min.z - o.max.z).max(0.0);
        (dx * dx + dy * dy + dz * dz).sqrt()
    }

    /// The box, moved by `iso`, bounded again by an axis-aligned box.
    #[inline]
    pub fn transformed(&self, iso: &Isometry3<f64>) -> Aabb {
        let abs_rot = iso.rotation.to_rotation_matrix().into_inner().abs();
        let c = iso * self.center();
        let h = abs_rot * self.half_extents();
        Aabb {
            min: c - h,
            max: c + h,
        }
    }
}

/// Node of the tree: a leaf holds `count > 0` items starting at `start` in the item order,
/// an inner node has children `start` and `start + 1`.
#[derive(Clone, Copy, Debug)]
struct Node {
    aabb: Aabb,
    start: u32,
    count: u32,
}

/// Most items per leaf.
const LEAF_SIZE: usize = 1;
/// Capacity of the fixed traversal stacks; the tree is balanced (median split), so its
/// depth is at most ⌈log2(n)⌉ ≤ 32 and a depth-first traversal holds at most 32 + 2 nodes.
const STACK: usize = 64;

/// A balanced AABB tree over items identified by `u32`.
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    items: Vec<u32>,
}

impl Bvh {
    /// Builds the tree over the given item boxes (item `i` is `aabbs[i]`).
    pub fn build(aabbs: &[Aabb]) -> Self {
        let mut items: Vec<u32> = (0..aabbs.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * aabbs.len() / LEAF_SIZE + 2);
        nodes.push(Node {
            aabb: Aabb::empty(),
            start: 0,
            count: 0,
        });
        if !aabbs.is_empty() {
            build_node(&mut nodes, 0, &mut items, 0, aabbs);
        }
        Self { nodes, items }
    }

    /// Whether the tree holds no item.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Bounding box of everything.
    pub fn root_aabb(&self) -> Aabb {
        self.nodes[0].aabb
    }

    /// Calls `f` for every item whose box overlaps `query`; stops and returns `true` as soon as
    /// `f` returns `true`.
    #[inline]
    pub fn any_overlap(&self, query: &Aabb, mut f: impl FnMut(u32) -> bool) -> bool {
        if self.items.is_empty() {
            return false;
        }
        let mut stack = [0u32; STACK];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if !node.aabb.intersects(query) {
                continue;
            }
            if node.count > 0 {
                let s = node.start as usize;
                for &item in &self.items[s..s + node.count as usize] {
                    if f(item) {
                        return true;
                    }
                }
            } else {
                stack[top] = node.start;
                stack[top + 1] = node.start + 1;
                top += 2;
            }
        }
        false
    }

    /// Best-first-ish search for the smallest value of `leaf(item, best)` over items whose box
    /// is closer than the current best to `query`. `leaf` returns a distance for the item (it
    /// may return `best` unchanged when it finds nothing better). Stops once `best <= stop`.
    #[inline]
    pub fn min_distance(
        &self,
        query: &Aabb,
        mut best: f64,
        stop: f64,
        mut leaf: impl FnMut(u32, f64) -> f64,
    ) -> f64 {
        if self.items.is_empty() {
            return best;
        }
        let mut stack = [0u32; STACK];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if node.aabb.distance(query) >= best {
                continue;
            }
            if node.count > 0 {
                let s = node.start as usize;
                for &item in &self.items[s..s + node.count as usize] {
                    best = best.min(leaf(item, best));
                    if best <= stop {
                        return best;
                    }
                }
            } else {
                let (l, r) = (node.start, node.start + 1);
                let dl = self.nodes[l as usize].aabb.distance(query);
                let dr = self.nodes[r as usize].aabb.distance(query);
                // Push the farther child first so the nearer is visited first.
                let (first, second) = if dl <= dr { (r, l) } else { (l, r) };
                stack[top] = first;
                stack[top + 1] = second;
                top += 2;
            }
        }
        best
    }
}

fn build_node(nodes: &mut Vec<Node>, index: usize, items: &mut [u32], start: u32, aabbs: &[Aabb]) {
    let mut bounds = Aabb::empty();
    let mut centroids = Aabb::empty();
    for &i in items.iter() {
        bounds = bounds.merged(&aabbs[i as usize]);
        centroids.include(&aabbs[i as usize].center());
    }
    if items.len() <= LEAF_SIZE {
        nodes[index] = Node {
            aabb: bounds,
            start,
            count: items.len() as u32,
        };
        return;
    }
    let ext = centroids.max - centroids.min;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |&p, &q| {
        let cp = aabbs[p as usize].center()[axis];
        let cq = aabbs[q as usize].center()[axis];
        cp.total_cmp(&cq)
    });
    let left = nodes.len();
    nodes.push(Node {
        aabb: Aabb::empty(),
        start: 0,
        count: 0,
    });
    nodes.push(Node {
        aabb: Aabb::empty(),
        start: 0,
        count: 0,
    });
    nodes[index] = Node {
        aabb: bounds,
        start: left as u32,
        count: 0,
    };
    let (l, r) = items.split_at_mut(mid);
    build_node(nodes, left, l, start, aabbs);
    build_node(nodes, left + 1, r, start + mid as u32, aabbs);
}
