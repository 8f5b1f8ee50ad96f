//! BVH traversal: GPU against the CPU reference and brute force, on random meshes that include
//! degenerate and sliver triangles (closest t and triangle id; any-hit queries).

mod common;

use duality::bvh::{self, brute_force_closest, Ray};
use duality::gpu::layout::{TestRay, MISS};
use duality::render::{trace::trace_rays, SceneGpu};
use duality::scene::{mesh, Material, Triangle};
use glam::Vec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn v(rng: &mut Pcg64, s: f32) -> Vec3 {
    Vec3::new(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-s..s))
}

/// Random triangles: ordinary, slivers (a vertex almost on the opposite edge, or two almost equal),
/// and exactly degenerate ones (zero area), which must simply never be hit.
fn random_mesh(rng: &mut Pcg64, n: usize) -> Vec<[Vec3; 3]> {
    (0..n)
        .map(|i| {
            let c = v(rng, 10.0);
            let a = c + v(rng, 1.0);
            let b = c + v(rng, 1.0);
            match i % 10 {
                0 => [a, b, a + 1e-6 * v(rng, 1.0)],            // two vertices nearly equal
                1 => [a, b, a.lerp(b, 0.5) + 1e-5 * v(rng, 1.0)], // nearly collinear
                2 => [a, b, a.lerp(b, 0.3)],                      // exactly collinear
                3 => [a, a, b],                                   // repeated vertex
                _ => [a, b, c + v(rng, 1.0)],
            }
        })
        .collect()
}

fn random_rays(rng: &mut Pcg64, n: usize) -> Vec<Ray> {
    (0..n)
        .map(|_| {
            let o = v(rng, 14.0);
            let target = v(rng, 10.0);
            Ray { o, d: (target - o).normalize(), t_max: f32::MAX }
        })
        .collect()
}

#[test]
fn cpu_bvh_matches_brute_force() {
    let mut rng = Pcg64::seed_from_u64(1);
    for n in [1, 7, 100, 3000] {
        let tris = random_mesh(&mut rng, n);
        let bvh = bvh::build(&tris);
        let rays = random_rays(&mut rng, 4000);
        let mut hits = 0;
        for r in &rays {
            let a = bvh.closest_hit(r);
            let b = brute_force_closest(&tris, r);
            match (a, b) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    hits += 1;
                    assert_eq!(a.t, b.t, "closest t differs for {r:?}");
                    if bvh.order[a.tri as usize] != b.tri {
                        // Only a tie at exactly the same t may pick another triangle.
                        let [p0, p1, p2] = tris[b.tri as usize];
                        assert!(duality::bvh::triangle::intersect(r.o, r.d, f32::MAX, p0, p1, p2).is_some());
                    }
                }
                _ => panic!("BVH and brute force disagree on {r:?}: {a:?} vs {b:?}"),
            }
        }
        assert!(n < 100 || hits > 200, "too few hits ({hits}) to test anything");
    }
}

#[test]
fn gpu_traversal_matches_cpu_reference() {
    let gpu = common::gpu();
    let mut rng = Pcg64::seed_from_u64(2);
    let tris = random_mesh(&mut rng, 5000);
    // The GPU scene takes scene triangles; the test bypasses the loader (which would drop degenerates).
    let scene_tris: Vec<Triangle> = tris.iter().map(|p| Triangle { p: *p, n: None, uv: None, material: 0 }).collect();
    let scene = mesh::scene("random", scene_tris, vec![Material::lambertian("grey", Vec3::splat(0.5))], vec![], None);
    let sg = SceneGpu::new(&gpu, &scene).unwrap();
    let rays = random_rays(&mut rng, 20000);
    // Closest hits, then any-hit queries with t_max around the closest hit.
    let mut queries: Vec<TestRay> = rays.iter().map(|r| TestRay { o: r.o.into(), t_max: r.t_max, d: r.d.into(), any_hit: 0 }).collect();
    let cpu: Vec<_> = rays.iter().map(|r| sg.bvh.closest_hit(r)).collect();
    for (r, c) in rays.iter().zip(&cpu) {
        let t_max = c.map(|h| h.t * if rng.random_bool(0.5) { 0.999 } else { 1.001 }).unwrap_or(30.0);
        queries.push(TestRay { o: r.o.into(), t_max, d: r.d.into(), any_hit: 1 });
    }
    let gpu_hits = trace_rays(&gpu, &sg, &queries).unwrap();
    let (closest, any) = gpu_hits.split_at(rays.len());
    let mut hits = 0;
    let mut near_edge_mismatch = 0;
    for (i, (g, c)) in closest.iter().zip(&cpu).enumerate() {
        match c {
            None if g.tri == MISS => {}
            Some(c) if g.tri != MISS => {
                hits += 1;
                // Rounding in t scales with the coordinates involved, not with t alone.
                let tol = 1e-5 * (c.t + rays[i].o.abs().max_element());
                assert!((g.t - c.t).abs() < tol, "ray {i}: GPU t {} vs CPU t {}", g.t, c.t);
                if g.tri != c.tri {
                    // A tie: the GPU's triangle must be hit at (nearly) the same t on the CPU too.
                    let [p0, p1, p2] = sg.bvh.triangles[g.tri as usize];
                    let t = duality::bvh::triangle::intersect(rays[i].o, rays[i].d, f32::MAX, p0, p1, p2).map(|h| h.0);
                    assert!(t.is_some_and(|t| (t - c.t).abs() < 1e-5 * (c.t + rays[i].o.abs().max_element())), "ray {i}: GPU tri {} vs CPU tri {}", g.tri, c.tri);
                }
            }
            _ => {
                // GPU and CPU round differently (FMA contraction): allowed only within a hair of an edge.
                let h = c.map(|c| (c.b1, c.b2)).unwrap_or((g.b1, g.b2));
                let b0 = 1.0 - h.0 - h.1;
                assert!(h.0.min(h.1).min(b0) < 1e-4, "ray {i}: GPU {g:?} vs CPU {c:?} away from any edge");
                near_edge_mismatch += 1;
            }
        }
    }
    assert!(hits > 2000, "too few hits ({hits})");
    assert!(near_edge_mismatch <= rays.len() / 1000, "{near_edge_mismatch} near-edge disagreements");
    for (i, (g, q)) in any.iter().zip(&queries[rays.len()..]).enumerate() {
        let expect = cpu[i].is_some_and(|c| c.t < q.t_max);
        assert_eq!(g.tri != MISS, expect, "any-hit ray {i}: t_max {}, CPU closest {:?}", q.t_max, cpu[i]);
    }
}
