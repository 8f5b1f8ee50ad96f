// Trowbridge–Reitz (GGX) microfacets with α = roughness² (glTF), height-correlated Smith
// masking-shadowing (glTF's V_GGX), visible-normal sampling (Heitz 2018), and exact dielectric
// Fresnel. Local frame: z is the shading normal. Follows pbrt-v4's TrowbridgeReitzDistribution.

fn ggx_d(h: vec3f, alpha: f32) -> f32 {
    let a2 = alpha * alpha;
    let c2 = h.z * h.z;
    let d = c2 * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

fn ggx_lambda(w: vec3f, alpha: f32) -> f32 {
    let c2 = w.z * w.z;
    if !(c2 > 0.0) {
        return F32_MAX;
    }
    let t2 = max(0.0, 1.0 - c2) / c2;
    return 0.5 * (-1.0 + sqrt(1.0 + alpha * alpha * t2));
}

fn ggx_g1(w: vec3f, alpha: f32) -> f32 {
    return 1.0 / (1.0 + ggx_lambda(w, alpha));
}

// Height-correlated G2 = 1 / (1 + Λ(wo) + Λ(wi)); G2 / (4 |cos_o cos_i|) is glTF's V_GGX.
fn ggx_g(wo: vec3f, wi: vec3f, alpha: f32) -> f32 {
    return 1.0 / (1.0 + ggx_lambda(wo, alpha) + ggx_lambda(wi, alpha));
}

// Density of visible normals D_wo(h) = G1(wo) max(0, wo·h) D(h) / |wo.z|.
fn ggx_pdf_visible(wo: vec3f, h: vec3f, alpha: f32) -> f32 {
    let c = abs(wo.z);
    if !(c > 0.0) {
        return 0.0;
    }
    return ggx_g1(wo, alpha) * max(0.0, dot(wo, h)) * ggx_d(h, alpha) / c;
}

// Heitz 2018, "Sampling the GGX distribution of visible normals"; wo in the upper hemisphere.
fn ggx_sample_visible(wo_in: vec3f, alpha: f32, u: vec2f) -> vec3f {
    let wo = select(-wo_in, wo_in, wo_in.z >= 0.0);
    let vh = normalize(vec3f(alpha * wo.x, alpha * wo.y, wo.z));
    let lensq = vh.x * vh.x + vh.y * vh.y;
    var t1 = vec3f(1.0, 0.0, 0.0);
    if lensq > 0.0 {
        t1 = vec3f(-vh.y, vh.x, 0.0) / sqrt(lensq);
    }
    let t2 = cross(vh, t1);
    let r = sqrt(u.x);
    let phi = 2.0 * PI * u.y;
    let p1 = r * cos(phi);
    var p2 = r * sin(phi);
    let s = 0.5 * (1.0 + vh.z);
    p2 = (1.0 - s) * sqrt(max(0.0, 1.0 - p1 * p1)) + s * p2;
    let nh = p1 * t1 + p2 * t2 + sqrt(max(0.0, 1.0 - p1 * p1 - p2 * p2)) * vh;
    return normalize(vec3f(alpha * nh.x, alpha * nh.y, max(1e-6, nh.z)));
}

// Exact unpolarised Fresnel reflectance for a dielectric interface (pbrt-v4 FrDielectric);
// cos_i > 0 on the side the normal points to, eta = n_inside / n_outside.
fn fresnel_dielectric(cos_i_in: f32, eta_in: f32) -> f32 {
    var cos_i = clamp(cos_i_in, -1.0, 1.0);
    var eta = eta_in;
    if cos_i < 0.0 {
        eta = 1.0 / eta;
        cos_i = -cos_i;
    }
    let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0; // total internal reflection
    }
    let cos_t = sqrt(max(0.0, 1.0 - sin2_t));
    let r_parl = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    return 0.5 * (r_parl * r_parl + r_perp * r_perp);
}

fn schlick(f0: vec3f, f90: vec3f, c: f32) -> vec3f {
    let m = clamp(1.0 - c, 0.0, 1.0);
    let m2 = m * m;
    return f0 + (f90 - f0) * (m2 * m2 * m);
}

// Refraction of w about n (same side as w), relative eta = n_t / n_i; false under TIR.
fn refract_dir(w: vec3f, n: vec3f, eta: f32) -> vec4f {
    let cos_i = dot(n, w);
    let sin2_t = max(0.0, 1.0 - cos_i * cos_i) / (eta * eta);
    if sin2_t >= 1.0 {
        return vec4f(0.0);
    }
    let cos_t = sqrt(1.0 - sin2_t);
    return vec4f(-w / eta + (cos_i / eta - cos_t) * n, 1.0);
}
