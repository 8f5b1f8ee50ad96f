// Group 0: the scene, read-only.
@group(0) @binding(0) var<uniform> globals: Globals;
// Data textures (src/render/scene_gpu.rs `data_texture`): texel i at (i mod 2^DATA_ROW_SHIFT, i >>
// DATA_ROW_SHIFT). Nodes: eight texels each (Bvh4Node's fields in order). Triangles: three texels
// each in BVH order, xyz vertices; v0.w = material id, v1.w = light id.
@group(0) @binding(1) var nodes: texture_2d<u32>;
@group(0) @binding(2) var tri_verts: texture_2d<u32>;
const DATA_ROW_SHIFT: u32 = 12u;
@group(0) @binding(3) var<storage, read> materials: array<Material>;
@group(0) @binding(4) var<storage, read> lights: array<Light>;
@group(0) @binding(5) var<storage, read> light_alias: array<AliasEntry>;

fn data_texel(t: texture_2d<u32>, i: u32) -> vec4u {
    return textureLoad(t, vec2u(i & ((1u << DATA_ROW_SHIFT) - 1u), i >> DATA_ROW_SHIFT), 0);
}

fn tri_texel(tri: u32, k: u32) -> vec4f {
    return bitcast<vec4f>(data_texel(tri_verts, 3u * tri + k));
}

fn load_node(i: u32) -> Bvh4Node {
    let b = 8u * i;
    return Bvh4Node(
        bitcast<vec4f>(data_texel(nodes, b)),
        bitcast<vec4f>(data_texel(nodes, b + 1u)),
        bitcast<vec4f>(data_texel(nodes, b + 2u)),
        bitcast<vec4f>(data_texel(nodes, b + 3u)),
        bitcast<vec4f>(data_texel(nodes, b + 4u)),
        bitcast<vec4f>(data_texel(nodes, b + 5u)),
        data_texel(nodes, b + 6u),
        data_texel(nodes, b + 7u),
    );
}
