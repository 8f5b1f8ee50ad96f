// accumulate: each finished path adds its sample to its pixel (box filter). One invocation per
// pixel of the batch adds that pixel's samples in pass order: no two invocations share a pixel
// and the sum order is fixed, so plain adds suffice and the result is deterministic.
@compute @workgroup_size(WORKGROUP)
fn accumulate(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    let per_pass = min(batch.batch_size, pixel_count());
    if i < per_pass {
        record_largest_sample(accumulate_pixel(i, per_pass));
    }
}

// Adds pixel i's samples of every pass layer (i < per_pass: one at least); returns the largest
// (max channel).
fn accumulate_pixel(i: u32, per_pass: u32) -> f32 {
    var largest = 0.0;
    var nonfinite = 0u;
    // Slot j = layer · per_pass + i: a loop variable that starts at the invocation's pixel, so
    // that lavapipe does not take batch.passes for a loop bound to inline (bvh.wgsl
    // HAS_TRIANGLES). The exit test at the bottom: gallivm runs a loop's body to its end under a
    // mask after the last lane has left, one more pass of the film's loads and stores.
    let end = batch.passes * per_pass;
    var j = i;
    loop {
        let l = paths[j].radiance;
        // Slot j's pixel (start_path: pixel = batch_start + j), computed rather than loaded: a CPU
        // adapter's storage load is a loop over its lanes, and the megakernel's store another.
        let pixel = linear_pixel(batch.batch_start + j);
        if is_finite3(l) {
            largest = max(largest, max(l.x, max(l.y, l.z)));
            film[pixel].sum += vec4f(l, 1.0);
            if FILM_VARIANCE {
                film[pixel].sum_sq += vec4f(l * l, 1.0);
            }
        } else {
            // Never on the film; counted so tests can insist it never happens.
            nonfinite += 1u;
        }
        j += per_pass;
        if j >= end {
            break;
        }
    }
    // One atomic site, after the loop: a CPU adapter runs each site as a loop over its lanes.
    if nonfinite > 0u {
        atomicAdd(&stats[S_NONFINITE], nonfinite);
    }
    return largest;
}
