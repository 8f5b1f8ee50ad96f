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
    var ray = CameraRay(globals.cam_pos, normalize(d));
    if THIN_LENS {
        // d has unit forward component, so the focus plane point is at focus_distance · d.
        let lens = globals.lens_radius * sample_concentric_disk(u_lens);
        let o = globals.cam_pos + lens.x * globals.cam_right + lens.y * globals.cam_up;
        let focus = globals.cam_pos + globals.focus_distance * d;
        // A pinhole camera of a thin-lens scene (the viewer can switch) keeps the pinhole ray:
        // chosen by select, since a branch on the uniform radius alone makes lavapipe rebuild
        // the shader at every bind (bvh.wgsl HAS_TRIANGLES).
        let thin = globals.lens_radius > 0.0;
        ray = CameraRay(select(ray.o, o, thin), select(ray.d, normalize(focus - o), thin));
    }
    return ray;
}

// Importance side of the pinhole camera (for light tracing and BDPT). With the image plane at
// distance 1, a direction w with cos θ = w·forward > 0 lands at raster position r(w); the
// camera ray pdf per pixel sample is 1 / (pixel_area · cos³θ) w.r.t. solid angle, and
// We = 1 / (pixel_area · cos⁴θ) per pixel (box filter): pbrt-v4 PerspectiveCamera::We.
struct CameraHit {
    raster: vec2f,
    cos_theta: f32,
    ok: bool,
}

fn camera_project(w: vec3f) -> CameraHit {
    var h = CameraHit(vec2f(0.0), 0.0, false);
    let c = dot(w, globals.cam_forward);
    if !(c > 0.0) {
        return h;
    }
    let d = w / c;
    let x = dot(d, globals.cam_right) / globals.tan_half_x;
    let y = dot(d, globals.cam_up) / globals.tan_half_y;
    h.raster = vec2f(0.5 * (x + 1.0) * f32(globals.width), 0.5 * (1.0 - y) * f32(globals.height));
    h.cos_theta = c;
    h.ok = h.raster.x >= 0.0 && h.raster.y >= 0.0 && h.raster.x < f32(globals.width) && h.raster.y < f32(globals.height);
    return h;
}

fn raster_to_pixel(r: vec2f) -> u32 {
    let x = min(u32(r.x), globals.width - 1u);
    let y = min(u32(r.y), globals.height - 1u);
    return y * globals.width + x;
}

// Where a scene point x is seen from: a point on the lens (uniform, pdf 1 / lens area; the
// pinhole for a zero aperture), and the raster position of the ray lens → x, found through its
// focus-plane point (pbrt-v4 PerspectiveCamera::SampleWi). With the lens area cancelling
// between We = 1 / (A_pixel · A_lens · cos⁴θ) and the lens pdf, a connection carries
// β f |cos_x| / (A_pixel cos³θ r²) for a thin lens as for a pinhole. Both t = 1 connections
// (light_path.wgsl) also need the unit direction x → lens and r²; ok is false when x is not
// seen or lies on the lens point itself (r² = 0).
struct CameraConnection {
    lens: vec3f,
    raster: vec2f,
    cos_theta: f32,
    // Unit direction from x to the lens point (0 when r2 = 0), and the squared distance.
    w: vec3f,
    r2: f32,
    ok: bool,
}

fn camera_connect(x: vec3f, u_lens: vec2f) -> CameraConnection {
    let h = camera_project(normalize(x - globals.cam_pos));
    var c = CameraConnection(globals.cam_pos, h.raster, h.cos_theta, vec3f(0.0), 0.0, h.ok);
    if THIN_LENS {
        let l = globals.lens_radius * sample_concentric_disk(u_lens);
        let lens = globals.cam_pos + l.x * globals.cam_right + l.y * globals.cam_up;
        let w = normalize(x - lens);
        let cw = dot(w, globals.cam_forward);
        // The focus-plane point on the ray, projected through the lens centre; none from
        // behind the lens (cw ≤ 0).
        let q = lens + w * (globals.focus_distance / cw);
        let ht = camera_project(normalize(q - globals.cam_pos));
        // Selected, not branched on the uniform radius (camera_ray says why).
        let thin = globals.lens_radius > 0.0;
        c.lens = select(c.lens, lens, thin);
        c.raster = select(c.raster, ht.raster, thin);
        c.cos_theta = select(c.cos_theta, cw, thin);
        c.ok = select(c.ok, ht.ok && cw > 0.0, thin);
    }
    let to_cam = c.lens - x;
    c.r2 = dot(to_cam, to_cam);
    let seen = c.r2 > 0.0;
    c.w = select(vec3f(0.0), to_cam / sqrt(select(1.0, c.r2, seen)), seen);
    c.ok = c.ok && seen;
    return c;
}

// Solid-angle pdf of the camera ray through direction cos θ (per pixel sample).
fn camera_pdf_w(cos_theta: f32) -> f32 {
    return 1.0 / (globals.pixel_area * cos_theta * cos_theta * cos_theta);
}
