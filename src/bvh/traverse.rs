//! CPU traversal: the reference the GPU's `intersect` stage is tested against.

use super::wide::EMPTY_SLOT;
use super::{triangle, Bvh};
use glam::Vec3;

#[derive(Clone, Copy, Debug)]
pub struct Ray {
    pub o: Vec3,
    pub d: Vec3,
    pub t_max: f32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f32,
    /// Index in BVH order (see `Bvh::order`).
    pub tri: u32,
    pub b1: f32,
    pub b2: f32,
}

/// 1/d with ±f32::MAX for zero components (the twin of `safe_inverse` in bvh.wgsl): no 0·∞ NaN.
pub fn safe_inverse(d: Vec3) -> Vec3 {
    Vec3::select(d.cmpeq(Vec3::ZERO), Vec3::splat(f32::MAX).copysign(d), Vec3::ONE / d)
}

/// Slab test, t_max widened by 1 + 2γ(3) as in pbrt-v4 so rounding never culls a box that is hit.
pub fn intersect_box(lo: Vec3, hi: Vec3, o: Vec3, inv_d: Vec3, t_max: f32) -> Option<f32> {
    let t0 = (lo - o) * inv_d;
    let t1 = (hi - o) * inv_d;
    let tnear = t0.min(t1);
    let tfar = t0.max(t1) * (1.0 + 2.0 * triangle::gamma(3.0));
    let enter = tnear.x.max(tnear.y).max(tnear.z).max(0.0);
    let exit = tfar.x.min(tfar.y).min(tfar.z).min(t_max);
    (enter <= exit).then_some(enter)
}

impl Bvh {
    /// The closest hit through the 4-wide tree the GPU traverses (shaders/bvh.wgsl `trace`): a
    /// node's leaf children first, then its interior children in reach, nearest first.
    /// `triangles` are the ones the tree was built over, in their order (BVH triangle i is
    /// `triangles[order[i]]`).
    pub fn closest_hit(&self, triangles: &[[Vec3; 3]], ray: &Ray) -> Option<Hit> {
        let nodes = &self.wide().nodes;
        if nodes.is_empty() {
            return None;
        }
        let inv_d = safe_inverse(ray.d);
        let mut best: Option<Hit> = None;
        let mut t_max = ray.t_max;
        let mut stack = vec![0u32];
        while let Some(i) = stack.pop() {
            let n = &nodes[i as usize];
            let mut inner: Vec<(f32, u32)> = Vec::with_capacity(4);
            for k in 0..4 {
                if n.count[k] == EMPTY_SLOT {
                    continue;
                }
                let lo = Vec3::new(n.lo_x[k], n.lo_y[k], n.lo_z[k]);
                let hi = Vec3::new(n.hi_x[k], n.hi_y[k], n.hi_z[k]);
                let Some(enter) = intersect_box(lo, hi, ray.o, inv_d, t_max) else { continue };
                if n.count[k] == 0 {
                    inner.push((enter, n.child[k]));
                    continue;
                }
                for t in n.child[k]..n.child[k] + n.count[k] {
                    let [p0, p1, p2] = triangles[self.order[t as usize] as usize];
                    if let Some((t_hit, b1, b2)) = triangle::intersect(ray.o, ray.d, t_max, p0, p1, p2) {
                        t_max = t_hit;
                        best = Some(Hit { t: t_hit, tri: t, b1, b2 });
                    }
                }
            }
            // Farthest pushed first, so the nearest is popped next.
            inner.sort_by(|a, b| b.0.total_cmp(&a.0));
            stack.extend(inner.iter().filter(|&&(enter, _)| enter <= t_max).map(|&(_, c)| c));
        }
        best
    }
}

/// Every triangle tested: the reference for the BVH itself.
pub fn brute_force_closest(triangles: &[[Vec3; 3]], ray: &Ray) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    let mut t_max = ray.t_max;
    for (i, [p0, p1, p2]) in triangles.iter().enumerate() {
        if let Some((t, b1, b2)) = triangle::intersect(ray.o, ray.d, t_max, *p0, *p1, *p2) {
            t_max = t;
            best = Some(Hit { t, tri: i as u32, b1, b2 });
        }
    }
    best
}
