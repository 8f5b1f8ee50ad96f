// The largest pixel sample of a workgroup into stats[S_MAX_SAMPLE] (the firefly statistic): one global atomic per
// workgroup (a per-sample one cost accumulate 2 ms per spp at 256² on lavapipe). For floats
// ≥ 0 the u32 order of the bits is the float order. Called in uniform control flow.
var<workgroup> wg_largest: atomic<u32>;

fn record_largest_sample(v: f32, li: u32) {
    if li == 0u {
        atomicStore(&wg_largest, 0u);
    }
    workgroupBarrier();
    atomicMax(&wg_largest, bitcast<u32>(max(v, 0.0)));
    workgroupBarrier();
    if li == 0u {
        atomicMax(&stats[S_MAX_SAMPLE], atomicLoad(&wg_largest));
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
