// BDPT's (VCM's, PPM's) camera subpaths: their start and the work at each of their vertices,
// shared by the wavefront stages (generate_camera, shade_camera) and the camera megakernel,
// which therefore compute the same bits.
//
// At a vertex: its MIS quantities are completed, then every strategy that ends there: s = 0 (the
// subpath found an emitter) [tech. rep. (42)-(43)], s = 1 (a light sample) [(44)-(45)], s ≥ 2
// (connections to each stored vertex of the paired light subpath, or through the light vertex
// cache) [(40)-(41)], merges with the light vertices within r (merging.wgsl) [(38)-(39)]; then
// the next direction is sampled in radiance transport [(34)-(36)]. PPM (merging only) merges at
// the first non-specular vertex and ends there, and counts emitters only where every vertex
// before was specular (SmallVCM).

// The camera subpath of batch slot i, with dVCM = N_L / p_camera and dVC = dVM = 0 [tech. rep.
// (31)-(33)]: the camera pdf is per pixel sample, N_L light subpaths per pass (light tracing's
// t = 1 splats them all into every pass). dVCM is t = 1's term, relative to a connection
// (mis.wgsl connection_density).
fn start_camera_path(i: u32) -> SubpathState {
    let slot = batch.batch_start + i;
    var rng = 0u;
    let ray = camera_sample(slot, &rng);
    let pdf_w = camera_pdf_w(dot(ray.d, globals.cam_forward));
    return SubpathState(ray.o, slot, ray.d, 1u, vec3f(1.0), mis(globals.light_paths / pdf_w) / mis(connection_density()), 0.0, rng, SUBPATH_SPECULAR, 1.0, 0.0);
}

// The s = 0 weight: 1 when seen directly; PPM counts only all-specular camera paths (weight 1),
// since its merges cover every other path.
fn emitter_weight(path: SubpathState, w_camera: f32) -> f32 {
    if path.length <= 1u {
        return 1.0;
    }
    if ppm() {
        return select(0.0, 1.0, (path.flags & SUBPATH_SPECULAR) != 0u);
    }
    return mis_weight(0.0, w_camera);
}

// A camera subpath vertex at the path's hit (or the environment it escaped to): every strategy
// that ends there, then the next direction; true when the subpath continues.
fn camera_vertex(path: ptr<function, SubpathState>, p: u32, hit: Hit) -> bool {
    let t = (*path).length + 1u; // camera subpath vertices including the camera
    if hit.tri == MISS {
        // s = 0 on the environment [tech. rep. (43)], before any MIS update (no hit point, and
        // no 1/r² for a light at infinity). Seen directly it has no other strategy: weight 1.
        if HAS_ENVIRONMENT && (*path).length - 1u <= globals.max_depth {
            let eh = env_hit((*path).dir);
            let w = emitter_weight(*path, mis(eh.pdf_li) * (*path).dvcm + mis(connection_density()) * mis(eh.pdf_emit) * (*path).dvc);
            if w > 0.0 {
                splat_contribution((*path).pixel, (*path).beta * eh.le * w, 0u, t, w);
            }
        }
        return false;
    }
    let si = make_interaction(hit);
    let m = material_at(load_material(si.material), hit.tri, hit.b1, hit.b2);
    let wo = -(*path).dir;
    if !arrive(path, si, m, hit.t) {
        return false;
    }

    // s = 0.
    if HAS_AREA_LIGHTS && si.light != NO_LIGHT && (*path).length - 1u <= globals.max_depth {
        let light = load_light(si.light);
        let le = area_le(light, si.ng, wo) * emission_scale(m, hit.tri, hit.b1, hit.b2);
        if any(le > vec3f(0.0)) {
            let direct_pdf_a = light.pmf / light.area;
            let emission_pdf_w = direct_pdf_a * pdf_le_dir_area(si.light, si.ng, wo);
            // dVC holds the connections' terms and t = 1's (mis.wgsl connection_density).
            let w = emitter_weight(*path, mis(direct_pdf_a) * (*path).dvcm + mis(connection_density()) * mis(emission_pdf_w) * (*path).dvc);
            if w > 0.0 {
                splat_contribution((*path).pixel, (*path).beta * le * w, 0u, t, w);
            }
        }
    }
    if (*path).length > globals.max_depth {
        return false;
    }
    var rng = (*path).rng;

    // s = 1.
    let u_sel = rng_next(&rng);
    let u_light = vec3f(rng_next(&rng), rng_next2(&rng));
    let delta = is_delta_bsdf(m);
    let mp = merge_params();
    if VERTEX_CONNECTION && (HAS_AREA_LIGHTS || HAS_POINT_LIGHTS || HAS_DIRECTIONAL_LIGHTS || HAS_ENVIRONMENT) && HAS_LIGHTS && !delta {
        let ls = sample_li(si.p, u_sel, u_light);
        if ls.pdf > 0.0 && any(ls.li > vec3f(0.0)) {
            let wi = normalize(ls.p - si.p);
            let e = bsdf_evaluate(m, wo, wi, si.ng, si.ns, false);
            let f = e.f;
            if any(f > vec3f(0.0)) {
                let bsdf_dir = e.pdf_dir;
                let bsdf_rev = e.pdf_rev;
                let cos_x = abs(dot(si.ng, wi));
                var w_light = 0.0; // a delta light cannot be hit by BSDF sampling
                if !ls.is_delta {
                    w_light = mis(bsdf_dir / ls.pdf);
                }
                let w_camera = mis(connection_density()) * mis(ls.emit_pdf_w * cos_x / (ls.direct_pdf_w * ls.cos_l)) * (mp.vm_weight + (*path).dvcm + (*path).dvc * mis(bsdf_rev));
                let w = mis_weight(w_light, w_camera);
                let c = (*path).beta * f * ls.li * (w / ls.pdf);
                var target_p = ls.p;
                let o = offset_ray_origin(si.p, si.p_err, si.ng, wi);
                if !ls.is_delta {
                    target_p = offset_ray_origin(ls.p, ls.p_err, ls.n, o - ls.p);
                }
                // The camera megakernel traces it with the next extension ray; the wavefront queues it.
                push_connection(ConnectionRay(o, target_p - o, (*path).pixel, c, 1u | (t << 16u), w), CONNECT_WITH_VERTEX);
            }
        }
    }

    // s ≥ 2: connections to stored light vertices (a delta vertex cannot be connected).
    if VERTEX_CONNECTION && !delta {
        if LIGHT_VERTEX_CACHE {
            // Davidovič et al. 2014: N_c vertices drawn uniformly from the light vertices of the
            // slot's cache group, N_c = n_c · |C| / N_L on average (rounded at random), so each
            // light subpath is connected n_c times in expectation (n_c = 1: as often as with
            // paired connections). Each connection counts 1 / n_c (connect_vertices) and the MIS
            // weights give these strategies n_c samples (connection_density). Groups are fixed
            // blocks of pixels of one pass (cache_group), so the image does not depend on how
            // the host cuts the work into batches.
            let g = cache_group((*path).pixel);
            let first = vertex_offsets[g.x];
            let total = vertex_offsets[g.y] - first;
            if total > 0u {
                let lambda = connection_density() * f32(total) / f32(g.y - g.x);
                let n_c = u32(lambda) + select(0u, 1u, rng_next(&rng) < fract(lambda));
                // The exit test at the bottom: gallivm (lavapipe) runs a loop's body to its end
                // under a mask after the last lane has left, a whole connection and its trace.
                if n_c > 0u {
                    var c = 0u;
                    loop {
                        let k = first + mul_hi(rng_next_u32(&rng), total);
                        let lv = load_light_vertex(vertex_offsets[batch.batch_size + 1u + k]);
                        if lv.length + (*path).length <= globals.max_depth {
                            connect_vertices(*path, si, m, wo, lv, t, mp);
                        }
                        c += 1u;
                        if c >= n_c {
                            break;
                        }
                    }
                }
            }
        } else {
            // The light subpath traced for this slot.
            let n_lv = vertex_count[p];
            if n_lv > 0u {
                var j = 0u;
                loop {
                    let lv = load_light_vertex(p * globals.max_light_vertices + j);
                    if lv.length + (*path).length > globals.max_depth {
                        break;
                    }
                    connect_vertices(*path, si, m, wo, lv, t, mp);
                    j += 1u;
                    if j >= n_lv {
                        break;
                    }
                }
            }
        }
    }

    // Merges (a delta vertex cannot merge: its BSDF has no density).
    if VERTEX_MERGING && !delta && mp.radius > 0.0 {
        merge_vertices(*path, si, m, wo, t, mp);
    }
    if ppm() && !delta {
        return false;
    }

    // Extend.
    (*path).rng = rng;
    return continue_subpath(path, m, si, wo, false);
}

// s ≥ 2 [tech. rep. (40)-(41)]: camera vertex si (t vertices) to light vertex lv.
fn connect_vertices(path: SubpathState, si: Interaction, m: Material, wo: vec3f, lv: LightVertex, t: u32, mp: MergeParams) {
    let d = lv.p - si.p;
    let r2 = dot(d, d);
    if !(r2 > 0.0) {
        return;
    }
    let dir = d / sqrt(r2);
    let e_c = bsdf_evaluate(m, wo, dir, si.ng, si.ns, false);
    let f_c = e_c.f;
    if !any(f_c > vec3f(0.0)) {
        return;
    }
    let ml = material_at(load_material(lv.material), lv.tri, lv.b1, lv.b2);
    let e_l = bsdf_evaluate(ml, lv.wo, -dir, lv.ng, lv.ns, true);
    let f_l = e_l.f;
    if !any(f_l > vec3f(0.0)) {
        return;
    }
    let c_dir_a = e_c.pdf_dir * abs(dot(lv.ng, dir)) / r2;
    let l_dir_a = e_l.pdf_dir * abs(dot(si.ng, dir)) / r2;
    let c_rev = e_c.pdf_rev;
    let l_rev = e_l.pdf_rev;
    let w_light = mis(c_dir_a) * (mp.vm_weight + lv.dvcm + lv.dvc * mis(l_rev));
    let w_camera = mis(l_dir_a) * (mp.vm_weight + path.dvcm + path.dvc * mis(c_rev));
    let w = mis_weight(w_light, w_camera);
    let c = path.beta * lv.beta * f_c * f_l * (w / (r2 * connection_density()));
    let seg = connection_between(si.p, si.p_err, si.ng, lv.p, vec3f(lv.p_err), lv.ng);
    push_connection(ConnectionRay(seg[0], seg[1], path.pixel, c, (lv.length + 1u) | (t << 16u), w), CONNECT_NOW);
}

// The light vertex cache group of linear slot l (passes.wgsl), as batch slots [x, y): the block
// of CACHE_GROUP pixels (src/render/wavefront.rs) of l's pass that holds l's pixel. The host
// cuts batches at group boundaries, so every group lies in one batch.
fn cache_group(l: u32) -> vec2u {
    let n = pixel_count();
    let layer = div_mod(l, n); // (pass layer, pixel): passes.wgsl linear_pixel's division
    let pass_start = layer.x * n;
    let lo = pass_start + (layer.y / CACHE_GROUP) * CACHE_GROUP;
    let hi = min(lo + CACHE_GROUP, pass_start + n);
    return vec2u(lo, hi) - batch.batch_start;
}
