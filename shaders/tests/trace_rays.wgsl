// Test kernel (Falcor's pattern): trace a list of rays with the renderer's own traversal.
struct TestRay {
    o: vec3f,
    t_max: f32,
    d: vec3f,
    any_hit: u32,
}

@group(1) @binding(0) var<storage, read> test_rays: array<TestRay>;
@group(1) @binding(1) var<storage, read_write> test_hits: array<Hit>;

@compute @workgroup_size(WORKGROUP)
fn trace_rays(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= arrayLength(&test_rays) {
        return;
    }
    let r = test_rays[i];
    test_hits[i] = trace(r.o, r.d, r.t_max, r.any_hit != 0u);
}
