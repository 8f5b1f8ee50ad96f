// One-workgroup exclusive prefix sum of n counts (cache_light_vertices, grid_scan): each of the
// SCAN_LANES invocations owns a contiguous run of the counts, the runs' totals are scanned in
// workgroup memory (Hillis–Steele), and each run then writes its offsets in order.
// Deterministic: the result depends on the counts only, never on timing.
const SCAN_LANES: u32 = 256u;
var<workgroup> scan_total: array<u32, SCAN_LANES>;

// The run of counts [x, y) that invocation `lane` owns.
fn scan_run(lane: u32, n: u32) -> vec2u {
    let run = (n + SCAN_LANES - 1u) / SCAN_LANES;
    let first = min(lane * run, n);
    return vec2u(first, min(first + run, n));
}

// The exclusive offset of the lane's run whose counts sum to `sum` (every lane must call it);
// afterwards scan_total[SCAN_LANES − 1] holds the total.
fn scan_runs(lane: u32, sum: u32) -> u32 {
    scan_total[lane] = sum;
    workgroupBarrier();
    for (var off = 1u; off < SCAN_LANES; off *= 2u) {
        var add = 0u;
        if lane >= off {
            add = scan_total[lane - off];
        }
        workgroupBarrier();
        scan_total[lane] += add;
        workgroupBarrier();
    }
    return scan_total[lane] - sum;
}
