// Group 0: the scene, read-only.
@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var<storage, read> nodes: array<Bvh4Node>;
// Three vec4 per triangle in BVH order: xyz vertices; v0.w = material id, v1.w = light id (bitcast).
@group(0) @binding(2) var<storage, read> tri_verts: array<vec4f>;
@group(0) @binding(3) var<storage, read> materials: array<Material>;
@group(0) @binding(4) var<storage, read> lights: array<Light>;
@group(0) @binding(5) var<storage, read> light_alias: array<AliasEntry>;
