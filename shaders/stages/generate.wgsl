// generate: one camera path per slot of the batch; all of them enter the first ray queue.
@compute @workgroup_size(WORKGROUP)
fn generate(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i == 0u {
        start_queues(batch.batch_size);
    }
    if i >= batch.batch_size {
        return;
    }
    let slot = batch.batch_start + i;
    var rng = 0u;
    let ray = camera_sample(slot, &rng);
    paths[i] = PathState(ray.o, slot, ray.d, 0u, vec3f(1.0), 0.0, vec3f(0.0), rng);
    queue_in[i] = i;
}
