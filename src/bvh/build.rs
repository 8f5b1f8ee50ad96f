//! Binned SAH build (Wald 2007): 16 bins per axis (4 for nodes of ≤ 12), all three axes binned in one pass; large
//! nodes binned and subtrees built in parallel with rayon where they are large enough to pay.

use super::{Bvh, BvhNode, INTERSECTION_COST, MAX_DEPTH, TRAVERSAL_COST};
use glam::{Vec3, Vec3A};
use std::time::Instant;

const BINS: usize = 16;
/// Small nodes use fewer bins: most nodes of a deep tree are small, and the per-node cost of
/// clearing and sweeping 3 × 16 bins, not the primitives, dominated their build.
const SMALL_BINS: usize = 4;
const SMALL_NODE: usize = 12;
const MAX_LEAF: usize = 8;
const PARALLEL_THRESHOLD: usize = 4096;
/// Nodes with at least this many primitives are binned in parallel chunks.
const PARALLEL_BINNING: usize = 1 << 16;

/// Bounds in SIMD lanes (Vec3A: 16-byte aligned, min/max in one instruction each).
#[derive(Clone, Copy)]
struct Aabb {
    lo: Vec3A,
    hi: Vec3A,
}

impl Aabb {
    const EMPTY: Aabb = Aabb { lo: Vec3A::splat(f32::INFINITY), hi: Vec3A::splat(f32::NEG_INFINITY) };
    fn grow(&mut self, o: &Aabb) {
        self.lo = self.lo.min(o.lo);
        self.hi = self.hi.max(o.hi);
    }
    fn grow_point(&mut self, p: Vec3A) {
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

/// A primitive's bounds (its centroid is their midpoint, recomputed where needed: 48 bytes
/// moved per partition step instead of 64).
struct Prim {
    bounds: Aabb,
    index: u32,
}

impl Prim {
    fn centroid(&self) -> Vec3A {
        0.5 * (self.bounds.lo + self.bounds.hi)
    }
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
            t.iter().for_each(|p| b.grow_point(Vec3A::from(*p)));
            Prim { bounds: b, index: i as u32 }
        })
        .collect();
    let mut nodes = Vec::new();
    if !prims.is_empty() {
        let (bounds, cbounds) = extent(&prims);
        let root = build_range(&mut prims, 0, 0, bounds, cbounds);
        nodes.reserve(2 * triangles.len());
        flatten(&root, &mut nodes);
    }
    let order: Vec<u32> = prims.iter().map(|p| p.index).collect();
    let tris = order.iter().map(|&i| triangles[i as usize]).collect();
    Bvh { nodes, triangles: tris, order, build_seconds: start.elapsed().as_secs_f64() }
}

/// Bounds and centroid bounds of a run of primitives (in parallel chunks when large).
fn extent(prims: &[Prim]) -> (Aabb, Aabb) {
    use rayon::prelude::*;
    let one = |c: &[Prim]| {
        let (mut b, mut cb) = (Aabb::EMPTY, Aabb::EMPTY);
        for p in c {
            b.grow(&p.bounds);
            cb.grow_point(p.centroid());
        }
        (b, cb)
    };
    if prims.len() < PARALLEL_BINNING {
        return one(prims);
    }
    prims.par_chunks(PARALLEL_BINNING / 4).map(one).reduce(
        || (Aabb::EMPTY, Aabb::EMPTY),
        |(mut a, mut ca), (b, cb)| {
            a.grow(&b);
            ca.grow(&cb);
            (a, ca)
        },
    )
}

/// `bounds` and `cbounds` (the centroids' bounds) come from the parent's partition pass, so
/// each level reads its primitives twice (binning, partition) rather than three times.
fn build_range(prims: &mut [Prim], offset: usize, depth: usize, bounds: Aabb, cbounds: Aabb) -> Node {
    let n = prims.len();
    let leaf = Node::Leaf { bounds, first: offset, count: n };
    // The GPU stack holds MAX_DEPTH entries; past that a (slow but correct) big leaf.
    if n <= 1 || depth + 2 >= MAX_DEPTH {
        return leaf;
    }
    let extent_c = cbounds.hi - cbounds.lo;
    let nbins = if n <= SMALL_NODE { SMALL_BINS } else { BINS };
    let split = if nbins == BINS { best_split::<BINS>(prims, &cbounds, bounds.area()) } else { best_split::<SMALL_BINS>(prims, &cbounds, bounds.area()) };
    let (mid, sides) = match split {
        Some((axis, bin, cost)) => {
            let leaf_cost = INTERSECTION_COST * n as f32;
            if n <= MAX_LEAF && cost >= leaf_cost {
                return leaf;
            }
            let lo = cbounds.lo[axis];
            let scale = nbins as f32 / extent_c[axis];
            // The same arithmetic as `bin`, so every primitive goes to the side it was binned on.
            partition(prims, |p| ((((p.centroid()[axis] - lo) * scale).max(0.0)) as usize).min(nbins - 1) <= bin)
        }
        None if n <= MAX_LEAF => return leaf,
        // All centroids coincide: split by count so leaves stay small.
        None => (n / 2, None),
    };
    let (mid, sides) = if mid == 0 || mid == n { (n / 2, None) } else { (mid, sides) };
    let (left, right) = prims.split_at_mut(mid);
    let ((lb, lcb), (rb, rcb)) = sides.unwrap_or_else(|| (extent(left), extent(right)));
    let (l, r) = if n >= PARALLEL_THRESHOLD {
        rayon::join(|| build_range(left, offset, depth + 1, lb, lcb), || build_range(right, offset + mid, depth + 1, rb, rcb))
    } else {
        (build_range(left, offset, depth + 1, lb, lcb), build_range(right, offset + mid, depth + 1, rb, rcb))
    };
    Node::Interior { bounds, children: Box::new((l, r)) }
}

/// Per-axis bins: bounds and counts of the primitives whose centroid falls in each bin.
type Bins<const B: usize> = [[(Aabb, usize); B]; 3];

/// Bins a run of primitives on all three axes in one pass over them.
fn bin<const B: usize>(prims: &[Prim], lo: Vec3A, scale: Vec3A) -> Bins<B> {
    let mut bins = [[(Aabb::EMPTY, 0usize); B]; 3];
    for p in prims {
        let b = ((p.centroid() - lo) * scale).max(Vec3A::ZERO);
        for axis in 0..3 {
            let k = (b[axis] as usize).min(B - 1);
            let bin = &mut bins[axis][k];
            bin.0.grow(&p.bounds);
            bin.1 += 1;
        }
    }
    bins
}

fn merge<const B: usize>(mut a: Bins<B>, b: Bins<B>) -> Bins<B> {
    for axis in 0..3 {
        for k in 0..B {
            a[axis][k].0.grow(&b[axis][k].0);
            a[axis][k].1 += b[axis][k].1;
        }
    }
    a
}

/// Best (axis, last bin of the left side, SAH cost) over B bins on each axis, all three binned
/// in one pass. Large nodes are binned in parallel chunks (bins merge exactly: the result does
/// not depend on the chunking).
fn best_split<const B: usize>(prims: &[Prim], cbounds: &Aabb, parent_area: f32) -> Option<(usize, usize, f32)> {
    use rayon::prelude::*;
    let extent = cbounds.hi - cbounds.lo;
    let scale = Vec3A::select(extent.cmpgt(Vec3A::ZERO), Vec3A::splat(B as f32) / extent, Vec3A::ZERO);
    let all = if prims.len() >= PARALLEL_BINNING {
        prims.par_chunks(PARALLEL_BINNING / 4).map(|c| bin::<B>(c, cbounds.lo, scale)).reduce(|| [[(Aabb::EMPTY, 0usize); B]; 3], merge)
    } else {
        bin::<B>(prims, cbounds.lo, scale)
    };
    let mut best: Option<(usize, usize, f32)> = None;
    for axis in 0..3 {
        if !(extent[axis] > 0.0) {
            continue;
        }
        let bins = &all[axis];
        // Sweep from the right to get areas and counts of every right side.
        let mut right_area = [0f32; B];
        let mut right_count = [0usize; B];
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for i in (1..B).rev() {
            acc.grow(&bins[i].0);
            cnt += bins[i].1;
            right_area[i] = acc.area();
            right_count[i] = cnt;
        }
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for i in 0..B - 1 {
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

/// Each side's bounds and centroid bounds, gathered by the partition pass.
type Sides = Option<((Aabb, Aabb), (Aabb, Aabb))>;

/// In-place partition; returns the number of elements for which `left` holds, and both sides'
/// bounds and centroid bounds.
fn partition(prims: &mut [Prim], left: impl Fn(&Prim) -> bool) -> (usize, Sides) {
    let (mut lb, mut lcb, mut rb, mut rcb) = (Aabb::EMPTY, Aabb::EMPTY, Aabb::EMPTY, Aabb::EMPTY);
    let mut i = 0;
    for j in 0..prims.len() {
        let c = prims[j].centroid();
        if left(&prims[j]) {
            lb.grow(&prims[j].bounds);
            lcb.grow_point(c);
            prims.swap(i, j);
            i += 1;
        } else {
            rb.grow(&prims[j].bounds);
            rcb.grow_point(c);
        }
    }
    (i, Some(((lb, lcb), (rb, rcb))))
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
