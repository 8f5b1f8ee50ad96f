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

fn wrap_texel(i: i32, n: i32, mode: u32) -> i32 {
    if mode == 1u {
        return clamp(i, 0, n - 1);
    }
    if mode == 2u {
        let p = ((i % (2 * n)) + 2 * n) % (2 * n);
        return select(2 * n - 1 - p, p, p < n);
    }
    return ((i % n) + n) % n;
}

fn tex_fetch(t: TexInfo, x: i32, y: i32) -> vec4f {
    let xi = wrap_texel(x, i32(t.width), t.flags & 3u);
    let yi = wrap_texel(y, i32(t.height), (t.flags >> 2u) & 3u);
    var c = unpack4x8unorm(data_word(texels, t.offset + u32(yi) * t.width + u32(xi)));
    if (t.flags & TEX_SRGB) != 0u {
        c = vec4f(srgb_decode(c.rgb), c.a);
    }
    return c;
}

fn tex_sample(id: u32, uv: vec2f) -> vec4f {
    let v = data_texel(tex_info, id);
    let t = TexInfo(v.x, v.y, v.z, v.w);
    let p = uv * vec2f(f32(t.width), f32(t.height));
    if (t.flags & TEX_NEAREST) != 0u {
        return tex_fetch(t, i32(floor(p.x)), i32(floor(p.y)));
    }
    let q = p - 0.5;
    let q0 = floor(q);
    let f = q - q0;
    let x = i32(q0.x);
    let y = i32(q0.y);
    return mix(mix(tex_fetch(t, x, y), tex_fetch(t, x + 1, y), f.x), mix(tex_fetch(t, x, y + 1), tex_fetch(t, x + 1, y + 1), f.x), f.y);
}

// The material at a surface point: factors × textures.
fn material_at(m_in: Material, tri: u32, b1: f32, b2: f32) -> Material {
    var m = m_in;
    if m.base_tex == NO_TEXTURE && m.mr_tex == NO_TEXTURE && m.transmission_tex == NO_TEXTURE {
        return m;
    }
    if m.base_tex != NO_TEXTURE {
        m.base_color *= tex_lookup(m.base_tex, tri, b1, b2).rgb;
    }
    if m.mr_tex != NO_TEXTURE {
        let mr = tex_lookup(m.mr_tex, tri, b1, b2);
        m.metallic *= mr.b;
        // α = roughness²: scale roughness (√α) by the G channel.
        let r = sqrt(m.alpha) * mr.g;
        m.alpha = r * r;
    }
    if m.transmission_tex != NO_TEXTURE {
        // The glass weight W = t (1 − metallic) scales with R; the base's renormalised
        // metallic m / (1 − W) follows (the host stored m / (1 − W₀)); bsdf.wgsl's mix.
        let w0 = m.transmission;
        let w = w0 * clamp(tex_lookup(m.transmission_tex, tri, b1, b2).r, 0.0, 1.0);
        m.metallic = select(1.0, min(m.metallic * (1.0 - w0) / (1.0 - w), 1.0), w < 1.0);
        m.transmission = w;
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
