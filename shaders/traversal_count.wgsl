// Traversal statistics into the wavefront's stats counters (a no-op unless COUNT_TRAVERSAL).
fn count_traversal(rays: u32, visits: u32, tests: u32) {
    if COUNT_TRAVERSAL {
        atomicAdd(&stats[S_TRAVERSALS], rays);
        atomicAdd(&stats[S_NODE_VISITS], visits);
        atomicAdd(&stats[S_TRI_TESTS], tests);
    }
}
