// grid_count: each light vertex of the batch counts itself into its cell (merging.wgsl).
@compute @workgroup_size(WORKGROUP)
fn grid_count(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    let mp = merge_params();
    if i >= batch.batch_size || !(mp.radius > 0.0) {
        return;
    }
    let inv_cell = 0.5 / mp.radius;
    for (var j = 0u; j < vertex_count[i]; j++) {
        let h = grid_bucket(grid_cell(light_vertices[light_vertex_index(i, j)].p, inv_cell));
        atomicAdd(&merge_grid[h], 1u);
    }
}
