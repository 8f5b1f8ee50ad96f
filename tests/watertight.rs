//! Watertightness: rays aimed exactly at shared edges and vertices of closed meshes never slip
//! through, on the CPU reference and on the GPU.

mod common;

use duality::bvh::Ray;
use duality::gpu::layout::{TestRay, MISS};
use duality::render::{trace::trace_rays, SceneGpu};
use duality::scene::{mesh, Material, Triangle};
use glam::Vec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Targets on every edge (ends, midpoint, random points) of every triangle.
fn edge_targets(tris: &[Triangle], rng: &mut Pcg64) -> Vec<Vec3> {
    let mut out = Vec::new();
    for t in tris {
        for k in 0..3 {
            let (a, b) = (t.p[k], t.p[(k + 1) % 3]);
            out.push(a);
            out.push(a.lerp(b, 0.5));
            out.push(a.lerp(b, rng.random::<f32>()));
        }
    }
    out
}

fn check(name: &str, tris: Vec<Triangle>, inside: &[Vec3], outside_scale: f32) {
    let gpu = common::gpu();
    let mut rng = Pcg64::seed_from_u64(7);
    let targets = edge_targets(&tris, &mut rng);
    let mut rays = Vec::new();
    for &o in inside {
        for &t in &targets {
            rays.push(Ray { o, d: (t - o).normalize(), t_max: f32::MAX });
        }
    }
    // From outside through the same points toward the inside: must hit on the way in.
    for &t in targets.iter().step_by(3) {
        let o = t * outside_scale + Vec3::new(0.013, -0.021, 0.007);
        rays.push(Ray { o, d: (inside[0] - o).normalize(), t_max: f32::MAX });
    }
    let scene = mesh::scene(name, tris, vec![Material::lambertian("grey", Vec3::splat(0.5))], vec![], None);
    let sg = SceneGpu::new(&gpu, &scene).unwrap();
    let positions: Vec<_> = scene.triangles.iter().map(|t| t.p).collect();
    let cpu_miss = rays.iter().filter(|r| sg.bvh.closest_hit(&positions, r).is_none()).count();
    assert_eq!(cpu_miss, 0, "{name}: {cpu_miss} of {} CPU rays slipped through", rays.len());
    let q: Vec<TestRay> = rays.iter().map(|r| TestRay { o: r.o.into(), t_max: r.t_max, d: r.d.into(), any_hit: 0 }).collect();
    let hits = trace_rays(&gpu, &sg, &q).unwrap();
    let gpu_miss = hits.iter().filter(|h| h.tri == MISS).count();
    assert_eq!(gpu_miss, 0, "{name}: {gpu_miss} of {} GPU rays slipped through", rays.len());
}

#[test]
fn icosphere_is_watertight() {
    let tris: Vec<Triangle> = mesh::icosphere(Vec3::new(0.3, -0.2, 0.1), 1.0, 3, 0);
    check("icosphere", tris, &[Vec3::new(0.3, -0.2, 0.1), Vec3::new(0.5, 0.1, -0.3)], 3.0);
}

#[test]
fn cube_is_watertight() {
    let tris = mesh::cuboid(Vec3::new(-1.0, -0.5, -2.0), Vec3::new(1.5, 0.75, 0.25), 0);
    check("cube", tris, &[Vec3::new(0.0, 0.0, -1.0), Vec3::new(1.2, 0.5, 0.0), Vec3::new(0.25, 0.125, -0.875)], 3.0);
}
