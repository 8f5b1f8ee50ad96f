// generate_camera: BDPT's (VCM's) camera subpaths, one per slot (camera_path.wgsl
// `start_camera_path`); all of them enter the first ray queue.
@compute @workgroup_size(WORKGROUP)
fn generate_camera(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i == 0u {
        start_queues(batch.batch_size);
    }
    if i >= batch.batch_size {
        return;
    }
    paths[i] = start_camera_path(i);
    queue_in[i] = i;
}
