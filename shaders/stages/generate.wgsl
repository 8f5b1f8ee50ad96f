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
    let pixel = linear_pixel(slot);
    var rng = rng_init(pixel, linear_sample(slot), globals.seed);
    let px = vec2f(f32(pixel % globals.width), f32(pixel / globals.width));
    let raster = px + rng_next2(&rng);
    let lens = rng_next2(&rng);
    let ray = camera_ray(raster, lens);
    paths[i] = PathState(ray.o, slot, ray.d, 0u, vec3f(1.0), 0.0, vec3f(0.0), rng);
    queue_in[i] = i;
}
