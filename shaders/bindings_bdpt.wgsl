// Group 1 for light tracing and BDPT: the same eight roles as bindings_wavefront.wgsl (paths are
// subpaths, shadow rays are connection rays), plus stored light vertices and the splat targets.
@group(1) @binding(0) var<storage, read_write> paths: array<SubpathState>;
@group(1) @binding(1) var<storage, read_write> hits: array<Hit>;
@group(1) @binding(2) var<storage, read_write> queue_in: array<u32>;
@group(1) @binding(3) var<storage, read_write> queue_out: array<u32>;
@group(1) @binding(4) var<storage, read_write> shadow_rays: array<ConnectionRay>;
@group(1) @binding(5) var<storage, read_write> counters: array<atomic<u32>, Q_COUNT>;
@group(1) @binding(6) var<storage, read_write> film: array<FilmPixel>;
@group(1) @binding(7) var<storage, read_write> stats: array<atomic<u32>, S_COUNT>;
@group(1) @binding(8) var<storage, read_write> light_vertices: array<LightVertex>;
@group(1) @binding(9) var<storage, read_write> vertex_count: array<u32>;
@group(1) @binding(10) var<storage, read_write> splat_accum: array<atomic<u32>>;
@group(1) @binding(11) var<storage, read_write> strategy_accum: array<atomic<u32>>;
// Per-strategy images, (weighted, unweighted) for each (s, t) kept, as sums over passes.
@group(1) @binding(12) var<storage, read_write> strategy_film: array<FilmPixel>;
// The light vertex cache's index: the exclusive prefix sum of vertex_count over the batch's
// slots and the total at [batch_size] (`cache_light_vertices`), then from [batch_size + 1] the
// light_vertices index of each cache vertex 0 .. total − 1 (`index_light_vertices`).
@group(1) @binding(13) var<storage, read_write> vertex_offsets: array<u32>;
// Vertex merging's hash grid of the batch's light vertices (merging.wgsl): per-cell counts,
// cell starts, then the vertices' indices sorted by cell and, within a cell, by index.
@group(1) @binding(14) var<storage, read_write> merge_grid: array<atomic<u32>>;
@group(2) @binding(0) var<uniform> batch: BatchParams;
