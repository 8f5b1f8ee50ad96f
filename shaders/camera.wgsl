// Perspective camera: raster (0,0) is the image's top-left corner; the image plane at distance 1
// spans ±tan_half_x × ±tan_half_y. Uniform raster positions in a pixel give the box filter.

override THIN_LENS: bool = false;

struct CameraRay {
    o: vec3f,
    d: vec3f,
}

fn camera_ray(raster: vec2f, u_lens: vec2f) -> CameraRay {
    let ndc = vec2f(2.0 * raster.x / f32(globals.width) - 1.0, 1.0 - 2.0 * raster.y / f32(globals.height));
    let d = globals.cam_forward + ndc.x * globals.tan_half_x * globals.cam_right + ndc.y * globals.tan_half_y * globals.cam_up;
    if THIN_LENS && globals.lens_radius > 0.0 {
        // d has unit forward component, so the focus plane point is at focus_distance · d.
        let lens = globals.lens_radius * sample_concentric_disk(u_lens);
        let o = globals.cam_pos + lens.x * globals.cam_right + lens.y * globals.cam_up;
        let focus = globals.cam_pos + globals.focus_distance * d;
        return CameraRay(o, normalize(focus - o));
    }
    return CameraRay(globals.cam_pos, normalize(d));
}
