// accumulate: each finished path adds its sample to its pixel (box filter). Slots map to distinct
// pixels within a batch, so plain adds suffice and the sum order is fixed: deterministic.
@compute @workgroup_size(WORKGROUP)
fn accumulate(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= batch.batch_size {
        return;
    }
    let path = paths[i];
    let l = path.radiance;
    if !is_finite3(l) {
        // Never on the film; counted so tests can insist it never happens.
        atomicAdd(&stats[S_NONFINITE], 1u);
        return;
    }
    var px = film[path.pixel];
    px.sum += vec4f(l, 1.0);
    px.sum_sq += vec4f(l * l, 1.0);
    film[path.pixel] = px;
}
