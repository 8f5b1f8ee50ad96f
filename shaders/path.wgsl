// Path tracing's work at a path's start and at each of its vertices, shared by the wavefront
// stages (generate, shade) and the megakernel, which therefore compute the same bits.

// The camera path of batch slot i (its pixel sample: `camera_sample`).
fn start_path(i: u32) -> PathState {
    let slot = batch.batch_start + i;
    var rng = 0u;
    let ray = camera_sample(slot, &rng);
    return PathState(ray.o, slot, ray.d, 0u, vec3f(1.0), 0.0, vec3f(0.0), rng);
}

// A shadow ray with t_max = 0: none.
fn no_shadow_ray() -> ShadowRay {
    return ShadowRay(vec3f(0.0), 0.0, vec3f(0.0), 0u, vec3f(0.0), 0u);
}

// Shading of the path's hit (or of the environment it escaped to); true when it continues, its
// next-event shadow ray, if any, in *shadow.
fn shade_path(path: ptr<function, PathState>, p: u32, hit: Hit, shadow: ptr<function, ShadowRay>) -> bool {
    if hit.tri == MISS {
        shade_miss(path);
        return false;
    }
    return shade_surface(path, p, hit, shadow);
}

// The environment seen by a path that left the scene, MIS-weighted against its own next-event
// estimation.
fn shade_miss(path: ptr<function, PathState>) {
    if HAS_ENVIRONMENT {
        let eh = env_hit((*path).dir);
        var w = 1.0;
        if (*path).pdf_dir > 0.0 {
            w = power_heuristic((*path).pdf_dir, eh.pdf_li);
        }
        (*path).radiance += (*path).throughput * eh.le * w;
    }
}

// Emission with MIS, next-event estimation (its shadow ray into *shadow, unless none) and BSDF
// sampling with Russian roulette at the path's hit; true when the path continues.
fn shade_surface(path: ptr<function, PathState>, p: u32, hit: Hit, shadow: ptr<function, ShadowRay>) -> bool {
    var rng = (*path).rng;
    let si = make_interaction(hit);
    let m = material_at(load_material(si.material), hit.tri, hit.b1, hit.b2);
    let wo = -(*path).dir;
    // Beer–Lambert over the segment just travelled inside a solid dielectric.
    if HAS_ABSORPTION && m.kind == MAT_DIELECTRIC && dot(si.ng, wo) < 0.0 {
        (*path).throughput *= exp(-m.sigma * hit.t);
    }

    // s = 0 in BDPT terms: the path found an emitter by itself.
    if HAS_AREA_LIGHTS && si.light != NO_LIGHT {
        let le = area_le(load_light(si.light), si.ng, wo) * emission_scale(m, hit.tri, hit.b1, hit.b2);
        if any(le > vec3f(0.0)) {
            var w = 1.0;
            if (*path).pdf_dir > 0.0 {
                w = power_heuristic((*path).pdf_dir, pdf_li_area(si.light, (*path).origin, si.p, si.ng));
            }
            (*path).radiance += (*path).throughput * le * w;
        }
    }
    if (*path).depth >= globals.max_depth {
        return false;
    }

    // Next-event estimation.
    let u_sel = rng_next(&rng);
    let u_light = vec3f(rng_next(&rng), rng_next2(&rng));
    if (HAS_AREA_LIGHTS || HAS_POINT_LIGHTS || HAS_DIRECTIONAL_LIGHTS || HAS_ENVIRONMENT) && HAS_LIGHTS && !is_delta_bsdf(m) {
        let ls = sample_li(si.p, u_sel, u_light);
        if ls.pdf > 0.0 && any(ls.li > vec3f(0.0)) {
            let wi = normalize(ls.p - si.p);
            let e = bsdf_evaluate(m, wo, wi, si.ng, si.ns, false);
            let f = e.f;
            if any(f > vec3f(0.0)) {
                var w = 1.0;
                if !ls.is_delta {
                    w = power_heuristic(ls.pdf, e.pdf_dir);
                }
                let contrib = (*path).throughput * f * ls.li * (w / ls.pdf);
                if is_finite3(contrib) {
                    let o = offset_ray_origin(si.p, si.p_err, si.ng, wi);
                    var target_p = ls.p;
                    if !ls.is_delta {
                        target_p = offset_ray_origin(ls.p, ls.p_err, ls.n, o - ls.p);
                    }
                    // Unnormalised direction: t in (0, 1 − ε) reaches just short of the light.
                    *shadow = ShadowRay(o, 1.0 - 1e-4, target_p - o, p, contrib, 0u);
                }
            }
        }
    }

    // BSDF sampling continues the path.
    let u_lobe = rng_next(&rng);
    let bs = bsdf_sample(m, wo, si.ng, si.ns, vec3f(u_lobe, rng_next2(&rng)), false);
    (*path).rng = rng;
    if !bs.ok {
        return false;
    }
    (*path).throughput *= bs.weight;
    (*path).depth += 1u;
    // Russian roulette (pbrt-v4): survive with probability max component of the throughput.
    if (*path).depth >= globals.rr_depth {
        let q = max(0.0, 1.0 - max3((*path).throughput));
        let killed = rng_next(&rng) < q;
        (*path).rng = rng;
        if killed {
            return false;
        }
        (*path).throughput /= 1.0 - q;
    }
    if !(max3((*path).throughput) > 0.0) || !is_finite3((*path).throughput) {
        return false;
    }
    (*path).origin = offset_ray_origin(si.p, si.p_err, si.ng, bs.wi);
    (*path).dir = bs.wi;
    (*path).pdf_dir = select(bs.pdf, 0.0, bs.delta); // after a delta lobe, emission counts fully
    return true;
}
