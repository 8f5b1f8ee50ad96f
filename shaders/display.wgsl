// display: the viewer's tonemap on the GPU (no readback per frame): the mean of two half-buffer
// films (sum.w counts each pixel's samples), times 2^exposure, clamped, sRGB-encoded, into the
// texture egui draws.
struct DisplayParams {
    width: u32,
    height: u32,
    // First pixel of the image in the films (strategy images sit at k · W·H).
    offset: u32,
    scale: f32,
}

@group(0) @binding(0) var<uniform> params: DisplayParams;
@group(0) @binding(1) var<storage, read> film_a: array<FilmPixel>;
@group(0) @binding(2) var<storage, read> film_b: array<FilmPixel>;
@group(0) @binding(3) var output: texture_storage_2d<rgba8unorm, write>;

fn srgb_encode(c: vec3f) -> vec3f {
    return select(1.055 * pow(c, vec3f(1.0 / 2.4)) - 0.055, 12.92 * c, c <= vec3f(0.0031308));
}

@compute @workgroup_size(8, 8)
fn display(@builtin(global_invocation_id) gid: vec3u) {
    if gid.x >= params.width || gid.y >= params.height {
        return;
    }
    let i = params.offset + gid.y * params.width + gid.x;
    let s = film_a[i].sum + film_b[i].sum;
    var v = s.xyz / max(s.w, 1.0) * params.scale;
    v = select(vec3f(0.0), clamp(v, vec3f(0.0), vec3f(1.0)), v == v);
    textureStore(output, vec2i(gid.xy), vec4f(srgb_encode(v), 1.0));
}
