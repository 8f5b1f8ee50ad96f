// aov: first-hit buffers for denoisers and inspection (`--aov albedo,normal,depth`), as
// pbrt-v4's and Mitsuba's AOV films: per pixel sample the same camera ray as the integrator's
// (same box filter, same random stream), then at its first hit the albedo (the material's
// base colour, textured), the shading normal in world space turned to face the camera, and the
// distance along the ray; a miss gives zeros. One invocation per pixel adds the batch's passes
// in order: no atomics, deterministic.
@compute @workgroup_size(WORKGROUP)
fn aov(@builtin(global_invocation_id) gid: vec3u) {
    let pixel = gid.x;
    let n = pixel_count();
    if pixel >= n {
        return;
    }
    var albedo = aov_film[3u * pixel];
    var normal = aov_film[3u * pixel + 1u];
    var depth = aov_film[3u * pixel + 2u];
    // Slot l = pass · n + pixel, from the invocation's pixel on (accumulate.wgsl says why).
    for (var l = pixel; l < batch.passes * n; l += n) {
        var rng = 0u;
        let ray = camera_sample(l, &rng);
        let hit = trace(ray.o, ray.d, F32_MAX, false);
        if hit.tri == MISS {
            continue;
        }
        let si = make_interaction(hit);
        let m = material_at(load_material(si.material), hit.tri, hit.b1, hit.b2);
        albedo += vec4f(m.base_color, 0.0);
        normal += vec4f(select(si.ns, -si.ns, dot(si.ns, ray.d) > 0.0), 0.0);
        depth += vec4f(hit.t, 0.0, 0.0, 0.0);
    }
    aov_film[3u * pixel] = albedo;
    aov_film[3u * pixel + 1u] = normal;
    aov_film[3u * pixel + 2u] = depth;
}
