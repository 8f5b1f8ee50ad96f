// grid_scatter: each light vertex writes its index into its cell's range (in any order within
// the cell: grid_sort fixes it).
@compute @workgroup_size(WORKGROUP)
fn grid_scatter(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    let mp = merge_params();
    if i >= batch.batch_size || !(mp.radius > 0.0) {
        return;
    }
    let inv_cell = 0.5 / mp.radius;
    for (var j = 0u; j < vertex_count[i]; j++) {
        let v = light_vertex_index(i, j);
        let h = grid_bucket(grid_cell(light_vertices[v].p, inv_cell));
        let e = grid_start(h) + atomicAdd(&merge_grid[h], 1u);
        atomicStore(&merge_grid[2u * globals.merge_cells + 1u + e], v);
    }
}
