// generate_light: one light subpath per slot (light_path.wgsl `start_light_path`); all of them
// enter the first ray queue.
@compute @workgroup_size(WORKGROUP)
fn generate_light(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i == 0u {
        start_queues(batch.batch_size);
    }
    if i >= batch.batch_size {
        return;
    }
    queue_in[i] = i;
    paths[i] = start_light_path(i);
}
