// index_light_vertices: after cache_light_vertices' prefix sum, each slot writes where its light
// vertices lie, so that cache vertex k (0 .. |C| − 1) is one load away
// (vertex_offsets[batch_size + 1 + k], camera_path.wgsl): a binary search over the offsets cost
// a dozen dependent loads per connection, each a lane loop on lavapipe. One invocation per slot.
@compute @workgroup_size(WORKGROUP)
fn index_light_vertices(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    let n = batch.batch_size;
    if i >= n {
        return;
    }
    let first = n + 1u + vertex_offsets[i];
    let c = vertex_count[i];
    // The exit test at the bottom: gallivm runs a loop's body to its end under a mask after the
    // last lane has left, a store's lane loop included (bvh.wgsl trace_pair).
    if c > 0u {
        var j = 0u;
        loop {
            vertex_offsets[first + j] = i * globals.max_light_vertices + j;
            j += 1u;
            if j >= c {
                break;
            }
        }
    }
}
