// splat: once per pass, turns each pixel's fixed-point splat sum (light tracing's t = 1 splats,
// and in BDPT every strategy) into this pass's sample of the pixel, adds it and its square to the
// film, and clears the counters for the next pass.
@compute @workgroup_size(WORKGROUP)
fn splat(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= globals.width * globals.height {
        return;
    }
    var v = vec3f(0.0);
    for (var c = 0u; c < 3u; c++) {
        let lo = atomicExchange(&splat_accum[6u * i + 2u * c], 0u);
        let hi = atomicExchange(&splat_accum[6u * i + 2u * c + 1u], 0u);
        if hi >= 0x80000000u {
            atomicAdd(&stats[S_OVERFLOW], 1u);
        }
        v[c] = f32(hi) * (TWO32 / SPLAT_SCALE) + f32(lo) / SPLAT_SCALE;
    }
    var px = film[i];
    px.sum += vec4f(v, 1.0);
    px.sum_sq += vec4f(v * v, 1.0);
    film[i] = px;
}
