// Test kernel: the light subpaths' stratified pairs (sampling.wgsl `stratified_2d`) at many
// (l, n, u, j, shift) (tests/light_sampling.rs).
struct StratifiedQuery {
    l: u32,
    n: u32,
    u: f32,
    pad: u32,
    j: vec2f,
    shift: vec2f,
}

@group(0) @binding(0) var<storage, read> stratified_queries: array<StratifiedQuery>;
@group(0) @binding(1) var<storage, read_write> stratified_samples: array<vec2f>;

@compute @workgroup_size(WORKGROUP)
fn sampling_probe(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= arrayLength(&stratified_queries) {
        return;
    }
    let q = stratified_queries[i];
    stratified_samples[i] = stratified_2d(q.l, q.n, q.u, q.j, q.shift);
}
