// grid_sort: one invocation per cell sorts the cell's vertex indices (insertion sort: cells
// hold a few vertices) and clears its fill cursor for the next batch's grid_count.
@compute @workgroup_size(WORKGROUP)
fn grid_sort(@builtin(global_invocation_id) gid: vec3u) {
    let c = gid.x;
    if c >= globals.merge_cells {
        return;
    }
    atomicStore(&merge_grid[c], 0u);
    let base = 2u * globals.merge_cells + 1u;
    let first = grid_start(c);
    let last = grid_start(c + 1u);
    for (var e = first + 1u; e < last; e++) {
        let v = atomicLoad(&merge_grid[base + e]);
        var k = e;
        while k > first && atomicLoad(&merge_grid[base + k - 1u]) > v {
            atomicStore(&merge_grid[base + k], atomicLoad(&merge_grid[base + k - 1u]));
            k -= 1u;
        }
        atomicStore(&merge_grid[base + k], v);
    }
}
