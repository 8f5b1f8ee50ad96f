//! Bounding volume hierarchy: binned SAH build on the host, flattened for the GPU, and a CPU
//! traversal that tests use as the reference.

mod build;
mod memory;
mod traverse;
pub mod triangle;
pub mod wide;

pub use build::build;
pub use traverse::{brute_force_closest, Hit, Ray};

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

/// Flattened node, depth-first: an interior node's first child is the next node and its second
/// child is `left_or_first`; a leaf (`count` > 0) holds triangles `left_or_first ..+ count`.
/// Host side only (CPU reference traversal, SAH cost): the GPU gets the 4-wide tree (`wide`).
/// Aligned as the build's primitive references, whose buffer it reuses.
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct BvhNode {
    pub lo: [f32; 3],
    pub left_or_first: u32,
    pub hi: [f32; 3],
    pub count: u32,
}

impl BvhNode {
    pub fn is_leaf(&self) -> bool {
        self.count > 0
    }
    fn area(&self) -> f32 {
        let d = Vec3::from(self.hi) - Vec3::from(self.lo);
        if d.min_element() < 0.0 {
            0.0
        } else {
            2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
        }
    }
}

/// SAH costs: one node visit against one triangle test (pbrt uses 1/8 … 1 for the ratio).
pub const TRAVERSAL_COST: f32 = 1.0;
pub const INTERSECTION_COST: f32 = 1.0;

pub struct Bvh {
    pub nodes: Vec<BvhNode>,
    /// The GPU's tree, collapsed from `nodes` in the build (it reuses the build's memory).
    wide: wide::WideBvh,
    /// Triangles in BVH order, as three vertices each.
    pub triangles: Vec<[Vec3; 3]>,
    /// `order[i]` is the scene index of BVH triangle `i`.
    pub order: Vec<u32>,
    /// The whole build, and the 4-wide collapse within it.
    pub build_seconds: f64,
    pub collapse_seconds: f64,
}

impl Bvh {
    pub fn wide(&self) -> &wide::WideBvh {
        &self.wide
    }

    /// Surface area heuristic cost of the whole tree, relative to the root's area.
    pub fn sah_cost(&self) -> f32 {
        let Some(root) = self.nodes.first() else { return 0.0 };
        let ra = root.area().max(f32::MIN_POSITIVE);
        self.nodes
            .iter()
            .map(|n| {
                let c = if n.is_leaf() { INTERSECTION_COST * n.count as f32 } else { TRAVERSAL_COST };
                c * n.area() / ra
            })
            .sum()
    }

    pub fn depth(&self) -> usize {
        fn d(nodes: &[BvhNode], i: usize) -> usize {
            let n = &nodes[i];
            if n.is_leaf() {
                1
            } else {
                1 + d(nodes, i + 1).max(d(nodes, n.left_or_first as usize))
            }
        }
        if self.nodes.is_empty() {
            0
        } else {
            d(&self.nodes, 0)
        }
    }
}

/// The GPU traversal stack holds this many entries; the builder keeps the tree shallower.
pub const MAX_DEPTH: usize = 64;
