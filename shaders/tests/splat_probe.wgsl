// Test kernel: splat_rgb (splat.wgsl) of given contributions into the fixed-point counters, with
// the renderer's own function (tests/splat.rs). Query i: contribution q.xyz to splat slot
// bitcast<u32>(q.w); the counters and stats are read back whole.
override VERTEX_MERGING: bool = false;

@group(0) @binding(0) var<storage, read> globals: Globals;
@group(0) @binding(1) var<storage, read> splat_queries: array<vec4f>;
@group(0) @binding(2) var<storage, read_write> splat_accum: array<atomic<u32>>;
@group(0) @binding(3) var<storage, read_write> strategy_accum: array<atomic<u32>>;
@group(0) @binding(4) var<storage, read_write> stats: array<atomic<u32>, S_COUNT>;

@compute @workgroup_size(WORKGROUP)
fn splat_probe(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i < arrayLength(&splat_queries) {
        let q = splat_queries[i];
        splat_rgb(ACC_SPLAT, bitcast<u32>(q.w), q.xyz);
    }
}
