// A batch covers slots batch_start … batch_start + batch_size of the linear index
// layer · (W·H) + pixel: one pass over part of the image, or (small images) several whole
// passes at once, `passes` layers, each layer one sample per pixel (sample_index + layer).
fn pixel_count() -> u32 {
    return globals.width * globals.height;
}

// The divisions by the pixel count and the width are math.wgsl's div_mod, exact for divisors
// below 2³⁰: src/render/wavefront.rs refuses images of more pixels.
fn linear_pixel(l: u32) -> u32 {
    return div_mod(l, pixel_count()).y;
}

fn linear_sample(l: u32) -> u32 {
    return batch.sample_index + div_mod(l, pixel_count()).x;
}

// The camera ray of slot l's pixel sample (box filter: uniform in the pixel), and its random
// stream, seeded by (pixel, sample index, seed) alone.
fn camera_sample(l: u32, rng: ptr<function, u32>) -> CameraRay {
    let pixel = linear_pixel(l);
    *rng = rng_init(pixel, linear_sample(l), globals.seed);
    let xy = div_mod(pixel, globals.width);
    let px = vec2f(f32(xy.y), f32(xy.x));
    let raster = px + rng_next2(rng);
    let lens = rng_next2(rng);
    return camera_ray(raster, lens);
}

// The splat slot of pixel `pixel` in the layer of linear index l.
fn splat_slot(l: u32, pixel: u32) -> u32 {
    return div_mod(l, pixel_count()).x * pixel_count() + pixel;
}
