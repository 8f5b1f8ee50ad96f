// splat: once per pass, turns each pixel's fixed-point splat sum (light tracing's t = 1 splats,
// and in BDPT every strategy) into this pass's sample of the pixel, adds it and its square to the
// film (and likewise for each strategy image kept), and clears the counters for the next pass.
@compute @workgroup_size(WORKGROUP)
fn splat(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    let n = globals.width * globals.height;
    if i >= n {
        return;
    }
    film[i] = add_sample(film[i], take_fixed(ACC_SPLAT, i));
    let images = 2u * strategy_image_count();
    for (var k = 0u; k < images; k++) {
        let slot = k * n + i;
        strategy_film[slot] = add_sample(strategy_film[slot], take_fixed(ACC_STRATEGY, slot));
    }
}
