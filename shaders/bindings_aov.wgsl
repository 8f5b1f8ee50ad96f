// Group 1 of the `aov` stage: per pixel three vec4 sums over samples (albedo, normal, (depth, 0,
// 0, 0)); group 2: the batch (sample index, passes).
@group(1) @binding(0) var<storage, read_write> aov_film: array<vec4f>;
@group(2) @binding(0) var<uniform> batch: BatchParams;
