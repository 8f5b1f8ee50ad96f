// intersect: closest hit for every ray in the queue.
@compute @workgroup_size(WORKGROUP)
fn intersect(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= atomicLoad(&counters[Q_RAYS]) {
        return;
    }
    let p = queue_in[i];
    let path = paths[p];
    hits[p] = trace(path.origin, path.dir, F32_MAX, false);
}
