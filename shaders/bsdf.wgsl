// BSDFs: eval, sample and pdf in both transport modes. Directions point away from the surface;
// wo is toward the previous vertex of the subpath being extended, wi toward the next. eval returns
// f·|cos θ_s| (shading normal), zero unless wo and wi are on the same geometric side (no leaks).
// Importance transport (light subpaths) multiplies by Veach's adjoint correction for shading
// normals (thesis eq. 5.17), |wo·ns| |wi·ng| / (|wo·ng| |wi·ns|), so that both directions of
// transport compute the same image.

const BSDF_LAMBERTIAN: u32 = 0u;

struct BsdfSample {
    wi: vec3f,
    weight: vec3f, // f·|cos θ_s| / pdf
    pdf: f32,
    ok: bool,
}

// Normals turned to the side of wo.
fn facing(n: vec3f, wo: vec3f, ng: vec3f) -> vec3f {
    return select(-n, n, dot(ng, wo) >= 0.0);
}

fn shading_correction(wo: vec3f, wi: vec3f, ng: vec3f, ns: vec3f) -> f32 {
    let den = abs(dot(wo, ng)) * abs(dot(wi, ns));
    if !(den > 0.0) {
        return 0.0;
    }
    return abs(dot(wo, ns)) * abs(dot(wi, ng)) / den;
}

fn bsdf_eval(m: Material, wo: vec3f, wi: vec3f, ng: vec3f, ns: vec3f, importance: bool) -> vec3f {
    let ngf = facing(ng, wo, ng);
    let nsf = facing(ns, wo, ng);
    let cos_s = dot(nsf, wi);
    if dot(ngf, wi) <= 0.0 || cos_s <= 0.0 || dot(nsf, wo) <= 0.0 {
        return vec3f(0.0);
    }
    var f = m.base_color * INV_PI * cos_s;
    if importance {
        f *= shading_correction(wo, wi, ng, ns);
    }
    return f;
}

fn bsdf_pdf(m: Material, wo: vec3f, wi: vec3f, ng: vec3f, ns: vec3f) -> f32 {
    let ngf = facing(ng, wo, ng);
    let nsf = facing(ns, wo, ng);
    let cos_s = dot(nsf, wi);
    if dot(ngf, wi) <= 0.0 || cos_s <= 0.0 || dot(nsf, wo) <= 0.0 {
        return 0.0;
    }
    return cos_s * INV_PI;
}

fn bsdf_sample(m: Material, wo: vec3f, ng: vec3f, ns: vec3f, u: vec2f, importance: bool) -> BsdfSample {
    var s = BsdfSample(vec3f(0.0), vec3f(0.0), 0.0, false);
    let ngf = facing(ng, wo, ng);
    let nsf = facing(ns, wo, ng);
    if dot(nsf, wo) <= 0.0 {
        return s; // wo below the shading hemisphere: eval would be 0 for every wi
    }
    let local = sample_cosine_hemisphere(u);
    let wi = normalize(basis(nsf) * local);
    let cos_s = dot(nsf, wi);
    if dot(ngf, wi) <= 0.0 || cos_s <= 0.0 {
        return s; // below the geometric surface: the path ends (shading normals are an approximation)
    }
    s.wi = wi;
    s.pdf = cos_s * INV_PI;
    s.weight = m.base_color; // (ρ/π)·cos / (cos/π)
    if importance {
        s.weight *= shading_correction(wo, wi, ng, ns);
    }
    s.ok = true;
    return s;
}
