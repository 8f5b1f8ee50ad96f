// Lights: area (emissive triangles) and point lights, chosen ∝ power through one alias table,
// the same distribution for next-event estimation and MIS everywhere.

override HAS_AREA_LIGHTS: bool = true;
override HAS_POINT_LIGHTS: bool = true;

struct LightSample {
    p: vec3f,       // point on the light
    n: vec3f,       // light's surface normal (0 for point lights)
    p_err: vec3f,   // rounding error bound of p
    li: vec3f,      // Le (area) or I / r² (point): radiance-equivalent arriving at the reference point
    pdf: f32,       // solid-angle pdf w.r.t. the reference point, selection included; for delta lights the pmf
    is_delta: bool,
}

// Le of an emitter seen from direction w (pointing away from the surface): front face only
// unless double-sided (scene-semantics.md).
fn area_le(light: Light, ng: vec3f, w: vec3f) -> vec3f {
    if light.double_sided == 0u && dot(ng, w) <= 0.0 {
        return vec3f(0.0);
    }
    return light.emission;
}

fn sample_li(ref_p: vec3f, u_sel: f32, u: vec2f) -> LightSample {
    var s = LightSample(vec3f(0.0), vec3f(0.0), vec3f(0.0), vec3f(0.0), 0.0, false);
    if globals.light_count == 0u {
        return s;
    }
    let light = lights[sample_alias(u_sel, globals.light_count)];
    if HAS_POINT_LIGHTS && light.kind == LIGHT_POINT {
        let d = light.position - ref_p;
        let r2 = dot(d, d);
        if r2 > 0.0 {
            s.p = light.position;
            s.li = light.emission / r2;
            s.pdf = light.pmf;
            s.is_delta = true;
        }
        return s;
    }
    if HAS_AREA_LIGHTS && light.kind == LIGHT_AREA {
        let p0 = tri_vertex(light.tri, 0u);
        let p1 = tri_vertex(light.tri, 1u);
        let p2 = tri_vertex(light.tri, 2u);
        let b = sample_uniform_triangle(u);
        let b0 = 1.0 - b.x - b.y;
        s.p = b0 * p0 + b.x * p1 + b.y * p2;
        s.p_err = gamma(6.0) * (abs(b0 * p0) + abs(b.x * p1) + abs(b.y * p2));
        s.n = normalize(cross(p1 - p0, p2 - p0));
        let d = s.p - ref_p;
        let r2 = dot(d, d);
        let cos_l = abs(dot(s.n, d)) / sqrt(r2);
        if r2 > 0.0 && cos_l > 0.0 && light.area > 0.0 {
            s.li = area_le(light, s.n, -d);
            // Area measure → solid angle: dA = r² dω / |cos θ_l|.
            s.pdf = light.pmf * r2 / (cos_l * light.area);
            if !(s.pdf < F32_MAX) {
                s.pdf = 0.0;
            }
        }
    }
    return s;
}

// Solid-angle pdf with which sample_li would have chosen point p_l (normal n_l) on area light `id`.
fn pdf_li_area(id: u32, ref_p: vec3f, p_l: vec3f, n_l: vec3f) -> f32 {
    let light = lights[id];
    let d = p_l - ref_p;
    let r2 = dot(d, d);
    let cos_l = abs(dot(n_l, d)) / sqrt(r2);
    if !(cos_l > 0.0) || light.area <= 0.0 {
        return 0.0;
    }
    return light.pmf * r2 / (cos_l * light.area);
}
