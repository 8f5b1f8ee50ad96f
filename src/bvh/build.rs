//! Binned SAH build (Wald 2007): 16 bins per axis, all three axes binned in one pass; large
//! nodes binned and subtrees built in parallel with rayon where they are large enough to pay.

use super::{Bvh, BvhNode, INTERSECTION_COST, MAX_DEPTH, TRAVERSAL_COST};
use glam::Vec3;
use std::time::Instant;

const BINS: usize = 16;
const MAX_LEAF: usize = 8;
const PARALLEL_THRESHOLD: usize = 4096;
/// Nodes with at least this many primitives are binned in parallel chunks.
const PARALLEL_BINNING: usize = 1 << 16;

#[derive(Clone, Copy)]
struct Aabb {
    lo: Vec3,
    hi: Vec3,
}

impl Aabb {
    const EMPTY: Aabb = Aabb { lo: Vec3::splat(f32::INFINITY), hi: Vec3::splat(f32::NEG_INFINITY) };
    fn grow(&mut self, o: &Aabb) {
        self.lo = self.lo.min(o.lo);
        self.hi = self.hi.max(o.hi);
    }
    fn grow_point(&mut self, p: Vec3) {
        self.lo = self.lo.min(p);
        self.hi = self.hi.max(p);
    }
    fn area(&self) -> f32 {
        let d = self.hi - self.lo;
        if d.x < 0.0 {
            0.0
        } else {
            2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
        }
    }
}

struct Prim {
    bounds: Aabb,
    centroid: Vec3,
    index: u32,
}

enum Node {
    Leaf { bounds: Aabb, first: usize, count: usize },
    Interior { bounds: Aabb, children: Box<(Node, Node)> },
}

/// Builds the BVH over `triangles` (scene order).
pub fn build(triangles: &[[Vec3; 3]]) -> Bvh {
    let start = Instant::now();
    let mut prims: Vec<Prim> = triangles
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let mut b = Aabb::EMPTY;
            t.iter().for_each(|p| b.grow_point(*p));
            Prim { bounds: b, centroid: 0.5 * (b.lo + b.hi), index: i as u32 }
        })
        .collect();
    let mut nodes = Vec::new();
    if !prims.is_empty() {
        let root = build_range(&mut prims, 0, 0);
        nodes.reserve(2 * triangles.len());
        flatten(&root, &mut nodes);
    }
    let order: Vec<u32> = prims.iter().map(|p| p.index).collect();
    let tris = order.iter().map(|&i| triangles[i as usize]).collect();
    Bvh { nodes, triangles: tris, order, build_seconds: start.elapsed().as_secs_f64() }
}

fn build_range(prims: &mut [Prim], offset: usize, depth: usize) -> Node {
    let mut bounds = Aabb::EMPTY;
    let mut cbounds = Aabb::EMPTY;
    for p in prims.iter() {
        bounds.grow(&p.bounds);
        cbounds.grow_point(p.centroid);
    }
    let n = prims.len();
    let leaf = Node::Leaf { bounds, first: offset, count: n };
    // The GPU stack holds MAX_DEPTH entries; past that a (slow but correct) big leaf.
    if n <= 1 || depth + 2 >= MAX_DEPTH {
        return leaf;
    }
    let extent = cbounds.hi - cbounds.lo;
    let mid = match best_split(prims, &cbounds, bounds.area()) {
        Some((axis, bin, cost)) => {
            let leaf_cost = INTERSECTION_COST * n as f32;
            if n <= MAX_LEAF && cost >= leaf_cost {
                return leaf;
            }
            let lo = cbounds.lo[axis];
            let scale = BINS as f32 / extent[axis];
            // The same arithmetic as `bin`, so every primitive goes to the side it was binned on.
            partition(prims, |p| ((((p.centroid[axis] - lo) * scale).max(0.0)) as usize).min(BINS - 1) <= bin)
        }
        None if n <= MAX_LEAF => return leaf,
        // All centroids coincide: split by count so leaves stay small.
        None => n / 2,
    };
    let mid = if mid == 0 || mid == n { n / 2 } else { mid };
    let (left, right) = prims.split_at_mut(mid);
    let (l, r) = if n >= PARALLEL_THRESHOLD {
        rayon::join(|| build_range(left, offset, depth + 1), || build_range(right, offset + mid, depth + 1))
    } else {
        (build_range(left, offset, depth + 1), build_range(right, offset + mid, depth + 1))
    };
    Node::Interior { bounds, children: Box::new((l, r)) }
}

/// Per-axis bins: bounds and counts of the primitives whose centroid falls in each bin.
type Bins = [[(Aabb, usize); BINS]; 3];

/// Bins a run of primitives on all three axes in one pass over them.
fn bin(prims: &[Prim], lo: Vec3, scale: Vec3) -> Bins {
    let mut bins = [[(Aabb::EMPTY, 0usize); BINS]; 3];
    for p in prims {
        let b = ((p.centroid - lo) * scale).max(Vec3::ZERO);
        for axis in 0..3 {
            let k = (b[axis] as usize).min(BINS - 1);
            let bin = &mut bins[axis][k];
            bin.0.grow(&p.bounds);
            bin.1 += 1;
        }
    }
    bins
}

fn merge(mut a: Bins, b: Bins) -> Bins {
    for axis in 0..3 {
        for k in 0..BINS {
            a[axis][k].0.grow(&b[axis][k].0);
            a[axis][k].1 += b[axis][k].1;
        }
    }
    a
}

/// Best (axis, last bin of the left side, SAH cost) over 16 bins on each axis, all three binned
/// in one pass. Large nodes are binned in parallel chunks (bins merge exactly: the result does
/// not depend on the chunking).
fn best_split(prims: &[Prim], cbounds: &Aabb, parent_area: f32) -> Option<(usize, usize, f32)> {
    use rayon::prelude::*;
    let extent = cbounds.hi - cbounds.lo;
    let scale = Vec3::select(extent.cmpgt(Vec3::ZERO), Vec3::splat(BINS as f32) / extent, Vec3::ZERO);
    let all = if prims.len() >= PARALLEL_BINNING {
        prims.par_chunks(PARALLEL_BINNING / 4).map(|c| bin(c, cbounds.lo, scale)).reduce(|| [[(Aabb::EMPTY, 0usize); BINS]; 3], merge)
    } else {
        bin(prims, cbounds.lo, scale)
    };
    let mut best: Option<(usize, usize, f32)> = None;
    for axis in 0..3 {
        if !(extent[axis] > 0.0) {
            continue;
        }
        let bins = &all[axis];
        // Sweep from the right to get areas and counts of every right side.
        let mut right_area = [0f32; BINS];
        let mut right_count = [0usize; BINS];
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for i in (1..BINS).rev() {
            acc.grow(&bins[i].0);
            cnt += bins[i].1;
            right_area[i] = acc.area();
            right_count[i] = cnt;
        }
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for i in 0..BINS - 1 {
            acc.grow(&bins[i].0);
            cnt += bins[i].1;
            if cnt == 0 || right_count[i + 1] == 0 {
                continue;
            }
            let cost = TRAVERSAL_COST
                + INTERSECTION_COST * (cnt as f32 * acc.area() + right_count[i + 1] as f32 * right_area[i + 1])
                    / parent_area.max(f32::MIN_POSITIVE);
            if best.is_none_or(|b| cost < b.2) {
                best = Some((axis, i, cost));
            }
        }
    }
    best
}

/// In-place partition; returns the number of elements for which `left` holds.
fn partition(prims: &mut [Prim], left: impl Fn(&Prim) -> bool) -> usize {
    let mut i = 0;
    for j in 0..prims.len() {
        if left(&prims[j]) {
            prims.swap(i, j);
            i += 1;
        }
    }
    i
}

fn flatten(node: &Node, out: &mut Vec<BvhNode>) -> usize {
    let idx = out.len();
    match node {
        Node::Leaf { bounds, first, count } => out.push(BvhNode {
            lo: bounds.lo.into(),
            left_or_first: *first as u32,
            hi: bounds.hi.into(),
            count: *count as u32,
        }),
        Node::Interior { bounds, children } => {
            out.push(BvhNode { lo: bounds.lo.into(), left_or_first: 0, hi: bounds.hi.into(), count: 0 });
            flatten(&children.0, out);
            let right = flatten(&children.1, out);
            out[idx].left_or_first = right as u32;
        }
    }
    idx
}
