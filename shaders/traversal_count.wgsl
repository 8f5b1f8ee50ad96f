// Traversal statistics into the wavefront's stats counters (a no-op unless COUNT_TRAVERSAL).
fn count_traversal(visits: u32, tests: u32) {
    if COUNT_TRAVERSAL {
        atomicAdd(&stats[S_TRAVERSALS], 1u);
        atomicAdd(&stats[S_NODE_VISITS], visits);
        atomicAdd(&stats[S_TRI_TESTS], tests);
    }
}
