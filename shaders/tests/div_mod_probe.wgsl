// Test kernel: math.wgsl `div_mod` at many (a, b) (tests/shader_checks.rs).
@group(0) @binding(0) var<storage, read> div_queries: array<vec2u>;
@group(0) @binding(1) var<storage, read_write> div_results: array<vec2u>;

@compute @workgroup_size(WORKGROUP)
fn div_mod_probe(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= arrayLength(&div_queries) {
        return;
    }
    let q = div_queries[i];
    div_results[i] = div_mod(q.x, q.y);
}
