// Kernels without the wavefront's stats counters count nothing.
fn count_traversal(rays: u32, visits: u32, tests: u32) {}
