// A batch covers slots batch_start … batch_start + batch_size of the linear index
// layer · (W·H) + pixel: one pass over part of the image, or (small images) several whole
// passes at once, `passes` layers, each layer one sample per pixel (sample_index + layer).
fn pixel_count() -> u32 {
    return globals.width * globals.height;
}

fn linear_pixel(l: u32) -> u32 {
    return l % pixel_count();
}

fn linear_sample(l: u32) -> u32 {
    return batch.sample_index + l / pixel_count();
}

// The splat slot of pixel `pixel` in the layer of linear index l.
fn splat_slot(l: u32, pixel: u32) -> u32 {
    return (l / pixel_count()) * pixel_count() + pixel;
}
