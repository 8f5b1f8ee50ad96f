// splat: after each pass (or batch of whole passes), turns each pixel's fixed-point splat sums
// (light tracing's t = 1 splats, and in BDPT every strategy), one per pass layer in order, into
// that pass's sample of the pixel, adds it and its square to the film (and likewise for each
// strategy image kept), and clears the counters for the next pass.
@compute @workgroup_size(WORKGROUP)
fn splat(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    let n = pixel_count();
    if i >= n {
        return;
    }
    let images = 2u * strategy_image_count();
    for (var layer = 0u; layer < batch.passes; layer++) {
        let v = take_fixed(ACC_SPLAT, layer * n + i);
        atomicMax(&stats[S_MAX_SAMPLE], bitcast<u32>(max(v.x, max(v.y, v.z))));
        film[i] = add_sample(film[i], v);
        for (var k = 0u; k < images; k++) {
            strategy_film[k * n + i] = add_sample(strategy_film[k * n + i], take_fixed(ACC_STRATEGY, strategy_slot(k, layer * n + i)));
        }
    }
}
