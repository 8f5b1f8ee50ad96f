//! BVH traversal: GPU against the CPU reference and brute force, on random meshes that include
//! degenerate and sliver triangles (closest t and triangle id; any-hit queries).

mod common;

use duality::bvh::{self, brute_force_closest, Ray};
use duality::gpu::layout::{TestRay, MISS};
use duality::render::{trace::{trace_rays, trace_rays_with}, SceneGpu};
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
            let a = bvh.closest_hit(&tris, r);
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
    let scene_tris: Vec<Triangle> = tris.iter().map(|p| Triangle { p: *p, ..Default::default() }).collect();
    let scene = mesh::scene("random", scene_tris, vec![Material::lambertian("grey", Vec3::splat(0.5))], vec![], None);
    let sg = SceneGpu::new(&gpu, &scene).unwrap();
    let rays = random_rays(&mut rng, 20000);
    // Closest hits, then any-hit queries with t_max around the closest hit.
    let mut queries: Vec<TestRay> = rays.iter().map(|r| TestRay { o: r.o.into(), t_max: r.t_max, d: r.d.into(), any_hit: 0 }).collect();
    let cpu: Vec<_> = rays.iter().map(|r| sg.bvh.closest_hit(&tris, r)).collect();
    for (r, c) in rays.iter().zip(&cpu) {
        let t_max = c.map(|h| h.t * if rng.random_bool(0.5) { 0.999 } else { 1.001 }).unwrap_or(30.0);
        queries.push(TestRay { o: r.o.into(), t_max, d: r.d.into(), any_hit: 1 });
    }
    let gpu_hits = trace_rays(&gpu, &sg, &queries).unwrap();
    // The tree is deep enough for while-while rounds; one visit at a time (what shallow trees
    // get) must visit the same nodes in the same order: the same hits to the bit.
    assert!(bvh::wide::while_while(sg.wide_depth), "the tree should be traversed in rounds (depth {})", sg.wide_depth);
    let one_at_a_time = trace_rays_with(&gpu, &sg, &queries, &[("WHILE_WHILE", 0.0)]).unwrap();
    for (i, (a, b)) in gpu_hits.iter().zip(&one_at_a_time).enumerate() {
        assert_eq!(bytemuck::bytes_of(a), bytemuck::bytes_of(b), "query {i}: rounds {a:?}, one visit at a time {b:?}");
    }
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
                    let [p0, p1, p2] = tris[sg.bvh.order[g.tri as usize] as usize];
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

/// The GPU's node (`Bvh4Node::gpu`) names each slot's child and count in one link word, and keeps
/// the boxes; a leaf or an index past what the word holds is refused, never wrapped.
#[test]
fn gpu_nodes_name_the_same_children() {
    use duality::bvh::wide::{Bvh4Node, EMPTY_SLOT, GPU_CODE_BITS, GPU_EMPTY, GPU_MAX_INDEX, GPU_MAX_LEAF};
    let mut rng = Pcg64::seed_from_u64(11);
    for n in [1, 5, 300, 20000] {
        let tris = random_mesh(&mut rng, n);
        let bvh = bvh::build(&tris);
        for node in &bvh.wide().nodes {
            let g = node.gpu().expect("a random mesh's tree fits the GPU's node");
            assert_eq!((g.lo_x, g.hi_x, g.lo_y, g.hi_y, g.lo_z, g.hi_z), (node.lo_x, node.hi_x, node.lo_y, node.hi_y, node.lo_z, node.hi_z));
            for k in 0..4 {
                let (child, code) = (g.child[k] >> GPU_CODE_BITS, g.child[k] & ((1 << GPU_CODE_BITS) - 1));
                if node.count[k] == EMPTY_SLOT {
                    assert_eq!(code, GPU_EMPTY);
                } else {
                    assert_eq!((child, code), (node.child[k], node.count[k]), "{n} triangles: slot {k}");
                }
            }
        }
    }
    let leaf = |child: u32, count: u32| Bvh4Node { child: [child, 0, 0, 0], count: [count, EMPTY_SLOT, EMPTY_SLOT, EMPTY_SLOT], ..Default::default() };
    assert!(leaf(GPU_MAX_INDEX, GPU_MAX_LEAF).gpu().is_ok());
    assert!(leaf(0, GPU_MAX_LEAF + 1).gpu().unwrap_err().contains("leaf of 15 triangles"));
    assert!(leaf(GPU_MAX_INDEX + 1, 1).gpu().unwrap_err().contains("BVH index"));
    assert!(leaf(GPU_MAX_INDEX + 1, 0).gpu().is_err(), "an interior child's index is checked too");
}

/// The 4-wide GPU tree holds every triangle exactly once, each child box contains its subtree's
/// triangles, and the host's stack bound is what a traversal that visits everything really needs.
#[test]
fn wide_bvh_is_a_faithful_collapse() {
    use duality::bvh::wide::{Bvh4Node, EMPTY_SLOT, STACK_SIZE};
    let mut rng = Pcg64::seed_from_u64(5);
    for n in [1, 2, 5, 9, 300, 20000] {
        let tris = random_mesh(&mut rng, n);
        let bvh = bvh::build(&tris);
        let wide = bvh.wide();
        assert!(wide.nodes.len() <= bvh.binary_nodes, "more wide nodes than binary ones");
        let mut seen = vec![0u32; n];
        // Depth-first walk with an explicit stack, pushing every interior child (the worst case).
        let mut stack = vec![0usize];
        let mut max_stack = 1usize;
        let mut leaves = 0;
        while let Some(i) = stack.pop() {
            let node: &Bvh4Node = &wide.nodes[i];
            for k in 0..4 {
                if node.count[k] == EMPTY_SLOT {
                    continue;
                }
                let (lo, hi) = (Vec3::new(node.lo_x[k], node.lo_y[k], node.lo_z[k]), Vec3::new(node.hi_x[k], node.hi_y[k], node.hi_z[k]));
                let inside = |p: Vec3| p.cmpge(lo).all() && p.cmple(hi).all();
                if node.count[k] > 0 {
                    leaves += 1;
                    for t in node.child[k]..node.child[k] + node.count[k] {
                        seen[t as usize] += 1;
                        assert!(tris[bvh.order[t as usize] as usize].iter().all(|&p| inside(p)), "triangle {t} outside its leaf box");
                    }
                } else {
                    let c = &wide.nodes[node.child[k] as usize];
                    for j in 0..4 {
                        if c.count[j] != EMPTY_SLOT {
                            assert!(inside(Vec3::new(c.lo_x[j], c.lo_y[j], c.lo_z[j])) && inside(Vec3::new(c.hi_x[j], c.hi_y[j], c.hi_z[j])), "child box outside its parent's");
                        }
                    }
                    stack.push(node.child[k] as usize);
                }
            }
            max_stack = max_stack.max(stack.len());
        }
        assert!(seen.iter().all(|&c| c == 1), "a triangle is missing or repeated in the wide BVH ({n} triangles)");
        // The binary tree the build reports on (and never stores) is a full binary tree over
        // the wide tree's leaves; a lone leaf costs one triangle test per ray, anything else more.
        assert_eq!(bvh.binary_nodes, 2 * leaves - 1, "{n} triangles: binary node count");
        if n == 1 {
            assert_eq!(bvh.sah_cost(), 1.0);
        } else {
            assert!(bvh.sah_cost() > 1.0, "{n} triangles: SAH cost {}", bvh.sah_cost());
        }
        assert!(max_stack as u32 <= wide.stack_need.max(1), "{n} triangles: walk needed {max_stack} entries, bound says {}", wide.stack_need);
        assert!(wide.stack_need <= STACK_SIZE);
        assert!(wide.depth as usize <= bvh.depth(), "wide tree deeper than the binary one");
    }
}

/// Long triangles spanning the whole volume overlap every box, so traversals push deep: the
/// stack's workgroup-memory spill (past its register part) must return the same hits.
#[test]
fn gpu_traversal_with_deep_stacks_matches_cpu() {
    let gpu = common::gpu();
    let mut rng = Pcg64::seed_from_u64(9);
    let tris: Vec<[Vec3; 3]> = (0..4000)
        .map(|_| {
            let a = v(&mut rng, 10.0);
            let b = -a + v(&mut rng, 0.5);
            [a, b, a.lerp(b, 0.5) + v(&mut rng, 0.3)]
        })
        .collect();
    let scene_tris: Vec<Triangle> = tris.iter().map(|p| Triangle { p: *p, ..Default::default() }).collect();
    let scene = mesh::scene("overlap", scene_tris, vec![Material::lambertian("grey", Vec3::splat(0.5))], vec![], None);
    let sg = SceneGpu::new(&gpu, &scene).unwrap();
    assert!(sg.wide_stack > 8, "the test should need more stack than the register part (needs {})", sg.wide_stack);
    let rays = random_rays(&mut rng, 4000);
    let queries: Vec<TestRay> = rays.iter().map(|r| TestRay { o: r.o.into(), t_max: r.t_max, d: r.d.into(), any_hit: 0 }).collect();
    let hits = trace_rays(&gpu, &sg, &queries).unwrap();
    let mut mismatches = 0;
    for (i, (g, r)) in hits.iter().zip(&rays).enumerate() {
        let c = sg.bvh.closest_hit(&tris, r);
        let tol = |t: f32| 1e-5 * (t + r.o.abs().max_element());
        match c {
            Some(c) if g.tri != MISS && (g.t - c.t).abs() < tol(c.t) => {}
            None if g.tri == MISS => {}
            _ => {
                mismatches += 1;
                eprintln!("ray {i}: GPU {g:?} CPU {c:?}");
            }
        }
    }
    assert!(mismatches <= rays.len() / 1000, "{mismatches} rays disagree");
}

/// The build runs in parallel (subtrees as rayon tasks, an arena filled in completion order,
/// large nodes binned in chunks and split from a sample): the tree must not depend on the number
/// of threads or their timing, nor on whether it reuses its input's buffer (`build_owned`).
/// 100 k triangles reach every parallel path (sampled splits from 1024 primitives, chunked
/// binning from 65 536); the big tree must still find the closest hits.
#[test]
fn bvh_build_does_not_depend_on_threads() {
    let mut rng = Pcg64::seed_from_u64(11);
    let tris = random_mesh(&mut rng, 100_000);
    let build_with = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| bvh::build(&tris))
    };
    let one = build_with(1);
    let one_wide = one.wide();
    for threads in [2, 5] {
        let b = build_with(threads);
        let w = b.wide();
        // Floats compare as values: a parallel reduction may pick either of −0.0 and 0.0.
        assert_eq!((b.binary_nodes, b.depth(), b.sah_cost()), (one.binary_nodes, one.depth(), one.sah_cost()), "binary tree differs with {threads} threads");
        assert_eq!(b.order, one.order, "triangle order differs with {threads} threads");
        assert!(w.nodes == one_wide.nodes, "wide nodes differ with {threads} threads");
        assert_eq!((w.stack_need, w.depth), (one_wide.stack_need, one_wide.depth));
    }
    // The build over a buffer it reuses (what the renderer and `duality info` call) makes the
    // same tree: its references are written over the positions in place.
    let owned = bvh::Triangles::new(tris.iter().copied());
    assert!(owned.as_slice() == &tris[..], "Triangles holds the positions it was given");
    let b = bvh::build_owned(owned);
    assert_eq!((b.binary_nodes, b.depth(), b.sah_cost()), (one.binary_nodes, one.depth(), one.sah_cost()), "build_owned's binary tree differs");
    assert_eq!(b.order, one.order, "build_owned's triangle order differs");
    assert!(b.wide().nodes == one_wide.nodes, "build_owned's wide nodes differ");
    let mut hits = 0;
    for r in &random_rays(&mut rng, 200) {
        let a = one.closest_hit(&tris, r).map(|h| h.t);
        let b = brute_force_closest(&tris, r).map(|h| h.t);
        assert_eq!(a, b, "closest t differs for {r:?}");
        hits += a.is_some() as usize;
    }
    assert!(hits > 100, "too few hits ({hits}) to test anything");
}
