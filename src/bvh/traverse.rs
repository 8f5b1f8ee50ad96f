//! CPU traversal: the reference the GPU's `intersect` stage is tested against.

use super::{triangle, Bvh, BvhNode, MAX_DEPTH};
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
pub fn intersect_box(n: &BvhNode, o: Vec3, inv_d: Vec3, t_max: f32) -> Option<f32> {
    let t0 = (Vec3::from(n.lo) - o) * inv_d;
    let t1 = (Vec3::from(n.hi) - o) * inv_d;
    let tnear = t0.min(t1);
    let tfar = t0.max(t1) * (1.0 + 2.0 * triangle::gamma(3.0));
    let enter = tnear.x.max(tnear.y).max(tnear.z).max(0.0);
    let exit = tfar.x.min(tfar.y).min(tfar.z).min(t_max);
    (enter <= exit).then_some(enter)
}

impl Bvh {
    pub fn closest_hit(&self, ray: &Ray) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv_d = safe_inverse(ray.d);
        let mut best: Option<Hit> = None;
        let mut t_max = ray.t_max;
        let mut stack = [0u32; MAX_DEPTH];
        let mut sp = 0usize;
        let mut node = 0usize;
        if intersect_box(&self.nodes[0], ray.o, inv_d, t_max).is_none() {
            return None;
        }
        loop {
            let n = &self.nodes[node];
            if n.is_leaf() {
                for i in n.left_or_first..n.left_or_first + n.count {
                    let [p0, p1, p2] = self.triangles[i as usize];
                    if let Some((t, b1, b2)) = triangle::intersect(ray.o, ray.d, t_max, p0, p1, p2) {
                        t_max = t;
                        best = Some(Hit { t, tri: i, b1, b2 });
                    }
                }
            } else {
                let a = node + 1;
                let b = n.left_or_first as usize;
                let ta = intersect_box(&self.nodes[a], ray.o, inv_d, t_max);
                let tb = intersect_box(&self.nodes[b], ray.o, inv_d, t_max);
                match (ta, tb) {
                    (Some(x), Some(y)) => {
                        let (near, far) = if x <= y { (a, b) } else { (b, a) };
                        stack[sp] = far as u32;
                        sp += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = a;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = b;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            if sp == 0 {
                break;
            }
            sp -= 1;
            node = stack[sp] as usize;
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
