//! Binned SAH build (Wald 2007): all three axes binned in one pass (16 bins, 8 below 256
//! primitives), and a full sweep along one axis for nodes of ≤ 32; large nodes binned in
//! parallel chunks and split as rayon tasks. The binary tree is not stored: `wide` assembles the GPU's 4-wide tree from the
//! splits as they are made.
//! Built for speed on few cores: 32-byte primitive references (the index rides in the bounds'
//! fourth lane, as in Embree's PrimRef), bins indexed from the doubled centroid with one clamp
//! and one vector truncation, both sides' bounds taken from the bins (the partition gathers only
//! centroid bounds), splits of nodes of ≥ 1024 chosen from a sample, bins filled in two
//! interleaved sets (no chain of stores through one bin), pairs split without bins,
//! small subtrees split into a per-thread scratch of compact nodes and collapsed from there
//! while in cache, the large buffers on huge pages (`memory`), and the references' pages reused
//! for the wide tree: fresh memory costs as much as arithmetic. The triangles are not copied into
//! BVH order (pbrt's `orderedPrims` are handles too): `Bvh::order` says where each comes from, and
//! the GPU's vertex table, which reads each triangle's material there anyway, reads its
//! vertices there too.

use super::memory::{recycle, vec_huge};
use super::wide;
use super::{Bvh, INTERSECTION_COST, MAX_DEPTH, TRAVERSAL_COST};
use glam::{Vec3, Vec3A, Vec3Swizzles, Vec4};
use rayon::prelude::*;
use std::time::Instant;

const BINS: usize = 16;
/// Nodes of fewer than `FEW_BINS_BELOW` primitives are binned in `FEW_BINS` per axis: clearing,
/// merging and sweeping bins, not the primitives, dominated their split.
const FEW_BINS: usize = 8;
const FEW_BINS_BELOW: usize = 256;
/// Nodes up to this size are swept rather than binned (`split_sweep`): most nodes of a deep tree
/// are small, and clearing and sweeping bins, not the primitives, dominated their build.
const SWEEP_MAX: usize = 32;
const MAX_LEAF: usize = 8;
/// Nodes at least this large are split as rayon tasks before the wide tree is assembled over
/// them (`wide::assemble`); smaller subtrees are split and assembled in one flat run each.
pub(super) const PARALLEL_THRESHOLD: usize = 4096;
/// Nodes with at least this many primitives choose their split from every `SAMPLE_STRIDE`th
/// primitive (at least 256 samples for 16 bins): the plane barely moves (SAH cost on the 2 M-
/// triangle test mesh 52.56 unsampled, 52.53 sampled from 16384, 52.55 from 1024, 52.58 from
/// 512), and binning is half the work of a node's pass. The partition then gathers both sides'
/// bounds itself.
const SAMPLED: usize = 1 << 10;
const SAMPLE_STRIDE: usize = 4;
/// Nodes with at least this many primitives sample every `SPARSE_STRIDE`th (at least 4096).
const SPARSE: usize = 1 << 16;
const SPARSE_STRIDE: usize = 16;
/// Nodes with at least this many primitives are binned in parallel chunks.
const PARALLEL_BINNING: usize = 1 << 16;
/// Scene indices up to 0x6000_0000 stay normal floats (exponent field 0x20..0xDF) with this bias.
const INDEX_BIAS: u32 = 0x1000_0000;

/// Bounds in SIMD lanes (the fourth lane is ignored by every use).
#[derive(Clone, Copy)]
struct Aabb {
    lo: Vec4,
    hi: Vec4,
}

impl Aabb {
    const EMPTY: Aabb = Aabb {
        lo: Vec4::splat(f32::INFINITY),
        hi: Vec4::splat(f32::NEG_INFINITY),
    };
    #[inline(always)]
    fn grow(&mut self, o: &Aabb) {
        self.lo = self.lo.min(o.lo);
        self.hi = self.hi.max(o.hi);
    }
    #[inline(always)]
    fn grow_point(&mut self, p: Vec4) {
        self.lo = self.lo.min(p);
        self.hi = self.hi.max(p);
    }
    /// 2 (dx dy + dy dz + dz dx), summed in that order, in SIMD lanes (the swept nodes compute
    /// two per primitive).
    #[inline(always)]
    fn area(&self) -> f32 {
        let d = Vec3A::from_vec4(self.hi - self.lo);
        if d.x < 0.0 {
            0.0
        } else {
            2.0 * (d * d.yzx()).element_sum()
        }
    }
}

/// A primitive reference: its bounds, with its scene index in `bounds.lo.w` (as bits, offset by
/// `INDEX_BIAS` so that the lane holds a normal float: arithmetic on the whole vector never meets a
/// denormal, which costs x86 a microcode assist). The centroid is used doubled (`lo + hi`), which
/// bins the same as the centroid at half the scale.
#[derive(Clone, Copy)]
struct Prim {
    bounds: Aabb,
}

impl Prim {
    #[inline(always)]
    fn centroid2(&self) -> Vec4 {
        self.bounds.lo + self.bounds.hi
    }
    fn index(&self) -> u32 {
        self.bounds.lo.w.to_bits() - INDEX_BIAS
    }
}

/// Where a doubled centroid falls among `B` bins starting at `lo2` (doubled), `scale` bins per
/// doubled unit: the same arithmetic in binning and partition, so every primitive goes to the
/// side it was binned on. NaN and negative values go to bin 0, values past the end to the last.
#[derive(Clone, Copy)]
struct Binner {
    lo2: Vec4,
    scale: Vec4,
    last: Vec4,
}

impl Binner {
    fn new(cbounds: &Aabb, bins: usize) -> Binner {
        let extent2 = 2.0 * (cbounds.hi - cbounds.lo);
        let scale = Vec4::select(
            extent2.cmpgt(Vec4::ZERO),
            Vec4::splat(bins as f32) / extent2,
            Vec4::ZERO,
        );
        // The fourth lane (the index) bins nowhere.
        Binner {
            lo2: (2.0 * cbounds.lo).truncate().extend(0.0),
            scale: scale.truncate().extend(0.0),
            last: Vec4::splat((bins - 1) as f32),
        }
    }
    /// The bin's position, unclamped, on every axis.
    #[inline(always)]
    fn position(&self, p: &Prim) -> Vec4 {
        (p.centroid2() - self.lo2) * self.scale
    }
    #[inline(always)]
    fn bins(&self, p: &Prim) -> [usize; 3] {
        // max first: SSE's max returns its second operand for NaN (and f32::max the number), so
        // NaN lands in bin 0; then all three lanes truncate in one instruction.
        let k = truncate(self.position(p).max(Vec4::ZERO).min(self.last));
        [k[0] as usize, k[1] as usize, k[2] as usize]
    }
    /// The test "binned at or below `bin` on `axis`" (`bin` < the last) for the partition.
    fn plane(&self, axis: usize, bin: usize) -> Plane {
        Plane { axis, lo2: lane(&self.lo2, axis), scale: lane(&self.scale, axis), end: (bin + 1) as f32 }
    }
}

/// A split plane as a bin boundary: the same as `bins(p)[axis] <= bin`, without the clamp (NaN
/// compares false and goes left), in scalars loaded straight from the primitive.
#[derive(Clone, Copy)]
struct Plane {
    axis: usize,
    lo2: f32,
    scale: f32,
    end: f32,
}

impl Plane {
    #[inline(always)]
    fn left(&self, p: &Prim) -> bool {
        let c = lane(&p.bounds.lo, self.axis) + lane(&p.bounds.hi, self.axis);
        !((c - self.lo2) * self.scale >= self.end)
    }
}

/// One lane of a vector in memory, by a run-time index (a load, not a shuffle).
#[inline(always)]
fn lane(v: &Vec4, axis: usize) -> f32 {
    let a: &[f32; 4] = v.as_ref();
    a[axis & 3]
}

/// Truncation toward zero of values in [0, 2^31).
#[inline(always)]
fn truncate(v: Vec4) -> [i32; 4] {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: SSE2 is part of x86_64; __m128i and [i32; 4] have the same size and no invalid bits.
    unsafe {
        std::mem::transmute::<_, [i32; 4]>(std::arch::x86_64::_mm_cvttps_epi32(v.into()))
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        v.to_array().map(|x| x as i32)
    }
}

/// The references' buffer: room for the wide tree too (whole 128-byte nodes), which reuses the
/// references' pages, and for `Triangles`' 36-byte positions.
fn prim_buffer(n: usize) -> Vec<Prim> {
    vec_huge((2 * n).next_multiple_of(4))
}

/// Triangle `i`'s reference.
#[inline(always)]
fn reference(i: usize, t: &[Vec3; 3]) -> Prim {
    let p = t.map(|v| v.extend(0.0));
    let lo = p[0].min(p[1]).min(p[2]);
    let hi = p[0].max(p[1]).max(p[2]);
    Prim {
        bounds: Aabb {
            lo: lo.truncate().extend(f32::from_bits(i as u32 + INDEX_BIAS)),
            hi,
        },
    }
}

/// Triangle positions (scene order) in a buffer that `build_owned` turns into its primitive
/// references in place: on this project's virtual machines the first write to a fresh page costs
/// about as much as the build's arithmetic (up to several ms per MB), and the pages its filler
/// wrote are not faulted in again. 64 MB less fresh memory for 2 M triangles.
pub struct Triangles {
    buf: Vec<Prim>,
    len: usize,
}

impl Triangles {
    pub fn new(triangles: impl ExactSizeIterator<Item = [Vec3; 3]>) -> Triangles {
        let len = triangles.len();
        let mut buf = prim_buffer(len);
        let base = buf.as_mut_ptr().cast::<[Vec3; 3]>();
        let mut written = 0;
        for (i, t) in triangles.enumerate().take(len) {
            // SAFETY: 36 · len bytes fit the buffer's 32 · 2 · len; [Vec3; 3] needs 4-byte
            // alignment and the buffer has 16.
            unsafe { base.add(i).write(t) };
            written += 1;
        }
        assert_eq!(written, len, "Triangles::new: the iterator gave fewer triangles than its length");
        Triangles { buf, len }
    }

    pub fn as_slice(&self) -> &[[Vec3; 3]] {
        // SAFETY: `new` wrote the first `len` positions; the buffer is not otherwise used until
        // `build_owned` takes it.
        unsafe { std::slice::from_raw_parts(self.buf.as_ptr().cast::<[Vec3; 3]>(), self.len) }
    }
}

/// Builds the BVH over `triangles` (scene order): the binary SAH splits, each made once, and the
/// 4-wide GPU tree assembled from them as they are made (`wide::assemble`).
pub fn build(triangles: &[[Vec3; 3]]) -> Bvh {
    let start = Instant::now();
    check_count(triangles.len());
    let mut prims = prim_buffer(triangles.len());
    triangles.par_iter().enumerate().map(|(i, t)| reference(i, t)).collect_into_vec(&mut prims);
    finish(prims, start)
}

/// `build` over triangles whose buffer it reuses: the references are written over the
/// positions, in order (reference i, 32 bytes at 32 i, is written after position i, 36 bytes at
/// 36 i, was read, and before any later position is: one pass, not parallel), and the wide tree
/// over the references. The same tree as `build`'s.
pub fn build_owned(triangles: Triangles) -> Bvh {
    let start = Instant::now();
    let Triangles { mut buf, len } = triangles;
    check_count(len);
    let base = buf.as_mut_ptr();
    for i in 0..len {
        // SAFETY: position i lies at bytes [36 i, 36 i + 36) and reference i goes to
        // [32 i, 32 i + 32): that overlaps only positions < i, already read, and position i, read
        // before the write; both lie within the capacity.
        unsafe {
            let t = base.cast::<[Vec3; 3]>().add(i).read();
            base.add(i).write(reference(i, &t));
        }
    }
    // SAFETY: the first `len` references were written above.
    unsafe { buf.set_len(len) };
    finish(buf, start)
}

fn check_count(n: usize) {
    assert!(n < (0x6000_0000) as usize, "BVH over {n} triangles: at most 1.6 G");
}

/// The splits and the wide tree over the references `prims` (in scene order).
fn finish(mut prims: Vec<Prim>, start: Instant) -> Bvh {
    let mut order = vec_huge(prims.len());
    let (wide, stats, root_area) = if prims.is_empty() {
        (wide::WideBvh { nodes: Vec::new(), stack_need: 0, depth: 0 }, wide::Stats::default(), 0.0)
    } else {
        let (bounds, cbounds) = extent(&prims);
        let arena = wide::Arena::new(prims.len());
        let (root, stats) = wide::assemble(Node::new(&mut prims, 0, 0, bounds, cbounds), &arena);
        prims.par_iter().map(|p| p.index()).collect_into_vec(&mut order);
        // The references' pages, already faulted in, hold the wide tree.
        let wide = wide::flatten(root, &stats, recycle(prims));
        (wide, stats, bounds.area())
    };
    Bvh {
        wide,
        order,
        binary_nodes: stats.binary_nodes,
        binary_depth: stats.binary_depth,
        sah_cost: (stats.sah / root_area.max(f32::MIN_POSITIVE) as f64) as f32,
        build_seconds: start.elapsed().as_secs_f64(),
    }
}

/// A node of the binary SAH tree: its primitives (at `offset` in BVH order), depth, bounds and
/// centroid bounds, and how it splits once that is decided (`split: None` until then).
pub(super) struct Node<'p> {
    prims: &'p mut [Prim],
    offset: usize,
    depth: usize,
    bounds: Aabb,
    cbounds: Aabb,
    split: Option<Split>,
}

/// What the wide tree needs of a binary node besides its primitives.
#[derive(Clone, Copy)]
pub(super) struct Info {
    /// Where its primitives start in BVH order.
    pub offset: usize,
    pub len: usize,
    /// Its depth in the binary tree (the root's is 0).
    pub depth: usize,
    pub lo: [f32; 3],
    pub hi: [f32; 3],
    /// Its surface area, the SAH's measure.
    pub area: f32,
}

impl<'p> Node<'p> {
    fn new(prims: &'p mut [Prim], offset: usize, depth: usize, bounds: Aabb, cbounds: Aabb) -> Self {
        Node { prims, offset, depth, bounds, cbounds, split: None }
    }
    pub fn len(&self) -> usize {
        self.prims.len()
    }
    pub fn info(&self) -> Info {
        Info {
            offset: self.offset,
            len: self.prims.len(),
            depth: self.depth,
            lo: self.bounds.lo.truncate().into(),
            hi: self.bounds.hi.truncate().into(),
            area: self.bounds.area(),
        }
    }
    /// Chooses its split (partitioning its primitives), once.
    pub fn decide(&mut self) {
        if self.split.is_none() {
            let s = split(self.prims, self.depth, &self.bounds, &self.cbounds, None);
            debug_assert!(s.is_some() || self.prims.len() <= MAX_LEAF || self.depth + 2 >= MAX_DEPTH);
            self.split = Some(s);
        }
    }
    /// Whether it is a leaf, deciding only where that is in doubt: `split` makes every node of
    /// more than MAX_LEAF primitives above the depth limit interior.
    pub fn is_leaf(&mut self) -> bool {
        if self.split.is_none() && (self.prims.len() <= MAX_LEAF || self.depth + 2 >= MAX_DEPTH) {
            self.decide();
        }
        matches!(self.split, Some(None))
    }
    /// Splits the whole subtree depth-first into `out` (second-child links are indices into
    /// `out`).
    pub fn build_flat(mut self, out: &mut Vec<FlatNode>) {
        self.decide();
        let split = self.split.flatten();
        flat(self.prims, self.offset, self.depth, &self.bounds, split, out);
    }
    /// Its two children, their splits not yet decided.
    pub fn children(mut self) -> (Node<'p>, Node<'p>) {
        self.decide();
        let (mid, (lb, lcb), (rb, rcb), _) = self.split.flatten().expect("children of a leaf");
        let (l, r) = self.prims.split_at_mut(mid);
        let (o, d) = (self.offset, self.depth + 1);
        (Node::new(l, o, d, lb, lcb), Node::new(r, o + mid, d, rb, rcb))
    }
}

/// A node of a flat binary subtree, depth-first: an interior node's first child is the next
/// node, its second `left_or_first`; a leaf (`count` > 0) holds primitives `left_or_first ..+
/// count` in BVH order.
#[derive(Clone, Copy, Default)]
pub(super) struct FlatNode {
    pub lo: [f32; 3],
    pub left_or_first: u32,
    pub hi: [f32; 3],
    pub count: u32,
}

impl FlatNode {
    pub fn is_leaf(&self) -> bool {
        self.count > 0
    }
    /// Its surface area (as `Aabb::area`, the SAH's measure).
    pub fn area(&self) -> f32 {
        let d = [self.hi[0] - self.lo[0], self.hi[1] - self.lo[1], self.hi[2] - self.lo[2]];
        if d[0] < 0.0 {
            0.0
        } else {
            2.0 * (d[0] * d[1] + d[1] * d[2] + d[2] * d[0])
        }
    }
}

/// `Node::build_flat` below a node that splits as `s`: one compact node pushed per split,
/// nothing moved but the primitives.
fn flat(prims: &mut [Prim], offset: usize, depth: usize, bounds: &Aabb, s: Split, out: &mut Vec<FlatNode>) {
    let (lo, hi) = (bounds.lo.truncate().into(), bounds.hi.truncate().into());
    match s {
        None => out.push(FlatNode { lo, left_or_first: offset as u32, hi, count: prims.len() as u32 }),
        Some((mid, (lb, lcb), (rb, rcb), sorted)) => {
            let idx = out.len();
            out.push(FlatNode { lo, left_or_first: 0, hi, count: 0 });
            let (left, right) = prims.split_at_mut(mid);
            let ls = split(left, depth + 1, &lb, &lcb, sorted);
            flat(left, offset, depth + 1, &lb, ls, out);
            out[idx].left_or_first = out.len() as u32;
            let rs = split(right, depth + 1, &rb, &rcb, sorted);
            flat(right, offset + mid, depth + 1, &rb, rs, out);
        }
    }
}

/// Bounds and centroid bounds of a run of primitives (in parallel chunks when large).
fn extent(prims: &[Prim]) -> (Aabb, Aabb) {
    let one = |c: &[Prim]| {
        let (mut b, mut cb) = (Aabb::EMPTY, Aabb::EMPTY);
        for p in c {
            b.grow(&p.bounds);
            cb.grow_point(0.5 * p.centroid2());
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

/// How a node is split: (number of primitives on the left, both sides' bounds and centroid
/// bounds, the axis along which both sides' primitives are in centroid order if known), or None
/// for a leaf.
type Split = Option<(usize, (Aabb, Aabb), (Aabb, Aabb), Option<usize>)>;

/// `bounds` and `cbounds` (the centroids' bounds) come from the parent's partition pass, so
/// each level reads its primitives twice (binning, partition) rather than three times.
/// `sorted`: an axis along which the primitives are known to be in centroid order.
fn split(prims: &mut [Prim], depth: usize, bounds: &Aabb, cbounds: &Aabb, sorted: Option<usize>) -> Split {
    let n = prims.len();
    // The GPU stack holds MAX_DEPTH entries; past that a (slow but correct) big leaf.
    if n <= 1 || depth + 2 >= MAX_DEPTH {
        return None;
    }
    if n == 2 {
        return split_pair(prims, bounds, cbounds);
    }
    if n <= SWEEP_MAX {
        return split_sweep(prims, bounds, cbounds, sorted);
    }
    let parted = if n >= SAMPLED {
        let binner = Binner::new(cbounds, BINS);
        let stride = if n >= SPARSE { SPARSE_STRIDE } else { SAMPLE_STRIDE };
        best_split::<BINS>(prims, stride, &binner, cbounds, bounds.area()).and_then(|b| {
            let (mid, l, r) = partition_with::<true>(prims, &binner, b.axis, b.bin);
            (mid != 0 && mid != n).then_some((mid, l, r, None))
        })
    } else if n < FEW_BINS_BELOW {
        binned::<FEW_BINS>(prims, bounds, cbounds)?
    } else {
        binned::<BINS>(prims, bounds, cbounds)?
    };
    // All centroids coincide (or one side came out empty): split by count so leaves stay small.
    Some(parted.unwrap_or_else(|| {
        let (l, r) = prims.split_at(n / 2);
        (n / 2, extent(l), extent(r), None)
    }))
}

/// A node split from all its primitives binned in `B` bins per axis: `None` for a leaf,
/// `Some(None)` where binning finds no split.
fn binned<const B: usize>(prims: &mut [Prim], bounds: &Aabb, cbounds: &Aabb) -> Option<Split> {
    let n = prims.len();
    let binner = Binner::new(cbounds, B);
    match best_split::<B>(prims, 1, &binner, cbounds, bounds.area()) {
        Some(b) => {
            if n <= MAX_LEAF && b.cost >= INTERSECTION_COST * n as f32 {
                return None;
            }
            let (mid, lcb, rcb) = partition(prims, &binner, b.axis, b.bin);
            Some((mid != 0 && mid != n).then_some((mid, (b.left, lcb), (b.right, rcb), None)))
        }
        None if n <= MAX_LEAF => None,
        None => Some(None),
    }
}

/// Small nodes: the full sweep SAH (MacDonald & Booth 1990) along the centroids' longest axis, as
/// pbrt bins only that axis. An insertion sort by centroid (neighbours arrive nearly sorted),
/// then every split position is evaluated exactly; the sorted order is the partition. Against
/// binning all three axes: SAH cost +1 % on the 2 M-triangle test mesh, and a quarter less time.
fn split_sweep(prims: &mut [Prim], bounds: &Aabb, cbounds: &Aabb, sorted: Option<usize>) -> Split {
    let n = prims.len();
    let e = cbounds.hi - cbounds.lo;
    let axis = if e.x >= e.y && e.x >= e.z {
        0
    } else if e.y >= e.z {
        1
    } else {
        2
    };
    // A child of a node swept on the same axis arrives sorted (ties in their order): nothing
    // to sort. Otherwise sorted as (order-preserving key bits, index) pairs in one u64 each,
    // then the primitives gathered once: moving 32-byte primitives in the insertion sort cost
    // more than the sweep. NaN keys sort to one end (where does not matter, only that it is
    // fixed).
    if sorted != Some(axis) {
        sort_by_centroid(prims, axis);
    }
    let mut right_area = [0f32; SWEEP_MAX];
    let mut acc = Aabb::EMPTY;
    for i in (1..n).rev() {
        acc.grow(&prims[i].bounds);
        right_area[i] = acc.area();
    }
    let inv_area = 1.0 / bounds.area().max(f32::MIN_POSITIVE);
    let (mut acc, mut best) = (Aabb::EMPTY, (f32::INFINITY, n / 2));
    for i in 1..n {
        acc.grow(&prims[i - 1].bounds);
        let cost = TRAVERSAL_COST
            + INTERSECTION_COST * (i as f32 * acc.area() + (n - i) as f32 * right_area[i]) * inv_area;
        if cost < best.0 {
            best = (cost, i);
        }
    }
    // A NaN cost never wins; then halves by count (or a leaf, if small enough).
    if n <= MAX_LEAF && !(best.0 < INTERSECTION_COST * n as f32) {
        return None;
    }
    let (l, r) = prims.split_at(best.1);
    Some((best.1, extent(l), extent(r), Some(axis)))
}

/// The primitives in the order of their centroids on `axis` (ties in their current order).
fn sort_by_centroid(prims: &mut [Prim], axis: usize) {
    let n = prims.len();
    let mut keys = [0u64; SWEEP_MAX];
    for (i, (k, p)) in keys.iter_mut().zip(prims.iter()).enumerate() {
        // Loaded as scalars (as `Plane::left`): the same sum as the vector's lane.
        let b = (lane(&p.bounds.lo, axis) + lane(&p.bounds.hi, axis)).to_bits();
        let ordered = if b >> 31 == 1 { !b } else { b | 0x8000_0000 };
        *k = (ordered as u64) << 32 | i as u64;
    }
    let keys = &mut keys[..n];
    let mut moved = false;
    for i in 1..n {
        let key = keys[i];
        let mut j = i;
        while j > 0 && keys[j - 1] > key {
            keys[j] = keys[j - 1];
            j -= 1;
        }
        moved |= j != i;
        keys[j] = key;
    }
    if moved {
        let mut sorted = [std::mem::MaybeUninit::<Prim>::uninit(); SWEEP_MAX];
        for (s, &k) in sorted.iter_mut().zip(keys.iter()) {
            s.write(prims[k as u32 as usize]);
        }
        // An element-wise copy: `copy_from_slice` of a run this short is a call into memcpy.
        for (p, s) in prims.iter_mut().zip(sorted.iter()) {
            // SAFETY: the first n entries were written above, and prims has n.
            *p = unsafe { s.assume_init() };
        }
    }
}

/// A pair splits only one way: the split binning would find (on the first axis where the
/// centroids differ, the lower one left), or a leaf where that costs more or they coincide,
/// without clearing and sweeping bins. Most calls are pairs (a tree over n triangles has about
/// n/2 of them).
fn split_pair(prims: &mut [Prim], bounds: &Aabb, cbounds: &Aabb) -> Split {
    let extent = cbounds.hi - cbounds.lo;
    let axis = (0..3).find(|&a| extent[a] > 0.0)?;
    let cost = TRAVERSAL_COST
        + INTERSECTION_COST * (prims[0].bounds.area() + prims[1].bounds.area())
            / bounds.area().max(f32::MIN_POSITIVE);
    if cost >= INTERSECTION_COST * 2.0 {
        return None;
    }
    if prims[0].centroid2()[axis] > prims[1].centroid2()[axis] {
        prims.swap(0, 1);
    }
    let side = |p: &Prim| {
        let c = 0.5 * p.centroid2();
        (p.bounds, Aabb { lo: c, hi: c })
    };
    Some((1, side(&prims[0]), side(&prims[1]), None))
}

/// Per-axis bins: bounds and counts of the primitives whose centroid falls in each bin.
struct Bins<const B: usize> {
    bounds: [[Aabb; B]; 3],
    count: [[u32; B]; 3],
}

impl<const B: usize> Bins<B> {
    fn new() -> Self {
        Bins {
            bounds: [[Aabb::EMPTY; B]; 3],
            count: [[0; B]; 3],
        }
    }
    #[inline(always)]
    fn add(&mut self, p: &Prim, binner: &Binner) {
        let k = binner.bins(p);
        for axis in 0..3 {
            self.bounds[axis][k[axis]].grow(&p.bounds);
            self.count[axis][k[axis]] += 1;
        }
    }
    /// Bins every `stride`th primitive of a run on all three axes in one pass over them, the
    /// even ones and the odd ones into two sets merged at the end (so that runs of neighbours in one bin do not chain
    /// each bin's update on the store before it).
    fn fill(mut self, prims: &[Prim], stride: usize, binner: &Binner) -> Self {
        let mut odd = Bins::new();
        let mut pairs = prims.chunks_exact(2 * stride);
        for pair in &mut pairs {
            self.add(&pair[0], binner);
            odd.add(&pair[stride], binner);
        }
        pairs.remainder().iter().step_by(stride).for_each(|p| self.add(p, binner));
        self.merge(odd)
    }
    fn merge(mut self, b: Self) -> Self {
        for axis in 0..3 {
            for k in 0..B {
                self.bounds[axis][k].grow(&b.bounds[axis][k]);
                self.count[axis][k] += b.count[axis][k];
            }
        }
        self
    }
}

/// The cheapest split over the bins: its axis, the last bin of its left side, its SAH cost and
/// both sides' bounds (the unions of their bins: exactly the unions of their primitives).
struct BestSplit {
    axis: usize,
    bin: usize,
    cost: f32,
    left: Aabb,
    right: Aabb,
}

/// The best split over B bins on each axis, all three binned in one pass, from every `stride`th
/// primitive (with a stride, the side bounds cover only the sample). Large nodes are binned in
/// parallel chunks (multiples of the stride; bins merge exactly: the result does not depend on
/// the chunking).
fn best_split<const B: usize>(
    prims: &[Prim],
    stride: usize,
    binner: &Binner,
    cbounds: &Aabb,
    parent_area: f32,
) -> Option<BestSplit> {
    let all = if prims.len() >= PARALLEL_BINNING {
        prims
            .par_chunks(PARALLEL_BINNING / 4)
            .map(|c| Bins::<B>::new().fill(c, stride, binner))
            .reduce(Bins::new, Bins::merge)
    } else {
        Bins::<B>::new().fill(prims, stride, binner)
    };
    let extent = cbounds.hi - cbounds.lo;
    let mut best: Option<(usize, usize, f32)> = None;
    for axis in 0..3 {
        if !(extent[axis] > 0.0) {
            continue;
        }
        if let Some((bin, cost)) = sweep_bins(&all.bounds[axis], &all.count[axis], parent_area) {
            if best.is_none_or(|b| cost < b.2) {
                best = Some((axis, bin, cost));
            }
        }
    }
    let (axis, bin, cost) = best?;
    Some(best_of(&all.bounds[axis], axis, bin, cost))
}

/// The cheapest split between bins of one axis: the last bin of its left side and its SAH cost
/// (None where all primitives share one bin).
fn sweep_bins<const B: usize>(bins: &[Aabb; B], counts: &[u32; B], parent_area: f32) -> Option<(usize, f32)> {
    // Sweep from the right to get areas and counts of every right side.
    let mut right_area = [0f32; B];
    let mut right_count = [0u32; B];
    let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
    for i in (1..B).rev() {
        acc.grow(&bins[i]);
        cnt += counts[i];
        right_area[i] = acc.area();
        right_count[i] = cnt;
    }
    let mut best: Option<(usize, f32)> = None;
    let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
    for i in 0..B - 1 {
        acc.grow(&bins[i]);
        cnt += counts[i];
        if cnt == 0 || right_count[i + 1] == 0 {
            continue;
        }
        let cost = TRAVERSAL_COST
            + INTERSECTION_COST
                * (cnt as f32 * acc.area() + right_count[i + 1] as f32 * right_area[i + 1])
                / parent_area.max(f32::MIN_POSITIVE);
        if best.is_none_or(|b| cost < b.1) {
            best = Some((i, cost));
        }
    }
    best
}

/// The split after `bin` on `axis`, with both sides' bounds the unions of their bins (exactly
/// the unions of their primitives).
fn best_of(bins: &[Aabb], axis: usize, bin: usize, cost: f32) -> BestSplit {
    let union = |bins: &[Aabb]| bins.iter().fold(Aabb::EMPTY, |mut a, b| {
        a.grow(b);
        a
    });
    BestSplit { axis, bin, cost, left: union(&bins[..=bin]), right: union(&bins[bin + 1..]) }
}

/// Two-sided in-place partition (Hoare): primitives binned at or below `bin` on `axis` go left.
/// Returns the left count and both sides' centroid bounds.
fn partition(prims: &mut [Prim], binner: &Binner, axis: usize, bin: usize) -> (usize, Aabb, Aabb) {
    let (mid, (_, lcb), (_, rcb)) = partition_with::<false>(prims, binner, axis, bin);
    (mid, lcb, rcb)
}

/// The partition, gathering both sides' bounds too when `BOUNDS` (for splits chosen from a
/// sample, whose bins do not hold every primitive).
fn partition_with<const BOUNDS: bool>(
    prims: &mut [Prim],
    binner: &Binner,
    axis: usize,
    bin: usize,
) -> (usize, (Aabb, Aabb), (Aabb, Aabb)) {
    let plane = binner.plane(axis, bin);
    let left = |p: &Prim| plane.left(p);
    let (mut lb, mut lcb, mut rb, mut rcb) = (Aabb::EMPTY, Aabb::EMPTY, Aabb::EMPTY, Aabb::EMPTY);
    let add = |b: &mut Aabb, cb: &mut Aabb, p: &Prim| {
        if BOUNDS {
            b.grow(&p.bounds);
        }
        cb.grow_point(p.centroid2());
    };
    let (mut i, mut j) = (0, prims.len());
    loop {
        while i < j && left(&prims[i]) {
            add(&mut lb, &mut lcb, &prims[i]);
            i += 1;
        }
        while i < j && !left(&prims[j - 1]) {
            add(&mut rb, &mut rcb, &prims[j - 1]);
            j -= 1;
        }
        if i >= j {
            break;
        }
        prims.swap(i, j - 1);
        add(&mut lb, &mut lcb, &prims[i]);
        add(&mut rb, &mut rcb, &prims[j - 1]);
        i += 1;
        j -= 1;
    }
    let half = |b: Aabb| Aabb {
        lo: 0.5 * b.lo,
        hi: 0.5 * b.hi,
    };
    (i, (lb, half(lcb)), (rb, half(rcb)))
}
