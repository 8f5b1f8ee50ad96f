//! MikkTSpace tangents (Mikkelsen 2008; the `bevy_mikktspace` port, byte-identical to the
//! reference C code) for normal-mapped primitives without a `TANGENT` attribute, as glTF asks.

use glam::{Vec2, Vec3, Vec4};

struct Geometry<'a> {
    positions: &'a [Vec3],
    normals: &'a [Vec3],
    uvs: &'a [Vec2],
    indices: &'a [u32],
    out: Vec<Vec4>,
}

impl bevy_mikktspace::Geometry for Geometry<'_> {
    fn num_faces(&self) -> usize {
        self.indices.len() / 3
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.positions[self.indices[3 * face + vert] as usize].into()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.indices[3 * face + vert] as usize].into()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        // glTF's v runs down the image, MikkTSpace's (and the normal map's +Y, "OpenGL"
        // convention, scene-semantics.md) up: flip it, which flips only the bitangent's sign.
        let uv = self.uvs[self.indices[3 * face + vert] as usize];
        [uv.x, 1.0 - uv.y]
    }
    fn set_tangent(&mut self, t: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
        self.out[3 * face + vert] = t.map(|t| Vec4::from(t.tangent_encoded())).unwrap_or(Vec4::new(1.0, 0.0, 0.0, 1.0));
    }
}

/// One tangent per face corner (corner k of face f at 3f + k): xyz unit, w = ±1 with the
/// bitangent b = w · (n × t) pointing up the texture image (+Y of the normal map).
pub fn mikktspace(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> Vec<Vec4> {
    let mut g = Geometry { positions, normals, uvs, indices, out: vec![Vec4::new(1.0, 0.0, 0.0, 1.0); indices.len()] };
    // The only error type is empty: generation cannot fail.
    let _ = bevy_mikktspace::generate_tangents(&mut g);
    g.out
}
