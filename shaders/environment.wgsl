// The environment: an equirectangular map of radiance at infinity (a constant background is a
// 1×1 map), importance-sampled ∝ (average radiance × sin θ) per texel through an alias table.
// Direction (x, y, z) ↔ u = 0.5 + atan2(x, −z) / 2π, v = acos(y) / π (scene-semantics.md).
// Data textures: radiance texels (one texel each), the texels' alias table (alias_entry) and pmf
// (data_word).
@group(0) @binding(7) var env_texels: texture_storage_2d_array<rgba32uint, read>;
@group(0) @binding(8) var env_alias: texture_storage_2d_array<rgba32uint, read>;
@group(0) @binding(9) var env_pmf: texture_storage_2d_array<rgba32uint, read>;

const HAS_ENVIRONMENT: bool = true;

fn env_dir_to_uv(w: vec3f) -> vec2f {
    return vec2f(0.5 + atan2(w.x, -w.z) / (2.0 * PI), acos(clamp(w.y, -1.0, 1.0)) / PI);
}

fn env_uv_to_dir(uv: vec2f) -> vec3f {
    let theta = uv.y * PI;
    let phi = (uv.x - 0.5) * 2.0 * PI;
    let s = sin(theta);
    return vec3f(s * sin(phi), cos(theta), -s * cos(phi));
}

fn env_texel(x: i32, y: i32) -> vec3f {
    let w = i32(globals.env_width);
    let h = i32(globals.env_height);
    // u wraps: env_le's texel pair has x in [−1, w] (clamped, should a NaN direction give any
    // other), where one step either way is the modulo; `%` would divide lane by lane on a CPU
    // adapter (math.wgsl div_mod).
    let xc = clamp(x, -1, w);
    let xi = select(select(xc, xc + w, xc < 0), xc - w, xc >= w);
    let yi = clamp(y, 0, h - 1); // v clamps at the poles
    return bitcast<vec4f>(data_texel(env_texels, u32(yi * w + xi))).xyz;
}

// Radiance arriving from direction w (bilinear, texel centres at (i + ½)/W).
fn env_le(w: vec3f) -> vec3f {
    let uv = env_dir_to_uv(w);
    let p = uv * vec2f(f32(globals.env_width), f32(globals.env_height)) - 0.5;
    let p0 = floor(p);
    let f = p - p0;
    let x = i32(p0.x);
    let y = i32(p0.y);
    return mix(mix(env_texel(x, y), env_texel(x + 1, y), f.x), mix(env_texel(x, y + 1), env_texel(x + 1, y + 1), f.x), f.y);
}

// Solid-angle pdf of env_sample producing w (the environment light's pmf not included):
// p_uv = pmf_texel · W · H, and dω = 2π² sin θ du dv.
fn env_pdf(w: vec3f) -> f32 {
    let uv = env_dir_to_uv(w);
    let s = sqrt(max(0.0, 1.0 - w.y * w.y));
    if !(s > 0.0) {
        return 0.0;
    }
    let x = min(u32(uv.x * f32(globals.env_width)), globals.env_width - 1u);
    let y = min(u32(uv.y * f32(globals.env_height)), globals.env_height - 1u);
    let pmf = bitcast<f32>(data_word(env_pmf, y * globals.env_width + x));
    return pmf * f32(globals.env_width * globals.env_height) / (2.0 * PI * PI * s);
}

// A direction ∝ the texel weights, uniform within the texel in (u, v): (w, pdf).
fn env_sample(u: vec3f) -> vec4f {
    let n = globals.env_width * globals.env_height;
    // Alias table over texels (same scheme as sample_alias over lights).
    let xa = u.x * f32(n);
    let i0 = min(u32(xa), n - 1u);
    let e = alias_entry(env_alias, i0);
    let i = select(e.alias_index, i0, min(xa - f32(i0), 0.99999994) < e.q);
    let t = div_mod(i, globals.env_width);
    let tx = t.y;
    let ty = t.x;
    let uv = vec2f((f32(tx) + u.y) / f32(globals.env_width), (f32(ty) + u.z) / f32(globals.env_height));
    let w = env_uv_to_dir(uv);
    return vec4f(w, env_pdf(w));
}
