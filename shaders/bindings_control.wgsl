@group(3) @binding(0) var<storage, read_write> dispatch_args: array<u32, 8>;

fn workgroups(n: u32) -> u32 {
    return (n + WORKGROUP - 1u) / WORKGROUP;
}
