// splat: after each pass (or batch of whole passes), turns each pixel's fixed-point splat sums
// (light tracing's t = 1 splats, and in BDPT and VCM every strategy), one per pass layer in order, into
// that pass's sample of the pixel, adds it and its square to the film (and likewise for each
// strategy image kept), and clears the counters for the next pass.
@compute @workgroup_size(WORKGROUP)
fn splat(@builtin(global_invocation_id) gid: vec3u, @builtin(local_invocation_index) li: u32) {
    let i = gid.x;
    let n = pixel_count();
    var largest = 0.0;
    if i < n {
        largest = splat_pixel(i, n);
    }
    record_largest_sample(largest, li);
}

// Turns pixel i's counters of every pass layer into samples; returns the largest (max channel).
fn splat_pixel(i: u32, n: u32) -> f32 {
    var largest = 0.0;
    let images = 2u * strategy_image_total();
    for (var layer = 0u; layer < batch.passes; layer++) {
        let v = take_fixed(ACC_SPLAT, layer * n + i);
        largest = max(largest, max(v.x, max(v.y, v.z)));
        film[i] = add_sample(film[i], v);
        for (var k = 0u; k < images; k++) {
            strategy_film[k * n + i] = add_sample(strategy_film[k * n + i], take_fixed(ACC_STRATEGY, strategy_slot(k, layer * n + i)));
        }
    }
    return largest;
}
