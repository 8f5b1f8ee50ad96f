// cache_light_vertices: the light vertex cache's index (Davidovič et al. 2014). The light pass
// stores each subpath's vertices compactly in its own slot; an exclusive prefix sum of the
// per-slot counts (scan.wgsl) numbers all of the batch's vertices 0 .. |C| − 1 in slot order, so
// a camera vertex can draw one uniformly (index_light_vertices then writes where each lies).
@compute @workgroup_size(SCAN_LANES)
fn cache_light_vertices(@builtin(local_invocation_index) lane: u32) {
    let n = batch.batch_size;
    let run = scan_run(lane, n);
    var sum = 0u;
    for (var i = run.x; i < run.y; i++) {
        sum += vertex_count[i];
    }
    var acc = scan_runs(lane, sum);
    for (var i = run.x; i < run.y; i++) {
        vertex_offsets[i] = acc;
        acc += vertex_count[i];
    }
    if lane == SCAN_LANES - 1u {
        vertex_offsets[n] = scan_total[lane];
    }
}
