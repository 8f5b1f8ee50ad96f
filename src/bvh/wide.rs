//! The GPU's BVH: the binary SAH tree collapsed into a 4-wide one whose nodes hold their
//! children's boxes (Aila & Laine 2009's one-fetch-per-visit layout, widened as in Wald et al.
//! 2008's QBVH and Ylitie et al. 2017's wide BVHs, without their quantisation). One visit tests
//! four boxes with vec4 arithmetic, and the tree is about half as deep as the binary one, so a
//! ray visits about half as many nodes: both matter on a GPU (fewer dependent fetches) and on a
//! CPU adapter (lavapipe runs each invocation as one SIMD lane: a loop lasts as long as its
//! slowest lane).

use super::memory::vec_huge;
use super::BvhNode;
use bytemuck::{Pod, Zeroable};
use rayon::prelude::*;
use std::mem::MaybeUninit;
use std::sync::atomic::{AtomicU32, Ordering};

/// `count` of a child slot that holds nothing (its box is never tested as hit).
pub const EMPTY_SLOT: u32 = u32::MAX;
/// The GPU traversal stack holds this many node indices (shaders/bvh.wgsl `STACK_SIZE`).
pub const STACK_SIZE: u32 = 64;
/// Of those, the top entries kept in registers (shaders/bvh.wgsl `STACK_REGS`): a tree that
/// never needs more has its pipelines built without the spill code (`STACK_SPILL`).
pub const STACK_REGS: u32 = 8;

/// Four child boxes, SoA by axis; child k is interior node `child[k]` when `count[k]` is 0, a leaf
/// of triangles `child[k] ..+ count[k]` otherwise, or nothing when `count[k]` is `EMPTY_SLOT`.
/// Shared with WGSL `Bvh4Node` (shaders/types.wgsl).
/// Aligned as `BvhNode`: the build's arena becomes the wide tree's buffer.
#[repr(C, align(16))]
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

/// Collapses the binary tree: each wide node takes its binary node's two children and, while it
/// has fewer than four, replaces the interior child of largest surface area by that child's two
/// children (the SAH's choice: the child most likely to be entered is opened). Two passes, each
/// in parallel over subtrees: one counts each wide subtree's nodes, the other writes every
/// subtree into its own slice of the depth-first output: `buf` (empty) where it has the room.
pub(super) fn collapse(nodes: &[BvhNode], buf: Vec<Bvh4Node>) -> WideBvh {
    let mut out = WideBvh { nodes: Vec::new(), stack_need: 0, depth: 0 };
    if nodes.is_empty() {
        return out;
    }
    let counts: Vec<AtomicU32> = (0..nodes.len()).map(|_| AtomicU32::new(0)).collect();
    let total = count(nodes, 0, &counts, 0) as usize;
    out.nodes = if buf.capacity() >= total { buf } else { vec_huge(total) };
    let (need, depth) = emit(nodes, 0, &counts, &mut out.nodes.spare_capacity_mut()[..total], 0, 0);
    // SAFETY: emit wrote all `total` slots (each subtree fills exactly its counted slice).
    unsafe { out.nodes.set_len(total) };
    out.stack_need = need;
    out.depth = depth;
    out
}

/// The wide tree's top levels fan out in parallel; each subtree from this level down is one
/// sequential task (up to 4^6 of them: plenty to share among cores).
const PARALLEL_LEVELS: u32 = 6;

/// The binary nodes that wide node `b` holds as its children (see `Bvh::wide`), in slot order.
fn kids(nodes: &[BvhNode], b: usize) -> ([usize; 4], usize) {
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
    (kids, m)
}

/// Counts the wide nodes of the subtree rooted at binary node `b`, recording each interior kid's.
fn count(nodes: &[BvhNode], b: usize, counts: &[AtomicU32], level: u32) -> u32 {
    let (kids, m) = kids(nodes, b);
    let interior = kids[..m].iter().copied().filter(|&k| !nodes[k].is_leaf());
    let below: u32 = if level < PARALLEL_LEVELS {
        interior.collect::<Vec<_>>().into_par_iter().map(|k| count(nodes, k, counts, level + 1)).sum()
    } else {
        interior.map(|k| count(nodes, k, counts, level + 1)).sum()
    };
    counts[b].store(1 + below, Ordering::Relaxed);
    1 + below
}

/// Writes the wide subtree for binary node `b` into `out` (its counted size; `base` is the index
/// of `out[0]`); returns (stack need, depth). A node popped from an empty stack pushes its m
/// interior children, then each child is popped with at most m − 1 siblings still below it:
/// need = max(m, m − 1 + max need of a child).
fn emit(nodes: &[BvhNode], b: usize, counts: &[AtomicU32], out: &mut [MaybeUninit<Bvh4Node>], base: u32, level: u32) -> (u32, u32) {
    let (kids, m) = kids(nodes, b);
    let kids = &kids[..m];
    let mut node = Bvh4Node { count: [EMPTY_SLOT; 4], ..Default::default() };
    let (first, mut rest) = out.split_first_mut().expect("a wide subtree has a node");
    // Each interior kid's subtree takes the next slice of the output, in slot order.
    let mut jobs: [Option<(usize, &mut [MaybeUninit<Bvh4Node>], u32)>; 4] = [None, None, None, None];
    let mut next = base + 1;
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
            let size = counts[k].load(Ordering::Relaxed);
            let (mine, others) = std::mem::take(&mut rest).split_at_mut(size as usize);
            rest = others;
            node.child[slot] = next;
            node.count[slot] = 0;
            jobs[slot] = Some((k, mine, next));
            next += size;
        }
    }
    first.write(node);
    let interior = jobs.iter().flatten().count() as u32;
    let run = |(k, mine, at): (usize, &mut [MaybeUninit<Bvh4Node>], u32)| emit(nodes, k, counts, mine, at, level + 1);
    let (mut child_need, mut child_depth) = (0, 0);
    let mut take = |(need, depth): (u32, u32)| {
        child_need = child_need.max(need);
        child_depth = child_depth.max(depth);
    };
    if level < PARALLEL_LEVELS {
        let below: Vec<(u32, u32)> = jobs.into_iter().flatten().collect::<Vec<_>>().into_par_iter().map(run).collect();
        below.into_iter().for_each(&mut take);
    } else {
        jobs.into_iter().flatten().map(run).for_each(&mut take);
    }
    let need = if interior == 0 { 0 } else { interior.max(interior - 1 + child_need) };
    (need, 1 + child_depth)
}
