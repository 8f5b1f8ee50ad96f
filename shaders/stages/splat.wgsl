// splat: after each pass (or batch of whole passes), turns each pixel's fixed-point splat sums
// (light tracing's t = 1 splats, and in BDPT and VCM every strategy), one per pass layer in order, into
// that pass's sample of the pixel, and adds it and its square to the film (and likewise for each
// strategy image kept). The host clears the counters after this stage (clear_buffer, a fill):
// reading them as plain words here and not with atomicExchange takes every atomic lane loop out
// of a CPU adapter's splat stage, and a GPU's fill is cheaper than its exchanges.

// The counters of bindings_bdpt's splat_accum and strategy_accum as plain words (only read here,
// but the access mode must match the layout's). This entry point uses only these, never the
// atomic views: WGSL and Vulkan allow aliases that no one entry point both uses.
@group(1) @binding(10) var<storage, read_write> splat_sums: array<u32>;
@group(1) @binding(11) var<storage, read_write> strategy_sums: array<u32>;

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

// One pixel's fixed-point sum of one pass: the pass's value. A high word of 2³¹ or more is beyond
// the range (splat.wgsl): counted in *overflow.
fn fixed_value(acc: u32, slot: u32, overflow: ptr<function, u32>) -> vec3f {
    var v = vec3f(0.0);
    for (var c = 0u; c < 3u; c++) {
        let k = 6u * slot + 2u * c;
        var lo: u32;
        var hi: u32;
        if acc == ACC_SPLAT {
            lo = splat_sums[k];
            hi = splat_sums[k + 1u];
        } else {
            lo = strategy_sums[k];
            hi = strategy_sums[k + 1u];
        }
        *overflow += select(0u, 1u, hi >= 0x80000000u);
        v[c] = f32(hi) * (TWO32 / globals.splat_scale) + f32(lo) / globals.splat_scale;
    }
    return v;
}

// Turns pixel i's counters of every pass layer into samples; returns the largest (max channel).
// Overflows are counted at one atomic site (a CPU adapter loops over its lanes at each).
fn splat_pixel(i: u32, n: u32) -> f32 {
    var largest = 0.0;
    var overflow = 0u;
    let images = 2u * strategy_image_total();
    var px = film[i];
    // Slot l = layer · n + i, image entry e = k · n + i: loop variables that start at the
    // invocation's pixel, so that lavapipe does not take the uniform bounds for loop bounds to
    // inline (bvh.wgsl HAS_TRIANGLES).
    for (var l = i; l < batch.passes * n; l += n) {
        let v = fixed_value(ACC_SPLAT, l, &overflow);
        largest = max(largest, max(v.x, max(v.y, v.z)));
        px = add_sample(px, v);
        var k = 0u;
        for (var e = i; e < images * n; e += n) {
            strategy_film[e] = add_sample(strategy_film[e], fixed_value(ACC_STRATEGY, strategy_slot(k, l), &overflow));
            k += 1u;
        }
    }
    film[i] = px;
    if overflow > 0u {
        atomicAdd(&stats[S_OVERFLOW], overflow);
    }
    return largest;
}
