// generate_light: one light subpath per slot (sample_le), with SmallVCM's initial MIS quantities
// [tech. rep. (31)-(33)], delta lights [(48)-(50)]. Light tracing alone also connects the light
// point itself to the camera (s = 1, t = 1), so that directly visible area emitters appear.
// Point lights stay invisible to the camera, as in path tracing (and pbrt, Mitsuba).
@compute @workgroup_size(WORKGROUP)
fn generate_light(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i == 0u {
        start_queues(batch.batch_size);
    }
    if i >= batch.batch_size {
        return;
    }
    let slot = batch.batch_start + i;
    // A stream of its own, independent of the camera subpath of the same pixel and sample.
    var rng = rng_init(linear_pixel(slot), linear_sample(slot), globals.seed ^ 0x9e3779b9u);
    vertex_count[i] = 0u;
    let u_sel = rng_next(&rng);
    let u_pos = rng_next2(&rng);
    let u_dir = vec3f(rng_next(&rng), rng_next2(&rng));
    let e = sample_le(u_sel, u_pos, u_dir);
    var path = SubpathState(vec3f(0.0), slot, vec3f(0.0, 0.0, 1.0), 1u, vec3f(0.0), 0.0, 0.0, rng, 0u, 0.0, 0.0, 0u, 0u, 0u);
    queue_in[i] = i;
    if !e.ok {
        paths[i] = path; // beta 0: shade_light ends it
        return;
    }
    if !BDPT && !e.is_delta && !e.is_infinite {
        var u_lens = vec2f(0.5);
        if THIN_LENS {
            u_lens = rng_next2(&rng);
        }
        connect_light_point(e, slot, u_lens);
    }
    path.origin = offset_ray_origin(e.p, e.p_err, e.n, e.dir);
    path.dir = e.dir;
    path.beta = e.le * (e.cos_l / e.pdf_emit);
    let b0 = max3(path.beta);
    path.rr_norm = select(0.0, min(1.0 / b0, F32_MAX), b0 > 0.0);
    path.dvcm = mis(e.pdf_pos / e.pdf_emit);
    path.dvc = select(mis(e.cos_l / e.pdf_emit), 0.0, e.is_delta);
    if VERTEX_MERGING {
        path.dvm = path.dvc * merge_params().vc_weight; // [tech. rep. (33)]
    }
    path.flags = select(0u, SUBPATH_INFINITE, e.is_infinite);
    paths[i] = path;
}

// s = 1, t = 1: Le(y → camera) · G · We / (pmf · pdf_pos), as a splat (weight 1: light tracing).
fn connect_light_point(e: EmissionSample, slot: u32, u_lens: vec2f) {
    let ch = camera_connect(e.p, u_lens);
    if !ch.ok {
        return;
    }
    let to_cam = ch.lens - e.p;
    let r2 = dot(to_cam, to_cam);
    if !(r2 > 0.0) {
        return;
    }
    let w_cam = to_cam / sqrt(r2);
    if !light_face_emits(e, w_cam) {
        return;
    }
    let cos_l = abs(dot(e.n, w_cam));
    let origin = offset_ray_origin(e.p, e.p_err, e.n, w_cam);
    let c = e.le * cos_l / (e.pdf_pos * globals.pixel_area * ch.cos_theta * ch.cos_theta * ch.cos_theta * r2 * globals.light_paths);
    push_connection(ConnectionRay(origin, 1.0 - 1e-4, ch.lens - origin, splat_slot(slot, raster_to_pixel(ch.raster)), c, 1u | (1u << 16u), 1.0, 0u, 0u, 0u));
}

// Whether the emitter sampled by `e` sends light along w (front face only unless double-sided).
fn light_face_emits(e: EmissionSample, w: vec3f) -> bool {
    // For double-sided emitters e.n is the sampled face, but either face emits: the sign of w·n
    // only picks which; for one-sided ones e.n is the geometric normal.
    return e.double_sided || dot(e.n, w) > 0.0;
}
