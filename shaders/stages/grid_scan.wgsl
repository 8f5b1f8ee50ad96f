// grid_scan: the cells' starts as an exclusive prefix sum of their counts (one workgroup, as
// cache_light_vertices: runs of cells per invocation, the runs' totals scanned in workgroup
// memory), and the counts cleared to serve grid_scatter as fill cursors.
const GRID_SCAN: u32 = 256u;
var<workgroup> grid_run_total: array<u32, GRID_SCAN>;

@compute @workgroup_size(GRID_SCAN)
fn grid_scan(@builtin(local_invocation_index) lane: u32) {
    let n = globals.merge_cells;
    let run = (n + GRID_SCAN - 1u) / GRID_SCAN;
    let first = min(lane * run, n);
    let last = min(first + run, n);
    var sum = 0u;
    for (var c = first; c < last; c++) {
        sum += atomicLoad(&merge_grid[c]);
    }
    grid_run_total[lane] = sum;
    workgroupBarrier();
    // Hillis–Steele inclusive scan of the run totals.
    for (var off = 1u; off < GRID_SCAN; off *= 2u) {
        var add = 0u;
        if lane >= off {
            add = grid_run_total[lane - off];
        }
        workgroupBarrier();
        grid_run_total[lane] += add;
        workgroupBarrier();
    }
    var acc = grid_run_total[lane] - sum;
    for (var c = first; c < last; c++) {
        let count = atomicExchange(&merge_grid[c], 0u);
        atomicStore(&merge_grid[n + c], acc);
        acc += count;
    }
    if lane == GRID_SCAN - 1u {
        atomicStore(&merge_grid[2u * n], grid_run_total[lane]);
    }
}
