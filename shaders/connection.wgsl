// Connection rays of light tracing and BDPT: queued by the shade stages, traced by `connect`.
fn push_connection(r: ConnectionRay) {
    if !is_finite3(r.contrib) || !(max3(r.contrib) > 0.0) {
        if !is_finite3(r.contrib) {
            atomicAdd(&stats[S_NONFINITE], 1u);
        }
        return;
    }
    let k = atomicAdd(&counters[Q_SHADOW_NEXT], 1u);
    if k >= arrayLength(&shadow_rays) {
        atomicAdd(&stats[S_OVERFLOW], 1u); // sized on the host so this never happens
        return;
    }
    shadow_rays[k] = r;
}

// Unnormalised direction from p (offset off its surface) to q (offset off its own): t in (0, 1).
fn connection_between(p: vec3f, p_err: vec3f, n_p: vec3f, q: vec3f, q_err: vec3f, n_q: vec3f) -> array<vec3f, 2> {
    let o = offset_ray_origin(p, p_err, n_p, q - p);
    let t = offset_ray_origin(q, q_err, n_q, o - q);
    return array<vec3f, 2>(o, t - o);
}
