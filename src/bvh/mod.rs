//! Bounding volume hierarchy: binned SAH build on the host into the GPU's 4-wide tree, and a CPU
//! traversal of that tree that tests use as the reference.

mod build;
mod memory;
mod traverse;
pub mod triangle;
pub mod wide;

pub use build::{build, build_owned, Triangles};
pub use traverse::{brute_force_closest, Hit, Ray};


/// SAH costs: one node visit against one triangle test (pbrt uses 1/8 … 1 for the ratio).
pub const TRAVERSAL_COST: f32 = 1.0;
pub const INTERSECTION_COST: f32 = 1.0;

pub struct Bvh {
    /// The GPU's tree, assembled in the build (the binary tree it is made of is not kept).
    wide: wide::WideBvh,
    /// `order[i]` is the scene index of BVH triangle `i` (the triangles are not copied).
    pub order: Vec<u32>,
    /// Nodes of the binary SAH tree.
    pub binary_nodes: usize,
    binary_depth: usize,
    sah_cost: f32,
    pub build_seconds: f64,
}

impl Bvh {
    pub fn wide(&self) -> &wide::WideBvh {
        &self.wide
    }

    /// Surface area heuristic cost of the binary tree, relative to the root's area.
    pub fn sah_cost(&self) -> f32 {
        self.sah_cost
    }

    /// Levels of the binary tree (0 for an empty one).
    pub fn depth(&self) -> usize {
        self.binary_depth
    }
}

/// The GPU traversal stack holds this many entries; the builder keeps the tree shallower.
pub const MAX_DEPTH: usize = 64;
