//! The OBB tree: nodes (a box and a triangle or two children) and the groups of triangles
//! under one tree level. Boxes are in the mesh frame \[m\].

use nalgebra::{Matrix3, Vector3};

use super::sat::LaneNode;

/// One node: a box and either one triangle (a leaf) or two children.
#[derive(Clone, Copy, Debug)]
pub(super) struct Node {
    /// Box axes as columns, mesh frame (orthonormal, right-handed).
    pub(super) axes: Matrix3<f64>,
    /// Box centre, mesh frame \[m\].
    pub(super) center: Vector3<f64>,
    /// Half extents along the axes \[m\].
    pub(super) half: Vector3<f64>,
    /// Half diagonal, the radius of the box's circumscribed sphere \[m\].
    pub(super) radius: f64,
    /// Leaf: the triangle index; inner node: index of the first child (the second follows).
    pub(super) index: u32,
    /// Whether the node is a leaf.
    pub(super) leaf: bool,
}

impl Node {
    /// Half diagonal \[m\], to choose which node of a pair to split.
    #[inline]
    pub(super) fn size(&self) -> f64 {
        self.radius
    }
}

/// An OBB tree over a mesh's triangles, one triangle per leaf.
#[derive(Clone, Debug)]
pub(crate) struct ObbTree {
    pub(super) nodes: Vec<Node>,
    /// The same nodes in lane form for the collision traversal (same indices).
    pub(super) lanes: Vec<LaneNode>,
}

impl ObbTree {
    #[inline]
    pub(super) fn node(&self, i: u32) -> &Node {
        &self.nodes[i as usize]
    }

    /// The triangles under the nodes of the shallowest tree level with at least `parts`
    /// nodes (leaves above it kept as they are): a partition of the mesh's triangles into
    /// spatially compact groups, one per node, each given as the node's box (which holds the
    /// group) and triangle indices.
    pub(crate) fn groups(&self, parts: usize) -> Vec<(GroupBox, Vec<u32>)> {
        let mut front = vec![0u32];
        while front.len() < parts && front.iter().any(|&i| !self.node(i).leaf) {
            front = front
                .iter()
                .flat_map(|&i| {
                    let n = self.node(i);
                    if n.leaf {
                        vec![i]
                    } else {
                        vec![n.index, n.index + 1]
                    }
                })
                .collect();
        }
        front
            .iter()
            .map(|&root| {
                let (mut out, mut stack) = (Vec::new(), vec![root]);
                while let Some(i) = stack.pop() {
                    let n = self.node(i);
                    if n.leaf {
                        out.push(n.index);
                    } else {
                        stack.extend([n.index, n.index + 1]);
                    }
                }
                let n = self.node(root);
                (
                    GroupBox {
                        axes: n.axes,
                        center: n.center,
                        half: n.half,
                    },
                    out,
                )
            })
            .collect()
    }
}

/// An oriented box in a mesh frame: axes as columns, centre and half extents \[m\].
#[derive(Clone, Copy, Debug)]
pub(crate) struct GroupBox {
    pub axes: Matrix3<f64>,
    pub center: Vector3<f64>,
    pub half: Vector3<f64>,
}
