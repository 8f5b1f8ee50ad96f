//! Programmatic geometry for tests and tools: closed meshes and simple scenes built in code.

use super::{Camera, Material, PointLight, Scene, Triangle};
pub use super::DirectionalLight;
use glam::Vec3;

/// Icosphere of `subdivisions` levels; outward winding, vertices shared exactly between faces
/// (so the mesh is closed at the bit level, as watertightness tests need).
pub fn icosphere(centre: Vec3, radius: f32, subdivisions: u32, material: u32) -> Vec<Triangle> {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut verts: Vec<Vec3> = [
        (-1.0, t, 0.0), (1.0, t, 0.0), (-1.0, -t, 0.0), (1.0, -t, 0.0),
        (0.0, -1.0, t), (0.0, 1.0, t), (0.0, -1.0, -t), (0.0, 1.0, -t),
        (t, 0.0, -1.0), (t, 0.0, 1.0), (-t, 0.0, -1.0), (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut faces: Vec<[usize; 3]> = vec![
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
        [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
        [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut mid = std::collections::HashMap::new();
        let mut midpoint = |a: usize, b: usize, verts: &mut Vec<Vec3>| -> usize {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                verts.push(((verts[a] + verts[b]) * 0.5).normalize());
                verts.len() - 1
            })
        };
        let mut next = Vec::with_capacity(faces.len() * 4);
        for [a, b, c] in faces {
            let ab = midpoint(a, b, &mut verts);
            let bc = midpoint(b, c, &mut verts);
            let ca = midpoint(c, a, &mut verts);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    let world: Vec<Vec3> = verts.iter().map(|v| centre + *v * radius).collect();
    faces
        .iter()
        .map(|f| Triangle { p: f.map(|i| world[i]), n: Some(f.map(|i| verts[i])), material, ..Default::default() })
        .collect()
}

/// Axis-aligned box with outward winding, 12 triangles sharing exact corner vertices.
pub fn cuboid(lo: Vec3, hi: Vec3, material: u32) -> Vec<Triangle> {
    let c = |i: usize| Vec3::new(if i & 1 == 0 { lo.x } else { hi.x }, if i & 2 == 0 { lo.y } else { hi.y }, if i & 4 == 0 { lo.z } else { hi.z });
    // Each face as a counter-clockwise quad seen from outside.
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    quads.iter().flat_map(|q| quad(c(q[0]), c(q[1]), c(q[2]), c(q[3]), material)).collect()
}

/// Two triangles a-b-c, a-c-d (normal by the right-hand rule).
pub fn quad(a: Vec3, b: Vec3, c: Vec3, d: Vec3, material: u32) -> [Triangle; 2] {
    [Triangle { p: [a, b, c], material, ..Default::default() }, Triangle { p: [a, c, d], material, ..Default::default() }]
}

/// A scene from parts, with the same no-light rule as a loaded file.
pub fn scene(name: &str, triangles: Vec<Triangle>, materials: Vec<Material>, point_lights: Vec<PointLight>, camera: Option<Camera>) -> Scene {
    let mut s = Scene {
        path: name.into(),
        triangles,
        materials,
        textures: Vec::new(),
        point_lights,
        directional_lights: Vec::new(),
        spot_lights: Vec::new(),
        cameras: camera.into_iter().collect(),
        background: Vec3::ZERO,
        environment: None,
        warnings: Vec::new(),
    };
    s.apply_no_light_rule();
    s
}
