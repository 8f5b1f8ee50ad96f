// Group 0: the scene, read-only.
@group(0) @binding(0) var<uniform> globals: Globals;
// Data textures (src/render/scene_gpu.rs `data_texture`): texel i in row r = i >> DATA_ROW_SHIFT,
// at (i mod 2^DATA_ROW_SHIFT, r mod 2^DATA_LAYER_SHIFT) of layer r >> DATA_LAYER_SHIFT. Nodes: eight texels each (Bvh4Node's fields in order). Triangles: three texels
// each in BVH order, xyz vertices; v0.w = material id, v1.w = light id.
@group(0) @binding(1) var nodes: texture_storage_2d_array<rgba32uint, read>;
@group(0) @binding(2) var tri_verts: texture_storage_2d_array<rgba32uint, read>;
const DATA_ROW_SHIFT: u32 = 12u;
// Materials: seven texels each; lights: five (fields in order; tests/layout.rs pins the sizes).
@group(0) @binding(3) var materials: texture_storage_2d_array<rgba32uint, read>;
@group(0) @binding(4) var lights: texture_storage_2d_array<rgba32uint, read>;
// The light alias table: one AliasEntry per two words (alias_entry).
@group(0) @binding(5) var light_alias: texture_storage_2d_array<rgba32uint, read>;

// Rows a layer (src/render/scene_gpu.rs `DataLayout`): the device's largest 2D texture height.
override DATA_LAYER_SHIFT: u32 = 14u;

// (x, y, layer) of texel i.
fn data_coords(i: u32) -> vec3u {
    let row = i >> DATA_ROW_SHIFT;
    return vec3u(i & ((1u << DATA_ROW_SHIFT) - 1u), row & ((1u << DATA_LAYER_SHIFT) - 1u), row >> DATA_LAYER_SHIFT);
}

fn data_texel(t: texture_storage_2d_array<rgba32uint, read>, i: u32) -> vec4u {
    let c = data_coords(i);
    return textureLoad(t, c.xy, c.z);
}

// Word i of a data texture (four a texel), and the two-word record i.
fn data_word(t: texture_storage_2d_array<rgba32uint, read>, i: u32) -> u32 {
    let v = data_texel(t, i >> 2u);
    let k = i & 3u;
    return select(select(v.x, v.y, k == 1u), select(v.z, v.w, k == 3u), k >= 2u);
}

fn data_pair(t: texture_storage_2d_array<rgba32uint, read>, i: u32) -> vec2u {
    let v = data_texel(t, i >> 1u);
    return select(v.xy, v.zw, (i & 1u) == 1u);
}

// Entry i of an alias table (the lights', the environment's): two words.
fn alias_entry(t: texture_storage_2d_array<rgba32uint, read>, i: u32) -> AliasEntry {
    let e = data_pair(t, i);
    return AliasEntry(bitcast<f32>(e.x), e.y);
}

fn tri_texel(tri: u32, k: u32) -> vec4f {
    return bitcast<vec4f>(data_texel(tri_verts, 3u * tri + k));
}

// A node's eight texels lie in one row (a row holds 512 nodes): its row and layer are computed
// once and shared by the loads (about 1 % fewer instructions in PT on lavapipe). The seventh
// holds a link word per slot, child << LINK_CODE_BITS | code (src/bvh/wide.rs `Bvh4Node::gpu`):
// 0 interior, 1 ..= 14 a leaf's triangle count, 15 (bvh.wgsl EMPTY_SLOT) nothing; the eighth is
// not read.
const LINK_CODE_BITS: u32 = 4u; // src/bvh/wide.rs GPU_CODE_BITS
fn load_node(i: u32) -> Bvh4Node {
    let c = data_coords(8u * i);
    let link = textureLoad(nodes, vec2u(c.x + 6u, c.y), c.z);
    return Bvh4Node(
        bitcast<vec4f>(textureLoad(nodes, vec2u(c.x, c.y), c.z)),
        bitcast<vec4f>(textureLoad(nodes, vec2u(c.x + 1u, c.y), c.z)),
        bitcast<vec4f>(textureLoad(nodes, vec2u(c.x + 2u, c.y), c.z)),
        bitcast<vec4f>(textureLoad(nodes, vec2u(c.x + 3u, c.y), c.z)),
        bitcast<vec4f>(textureLoad(nodes, vec2u(c.x + 4u, c.y), c.z)),
        bitcast<vec4f>(textureLoad(nodes, vec2u(c.x + 5u, c.y), c.z)),
        link >> vec4u(LINK_CODE_BITS),
        link & vec4u((1u << LINK_CODE_BITS) - 1u),
    );
}

fn load_material(i: u32) -> Material {
    let b = 7u * i;
    let t0 = data_texel(materials, b);
    let t1 = data_texel(materials, b + 1u);
    let t2 = data_texel(materials, b + 2u);
    let t3 = data_texel(materials, b + 3u);
    let t4 = data_texel(materials, b + 4u);
    let t5 = data_texel(materials, b + 5u);
    let t6 = data_texel(materials, b + 6u);
    return Material(
        bitcast<vec3f>(t0.xyz), t0.w,
        bitcast<vec3f>(t1.xyz), t1.w,
        bitcast<vec3f>(t2.xyz), bitcast<f32>(t2.w),
        bitcast<vec3f>(t3.xyz), bitcast<f32>(t3.w),
        bitcast<f32>(t4.x), bitcast<f32>(t4.y), t4.z, t4.w,
        t5.x, t5.y, bitcast<f32>(t5.z), t5.w,
        bitcast<f32>(t6.x), bitcast<f32>(t6.y), bitcast<f32>(t6.z), t6.w,
    );
}

fn load_light(i: u32) -> Light {
    let b = 5u * i;
    let t0 = data_texel(lights, b);
    let t1 = data_texel(lights, b + 1u);
    let t2 = data_texel(lights, b + 2u);
    let t3 = data_texel(lights, b + 3u);
    let t4 = data_texel(lights, b + 4u);
    return Light(
        bitcast<vec3f>(t0.xyz), t0.w,
        bitcast<vec3f>(t1.xyz), t1.w,
        bitcast<vec3f>(t2.xyz), bitcast<f32>(t2.w),
        bitcast<f32>(t3.x), bitcast<f32>(t3.y), t3.z, t3.w,
        bitcast<f32>(t4.x), bitcast<f32>(t4.y), t4.z, t4.w,
    );
}
