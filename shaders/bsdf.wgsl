// BSDFs of scene-semantics.md: evaluate, sample and pdf in both transport modes. Directions
// point away from the surface; wo is toward the previous vertex of the subpath being extended,
// wi toward the next. evaluate returns f·|cos θ_s| (shading normal) of the non-delta part with
// both densities; pdf is the solid-angle density of sample() producing wi (lobe choice
// included), non-delta part only.
// A delta lobe is reached only through sample(), which flags it. Geometric-side checks keep
// reflection on wo's side and transmission on the other (no light leaks through shading normals).
// Importance transport (light subpaths) multiplies by Veach's adjoint correction for shading
// normals (thesis eq. 5.17), |wo·ns| |wi·ng| / (|wo·ng| |wi·ns|); refraction scales radiance by
// 1/η² and importance not (Veach §5.2).

const MAT_LAMBERTIAN: u32 = 0u;
const MAT_PBR: u32 = 1u;        // glTF metal/dielectric mix: GGX specular over Lambertian
const MAT_DIELECTRIC: u32 = 2u; // solid glass (transmission + volume)
const MAT_THIN: u32 = 3u;       // thin-walled glass (transmission without volume)

// Below this α (roughness ≈ 0.01) a GGX lobe is a delta (mirror or perfect refraction).
const DELTA_ALPHA: f32 = 1e-4;

override HAS_PBR: bool = true;
override HAS_DIELECTRIC: bool = true;
override HAS_THIN: bool = true;
// Whether any metal/dielectric lobe can be rough, any has a diffuse base (metallic < 1), any glass
// can be rough (features.rs): without them the lobes are deltas and their code is left out, which
// counts on a CPU adapter, where every branch runs under a lane mask, taken or not.
override HAS_ROUGH_PBR: bool = true;
override HAS_PBR_DIFFUSE: bool = true;
override HAS_ROUGH_GLASS: bool = true;
// Whether any glass is glTF's transmission mix (its bsdf_evaluate runs bsdf_evaluate_1 twice more,
// its bsdf_sample a second bsdf_sample_1 and a whole bsdf_evaluate).
override HAS_TRANSMISSION_MIX: bool = true;
// Beer–Lambert inside solid dielectrics (applied by the shade stages to the segment just travelled).
override HAS_ABSORPTION: bool = true;

struct BsdfSample {
    wi: vec3f,
    weight: vec3f, // f·|cos θ_s| / pdf
    pdf: f32,      // for a delta lobe: the probability of choosing it
    ok: bool,
    delta: bool,
}

fn no_sample() -> BsdfSample {
    return BsdfSample(vec3f(0.0), vec3f(0.0), 0.0, false, false);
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

fn is_delta_bsdf(m: Material) -> bool {
    if m.kind == MAT_DIELECTRIC || m.kind == MAT_THIN {
        // A transmission mix has the metal/dielectric part's diffuse base: never all delta.
        return !is_rough_glass(m) && !is_transmission_mix(m);
    }
    return m.kind == MAT_PBR && !is_rough_pbr(m) && (!HAS_PBR_DIFFUSE || m.metallic >= 1.0);
}

// A GGX lobe with α at or above DELTA_ALPHA, where the scene has any.
fn is_rough_pbr(m: Material) -> bool {
    return HAS_ROUGH_PBR && m.alpha >= DELTA_ALPHA;
}

fn is_rough_glass(m: Material) -> bool {
    return HAS_ROUGH_GLASS && m.alpha >= DELTA_ALPHA;
}

// Relative index across the interface as seen from wo: entering a solid through its front face
// (the geometric normal's side) gives ior, leaving gives 1/ior; a thin wall is always entered.
fn eta_seen_from(m: Material, wo: vec3f, ng: vec3f) -> f32 {
    if m.kind == MAT_THIN || dot(ng, wo) >= 0.0 {
        return m.ior;
    }
    return 1.0 / m.ior;
}

// ---- glTF metal/dielectric mix (KHR_materials_specular's dielectric_f0, f90) ----

fn pbr_spec_color(m: Material, voh: f32) -> vec3f {
    let f_d = schlick(m.spec_f0, vec3f(m.spec_f90), voh);
    let f_m = schlick(m.base_color, vec3f(1.0), voh);
    return (1.0 - m.metallic) * f_d + m.metallic * f_m;
}

fn pbr_spec_probability(m: Material, cos_o: f32) -> f32 {
    if !HAS_PBR_DIFFUSE {
        return 1.0; // metallic 1 everywhere: wd = 0 below
    }
    let ws = average(pbr_spec_color(m, cos_o));
    let wd = average((1.0 - m.metallic) * (vec3f(1.0) - schlick(m.spec_f0, vec3f(m.spec_f90), cos_o)) * m.base_color);
    if !(wd > 0.0) {
        return 1.0;
    }
    if !(ws > 0.0) {
        return 0.0;
    }
    return clamp(ws / (ws + wd), 0.1, 0.9);
}

fn pbr_eval(m: Material, wo: vec3f, wi: vec3f) -> vec3f {
    let h = normalize(wo + wi);
    let voh = max(dot(wo, h), 0.0);
    var f = vec3f(0.0);
    if HAS_PBR_DIFFUSE {
        let f_d = schlick(m.spec_f0, vec3f(m.spec_f90), voh);
        f = (1.0 - m.metallic) * (vec3f(1.0) - f_d) * m.base_color * INV_PI;
    }
    if is_rough_pbr(m) {
        let spec = ggx_d(h, m.alpha) * ggx_g(wo, wi, m.alpha) / (4.0 * wo.z * wi.z);
        f += pbr_spec_color(m, voh) * spec;
    }
    return f * wi.z;
}

fn pbr_pdf(m: Material, wo: vec3f, wi: vec3f) -> f32 {
    let ps = pbr_spec_probability(m, wo.z);
    var pdf = 0.0;
    if HAS_PBR_DIFFUSE {
        pdf = (1.0 - ps) * wi.z * INV_PI;
    }
    if is_rough_pbr(m) {
        let h = normalize(wo + wi);
        pdf += ps * ggx_pdf_visible(wo, h, m.alpha) / (4.0 * max(dot(wo, h), 1e-8));
    }
    return pdf;
}

fn pbr_sample(m: Material, wo: vec3f, u: vec3f) -> BsdfSample {
    var s = no_sample();
    let ps = pbr_spec_probability(m, wo.z);
    var wi: vec3f;
    if !HAS_PBR_DIFFUSE || u.x < ps {
        if !is_rough_pbr(m) {
            s.wi = vec3f(-wo.x, -wo.y, wo.z);
            s.weight = pbr_spec_color(m, wo.z) / ps;
            s.pdf = ps;
            s.delta = true;
            s.ok = true;
            return s;
        }
        let h = ggx_sample_visible(wo, m.alpha, u.yz);
        wi = reflect(-wo, h);
    } else {
        wi = sample_cosine_hemisphere(u.yz);
    }
    if !(wi.z > 0.0) {
        return s;
    }
    s.wi = wi;
    s.pdf = pbr_pdf(m, wo, wi);
    if !(s.pdf > 0.0) {
        return no_sample();
    }
    s.weight = pbr_eval(m, wo, wi) / s.pdf;
    s.ok = true;
    return s;
}

// ---- rough dielectric (pbrt-v4 DielectricBxDF), frame z toward wo ----

// The generalised half vector of (wo, wi) and the relative eta of that event.
fn dielectric_half(wo: vec3f, wi: vec3f, etap_t: f32) -> vec4f {
    let reflect_event = wi.z > 0.0;
    let etap = select(etap_t, 1.0, reflect_event);
    var wm = wi * etap + wo;
    if dot(wm, wm) == 0.0 {
        return vec4f(0.0);
    }
    wm = normalize(wm);
    if wm.z < 0.0 {
        wm = -wm;
    }
    if dot(wm, wi) * wi.z < 0.0 || dot(wm, wo) * wo.z < 0.0 {
        return vec4f(0.0); // back-facing microfacet
    }
    return vec4f(wm, etap);
}

fn dielectric_eval(m: Material, wo: vec3f, wi: vec3f, etap_t: f32, importance: bool) -> vec3f {
    let hm = dielectric_half(wo, wi, etap_t);
    if hm.w == 0.0 {
        return vec3f(0.0);
    }
    let wm = hm.xyz;
    let etap = hm.w;
    let f = fresnel_dielectric(dot(wo, wm), etap_t);
    let dg = ggx_d(wm, m.alpha) * ggx_g(wo, wi, m.alpha);
    if wi.z > 0.0 {
        return vec3f(dg * f / (4.0 * wo.z * wi.z));
    }
    let denom = (dot(wi, wm) + dot(wo, wm) / etap);
    var ft = (1.0 - f) * dg * abs(dot(wi, wm) * dot(wo, wm) / (denom * denom * wo.z * wi.z));
    if !importance {
        ft /= etap * etap;
    }
    return m.base_color * ft;
}

fn dielectric_pdf(m: Material, wo: vec3f, wi: vec3f, etap_t: f32) -> f32 {
    let hm = dielectric_half(wo, wi, etap_t);
    if hm.w == 0.0 {
        return 0.0;
    }
    let wm = hm.xyz;
    let etap = hm.w;
    let r = fresnel_dielectric(dot(wo, wm), etap_t);
    let dv = ggx_pdf_visible(wo, wm, m.alpha);
    if wi.z > 0.0 {
        return dv / (4.0 * abs(dot(wo, wm))) * r;
    }
    let denom = dot(wi, wm) + dot(wo, wm) / etap;
    return dv * abs(dot(wi, wm)) / (denom * denom) * (1.0 - r);
}

fn dielectric_sample(m: Material, wo: vec3f, u: vec3f, etap_t: f32, importance: bool) -> BsdfSample {
    var s = no_sample();
    if !is_rough_glass(m) {
        // Smooth: mirror with probability F, refraction with 1 − F (exact Fresnel, TIR included).
        let r = fresnel_dielectric(wo.z, etap_t);
        if u.x < r {
            s.wi = vec3f(-wo.x, -wo.y, wo.z);
            s.weight = vec3f(1.0);
            s.pdf = r;
        } else {
            let t = refract_dir(wo, vec3f(0.0, 0.0, 1.0), etap_t);
            if t.w == 0.0 {
                return s;
            }
            s.wi = t.xyz;
            s.weight = m.base_color;
            if !importance {
                s.weight /= etap_t * etap_t;
            }
            s.pdf = 1.0 - r;
        }
        s.delta = true;
        s.ok = true;
        return s;
    }
    let wm = ggx_sample_visible(wo, m.alpha, u.yz);
    let r = fresnel_dielectric(dot(wo, wm), etap_t);
    var wi: vec3f;
    if u.x < r {
        wi = reflect(-wo, wm);
        if !(wi.z > 0.0) {
            return s;
        }
    } else {
        let t = refract_dir(wo, wm, etap_t);
        if t.w == 0.0 || !(t.z < 0.0) {
            return s;
        }
        wi = t.xyz;
    }
    s.wi = normalize(wi);
    s.pdf = dielectric_pdf(m, wo, s.wi, etap_t);
    if !(s.pdf > 0.0) {
        return no_sample();
    }
    s.weight = dielectric_eval(m, wo, s.wi, etap_t, importance) * abs(s.wi.z) / s.pdf;
    s.ok = true;
    return s;
}

// ---- thin-walled dielectric: reflect F, transmit (1 − F) straight through, tinted, no
// inter-reflection; a rough wall spreads the transmitted lobe as the reflected one, mirrored ----

fn mirror_z(w: vec3f) -> vec3f {
    return vec3f(w.x, w.y, -w.z);
}

fn thin_eval(m: Material, wo: vec3f, wi: vec3f) -> vec3f {
    let wr = select(mirror_z(wi), wi, wi.z > 0.0);
    let h = normalize(wo + wr);
    let f = fresnel_dielectric(dot(wo, h), m.ior);
    let spec = ggx_d(h, m.alpha) * ggx_g(wo, wr, m.alpha) / (4.0 * wo.z * wr.z);
    if wi.z > 0.0 {
        return vec3f(f * spec);
    }
    return m.base_color * ((1.0 - f) * spec);
}

fn thin_pdf(m: Material, wo: vec3f, wi: vec3f) -> f32 {
    let wr = select(mirror_z(wi), wi, wi.z > 0.0);
    let h = normalize(wo + wr);
    let f = fresnel_dielectric(dot(wo, h), m.ior);
    let p = ggx_pdf_visible(wo, h, m.alpha) / (4.0 * max(dot(wo, h), 1e-8));
    return p * select(1.0 - f, f, wi.z > 0.0);
}

fn thin_sample(m: Material, wo: vec3f, u: vec3f) -> BsdfSample {
    var s = no_sample();
    if !is_rough_glass(m) {
        let r = fresnel_dielectric(wo.z, m.ior);
        if u.x < r {
            s.wi = vec3f(-wo.x, -wo.y, wo.z);
            s.weight = vec3f(1.0);
            s.pdf = r;
        } else {
            s.wi = -wo;
            s.weight = m.base_color;
            s.pdf = 1.0 - r;
        }
        s.delta = true;
        s.ok = true;
        return s;
    }
    let h = ggx_sample_visible(wo, m.alpha, u.yz);
    let wr = reflect(-wo, h);
    if !(wr.z > 0.0) {
        return s;
    }
    let f = fresnel_dielectric(dot(wo, h), m.ior);
    s.wi = select(mirror_z(wr), wr, u.x < f);
    s.pdf = thin_pdf(m, wo, s.wi);
    if !(s.pdf > 0.0) {
        return no_sample();
    }
    s.weight = thin_eval(m, wo, s.wi) * abs(s.wi.z) / s.pdf;
    s.ok = true;
    return s;
}

// ---- dispatch ----

// Local frame about the shading normal turned to wo's geometric side.
fn shading_frame(wo: vec3f, ng: vec3f, ns: vec3f) -> mat3x3f {
    return basis(facing(ns, wo, ng));
}

// Geometric and shading sides agree for wi's event (reflection or transmission).
fn sides_ok(m: Material, wo: vec3f, wi: vec3f, ng: vec3f, lo: vec3f, li: vec3f) -> bool {
    let transmit_g = dot(ng, wo) * dot(ng, wi) < 0.0;
    let transmit_s = li.z < 0.0;
    if !(lo.z > 0.0) || transmit_g != transmit_s || li.z == 0.0 {
        return false;
    }
    return !transmit_g || m.kind == MAT_DIELECTRIC || m.kind == MAT_THIN;
}

fn bsdf_pdf_1(m: Material, wo: vec3f, wi: vec3f, ng: vec3f, ns: vec3f) -> f32 {
    return bsdf_pdf_kinds(m, wo, wi, ng, ns, false);
}

// bsdf_pdf_1, with `glass_only` (a constant at each call) leaving out the other kinds' code:
// bsdf_evaluate_1 takes a glass's reverse density from it.
fn bsdf_pdf_kinds(m: Material, wo: vec3f, wi: vec3f, ng: vec3f, ns: vec3f, glass_only: bool) -> f32 {
    let frame = shading_frame(wo, ng, ns);
    let lo = wo * frame;
    let li = wi * frame;
    if !sides_ok(m, wo, wi, ng, lo, li) {
        return 0.0;
    }
    var p = 0.0;
    if !glass_only && m.kind == MAT_LAMBERTIAN {
        p = li.z * INV_PI;
    } else if !glass_only && HAS_PBR && m.kind == MAT_PBR {
        p = pbr_pdf(m, lo, li);
    } else if HAS_DIELECTRIC && m.kind == MAT_DIELECTRIC && is_rough_glass(m) {
        p = dielectric_pdf(m, lo, li, eta_seen_from(m, wo, ng));
    } else if HAS_THIN && m.kind == MAT_THIN && is_rough_glass(m) {
        p = thin_pdf(m, lo, li);
    }
    return select(0.0, p, p < F32_MAX);
}

// f·|cos θ_s| of (wo → wi) with the solid-angle densities of sampling wi from wo (pdf_dir) and
// wo from wi (pdf_rev) in one call, as SmallVCM's BSDF::Evaluate: every connection and light
// sample needs all three. Reflection-only kinds share one frame and side test; a transmission
// event sees the surface from the other side, so glass takes its reverse density from bsdf_pdf_kinds.
struct BsdfEval {
    f: vec3f,
    pdf_dir: f32,
    pdf_rev: f32,
}

fn bsdf_evaluate_1(m: Material, wo: vec3f, wi: vec3f, ng: vec3f, ns: vec3f, importance: bool) -> BsdfEval {
    var e = BsdfEval(vec3f(0.0), 0.0, 0.0);
    let frame = shading_frame(wo, ng, ns);
    let lo = wo * frame;
    let li = wi * frame;
    if !sides_ok(m, wo, wi, ng, lo, li) {
        return e;
    }
    if m.kind == MAT_LAMBERTIAN {
        e = BsdfEval(m.base_color * INV_PI * li.z, li.z * INV_PI, lo.z * INV_PI);
    } else if HAS_PBR && m.kind == MAT_PBR {
        e = BsdfEval(pbr_eval(m, lo, li), pbr_pdf(m, lo, li), pbr_pdf(m, li, lo));
    } else if HAS_DIELECTRIC && m.kind == MAT_DIELECTRIC {
        if is_rough_glass(m) {
            let eta = eta_seen_from(m, wo, ng);
            e = BsdfEval(dielectric_eval(m, lo, li, eta, importance) * abs(li.z), dielectric_pdf(m, lo, li, eta), 0.0);
        }
    } else if HAS_THIN && m.kind == MAT_THIN {
        if is_rough_glass(m) {
            e = BsdfEval(thin_eval(m, lo, li) * abs(li.z), thin_pdf(m, lo, li), 0.0);
        }
    }
    if (HAS_DIELECTRIC || HAS_THIN) && is_rough_glass(m) && (m.kind == MAT_DIELECTRIC || m.kind == MAT_THIN) {
        e.pdf_rev = bsdf_pdf_kinds(m, wi, wo, ng, ns, true);
    }
    if importance {
        e.f *= shading_correction(wo, wi, ng, ns);
    }
    e.f = select(vec3f(0.0), e.f, is_finite3(e.f));
    e.pdf_dir = select(0.0, e.pdf_dir, e.pdf_dir < F32_MAX);
    e.pdf_rev = select(0.0, e.pdf_rev, e.pdf_rev < F32_MAX);
    return e;
}

fn bsdf_sample_1(m: Material, wo: vec3f, ng: vec3f, ns: vec3f, u: vec3f, importance: bool) -> BsdfSample {
    let frame = shading_frame(wo, ng, ns);
    let lo = wo * frame;
    if !(lo.z > 0.0) {
        return no_sample(); // wo below the shading hemisphere: nothing to scatter into
    }
    var s = no_sample();
    if m.kind == MAT_LAMBERTIAN {
        let li = sample_cosine_hemisphere(u.yz);
        s = BsdfSample(li, m.base_color, li.z * INV_PI, li.z > 0.0, false);
    } else if HAS_PBR && m.kind == MAT_PBR {
        s = pbr_sample(m, lo, u);
    } else if HAS_DIELECTRIC && m.kind == MAT_DIELECTRIC {
        s = dielectric_sample(m, lo, u, eta_seen_from(m, wo, ng), importance);
    } else if HAS_THIN && m.kind == MAT_THIN {
        s = thin_sample(m, lo, u);
    }
    if !s.ok {
        return no_sample();
    }
    let li = s.wi;
    s.wi = normalize(frame * li);
    if !sides_ok(m, wo, s.wi, ng, lo, li) {
        return no_sample(); // the sample crossed the geometric surface the wrong way
    }
    if importance {
        s.weight *= shading_correction(wo, s.wi, ng, ns);
    }
    if !is_finite3(s.weight) || !(s.pdf > 0.0) {
        return no_sample();
    }
    return s;
}

// ---- glTF's transmission mix (KHR_materials_transmission, factor t < 1) ----
// glTF: mix(dielectric(mix(diffuse, transmission, t)), metal, metallic) = W_g · glass +
// (1 − W_g) · metal/dielectric with W_g = t (1 − metallic) and that part's metallic
// m' = metallic / (1 − W_g) (the host stores W_g in `transmission` and m' in `metallic`).
// Sampling picks a part by its weight; a non-delta sample is weighted by the whole BSDF
// (one-sample MIS over the parts), a delta one keeps its weight at W times its probability.

fn is_transmission_mix(m: Material) -> bool {
    return HAS_TRANSMISSION_MIX && HAS_PBR && (m.kind == MAT_DIELECTRIC || m.kind == MAT_THIN) && m.transmission < 1.0;
}

fn mix_part(m: Material, glass: bool) -> Material {
    var p = m;
    if glass {
        p.transmission = 1.0;
    } else {
        p.kind = MAT_PBR;
    }
    return p;
}

fn bsdf_pdf(m: Material, wo: vec3f, wi: vec3f, ng: vec3f, ns: vec3f) -> f32 {
    if !is_transmission_mix(m) {
        return bsdf_pdf_1(m, wo, wi, ng, ns);
    }
    return m.transmission * bsdf_pdf_1(mix_part(m, true), wo, wi, ng, ns)
        + (1.0 - m.transmission) * bsdf_pdf_1(mix_part(m, false), wo, wi, ng, ns);
}

fn bsdf_evaluate(m: Material, wo: vec3f, wi: vec3f, ng: vec3f, ns: vec3f, importance: bool) -> BsdfEval {
    if !is_transmission_mix(m) {
        return bsdf_evaluate_1(m, wo, wi, ng, ns, importance);
    }
    let g = bsdf_evaluate_1(mix_part(m, true), wo, wi, ng, ns, importance);
    let b = bsdf_evaluate_1(mix_part(m, false), wo, wi, ng, ns, importance);
    let t = m.transmission;
    return BsdfEval(t * g.f + (1.0 - t) * b.f, t * g.pdf_dir + (1.0 - t) * b.pdf_dir, t * g.pdf_rev + (1.0 - t) * b.pdf_rev);
}

fn bsdf_sample(m: Material, wo: vec3f, ng: vec3f, ns: vec3f, u: vec3f, importance: bool) -> BsdfSample {
    if !is_transmission_mix(m) {
        return bsdf_sample_1(m, wo, ng, ns, u, importance);
    }
    let w = m.transmission;
    let glass = u.x < w;
    let ux = select((u.x - w) / max(1.0 - w, 1e-30), u.x / max(w, 1e-30), glass);
    var s = bsdf_sample_1(mix_part(m, glass), wo, ng, ns, vec3f(min(ux, 0.99999994), u.yz), importance);
    if !s.ok {
        return no_sample();
    }
    if s.delta {
        s.pdf *= select(1.0 - w, w, glass);
        return s;
    }
    let e = bsdf_evaluate(m, wo, s.wi, ng, ns, importance);
    let f = e.f;
    let pdf = e.pdf_dir;
    if !(pdf > 0.0) {
        return no_sample();
    }
    s.weight = f / pdf;
    s.pdf = pdf;
    if !is_finite3(s.weight) {
        return no_sample();
    }
    return s;
}
