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
fn splat(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    let n = pixel_count();
    if i < n {
        record_largest_sample(splat_pixel(i, n));
    }
}

// One pixel's fixed-point sum of one pass: the pass's value. A high word of 2³¹ or more is beyond
// the range (splat.wgsl): counted in *overflow.
// The channels one by one, not in a loop: gallivm (lavapipe) would run a fourth, masked pass.
fn fixed_value(acc: u32, slot: u32, overflow: ptr<function, u32>) -> vec3f {
    let k = 6u * slot;
    return vec3f(fixed_channel(acc, k, overflow), fixed_channel(acc, k + 2u, overflow), fixed_channel(acc, k + 4u, overflow));
}

// One channel's value from its low word k and high word k + 1.
fn fixed_channel(acc: u32, k: u32, overflow: ptr<function, u32>) -> f32 {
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
    return f32(hi) * (TWO32 / globals.splat_scale) + f32(lo) / globals.splat_scale;
}

// The image's film or the strategy images' (a constant at each call).
const FILM: u32 = 0u;
const STRATEGY_FILM: u32 = 1u;

// Film pixel i, its squared sums only where kept (FILM_VARIANCE; 0 otherwise).
fn load_film(which: u32, i: u32) -> FilmPixel {
    var px = FilmPixel(vec4f(0.0), vec4f(0.0));
    if which == FILM {
        px.sum = film[i].sum;
        if FILM_VARIANCE {
            px.sum_sq = film[i].sum_sq;
        }
    } else {
        px.sum = strategy_film[i].sum;
        if FILM_VARIANCE {
            px.sum_sq = strategy_film[i].sum_sq;
        }
    }
    return px;
}

fn store_film(which: u32, i: u32, px: FilmPixel) {
    if which == FILM {
        film[i].sum = px.sum;
        if FILM_VARIANCE {
            film[i].sum_sq = px.sum_sq;
        }
    } else {
        strategy_film[i].sum = px.sum;
        if FILM_VARIANCE {
            strategy_film[i].sum_sq = px.sum_sq;
        }
    }
}

// Turns pixel i's counters of every pass layer into samples; returns the largest (max channel).
// Overflows are counted at one atomic site (a CPU adapter loops over its lanes at each).
fn splat_pixel(i: u32, n: u32) -> f32 {
    var largest = 0.0;
    var overflow = 0u;
    // Strategy-image entries per pass layer: 2 · strategy_image_total() images of n pixels.
    let entries = 2u * strategy_image_total() * n;
    var px = load_film(FILM, i);
    // Slot l = layer · n + i, image entry e = k · n + i: loop variables that start at the
    // invocation's pixel, so that lavapipe does not take the uniform bounds for loop bounds to
    // inline (bvh.wgsl HAS_TRIANGLES). The exit tests at the bottom, and the strategy images'
    // loop compiled out without them: gallivm runs a loop's body to its end under a mask after
    // the last lane has left (so at least once), its loads and stores included.
    let end = batch.passes * n;
    var l = i;
    loop {
        let v = fixed_value(ACC_SPLAT, l, &overflow);
        largest = max(largest, max(v.x, max(v.y, v.z)));
        px = add_sample(px, v);
        // i < entries: some strategy image (i < n), tested with the pixel so that the branch is
        // not on uniforms alone (tests/uniform_branches.rs).
        if STRATEGY_IMAGES && i < entries {
            var k = 0u;
            var e = i;
            loop {
                store_film(STRATEGY_FILM, e, add_sample(load_film(STRATEGY_FILM, e), fixed_value(ACC_STRATEGY, strategy_slot(k, l), &overflow)));
                k += 1u;
                e += n;
                if e >= entries {
                    break;
                }
            }
        }
        l += n;
        if l >= end {
            break;
        }
    }
    store_film(FILM, i, px);
    if overflow > 0u {
        atomicAdd(&stats[S_OVERFLOW], overflow);
    }
    return largest;
}
