// Light tracing's work at a light subpath's start and at each of its vertices (also BDPT's light
// subpaths), shared by the wavefront stages (generate_light, shade_light) and light tracing's
// megakernel, which therefore compute the same bits.

// The light subpath of batch slot i: sample_le, with SmallVCM's initial MIS quantities [tech.
// rep. (31)-(33)], delta lights [(48)-(50)]. Light tracing alone also connects the light point
// itself to the camera (s = 1, t = 1), so that directly visible area emitters appear. Point
// lights stay invisible to the camera, as in path tracing (and pbrt, Mitsuba). A failed sample
// has beta 0: light_vertex ends it.
fn start_light_path(i: u32) -> SubpathState {
    let slot = batch.batch_start + i;
    // A stream of its own, independent of the camera subpath of the same pixel and sample.
    var rng = rng_init(linear_pixel(slot), linear_sample(slot), globals.seed ^ 0x9e3779b9u);
    if BDPT {
        // Only BDPT's camera subpaths read the light vertices (a store is a lane loop on a CPU
        // adapter, run at every megakernel iteration under a mask).
        vertex_count[i] = 0u;
    }
    var u_sel = rng_next(&rng);
    // The pair that aims the first ray (sample_le's u_lead) is stratified over each cache
    // group's pixels (blocks of CACHE_GROUP: a camera vertex draws among one group's subpaths)
    // along a Morton curve, shifted at random per block and pass: unbiased, and neighbouring
    // pixels, which neighbouring lanes trace (slots.wgsl RUN_LANES), start in neighbouring
    // directions, so their traversals visit the same nodes. JIT instructions of light tracing
    // −13 to −28 % on the point, directional, environment and small area light scenes
    // (docs/performance.md, session 31).
    let pixel = linear_pixel(slot);
    let block = pixel / CACHE_GROUP;
    let n = min(CACHE_GROUP, pixel_count() - block * CACHE_GROUP);
    let l = pixel - block * CACHE_GROUP;
    var shift_rng = rng_init(block, linear_sample(slot), globals.seed ^ 0x2545f491u);
    let u_run = rng_next(&rng);
    let j = rng_next2(&rng);
    let shift = rng_next2(&shift_rng);
    var u_lead: vec2f;
    if STRATIFY_SELECTION {
        // Many lights (veach-mis: 2112 triangles): the selection is stratified instead, in 1D
        // over the group and shifted, so that neighbouring lanes start on neighbouring table
        // entries (a mesh's triangles lie in a row: nearby origins), the pair independent. Both
        // stratified along one curve would tie each triangle to a few directions: per pass the
        // emission comes in clumps (the image mean's spread 1.4× on veach-mis). Light tracing's
        // JIT instructions −6.1 % there (docs/performance.md, session 32); with one or two
        // lights the direction's strata pay more.
        u_sel = fract((f32(l) + u_sel) / f32(n) + rng_next(&shift_rng));
        u_lead = j;
    } else {
        u_lead = stratified_2d(l, n, u_run, j, shift);
    }
    let u = vec4f(rng_next2(&rng), rng_next2(&rng));
    let e = sample_le(u_sel, u_lead, u);
    var path = SubpathState(vec3f(0.0), slot, vec3f(0.0, 0.0, 1.0), 1u, vec3f(0.0), 0.0, 0.0, rng, 0u, 0.0, 0.0);
    if !e.ok {
        return path;
    }
    // Only an area light's point can be seen by the camera: without area lights the code goes.
    if !BDPT && HAS_AREA_LIGHTS && !e.is_delta && !e.is_infinite {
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
    // The s = 1 and s = 0 terms, relative to a connection (mis.wgsl connection_density).
    let n_c = mis(connection_density());
    path.dvcm = mis(e.pdf_pos / e.pdf_emit) / n_c;
    path.dvc = select(mis(e.cos_l / e.pdf_emit), 0.0, e.is_delta) / n_c;
    if VERTEX_MERGING {
        path.dvm = path.dvc * merge_params().vc_weight; // [tech. rep. (33)]
    }
    path.flags = select(0u, SUBPATH_INFINITE, e.is_infinite);
    return path;
}

// s = 1, t = 1: Le(y → camera) · G · We / (pmf · pdf_pos), as a splat (weight 1: light tracing).
fn connect_light_point(e: EmissionSample, slot: u32, u_lens: vec2f) {
    let ch = camera_connect(e.p, u_lens);
    let w_cam = ch.w;
    let r2 = ch.r2;
    if !ch.ok || !light_face_emits(e, w_cam) {
        return;
    }
    let cos_l = abs(dot(e.n, w_cam));
    let origin = offset_ray_origin(e.p, e.p_err, e.n, w_cam);
    let c = e.le * cos_l / (e.pdf_pos * globals.pixel_area * ch.cos_theta * ch.cos_theta * ch.cos_theta * r2 * globals.light_paths);
    push_connection(ConnectionRay(origin, ch.lens - origin, splat_slot(slot, raster_to_pixel(ch.raster)), c, 1u | (1u << 16u), 1.0), CONNECT_WITH_LIGHT_POINT);
}

// Whether the emitter sampled by `e` sends light along w (front face only unless double-sided).
fn light_face_emits(e: EmissionSample, w: vec3f) -> bool {
    // For double-sided emitters e.n is the sampled face, but either face emits: the sign of w·n
    // only picks which; for one-sided ones e.n is the geometric normal.
    return e.double_sided || dot(e.n, w) > 0.0;
}

// A light subpath vertex at the path's hit: completes the MIS quantities [tech. rep. (31)-(33)],
// stores the vertex for BDPT, connects it to the camera (t = 1, a splat), and samples the next
// direction in importance transport [(34)-(36)]; true when the subpath continues.
fn light_vertex(path: ptr<function, SubpathState>, p: u32, hit: Hit) -> bool {
    if hit.tri == MISS || !(max3((*path).beta) > 0.0) {
        return false;
    }
    let si = make_interaction(hit);
    let m = material_at(load_material(si.material), hit.tri, hit.b1, hit.b2);
    let wo = -(*path).dir;
    if !arrive(path, si, m, hit.t) {
        return false;
    }
    let k = (*path).length;
    let delta = is_delta_bsdf(m);
    // Stored compactly: a delta vertex (never connected) takes no slot, so slots 0 .. count − 1
    // are exactly this subpath's connectable vertices, in order of length. A connection adds an
    // edge (k + 1 ≤ D), a merge does not (k ≤ D).
    let stored = vertex_count[p];
    let usable = k + select(1u, 0u, VERTEX_MERGING) <= globals.max_depth;
    if BDPT && !delta && usable && stored < globals.max_light_vertices {
        store_light_vertex(p * globals.max_light_vertices + stored,
            LightVertex(si.p, si.material, si.ng, k, si.ns, (*path).dvcm, wo, (*path).dvc, (*path).beta, max3(si.p_err), hit.tri, hit.b1, hit.b2, (*path).dvm));
        vertex_count[p] = stored + 1u;
    }
    var rng = (*path).rng;
    if (!BDPT || VERTEX_CONNECTION) && !delta && k <= globals.max_depth {
        var u_lens = vec2f(0.5);
        if THIN_LENS {
            u_lens = rng_next2(&rng);
        }
        connect_to_camera(*path, si, m, wo, u_lens);
    }
    if k + 1u > globals.max_depth {
        return false;
    }
    (*path).rng = rng;
    return continue_subpath(path, m, si, wo, true);
}

// Whether a shading normal can differ from the geometric one.
const SHADING_NORMALS: bool = INTERPOLATED_NORMALS || NORMAL_MAPS;

// Light vertex i, member by member and only what the scene's features read back (load_light_vertex):
// the shading normal where one differs from ng, the hit's triangle and barycentrics where
// textures need them, dVM where merging does. lavapipe stores every member written, a lane loop
// per word.
fn store_light_vertex(i: u32, lv: LightVertex) {
    light_vertices[i].p = lv.p;
    light_vertices[i].material = lv.material;
    light_vertices[i].ng = lv.ng;
    light_vertices[i].length = lv.length;
    if SHADING_NORMALS {
        light_vertices[i].ns = lv.ns;
    }
    light_vertices[i].dvcm = lv.dvcm;
    light_vertices[i].wo = lv.wo;
    light_vertices[i].dvc = lv.dvc;
    light_vertices[i].beta = lv.beta;
    light_vertices[i].p_err = lv.p_err;
    if TEXTURES {
        light_vertices[i].tri = lv.tri;
        light_vertices[i].b1 = lv.b1;
        light_vertices[i].b2 = lv.b2;
    }
    if VERTEX_MERGING {
        light_vertices[i].dvm = lv.dvm;
    }
}

// Light vertex i as store_light_vertex left it: ns = ng where no shading normal differs from it.
fn load_light_vertex(i: u32) -> LightVertex {
    var lv = light_vertices[i];
    if !SHADING_NORMALS {
        lv.ns = lv.ng;
    }
    return lv;
}

// t = 1 [tech. rep. (46)-(47)]: splat β · f · We-factor into the pixel the vertex projects to.
fn connect_to_camera(path: SubpathState, si: Interaction, m: Material, wo: vec3f, u_lens: vec2f) {
    let ch = camera_connect(si.p, u_lens);
    if !ch.ok {
        return;
    }
    let w_cam = ch.w;
    let r2 = ch.r2;
    let e = bsdf_evaluate(m, wo, w_cam, si.ng, si.ns, true);
    let f = e.f;
    if !(max3(f) > 0.0) {
        return;
    }
    var w = 1.0;
    if BDPT {
        let pdf_rev = e.pdf_rev;
        let camera_pdf_a = camera_pdf_w(ch.cos_theta) * abs(dot(si.ng, w_cam)) / r2;
        let w_light = mis(connection_density()) * mis(camera_pdf_a / globals.light_paths) * (merge_params().vm_weight + path.dvcm + path.dvc * mis(pdf_rev));
        w = mis_weight(w_light, 0.0);
    }
    let c3 = ch.cos_theta * ch.cos_theta * ch.cos_theta;
    let c = path.beta * f * (w / (globals.pixel_area * c3 * r2 * globals.light_paths));
    let o = offset_ray_origin(si.p, si.p_err, si.ng, w_cam);
    push_connection(ConnectionRay(o, ch.lens - o, splat_slot(path.pixel, raster_to_pixel(ch.raster)), c, (path.length + 1u) | (1u << 16u), w), CONNECT_WITH_VERTEX);
}
