@group(3) @binding(0) var<storage, read_write> dispatch_args: array<u32, 8>;

fn workgroups(n: u32) -> u32 {
    return (n + WORKGROUP - 1u) / WORKGROUP;
}

// A generate stage's invocation 0: every slot of the batch enters the first ray queue. The
// *_NEXT queues are already empty (every advance leaves them so, and buffers start zeroed), and
// other invocations of the stage may be pushing connections into them: they are not touched.
fn start_queues(n: u32) {
    atomicStore(&counters[Q_RAYS], n);
    dispatch_args[0] = workgroups(n);
    dispatch_args[1] = 1u;
    dispatch_args[2] = 1u;
    dispatch_args[3] = 0u;
    dispatch_args[4] = 1u;
    dispatch_args[5] = 1u;
}
