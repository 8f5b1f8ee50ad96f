// megakernel (path tracing, the default on CPU adapters): generate, intersect, shade and
// shadow of the wavefront in one loop per invocation, the path in registers (Laine, Karras and
// Aila 2013 call this the megakernel). On lavapipe every storage-buffer access is a loop over
// the SIMD lanes with a bounds check per word, and the wavefront moves about 70 words of path,
// hit and shadow-ray state per bounce through storage; here a finished path stores its radiance
// (3 words) for `accumulate`. Each invocation traces a run of batch slots claimed from a shared
// counter (slots.wgsl `claim_slots`), starting the next as soon as one ends (path regeneration,
// Novák et al. 2010), so the lanes of a SIMD group stay busy. Each shadow ray is traced in one loop
// with the next extension ray (`trace_pair`). The arithmetic is the wavefront's (path.wgsl), so
// is the image, bit for bit (tests/megakernel.rs).
@compute @workgroup_size(WORKGROUP)
fn megakernel() {
    let run = claim_slots();
    var p = run.x;
    var rays = 0u;
    var shadow_traced = 0u;
    if p < run.y {
        var path = start_path(p);
        // The shadow ray of the last shade, traced with the next extension ray (`trace_pair`).
        // A path that ended with one still to trace waits in `done` for it while the
        // invocation's next path starts.
        var shadow = no_shadow_ray();
        var done = false;
        var done_p = 0u;
        var done_radiance = vec3f(0.0);
        var live = true;
        loop {
            let pair = trace_pair(path.origin, path.dir, select(0.0, F32_MAX, live), shadow.origin, shadow.dir, shadow.t_max);
            if shadow.t_max > 0.0 {
                shadow_traced += 1u;
                if !pair.occluded {
                    if done {
                        done_radiance += shadow.contrib;
                    } else {
                        path.radiance += shadow.contrib;
                    }
                }
            }
            if done {
                // What accumulate reads (the pixel follows from the slot).
                paths[done_p].radiance = done_radiance;
                done = false;
            }
            if !live {
                break;
            }
            rays += 1u;
            shadow = no_shadow_ray();
            if !shade_path(&path, p, pair.hit, &shadow) {
                done = true;
                done_p = p;
                done_radiance = path.radiance;
                if next_slot(&p, run.y) {
                    path = start_path(p);
                } else {
                    live = false;
                }
            }
        }
    }
    count_rays(rays, shadow_traced);
}
