// shade_camera: a BDPT (VCM, PPM) camera subpath vertex (camera_path.wgsl `camera_vertex`);
// continuing subpaths enter the next queue.
@compute @workgroup_size(WORKGROUP)
fn shade_camera(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= atomicLoad(&counters[Q_RAYS]) {
        return;
    }
    let p = queue_in[i];
    var path = paths[p];
    if camera_vertex(&path, p, hits[p]) {
        queue_subpath(p, path);
    }
}
