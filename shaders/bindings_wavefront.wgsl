// Group 1: wavefront state; group 2: this batch's parameters; group 3: indirect dispatch args
// (a separate group: a buffer cannot be storage and indirect in the same dispatch).
@group(1) @binding(0) var<storage, read_write> paths: array<PathState>;
@group(1) @binding(1) var<storage, read_write> hits: array<Hit>;
@group(1) @binding(2) var<storage, read_write> queue_in: array<u32>;
@group(1) @binding(3) var<storage, read_write> queue_out: array<u32>;
@group(1) @binding(4) var<storage, read_write> shadow_rays: array<ShadowRay>;
@group(1) @binding(5) var<storage, read_write> counters: array<atomic<u32>, Q_COUNT>;
@group(1) @binding(6) var<storage, read_write> film: array<FilmPixel>;
@group(1) @binding(7) var<storage, read_write> stats: array<atomic<u32>, S_COUNT>;
@group(2) @binding(0) var<uniform> batch: BatchParams;
