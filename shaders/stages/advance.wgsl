// advance: turns the queues shade filled into this bounce's shadow queue and the next bounce's
// ray queue, writes their indirect dispatch sizes, and counts traced rays. One invocation.

@compute @workgroup_size(1)
fn advance() {
    let traced = atomicLoad(&counters[Q_RAYS]);
    let next = atomicLoad(&counters[Q_RAYS_NEXT]);
    let shadow = atomicLoad(&counters[Q_SHADOW_NEXT]);
    count_rays(traced, shadow);
    atomicStore(&counters[Q_RAYS], next);
    atomicStore(&counters[Q_RAYS_NEXT], 0u);
    atomicStore(&counters[Q_SHADOW], shadow);
    atomicStore(&counters[Q_SHADOW_NEXT], 0u);
    dispatch_args[0] = workgroups(next);
    dispatch_args[3] = workgroups(shadow);
}
