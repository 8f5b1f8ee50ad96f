// intersect_shade_camera: intersect and shade_camera in one dispatch, the hit kept in registers
// (the mixed kernel's camera wavefront, CPU adapters): on lavapipe the hit's store and load and
// the path's second load are lane loops per word, and the stage boundary saves nothing there.
// The same arithmetic, so the same bits (tests/megakernel.rs).
@compute @workgroup_size(WORKGROUP)
fn intersect_shade_camera(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= atomicLoad(&counters[Q_RAYS]) {
        return;
    }
    let p = queue_in[i];
    var path = paths[p];
    let hit = trace(path.origin, path.dir, F32_MAX, false);
    if camera_vertex(&path, p, hit) {
        queue_subpath(p, path);
    }
}
