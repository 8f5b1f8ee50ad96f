// Warps from [0,1)² to the domains the integrators sample.

fn sample_cosine_hemisphere(u: vec2f) -> vec3f {
    // Concentric disk (Shirley–Chiu), then lifted: pdf = cos θ / π.
    let d = sample_concentric_disk(u);
    let z = sqrt(max(0.0, 1.0 - dot(d, d)));
    return vec3f(d.x, d.y, z);
}

fn sample_concentric_disk(u: vec2f) -> vec2f {
    let o = 2.0 * u - vec2f(1.0);
    if o.x == 0.0 && o.y == 0.0 {
        return vec2f(0.0);
    }
    var r: f32;
    var theta: f32;
    if abs(o.x) > abs(o.y) {
        r = o.x;
        theta = (PI / 4.0) * (o.y / o.x);
    } else {
        r = o.y;
        theta = PI / 2.0 - (PI / 4.0) * (o.x / o.y);
    }
    return r * vec2f(cos(theta), sin(theta));
}

// Uniform barycentrics (b1, b2) on a triangle (pbrt-v4 SampleUniformTriangle, Heitz 2019).
fn sample_uniform_triangle(u: vec2f) -> vec2f {
    var b0: f32;
    var b1: f32;
    if u.x < u.y {
        b0 = u.x / 2.0;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2.0;
        b0 = u.x - b1;
    }
    return vec2f(b1, 1.0 - b0 - b1);
}

// Sample l of n (l < n ≤ 4096) of a set stratified along a 2D Morton curve (Z-order): the
// curve's 2²⁰ cells (1024 a side) cut into n runs of equal length, sample l in the cell of run l
// at u, jittered in it (j), the whole set shifted by `shift` modulo 1 (Cranley and Patterson
// 1976). For a uniform shift each sample is uniform on [0,1)² whatever the points before it, so
// an estimator stays unbiased (and f32 rounding, which may move a point by a cell, cannot bias
// it); the set is stratified, and neighbouring l lie in neighbouring cells. In f32, not by an
// integer division: a CPU adapter has no vector one and divides lane by lane.
fn stratified_2d(l: u32, n: u32, u: f32, j: vec2f, shift: vec2f) -> vec2f {
    let m = min(u32((f32(l) + u) / f32(n) * 1048576.0), 1048575u);
    let cell = vec2f(f32(morton2_axis(m)), f32(morton2_axis(m >> 1u)));
    return fract((cell + j) / 1024.0 + shift);
}

// Even bits of m (10 of them), packed: one axis of a 2D Morton index.
fn morton2_axis(m_in: u32) -> u32 {
    var m = m_in & 0x55555u;
    m = (m | (m >> 1u)) & 0x33333u;
    m = (m | (m >> 2u)) & 0x0f0f0fu;
    m = (m | (m >> 4u)) & 0x00ff00ffu;
    m = (m | (m >> 8u)) & 0x0000ffffu;
    return m;
}
