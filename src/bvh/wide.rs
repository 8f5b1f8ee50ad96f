//! The GPU's BVH: the binary SAH tree collapsed into a 4-wide one whose nodes hold their
//! children's boxes (Aila & Laine 2009's one-fetch-per-visit layout, widened as in Wald et al.
//! 2008's QBVH and Ylitie et al. 2017's wide BVHs, without their quantisation). One visit tests
//! four boxes with vec4 arithmetic, and the tree is about half as deep as the binary one, so a
//! ray visits about half as many nodes: both matter on a GPU (fewer dependent fetches) and on a
//! CPU adapter (lavapipe runs each invocation as one SIMD lane: a loop lasts as long as its
//! slowest lane).

use super::{Bvh, BvhNode};
use bytemuck::{Pod, Zeroable};

/// `count` of a child slot that holds nothing (its box is never tested as hit).
pub const EMPTY_SLOT: u32 = u32::MAX;
/// The GPU traversal stack holds this many node indices (shaders/bvh.wgsl `STACK_SIZE`).
pub const STACK_SIZE: u32 = 64;

/// Four child boxes, SoA by axis; child k is interior node `child[k]` when `count[k]` is 0, a leaf
/// of triangles `child[k] ..+ count[k]` otherwise, or nothing when `count[k]` is `EMPTY_SLOT`.
/// Shared with WGSL `Bvh4Node` (shaders/types.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct Bvh4Node {
    pub lo_x: [f32; 4],
    pub hi_x: [f32; 4],
    pub lo_y: [f32; 4],
    pub hi_y: [f32; 4],
    pub lo_z: [f32; 4],
    pub hi_z: [f32; 4],
    pub child: [u32; 4],
    pub count: [u32; 4],
}

pub struct WideBvh {
    pub nodes: Vec<Bvh4Node>,
    /// Stack entries the GPU traversal needs at most on this tree (≤ `STACK_SIZE` or refused).
    pub stack_need: u32,
    pub depth: u32,
}

fn area(n: &BvhNode) -> f32 {
    let d = [n.hi[0] - n.lo[0], n.hi[1] - n.lo[1], n.hi[2] - n.lo[2]];
    d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
}

impl Bvh {
    /// Collapses the binary tree: each wide node takes its binary node's two children and, while
    /// it has fewer than four, replaces the interior child of largest surface area by that child's
    /// two children (the SAH's choice: the child most likely to be entered is opened).
    pub fn wide(&self) -> WideBvh {
        let mut out = WideBvh { nodes: Vec::with_capacity(self.nodes.len() / 2 + 1), stack_need: 0, depth: 0 };
        if self.nodes.is_empty() {
            return out;
        }
        let (need, depth) = emit(&self.nodes, 0, &mut out.nodes);
        out.stack_need = need;
        out.depth = depth;
        out
    }
}

/// Appends the wide node for binary node `b` (and its subtree); returns (stack need, depth).
/// A node popped from an empty stack pushes its m interior children, then each child is popped
/// with at most m − 1 siblings still below it: need = max(m, m − 1 + max need of a child).
fn emit(nodes: &[BvhNode], b: usize, out: &mut Vec<Bvh4Node>) -> (u32, u32) {
    let (mut kids, mut m) = ([b, 0, 0, 0], 1);
    if !nodes[b].is_leaf() {
        (kids[0], kids[1], m) = (b + 1, nodes[b].left_or_first as usize, 2);
    }
    while m < 4 {
        // The interior child of largest area (the last of equals, as `max_by` picks).
        let mut open: Option<(usize, f32)> = None;
        for (i, &k) in kids[..m].iter().enumerate() {
            if !nodes[k].is_leaf() && open.is_none_or(|(_, a)| area(&nodes[k]) >= a) {
                open = Some((i, area(&nodes[k])));
            }
        }
        let Some((i, _)) = open else { break };
        let k = kids[i];
        // As `swap_remove` and two pushes did: the slot order is part of the layout.
        kids[i] = kids[m - 1];
        kids[m - 1] = k + 1;
        kids[m] = nodes[k].left_or_first as usize;
        m += 1;
    }
    let kids = &kids[..m];
    let idx = out.len();
    out.push(Bvh4Node { count: [EMPTY_SLOT; 4], ..Default::default() });
    let mut node = out[idx];
    let (mut interior, mut child_need, mut child_depth) = (0u32, 0u32, 0u32);
    for (slot, &k) in kids.iter().enumerate() {
        let n = &nodes[k];
        node.lo_x[slot] = n.lo[0];
        node.lo_y[slot] = n.lo[1];
        node.lo_z[slot] = n.lo[2];
        node.hi_x[slot] = n.hi[0];
        node.hi_y[slot] = n.hi[1];
        node.hi_z[slot] = n.hi[2];
        if n.is_leaf() {
            node.child[slot] = n.left_or_first;
            node.count[slot] = n.count;
        } else {
            node.child[slot] = out.len() as u32; // emit pushes the child's node first
            let (need, depth) = emit(nodes, k, out);
            node.count[slot] = 0;
            interior += 1;
            child_need = child_need.max(need);
            child_depth = child_depth.max(depth);
        }
    }
    out[idx] = node;
    let need = if interior == 0 { 0 } else { interior.max(interior - 1 + child_need) };
    (need, 1 + child_depth)
}
