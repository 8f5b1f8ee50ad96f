// MIS for light tracing and BDPT: SmallVCM's recursive quantities dVCM and dVC (Georgiev,
// "Implementing Vertex Connection and Merging", 2012), vertex merging off. Each pdf or pdf ratio
// passes through mis(): the balance heuristic, or the power heuristic with β = 2.

override MIS_POWER: bool = false;
override BDPT: bool = true;
// BDPT's s ≥ 2 connections through the light vertex cache (`--connections cache`).
override LIGHT_VERTEX_CACHE: bool = false;

fn mis(x: f32) -> f32 {
    if MIS_POWER {
        return x * x;
    }
    return x;
}

// 1 / (sum of relative strategy weights), guarded: a non-finite sum gives weight 0, never NaN.
fn mis_weight(w_light: f32, w_camera: f32) -> f32 {
    let s = w_light + 1.0 + w_camera;
    if !(s < F32_MAX) || !(s >= 1.0) {
        return select(0.0, 1.0, s == 1.0);
    }
    return 1.0 / s;
}

// The subpath's MIS quantities after sampling bs at this vertex [tech. rep. (34)-(36)]; a delta
// lobe [(53)-(55)]: dVCM = 0 (no strategy can end here) and dVC picks up only the cosine, since
// its forward and reverse pdfs are the same lobe probability and cancel.
fn advance_mis(path: ptr<function, SubpathState>, m: Material, si: Interaction, wo: vec3f, bs: BsdfSample) {
    let cos_out = abs(dot(si.ng, bs.wi));
    if bs.delta {
        (*path).dvcm = 0.0;
        (*path).dvc *= mis(cos_out);
        return;
    }
    let pdf_rev = bsdf_pdf(m, bs.wi, wo, si.ng, si.ns);
    (*path).dvc = mis(cos_out / bs.pdf) * ((*path).dvc * mis(pdf_rev) + (*path).dvcm);
    (*path).dvcm = mis(1.0 / bs.pdf);
}

// A subpath arrives at si after a segment of length t: Beer–Lambert if it travelled inside a
// solid dielectric, and the MIS quantities completed for the hit [tech. rep. (31)-(33)] — no
// 1/r² for the first segment from a light at infinity (SmallVCM §5.1). False: nothing to do here
// (a grazing hit).
fn arrive(path: ptr<function, SubpathState>, si: Interaction, m: Material, t: f32) -> bool {
    let wo = -(*path).dir;
    if HAS_ABSORPTION && m.kind == MAT_DIELECTRIC && dot(si.ng, wo) < 0.0 {
        (*path).beta *= exp(-m.sigma * t);
    }
    let cos_in = abs(dot(si.ng, wo));
    if !(cos_in > 0.0) {
        return false;
    }
    if (*path).length > 1u || ((*path).flags & SUBPATH_INFINITE) == 0u {
        (*path).dvcm *= mis(t * t);
    }
    (*path).dvcm /= mis(cos_in);
    (*path).dvc /= mis(cos_in);
    return true;
}
