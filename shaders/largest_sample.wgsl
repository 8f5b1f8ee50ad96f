// The largest pixel sample into stats[S_MAX_SAMPLE] (the firefly statistic). Only a lane whose
// sample is above the maximum recorded so far raises it, and after a render's first workgroups
// almost none is: a CPU adapter's atomic site, a loop over the lanes, then skips nearly all of
// them (an atomic for every sample cost accumulate 2 ms per spp at 256² on lavapipe). This
// replaced a workgroup reduction whose two barriers (on lavapipe a coroutine switch per SIMD
// group) were about a third of `accumulate` (docs/performance.md, session 36); a GPU's warp does
// one broadcast load here and, past the first wave, no atomic. For floats ≥ 0 the u32 order of
// the bits is the float order, and a maximum does not depend on the order the lanes raise it in.
fn record_largest_sample(v: f32) {
    let bits = bitcast<u32>(max(v, 0.0));
    if bits > atomicLoad(&stats[S_MAX_SAMPLE]) {
        atomicMax(&stats[S_MAX_SAMPLE], bits);
    }
}

// Adds n to the 64-bit counter stats[slot], stats[slot + 1] (low word first).
fn add64(slot: u32, n: u32) {
    let old = atomicAdd(&stats[slot], n);
    if old + n < n {
        atomicAdd(&stats[slot + 1u], 1u); // carry
    }
}

// Rays traced (closest-hit, then shadow or connection rays), as `advance` counts them.
fn count_rays(closest: u32, shadow: u32) {
    add64(S_RAYS, closest);
    add64(S_SHADOW, shadow);
}
