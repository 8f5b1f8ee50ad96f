// A megakernel invocation's run of batch slots, from x in steps of RUN_LANES below y:
// MEGAKERNEL_PATHS of them, claimed from a shared counter (persistent threads, Aila and Laine 2009)
// and clipped to the batch. lavapipe hands each of its threads a fixed half of a dispatch's
// workgroups, so with fixed runs a thread slowed by anything else on its core left the other idle
// at the dispatch's end (about a tenth of the PT megakernel's time on 2 cores, docs/performance.md
// session 12). Twice the runs needed are dispatched and each claims its own, so either thread can
// take all of them; the workgroups that find none left end at once. Claimed at the entry point,
// where every lane is active: one slot per atomic, taken as each path ended (under a divergent
// mask), gave wrong images on Mesa 22.3's lavapipe, even on one thread (not understood). Which
// invocation traces a slot does not change its result: its random stream and its film slot follow
// from the slot alone, so the image is the same bits (tests/megakernel.rs).
fn claim_slots() -> vec2u {
    let start = atomicAdd(&counters[Q_SLOTS], MEGAKERNEL_PATHS);
    // Runs interleaved by RUN_LANES: the runs r = 0 … RUN_LANES − 1 of a block of RUN_LANES ·
    // MEGAKERNEL_PATHS slots take slots r, r + RUN_LANES, r + 2 RUN_LANES, …, so neighbouring
    // invocations (a SIMD group claims its runs in lane order) trace neighbouring pixels'
    // paths: coherent camera rays, and after them coherent shadow rays and specular bounces.
    let r = start / MEGAKERNEL_PATHS;
    let block = (r / RUN_LANES) * (RUN_LANES * MEGAKERNEL_PATHS);
    return vec2u(block + r % RUN_LANES, min(block + RUN_LANES * MEGAKERNEL_PATHS, batch.batch_size));
}

// The next slot of the run ending at `end`; false past it.
fn next_slot(p: ptr<function, u32>, end: u32) -> bool {
    *p += RUN_LANES;
    return *p < end;
}
