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

