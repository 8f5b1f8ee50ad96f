// megakernel (path tracing, the default on CPU adapters): generate, intersect, shade and
// shadow of the wavefront in one loop per invocation, the path in registers (Laine, Karras and
// Aila 2013 call this the megakernel). On lavapipe every storage-buffer access is a loop over
// the SIMD lanes with a bounds check per word, and the wavefront moves about 70 words of path,
// hit and shadow-ray state per bounce through storage; here a finished path stores 4 words for
// `accumulate`. Each invocation traces the batch's slots p, p + N, p + 2N, … (N invocations in
// all), starting the next as soon as one ends (path regeneration, Novák et al. 2010), so the
// lanes of a SIMD group stay busy. The arithmetic is the wavefront's (path.wgsl), so is the
// image, bit for bit (tests/megakernel.rs).
@compute @workgroup_size(WORKGROUP)
fn megakernel(
    @builtin(global_invocation_id) gid: vec3u,
    @builtin(num_workgroups) groups: vec3u,
    @builtin(local_invocation_index) lane: u32,
) {
    let stride = groups.x * WORKGROUP;
    var p = gid.x;
    var rays = 0u;
    var shadow_traced = 0u;
    if p < batch.batch_size {
        var path = start_path(p);
        loop {
            let hit = trace(path.origin, path.dir, F32_MAX, false, lane);
            rays += 1u;
            var shadow = no_shadow_ray();
            let alive = shade_path(&path, p, hit, &shadow);
            if shadow.t_max > 0.0 {
                shadow_traced += 1u;
                if trace(shadow.origin, shadow.dir, shadow.t_max, true, lane).tri == MISS {
                    path.radiance += shadow.contrib;
                }
            }
            if !alive {
                // What accumulate reads.
                paths[p].pixel = path.pixel;
                paths[p].radiance = path.radiance;
                if !next_slot(&p, stride) {
                    break;
                }
                path = start_path(p);
            }
        }
    }
    count_rays(rays, shadow_traced);
}
