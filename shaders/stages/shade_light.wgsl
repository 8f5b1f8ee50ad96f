// shade_light: a light subpath vertex. Completes the MIS quantities for the hit [tech. rep.
// (31)-(33)], stores the vertex for BDPT, connects it to the camera (t = 1, a splat), and
// samples the next direction in importance transport [(34)-(36)].
@compute @workgroup_size(WORKGROUP)
fn shade_light(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= atomicLoad(&counters[Q_RAYS]) {
        return;
    }
    let p = queue_in[i];
    var path = paths[p];
    let hit = hits[p];
    if hit.tri == MISS || !(max3(path.beta) > 0.0) {
        return;
    }
    let si = make_interaction(hit);
    let m = material_at(load_material(si.material), hit.tri, hit.b1, hit.b2);
    let wo = -path.dir;
    if !arrive(&path, si, m, hit.t) {
        return;
    }
    let k = path.length;
    let delta = is_delta_bsdf(m);
    // Stored compactly: a delta vertex (never connected) takes no slot, so slots 0 .. count − 1
    // are exactly this subpath's connectable vertices, in order of length. A connection adds an
    // edge (k + 1 ≤ D), a merge does not (k ≤ D).
    let stored = vertex_count[p];
    let usable = k + select(1u, 0u, VERTEX_MERGING) <= globals.max_depth;
    if BDPT && !delta && usable && stored < globals.max_light_vertices {
        light_vertices[p * globals.max_light_vertices + stored] =
            LightVertex(si.p, si.material, si.ng, k, si.ns, path.dvcm, wo, path.dvc, path.beta, max3(si.p_err), hit.tri, hit.b1, hit.b2, path.dvm);
        vertex_count[p] = stored + 1u;
    }
    var rng = path.rng;
    if (!BDPT || VERTEX_CONNECTION) && !delta && k <= globals.max_depth {
        var u_lens = vec2f(0.5);
        if THIN_LENS {
            u_lens = rng_next2(&rng);
        }
        connect_to_camera(path, si, m, wo, u_lens);
    }
    if k + 1u > globals.max_depth {
        return;
    }
    path.rng = rng;
    extend_subpath(p, path, m, si, wo, true);
}

// t = 1 [tech. rep. (46)-(47)]: splat β · f · We-factor into the pixel the vertex projects to.
fn connect_to_camera(path: SubpathState, si: Interaction, m: Material, wo: vec3f, u_lens: vec2f) {
    let ch = camera_connect(si.p, u_lens);
    if !ch.ok {
        return;
    }
    let to_cam = ch.lens - si.p;
    let r2 = dot(to_cam, to_cam);
    if !(r2 > 0.0) {
        return;
    }
    let w_cam = to_cam / sqrt(r2);
    let f = bsdf_eval(m, wo, w_cam, si.ng, si.ns, true);
    if !(max3(f) > 0.0) {
        return;
    }
    var w = 1.0;
    if BDPT {
        let pdf_rev = bsdf_pdf(m, w_cam, wo, si.ng, si.ns);
        let camera_pdf_a = camera_pdf_w(ch.cos_theta) * abs(dot(si.ng, w_cam)) / r2;
        let w_light = mis(camera_pdf_a / globals.light_paths) * (merge_params().vm_weight + path.dvcm + path.dvc * mis(pdf_rev));
        w = mis_weight(w_light, 0.0);
    }
    let c3 = ch.cos_theta * ch.cos_theta * ch.cos_theta;
    let c = path.beta * f * (w / (globals.pixel_area * c3 * r2 * globals.light_paths));
    let o = offset_ray_origin(si.p, si.p_err, si.ng, w_cam);
    push_connection(ConnectionRay(o, 1.0 - 1e-4, ch.lens - o, splat_slot(path.pixel, raster_to_pixel(ch.raster)), c, (path.length + 1u) | (1u << 16u), w, 0u, 0u, 0u));
}
