//! The GPU's BVH: the binary SAH tree collapsed into a 4-wide one whose nodes hold their
//! children's boxes (Aila & Laine 2009's one-fetch-per-visit layout, widened as in Wald et al.
//! 2008's QBVH and Ylitie et al. 2017's wide BVHs, without their quantisation). One visit tests
//! four boxes with vec4 arithmetic, and the tree is about half as deep as the binary one, so a
//! ray visits about half as many nodes: both matter on a GPU (fewer dependent fetches) and on a
//! CPU adapter (lavapipe runs each invocation as one SIMD lane: a loop lasts as long as its
//! slowest lane).
//!
//! The collapse runs inside the build, as Embree builds its wide BVHs directly: the top of the
//! binary tree (nodes of ≥ `PARALLEL_THRESHOLD` primitives) is split in parallel and collapsed
//! from a small tree of its nodes; each subtree below is split into a per-thread scratch of
//! compact nodes and collapsed from there while still in cache. Collapsing afterwards took two
//! more walks over all 4 M binary nodes of a 2 M-triangle build, mostly out of cache, a sixth of
//! its time (docs/performance.md, session 12). No binary tree is kept; what the host reports of
//! it (SAH cost, depth, node count) is summed on the way.

use super::build::{FlatNode, Info, Node, PARALLEL_THRESHOLD};
use super::memory::vec_huge;
use super::{INTERSECTION_COST, TRAVERSAL_COST};
use bytemuck::{Pod, Zeroable};
use rayon::prelude::*;
use std::cell::RefCell;
use std::mem::MaybeUninit;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `count` of a child slot that holds nothing (its box is never tested as hit).
pub const EMPTY_SLOT: u32 = u32::MAX;
/// The GPU traversal stack holds this many node indices (shaders/bvh.wgsl `STACK_SIZE`).
pub const STACK_SIZE: u32 = 64;
/// Of those, the top entries kept in registers (shaders/bvh.wgsl `STACK_REGS`): a tree that
/// never needs more has its pipelines built without the spill code (`STACK_SPILL`).
pub const STACK_REGS: u32 = 8;
/// Trees at least this deep are traversed in while-while rounds (shaders/bvh.wgsl
/// `WHILE_WHILE`): on the 14 scenes, depths 7–9 gained 4–17 % with them and depths 2–4 lost up
/// to 8 % (docs/performance.md, session 25).
pub const WHILE_WHILE_DEPTH: u32 = 5;

/// Whether a tree of this depth is traversed in while-while rounds (`WHILE_WHILE_DEPTH`).
pub fn while_while(depth: u32) -> bool {
    depth >= WHILE_WHILE_DEPTH
}

/// The traversal a tree of this depth gets, as `duality info` and `bench` name it.
pub fn traversal_kind(depth: u32) -> &'static str {
    if while_while(depth) { "while-while rounds" } else { "one visit at a time" }
}

/// Four child boxes, SoA by axis; child k is interior node `child[k]` when `count[k]` is 0, a leaf
/// of triangles `child[k] ..+ count[k]` otherwise, or nothing when `count[k]` is `EMPTY_SLOT`.
/// Shared with WGSL `Bvh4Node` (shaders/types.wgsl).
/// Aligned as the build's primitive references, whose buffer the tree reuses.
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

/// Bits of a GPU node's link word (`Bvh4Node::gpu`) that hold the slot's code: 0 for an interior
/// child, the triangle count of a leaf (1 ..= `GPU_MAX_LEAF`), or `GPU_EMPTY`.
pub const GPU_CODE_BITS: u32 = 4;
pub const GPU_EMPTY: u32 = (1 << GPU_CODE_BITS) - 1;
/// The largest leaf the GPU's node names (the builder makes none past MAX_LEAF = 8 above its
/// depth limit).
pub const GPU_MAX_LEAF: u32 = GPU_EMPTY - 1;
/// Child and triangle indices the link word holds.
pub const GPU_MAX_INDEX: u32 = (1 << (32 - GPU_CODE_BITS)) - 1;

impl Bvh4Node {
    /// The node as the GPU reads it (shaders/bindings_scene.wgsl `load_node`): the boxes, then
    /// one link word per slot, child index << GPU_CODE_BITS | code, in `child`; `count` is
    /// never read there (seven texels loaded of the eight, not eight: lavapipe gathers each
    /// texel lane by lane). Fails for an index or a leaf past what the word holds.
    pub fn gpu(&self) -> Result<Bvh4Node, String> {
        let mut g = *self;
        for k in 0..4 {
            let code = match self.count[k] {
                EMPTY_SLOT => GPU_EMPTY,
                c if c > GPU_MAX_LEAF => return Err(format!("a BVH leaf of {c} triangles, over the {GPU_MAX_LEAF} a GPU node names (the builder's depth limit was reached)")),
                c => c,
            };
            let child = if code == GPU_EMPTY { 0 } else { self.child[k] };
            if child > GPU_MAX_INDEX {
                return Err(format!("BVH index {child}, over the {GPU_MAX_INDEX} a GPU node names"));
            }
            g.child[k] = child << GPU_CODE_BITS | code;
            g.count[k] = 0;
        }
        Ok(g)
    }
}

pub struct WideBvh {
    pub nodes: Vec<Bvh4Node>,
    /// Stack entries the GPU traversal needs at most on this tree (≤ `STACK_SIZE` or refused).
    pub stack_need: u32,
    pub depth: u32,
}

/// What the assembly of a wide subtree learns of it and of the binary nodes it holds.
#[derive(Clone, Copy, Default)]
pub(super) struct Stats {
    /// Σ cost × surface area over the binary nodes (the SAH cost times the root's area).
    pub sah: f64,
    pub binary_nodes: usize,
    /// Levels of the binary tree (a lone leaf is 1).
    pub binary_depth: usize,
    /// Wide nodes.
    pub nodes: usize,
    /// Stack entries a traversal of the subtree needs (`WideBvh::stack_need`).
    pub stack_need: u32,
    pub depth: u32,
}

impl Stats {
    fn binary(&mut self, n: &Info, cost: f32) {
        self.sah += (cost * n.area) as f64;
        self.binary_nodes += 1;
        self.binary_depth = self.binary_depth.max(n.depth + 1);
    }

    /// A wide node's, from its own binary nodes' (`self`) and its interior children's subtrees'
    /// in slot order. Popped from an empty stack, a node pushes its m interior children; each is
    /// then popped with at most m − 1 siblings still below it: need = max(m, m − 1 + max need).
    fn with_children(mut self, children: impl Iterator<Item = Stats>) -> Stats {
        let (mut m, mut need, mut depth) = (0u32, 0u32, 0u32);
        self.nodes = 1;
        for c in children {
            self.sah += c.sah;
            self.binary_nodes += c.binary_nodes;
            self.binary_depth = self.binary_depth.max(c.binary_depth);
            self.nodes += c.nodes;
            need = need.max(c.stack_need);
            depth = depth.max(c.depth);
            m += 1;
        }
        self.stack_need = if m == 0 { 0 } else { m.max(m - 1 + need) };
        self.depth = 1 + depth;
        self
    }
}

/// A binary tree as the collapse reads it, its nodes named by `K`.
trait Binary {
    type K: Copy;
    fn is_leaf(&mut self, k: Self::K) -> bool;
    fn info(&self, k: Self::K) -> Info;
    /// The measure by which the collapse opens children: their surface area (halved; same
    /// order).
    fn half_area(&self, k: Self::K) -> f32 {
        let n = self.info(k);
        half_area(n.lo, n.hi)
    }
    /// An interior node's two children.
    fn open(&mut self, k: Self::K) -> (Self::K, Self::K);
}

fn half_area(lo: [f32; 3], hi: [f32; 3]) -> f32 {
    let d = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
}

/// The binary nodes that become the children of the wide node headed by `head`, in slot order:
/// the head's two children; while fewer than four, the interior child of largest area (the last
/// of equals) is replaced by its two children (the SAH's choice: the child most likely to be
/// entered is opened). A leaf head (a one-leaf tree) is its own only child. Writes the node's
/// boxes and leaf runs (interior slots get count 0, their child index once it is known) and
/// counts the head, the opened nodes and the leaves in `stats`.
fn collapse<T: Binary>(t: &mut T, head: T::K, stats: &mut Stats) -> (Bvh4Node, [T::K; 4], usize) {
    let mut kids = [head; 4];
    let mut m = 1;
    if !t.is_leaf(head) {
        stats.binary(&t.info(head), TRAVERSAL_COST);
        (kids[0], kids[1]) = t.open(head);
        m = 2;
    }
    while m < 4 {
        let mut open: Option<(usize, f32)> = None;
        for (i, &k) in kids[..m].iter().enumerate() {
            if !t.is_leaf(k) {
                let a = t.half_area(k);
                if open.is_none_or(|(_, o)| a >= o) {
                    open = Some((i, a));
                }
            }
        }
        let Some((i, _)) = open else { break };
        let k = kids[i];
        stats.binary(&t.info(k), TRAVERSAL_COST);
        // The slot order is part of the layout: the last slot moves into the opened one.
        kids[i] = kids[m - 1];
        (kids[m - 1], kids[m]) = t.open(k);
        m += 1;
    }
    let mut node = Bvh4Node { count: [EMPTY_SLOT; 4], ..Default::default() };
    for (slot, &k) in kids[..m].iter().enumerate() {
        let n = t.info(k);
        (node.lo_x[slot], node.lo_y[slot], node.lo_z[slot]) = (n.lo[0], n.lo[1], n.lo[2]);
        (node.hi_x[slot], node.hi_y[slot], node.hi_z[slot]) = (n.hi[0], n.hi[1], n.hi[2]);
        if t.is_leaf(k) {
            stats.binary(&n, INTERSECTION_COST * n.len as f32);
            node.child[slot] = n.offset as u32;
            node.count[slot] = n.len as u32;
        } else {
            node.count[slot] = 0;
        }
    }
    (node, kids, m)
}

/// The top of the binary tree: every node of at least `PARALLEL_THRESHOLD` primitives and its
/// children, split in parallel (rayon tasks, as a binary build) before any wide node is made;
/// the wide nodes' choices then wait on no split up there.
enum Upper<'p> {
    Inner(Info, Box<(Upper<'p>, Upper<'p>)>),
    /// A node of fewer primitives (or a leaf), its own split decided.
    Below(Node<'p>),
}

fn grow(mut node: Node) -> Upper {
    node.decide();
    if node.len() < PARALLEL_THRESHOLD || node.is_leaf() {
        return Upper::Below(node);
    }
    let info = node.info();
    let (l, r) = node.children();
    let children = rayon::join(|| grow(l), || grow(r));
    Upper::Inner(info, Box::new(children))
}

/// The top's nodes that one wide node is collapsed from, by index; opening a node below the top
/// splits its children's primitives as it goes.
struct Top<'p>(Vec<Option<Upper<'p>>>);

impl<'p> Top<'p> {
    fn get(&self, k: usize) -> &Upper<'p> {
        self.0[k].as_ref().expect("a node of the top is opened once")
    }
    fn take(&mut self, k: usize) -> Upper<'p> {
        self.0[k].take().expect("a node of the top is opened once")
    }
}

impl Binary for Top<'_> {
    type K = usize;
    fn is_leaf(&mut self, k: usize) -> bool {
        match self.0[k].as_mut().expect("a node of the top is opened once") {
            Upper::Inner(..) => false,
            Upper::Below(n) => n.is_leaf(),
        }
    }
    fn info(&self, k: usize) -> Info {
        match self.get(k) {
            Upper::Inner(info, _) => *info,
            Upper::Below(n) => n.info(),
        }
    }
    fn open(&mut self, k: usize) -> (usize, usize) {
        let (l, r) = match self.take(k) {
            Upper::Inner(_, children) => *children,
            Upper::Below(n) => {
                let (l, r) = n.children();
                (Upper::Below(l), Upper::Below(r))
            }
        };
        self.0.push(Some(l));
        self.0.push(Some(r));
        (self.0.len() - 2, self.0.len() - 1)
    }
}

/// A flat binary subtree (`Node::build_flat`) as the collapse reads it: nodes by index, with
/// their depth.
struct Flat<'a>(&'a [FlatNode]);

impl Binary for Flat<'_> {
    type K = (u32, u32);
    fn is_leaf(&mut self, (k, _): (u32, u32)) -> bool {
        self.0[k as usize].is_leaf()
    }
    fn info(&self, (k, depth): (u32, u32)) -> Info {
        let n = &self.0[k as usize];
        Info { offset: n.left_or_first as usize, len: n.count as usize, depth: depth as usize, lo: n.lo, hi: n.hi, area: n.area() }
    }
    fn half_area(&self, (k, _): (u32, u32)) -> f32 {
        half_area(self.0[k as usize].lo, self.0[k as usize].hi)
    }
    fn open(&mut self, (k, depth): (u32, u32)) -> ((u32, u32), (u32, u32)) {
        ((k + 1, depth + 1), (self.0[k as usize].left_or_first, depth + 1))
    }
}

/// Collapses the flat subtree from node `k` (a head) depth-first into `out` (child links are
/// indices into `out`, rebased by `write`). It was just built, so it is read from cache.
fn collapse_flat(bin: &mut Flat, k: (u32, u32), out: &mut Vec<Bvh4Node>) -> Stats {
    let mut stats = Stats::default();
    let (node, kids, m) = collapse(bin, k, &mut stats);
    let idx = out.len();
    out.push(node);
    let mut below = [Stats::default(); 4];
    let mut c = 0;
    for (slot, &k) in kids[..m].iter().enumerate() {
        if !bin.is_leaf(k) {
            out[idx].child[slot] = out.len() as u32;
            below[c] = collapse_flat(bin, k, out);
            c += 1;
        }
    }
    stats.with_children(below[..c].iter().copied())
}

/// The wide tree in pieces: the top's nodes, each with its interior children (in slot order) as
/// parts, and below them subtrees in their own runs of the arena (child links relative to the
/// run's start), at first by their index among the heads below the top.
pub(super) enum Part<'a> {
    Flat(&'a [Bvh4Node]),
    Head(usize),
    Wide { node: Bvh4Node, size: usize, own: Stats, children: Vec<Part<'a>> },
}

impl Part<'_> {
    fn size(&self) -> usize {
        match self {
            Part::Flat(nodes) => nodes.len(),
            Part::Wide { size, .. } => *size,
            Part::Head(_) => unreachable!("heads are resolved before sizes are asked"),
        }
    }
}

/// Where the subtrees below the top keep their nodes until `flatten`. Each is assembled in a
/// per-thread scratch vector (warm in cache, reused) and then claims an exact run of one buffer,
/// in completion order (`flatten` restores depth-first order, so the tree does not depend on
/// it).
pub(super) struct Arena {
    /// Only its capacity is used: the runs are written through `base`.
    _buf: Vec<Bvh4Node>,
    base: *mut Bvh4Node,
    capacity: usize,
    used: AtomicUsize,
}

// SAFETY: threads write only the disjoint runs that `claim` hands out, through `base`; the vector
// itself is never touched while the arena lives.
unsafe impl Sync for Arena {}

impl Arena {
    /// Room for every wide node of a tree over `n` primitives (each is headed by an interior
    /// binary node, at most n − 1, or is a one-leaf tree's only node).
    pub fn new(n: usize) -> Arena {
        let mut buf: Vec<Bvh4Node> = vec_huge(n.max(1));
        let base = buf.as_mut_ptr();
        let capacity = buf.capacity();
        Arena { _buf: buf, base, capacity, used: AtomicUsize::new(0) }
    }

    fn claim(&self, nodes: &[Bvh4Node]) -> &[Bvh4Node] {
        let start = self.used.fetch_add(nodes.len(), Ordering::Relaxed);
        assert!(start + nodes.len() <= self.capacity, "BVH arena overflow");
        // SAFETY: [start, start + len) lies in the buffer's capacity and no other claim overlaps
        // it; the run is fully written before the shared slice is made.
        unsafe {
            let run = self.base.add(start);
            std::ptr::copy_nonoverlapping(nodes.as_ptr(), run, nodes.len());
            std::slice::from_raw_parts(run, nodes.len())
        }
    }
}

thread_local! {
    static SCRATCH: RefCell<(Vec<FlatNode>, Vec<Bvh4Node>)> = const { RefCell::new((Vec::new(), Vec::new())) };
}

/// The wide tree over `root`, in three steps: the top of the binary tree split in parallel
/// (`grow`); its wide nodes assembled, collecting the heads of the subtrees below; those
/// subtrees split and assembled as parallel tasks, each in one flat run of `arena`.
pub(super) fn assemble<'a>(root: Node, arena: &'a Arena) -> (Part<'a>, Stats) {
    let mut heads = Vec::new();
    let top = assemble_top(grow(root), &mut heads);
    let flats: Vec<(&[Bvh4Node], Stats)> = heads
        .into_par_iter()
        .map(|head| {
            SCRATCH.with(|scratch| {
                let (bin, out) = &mut *scratch.borrow_mut();
                bin.clear();
                out.clear();
                let depth = head.info().depth as u32;
                head.build_flat(bin);
                let stats = collapse_flat(&mut Flat(bin), (0, depth), out);
                (arena.claim(out), stats)
            })
        })
        .collect();
    resolve(top, &flats)
}

fn assemble_top<'p>(head: Upper<'p>, heads: &mut Vec<Node<'p>>) -> Part<'static> {
    let head = match head {
        Upper::Below(n) => {
            heads.push(n);
            return Part::Head(heads.len() - 1);
        }
        inner => inner,
    };
    let mut own = Stats::default();
    let mut top = Top(vec![Some(head)]);
    let (node, kids, m) = collapse(&mut top, 0, &mut own);
    let mut children = Vec::with_capacity(4);
    for &k in &kids[..m] {
        if !top.is_leaf(k) {
            children.push(assemble_top(top.take(k), heads));
        }
    }
    Part::Wide { node, size: 0, own, children }
}

/// The top's parts with the assembled subtrees in place of their heads, and the statistics of
/// the whole.
fn resolve<'a>(part: Part<'static>, flats: &[(&'a [Bvh4Node], Stats)]) -> (Part<'a>, Stats) {
    match part {
        Part::Head(i) => (Part::Flat(flats[i].0), flats[i].1),
        Part::Wide { node, own, children, .. } => {
            let below: Vec<(Part, Stats)> = children.into_iter().map(|c| resolve(c, flats)).collect();
            let stats = own.with_children(below.iter().map(|(_, s)| *s));
            let children = below.into_iter().map(|(p, _)| p).collect();
            (Part::Wide { node, size: stats.nodes, own, children }, stats)
        }
        Part::Flat(_) => unreachable!("the top holds no flat runs yet"),
    }
}

/// The wide tree, depth-first, in `buf` (empty) where it has the room.
pub(super) fn flatten(root: Part, stats: &Stats, buf: Vec<Bvh4Node>) -> WideBvh {
    let total = stats.nodes;
    let mut nodes = if buf.capacity() >= total { buf } else { vec_huge(total) };
    write(root, &mut nodes.spare_capacity_mut()[..total], 0);
    // SAFETY: write filled all `total` slots (each part fills exactly its size).
    unsafe { nodes.set_len(total) };
    WideBvh { nodes, stack_need: stats.stack_need, depth: stats.depth }
}

/// Copies the parts out depth-first into `out` (exactly `part.size()` slots; `base` is the index
/// of `out[0]`), rebasing each flat run's interior links: parts in parallel, as they were built.
fn write(part: Part, out: &mut [MaybeUninit<Bvh4Node>], base: u32) {
    match part {
        Part::Flat(nodes) => {
            for (o, &n) in out.iter_mut().zip(nodes) {
                let mut n = n;
                for k in 0..4 {
                    if n.count[k] == 0 {
                        n.child[k] += base;
                    }
                }
                o.write(n);
            }
        }
        Part::Wide { mut node, children, .. } => {
            let (first, mut rest) = out.split_first_mut().expect("a wide part has a node");
            let mut jobs = Vec::with_capacity(children.len());
            let mut children = children.into_iter();
            let mut next = base + 1;
            for k in 0..4 {
                if node.count[k] == 0 {
                    let c = children.next().expect("a part for every interior slot");
                    let (mine, others) = std::mem::take(&mut rest).split_at_mut(c.size());
                    rest = others;
                    node.child[k] = next;
                    next += c.size() as u32;
                    jobs.push((c, mine, node.child[k]));
                }
            }
            first.write(node);
            jobs.into_par_iter().for_each(|(c, mine, at)| write(c, mine, at));
        }
        Part::Head(_) => unreachable!("heads are resolved before the tree is written"),
    }
}
