// MIS for light tracing, BDPT and VCM: SmallVCM's recursive quantities dVCM, dVC and dVM
// (Georgiev, "Implementing Vertex Connection and Merging", 2012). Each pdf or pdf ratio passes
// through mis(): the balance heuristic, or the power heuristic with β = 2.

override MIS_POWER: bool = false;
// Camera subpaths against stored light vertices (BDPT, VCM, PPM); false: light tracing.
override BDPT: bool = true;
// BDPT's s ≥ 2 connections through the light vertex cache (`--connections cache`).
override LIGHT_VERTEX_CACHE: bool = false;
// Vertex merging (VCM, PPM) and vertex connection (BDPT, VCM; off: PPM, merging only).
override VERTEX_MERGING: bool = false;
override VERTEX_CONNECTION: bool = true;

// Merging only, SmallVCM's PPM mode: one merge at the first non-specular camera vertex, weight 1.
fn ppm() -> bool {
    return VERTEX_MERGING && !VERTEX_CONNECTION;
}

// One iteration's merging constants [tech. rep. §4.2]: radius r, MIS factors mis(η_VCM) and
// mis(1/η_VCM), and the density estimate's 1/(π r² N_VM), with η_VCM = π r² N_VM / N_VC.
struct MergeParams {
    radius: f32,
    vm_weight: f32,
    vc_weight: f32,
    vm_norm: f32,
}

// The batch's iteration: r_i = r₀ · i^((α − 1)/2) and η_VCM, computed once per batch on the host
// (`Renderer::batch_params`, where the formulas are).
fn merge_params() -> MergeParams {
    if !VERTEX_MERGING {
        return MergeParams(0.0, 0.0, 0.0, 0.0);
    }
    return MergeParams(batch.merge_radius, batch.vm_weight, batch.vc_weight, batch.vm_norm);
}

// The light vertex cache's connection density n_c = E[N_c] · N_L / |C| (`--connection-density`):
// a camera vertex connects to n_c · |C| / N_L cached vertices on average, so the s ≥ 2, t ≥ 2
// strategies take n_c samples per path where s = 0, s = 1 and t = 1 take one. The balance
// heuristic then weighs each strategy by its count, n_i p_i / Σ_k n_k p_k (Veach 1997, (9.13)).
// dVCM and dVC are kept relative to a connection: the terms of s = 0 and s = 1 (the light
// subpath's start) and of t = 1 (the camera subpath's start) enter divided by mis(n_c), and the
// weights of s = 0, s = 1 and t = 1 multiply their sums by mis(n_c). Paired connections: 1.
fn connection_density() -> f32 {
    if LIGHT_VERTEX_CACHE {
        return globals.connection_density;
    }
    return 1.0;
}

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
        if VERTEX_MERGING {
            (*path).dvm *= mis(cos_out);
        }
        return;
    }
    (*path).flags &= ~SUBPATH_SPECULAR;
    let pdf_rev = bsdf_pdf(m, bs.wi, wo, si.ng, si.ns);
    if VERTEX_MERGING {
        // [tech. rep. (35)-(36)] with merging: η_VCM and 1/η_VCM enter dVC and dVM.
        let mp = merge_params();
        let k = mis(cos_out / bs.pdf);
        let dvc = (*path).dvc;
        (*path).dvc = k * (dvc * mis(pdf_rev) + (*path).dvcm + mp.vm_weight);
        (*path).dvm = k * ((*path).dvm * mis(pdf_rev) + (*path).dvcm * mp.vc_weight + 1.0);
    } else {
        (*path).dvc = mis(cos_out / bs.pdf) * ((*path).dvc * mis(pdf_rev) + (*path).dvcm);
    }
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
    if VERTEX_MERGING {
        (*path).dvm /= mis(cos_in);
    }
    return true;
}
