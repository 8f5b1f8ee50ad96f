// cache_light_vertices: the light vertex cache's index (Davidovič et al. 2014). The light pass
// stores each subpath's vertices compactly in its own slot; an exclusive prefix sum of the
// per-slot counts numbers all of the batch's vertices 0 .. |C| − 1 in slot order, so a camera
// vertex can draw one uniformly (binary search on the offsets). One workgroup: each invocation
// sums a contiguous run of slots, the runs' totals are scanned in workgroup memory, then each
// run is written. Deterministic: the numbering depends on the slots only, never on timing.
const CACHE_SCAN: u32 = 256u;
var<workgroup> run_total: array<u32, CACHE_SCAN>;

@compute @workgroup_size(CACHE_SCAN)
fn cache_light_vertices(@builtin(local_invocation_index) lane: u32) {
    let n = batch.batch_size;
    let run = (n + CACHE_SCAN - 1u) / CACHE_SCAN;
    let first = min(lane * run, n);
    let last = min(first + run, n);
    var sum = 0u;
    for (var i = first; i < last; i++) {
        sum += vertex_count[i];
    }
    run_total[lane] = sum;
    workgroupBarrier();
    // Hillis–Steele inclusive scan of the run totals.
    for (var off = 1u; off < CACHE_SCAN; off *= 2u) {
        var add = 0u;
        if lane >= off {
            add = run_total[lane - off];
        }
        workgroupBarrier();
        run_total[lane] += add;
        workgroupBarrier();
    }
    var acc = run_total[lane] - sum;
    for (var i = first; i < last; i++) {
        vertex_offsets[i] = acc;
        acc += vertex_count[i];
    }
    if lane == CACHE_SCAN - 1u {
        vertex_offsets[n] = run_total[lane];
    }
}
