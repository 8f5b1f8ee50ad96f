// Per-path random numbers: PCG (O'Neill 2014) RXS-M-XS on a 32-bit LCG state, seeded by hashing
// (pixel, sample, seed), so a sample's numbers do not depend on batch size or scheduling.

fn pcg_hash(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn rng_init(pixel: u32, sample: u32, seed: u32) -> u32 {
    return pcg_hash(pixel ^ pcg_hash(sample ^ pcg_hash(seed)));
}

// 32 random bits.
fn rng_next_u32(state: ptr<function, u32>) -> u32 {
    *state = *state * 747796405u + 2891336453u;
    let s = *state;
    let word = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    return (word >> 22u) ^ word;
}

fn rng_next(state: ptr<function, u32>) -> f32 {
    // 24 bits: uniform on [0, 1), never 1.
    return f32(rng_next_u32(state) >> 8u) * 5.9604645e-8;
}

fn rng_next2(state: ptr<function, u32>) -> vec2f {
    let a = rng_next(state);
    let b = rng_next(state);
    return vec2f(a, b);
}
