// Kernels without the wavefront's stats counters count nothing.
fn count_traversal(visits: u32, tests: u32) {}
