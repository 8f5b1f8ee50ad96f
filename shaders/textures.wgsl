// Textures (baseColor, metallicRoughness, emissive, normal) on TEXCOORD_0 or _1 through
// KHR_texture_transform (scene-semantics.md, real-world assets): RGBA8 texels in one buffer
// (lavapipe has no binding arrays), glTF's wrap modes, bilinear unless the sampler says NEAREST,
// sRGB decoded to linear before filtering (scene-semantics.md). uv (0, 0) is the image's
// top-left corner; texel centres sit at (i + ½) / size.
// Data textures: TexInfo (one texel each), the RGBA8 texels (data_word), uvs, TexRef (two texels).
const TEXTURES: bool = true;
@group(0) @binding(10) var tex_info: texture_storage_2d_array<rgba32uint, read>;
@group(0) @binding(11) var texels: texture_storage_2d_array<rgba32uint, read>;
// Two vec4 per triangle and uv set: (u0, v0, u1, v1), (u2, v2, –, –); set 1 (when a texture
// reads it) follows all of set 0.
@group(0) @binding(12) var tri_uvs: texture_storage_2d_array<rgba32uint, read>;
@group(0) @binding(13) var tex_refs: texture_storage_2d_array<rgba32uint, read>;

fn tri_uv(tri: u32, uv_set: u32, b1: f32, b2: f32) -> vec2f {
    let k = 2u * (uv_set * globals.tri_count + tri);
    let a = bitcast<vec4f>(data_texel(tri_uvs, k));
    let c = bitcast<vec4f>(data_texel(tri_uvs, k + 1u)).xy;
    return (1.0 - b1 - b2) * a.xy + b1 * a.zw + b2 * c;
}

// Texture reference `r` at a surface point.
fn tex_lookup(r: u32, tri: u32, b1: f32, b2: f32) -> vec4f {
    let r0 = data_texel(tex_refs, 2u * r);
    let r1 = data_texel(tex_refs, 2u * r + 1u);
    let t = TexRef(bitcast<vec3f>(r0.xyz), r0.w, bitcast<vec3f>(r1.xyz), r1.w);
    let uv = vec3f(tri_uv(tri, t.uv_set, b1, b2), 1.0);
    return tex_sample(t.tex, vec2f(dot(t.row0, uv), dot(t.row1, uv)));
}

fn srgb_decode(c: vec3f) -> vec3f {
    return select(pow((c + 0.055) / 1.055, vec3f(2.4)), c / 12.92, c <= vec3f(0.04045));
}

// i mod n in [0, n) for integer-valued i, n (|i| < 2^24): in floats, since an integer % is a
// division per lane on a CPU adapter.
fn float_mod(i: vec2f, n: f32) -> vec2f {
    var r = i - n * floor(i / n);
    r = select(r, r - n, r >= vec2f(n)); // i / n rounded up to the next integer
    return select(r, r + n, r < vec2f(0.0));
}

// Texel columns (or rows) i and i + 1 wrapped into [0, n) by glTF's mode (0 repeat, 1 clamp,
// 2 mirrored repeat). Every mode is computed and one selected: a CPU adapter runs each branch
// under a lane mask, taken or not.
fn wrap_texels(i: f32, n: u32, mode: u32) -> vec2u {
    let nf = f32(n);
    // Columns beyond ±2²² texels (no real uv reaches them) are clamped, so float_mod stays exact.
    let c = clamp(vec2f(i, i + 1.0), vec2f(-4194304.0), vec2f(4194304.0));
    let p = float_mod(c, 2.0 * nf);
    let mirrored = select(2.0 * nf - 1.0 - p, p, p < vec2f(nf));
    let w = select(select(float_mod(c, nf), clamp(c, vec2f(0.0), vec2f(nf - 1.0)), mode == 1u), mirrored, mode == 2u);
    return vec2u(w);
}

fn tex_fetch(t: TexInfo, xi: u32, yi: u32) -> vec4f {
    var c = unpack4x8unorm(data_word(texels, t.offset + yi * t.width + xi));
    if (t.flags & TEX_SRGB) != 0u {
        c = vec4f(srgb_decode(c.rgb), c.a);
    }
    return c;
}

fn tex_sample(id: u32, uv: vec2f) -> vec4f {
    let v = data_texel(tex_info, id);
    let t = TexInfo(v.x, v.y, v.z, v.w);
    let p = uv * vec2f(f32(t.width), f32(t.height));
    // NEAREST: the texel under p, weight 1 (f = 0); bilinear: the four about p − ½.
    let nearest = (t.flags & TEX_NEAREST) != 0u;
    let q = select(p - 0.5, p, nearest);
    let q0 = floor(q);
    let f = select(q - q0, vec2f(0.0), nearest);
    let x = wrap_texels(q0.x, t.width, t.flags & 3u);
    let y = wrap_texels(q0.y, t.height, (t.flags >> 2u) & 3u);
    return mix(mix(tex_fetch(t, x.x, y.x), tex_fetch(t, x.y, y.x), f.x), mix(tex_fetch(t, x.x, y.y), tex_fetch(t, x.y, y.y), f.x), f.y);
}

// The material at a surface point: factors × textures.
fn material_at(m_in: Material, tri: u32, b1: f32, b2: f32) -> Material {
    var m = m_in;
    // The textures in turn (base colour, metallic-roughness, transmission), one lookup a pass: a
    // loop runs as many passes as its busiest lane needs (one at least), where a lookup per
    // texture would run for every lane on a CPU adapter, textured or not.
    // The exit test at the bottom: gallivm runs a loop's body to its end under a mask after the
    // last lane has left, so a test at the top costs one more lookup (bvh.wgsl trace_pair).
    var todo = vec3u(m.base_tex, m.mr_tex, m.transmission_tex);
    if any(todo != vec3u(NO_TEXTURE)) {
        loop {
            let k = select(select(2u, 1u, todo.y != NO_TEXTURE), 0u, todo.x != NO_TEXTURE);
            let r = select(select(todo.z, todo.y, k == 1u), todo.x, k == 0u);
            let c = tex_lookup(r, tri, b1, b2);
            if k == 0u {
                m.base_color *= c.rgb;
                todo.x = NO_TEXTURE;
            } else if k == 1u {
                m.metallic *= c.b;
                // α = roughness²: scale roughness (√α) by the G channel.
                let rough = sqrt(m.alpha) * c.g;
                m.alpha = rough * rough;
                todo.y = NO_TEXTURE;
            } else {
                // The glass weight W = t (1 − metallic) scales with R; the base's renormalised
                // metallic m / (1 − W) follows (the host stored m / (1 − W₀)); bsdf.wgsl's mix.
                let w0 = m.transmission;
                let w = w0 * clamp(c.r, 0.0, 1.0);
                m.metallic = select(1.0, min(m.metallic * (1.0 - w0) / (1.0 - w), 1.0), w < 1.0);
                m.transmission = w;
                todo.z = NO_TEXTURE;
            }
            if all(todo == vec3u(NO_TEXTURE)) {
                break;
            }
        }
    }
    return m;
}

// The emissive texture's factor on Le at a surface point (1 without one).
fn emission_scale(m: Material, tri: u32, b1: f32, b2: f32) -> vec3f {
    if m.emissive_tex == NO_TEXTURE {
        return vec3f(1.0);
    }
    return tex_lookup(m.emissive_tex, tri, b1, b2).rgb;
}

// alpha = baseColorFactor.a × the base colour texture's (filtered) alpha.
fn material_alpha(m: Material, tri: u32, b1: f32, b2: f32) -> f32 {
    if m.base_tex == NO_TEXTURE {
        return m.base_alpha;
    }
    return m.base_alpha * tex_lookup(m.base_tex, tri, b1, b2).a;
}
