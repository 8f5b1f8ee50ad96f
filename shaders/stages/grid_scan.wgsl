// grid_scan: the cells' starts as an exclusive prefix sum of their counts (scan.wgsl), and the
// counts cleared to serve grid_scatter as fill cursors.
@compute @workgroup_size(SCAN_LANES)
fn grid_scan(@builtin(local_invocation_index) lane: u32) {
    let n = globals.merge_cells;
    let run = scan_run(lane, n);
    var sum = 0u;
    for (var c = run.x; c < run.y; c++) {
        sum += atomicLoad(&merge_grid[c]);
    }
    var acc = scan_runs(lane, sum);
    for (var c = run.x; c < run.y; c++) {
        let count = atomicExchange(&merge_grid[c], 0u);
        atomicStore(&merge_grid[n + c], acc);
        acc += count;
    }
    if lane == SCAN_LANES - 1u {
        atomicStore(&merge_grid[2u * n], scan_total[lane]);
    }
}
