// Lights: area (emissive triangles) and point lights, chosen ∝ power through one alias table,
// the same distribution for next-event estimation and MIS everywhere.

override HAS_AREA_LIGHTS: bool = true;
override HAS_POINT_LIGHTS: bool = true;
override HAS_DIRECTIONAL_LIGHTS: bool = true;
// Whether the light table is not empty, and whether an environment light is in it
// (globals.env_light; the general pipelines' black placeholder environment is not): the host's
// facts as override constants, not branches on uniforms (bvh.wgsl HAS_TRIANGLES says why).
override HAS_LIGHTS: bool = true;
override HAS_ENV_LIGHT: bool = true;
// More than STRATIFY_SELECTION_LIGHTS (src/render/scene_gpu.rs) lights: a light subpath's
// selection is stratified, not its first direction (light_path.wgsl start_light_path).
override STRATIFY_SELECTION: bool = false;

// Walker–Vose alias table: O(1) choice of light i with probability pmf_i.
fn sample_alias(u: f32, n: u32) -> u32 {
    let x = u * f32(n);
    let i = min(u32(x), n - 1u);
    let up = min(x - f32(i), 0.99999994);
    let e = alias_entry(light_alias, i);
    return select(e.alias_index, i, up < e.q);
}


struct LightSample {
    p: vec3f,       // point on the light
    n: vec3f,       // light's surface normal (0 for point lights)
    p_err: vec3f,   // rounding error bound of p
    li: vec3f,      // Le (area) or I / r² (point): radiance-equivalent arriving at the reference point
    pdf: f32,       // solid-angle pdf w.r.t. the reference point, selection included; for delta lights the pmf
    is_delta: bool,
    // For BDPT's weights (SmallVCM's Illuminate outputs, without the pmf): the solid-angle pdf of
    // this sample (r² for a point light), the emission pdf toward the reference point
    // (position × direction), and the cosine at the light.
    direct_pdf_w: f32,
    emit_pdf_w: f32,
    cos_l: f32,
}

// Le of an emitter seen from direction w (pointing away from the surface): front face only
// unless double-sided (scene-semantics.md).
fn area_le(light: Light, ng: vec3f, w: vec3f) -> vec3f {
    if light.double_sided == 0u && dot(ng, w) <= 0.0 {
        return vec3f(0.0);
    }
    return light.emission;
}

// glTF's spot falloff along w (from the light): t² with t = clamp((cos θ − cos_outer)·scale, 0, 1).
fn spot_falloff(light: Light, w: vec3f) -> f32 {
    let t = clamp((dot(light.direction, w) - light.cos_outer) * light.spot_scale, 0.0, 1.0);
    return t * t;
}

// Spot lights emit into their outer cone, sampled uniformly in solid angle.
fn spot_cone_pdf(light: Light) -> f32 {
    return 1.0 / (2.0 * PI * max(1.0 - light.cos_outer, 1e-7));
}

// A point uniform in area on an emissive triangle: position, its rounding error bound, the
// geometric normal and the barycentrics (b1, b2) (for emissive textures).
struct AreaPoint {
    p: vec3f,
    p_err: vec3f,
    n: vec3f,
    b: vec2f,
}

fn sample_area_point(tri: u32, u: vec2f) -> AreaPoint {
    let p0 = tri_vertex(tri, 0u);
    let p1 = tri_vertex(tri, 1u);
    let p2 = tri_vertex(tri, 2u);
    let b = sample_uniform_triangle(u);
    let b0 = 1.0 - b.x - b.y;
    let p = b0 * p0 + b.x * p1 + b.y * p2;
    let p_err = gamma(6.0) * (abs(b0 * p0) + abs(b.x * p1) + abs(b.y * p2));
    return AreaPoint(p, p_err, normalize(cross(p1 - p0, p2 - p0)), b);
}

fn sample_li(ref_p: vec3f, u_sel: f32, u3: vec3f) -> LightSample {
    let u = u3.yz;
    var s = LightSample(vec3f(0.0), vec3f(0.0), vec3f(0.0), vec3f(0.0), 0.0, false, 0.0, 0.0, 0.0);
    if !HAS_LIGHTS {
        return s;
    }
    let light = load_light(sample_alias(u_sel, globals.light_count));
    if HAS_POINT_LIGHTS && (light.kind == LIGHT_POINT || light.kind == LIGHT_SPOT) {
        let d = light.position - ref_p;
        let r2 = dot(d, d);
        if r2 > 0.0 {
            s.p = light.position;
            s.li = light.emission / r2;
            s.pdf = light.pmf;
            s.is_delta = true;
            s.direct_pdf_w = r2;
            s.emit_pdf_w = 1.0 / (4.0 * PI);
            s.cos_l = 1.0;
            if light.kind == LIGHT_SPOT {
                s.li *= spot_falloff(light, -d / sqrt(r2));
                s.emit_pdf_w = select(0.0, spot_cone_pdf(light), dot(light.direction, -d) > light.cos_outer * sqrt(r2));
            }
        }
        return s;
    }
    if HAS_ENVIRONMENT && light.kind == LIGHT_ENV {
        let es = env_sample(u3);
        if es.w > 0.0 {
            s.p = ref_p + es.xyz * (2.0 * light.radius + distance(ref_p, light.position));
            s.li = env_le(es.xyz);
            s.pdf = light.pmf * es.w;
            s.direct_pdf_w = es.w;
            s.emit_pdf_w = es.w / (PI * light.radius * light.radius);
            s.cos_l = 1.0;
        }
        return s;
    }
    if HAS_DIRECTIONAL_LIGHTS && light.kind == LIGHT_DIRECTIONAL {
        // Irradiance E from −direction; the shadow ray runs to a point beyond the scene.
        let wi = -light.direction;
        s.p = ref_p + wi * (2.0 * light.radius + distance(ref_p, light.position));
        s.li = light.emission;
        s.pdf = light.pmf;
        s.is_delta = true;
        s.direct_pdf_w = 1.0;
        s.emit_pdf_w = 1.0 / (PI * light.radius * light.radius);
        s.cos_l = 1.0;
        return s;
    }
    if HAS_AREA_LIGHTS && light.kind == LIGHT_AREA {
        let ap = sample_area_point(light.tri, u);
        let b = ap.b;
        s.p = ap.p;
        s.p_err = ap.p_err;
        s.n = ap.n;
        let d = s.p - ref_p;
        let r2 = dot(d, d);
        let cos_l = abs(dot(s.n, d)) / sqrt(r2);
        if r2 > 0.0 && cos_l > 0.0 && light.area > 0.0 {
            s.li = area_le(light, s.n, -d) * emission_scale(load_material(tri_material(light.tri)), light.tri, b.x, b.y) * light_coverage(light.tri, b.x, b.y);
            // Area measure → solid angle: dA = r² dω / |cos θ_l|.
            s.pdf = light.pmf * r2 / (cos_l * light.area);
            if !(s.pdf < F32_MAX) {
                s.pdf = 0.0;
            }
            s.direct_pdf_w = r2 / (cos_l * light.area);
            s.cos_l = cos_l;
            let c = dot(s.n, -d) / sqrt(r2);
            s.emit_pdf_w = select(max(c, 0.0), 0.5 * abs(c), light.double_sided != 0u) * INV_PI / light.area;
        }
    }
    return s;
}

// Solid-angle pdf with which sample_li would have chosen point p_l (normal n_l) on area light `id`.
fn pdf_li_area(id: u32, ref_p: vec3f, p_l: vec3f, n_l: vec3f) -> f32 {
    let light = load_light(id);
    let d = p_l - ref_p;
    let r2 = dot(d, d);
    let cos_l = abs(dot(n_l, d)) / sqrt(r2);
    if !(cos_l > 0.0) || light.area <= 0.0 {
        return 0.0;
    }
    return light.pmf * r2 / (cos_l * light.area);
}

// Emission sampling for light subpaths (pbrt's sample_le): a light ∝ power, a point on it
// (uniform in area) and a direction (cosine-weighted about the emitting face; a double-sided
// emitter picks a face with probability 1/2; point lights emit uniformly over the sphere).
struct EmissionSample {
    p: vec3f,
    n: vec3f,          // emitting face's normal (0 for point lights)
    p_err: vec3f,
    dir: vec3f,
    le: vec3f,         // Le (area) or I (point)
    pdf_pos: f32,      // pmf · area pdf of the point (SmallVCM's directPdfA; pmf for a point light)
    pdf_emit: f32,     // pmf · pdf_pos · pdf_dir (SmallVCM's emissionPdfW)
    cos_l: f32,
    is_delta: bool,
    double_sided: bool,
    // From an infinitely distant light: the first segment has no 1/r² (SmallVCM §5.1).
    is_infinite: bool,
    ok: bool,
}

// u_lead is the pair that decides where a light subpath's first ray goes, stratified across
// neighbouring subpaths by the caller (start_light_path; with many lights it stratifies u_sel
// instead and u_lead is independent): the direction of point, spot and area
// lights, the point on the disk of directional lights and the environment (whose direction,
// through its alias table, takes u.xyz); an area light's point takes u.xy.
fn sample_le(u_sel: f32, u_lead: vec2f, u: vec4f) -> EmissionSample {
    var e = EmissionSample(vec3f(0.0), vec3f(0.0), vec3f(0.0), vec3f(0.0), vec3f(0.0), 0.0, 0.0, 0.0, false, false, false, false);
    if !HAS_LIGHTS {
        return e;
    }
    let light = load_light(sample_alias(u_sel, globals.light_count));
    if HAS_POINT_LIGHTS && light.kind == LIGHT_SPOT {
        let c = 1.0 - u_lead.x * (1.0 - light.cos_outer);
        let r = sqrt(max(0.0, 1.0 - c * c));
        let phi = 2.0 * PI * u_lead.y;
        e.p = light.position;
        e.dir = normalize(basis(light.direction) * vec3f(r * cos(phi), r * sin(phi), c));
        e.le = light.emission * spot_falloff(light, e.dir);
        e.pdf_pos = light.pmf;
        e.pdf_emit = light.pmf * spot_cone_pdf(light);
        e.cos_l = 1.0;
        e.is_delta = true;
        e.ok = light.pmf > 0.0 && max3(e.le) > 0.0;
        return e;
    }
    if HAS_POINT_LIGHTS && light.kind == LIGHT_POINT {
        let z = 1.0 - 2.0 * u_lead.x;
        let r = sqrt(max(0.0, 1.0 - z * z));
        let phi = 2.0 * PI * u_lead.y;
        e.p = light.position;
        e.dir = vec3f(r * cos(phi), r * sin(phi), z);
        e.le = light.emission;
        e.pdf_pos = light.pmf;
        e.pdf_emit = light.pmf / (4.0 * PI);
        e.cos_l = 1.0;
        e.is_delta = true;
        e.ok = light.pmf > 0.0;
        return e;
    }
    if HAS_ENVIRONMENT && light.kind == LIGHT_ENV {
        // A direction w from the map, then a point on the disk of the bounding sphere's radius
        // perpendicular to it, outside the sphere; the light travels along −w (SmallVCM's
        // BackgroundLight::Emit).
        let es = env_sample(u.xyz);
        if !(es.w > 0.0) {
            return e;
        }
        let w = es.xyz;
        let r = light.radius;
        let frame = basis(w);
        let d = r * sample_concentric_disk(u_lead);
        e.p = light.position + w * r + frame[0] * d.x + frame[1] * d.y;
        e.dir = -w;
        e.le = env_le(w);
        e.pdf_pos = light.pmf * es.w;
        e.pdf_emit = e.pdf_pos / (PI * r * r);
        e.cos_l = 1.0;
        e.is_infinite = true;
        e.ok = e.pdf_emit > 0.0 && max3(e.le) > 0.0;
        return e;
    }
    if HAS_DIRECTIONAL_LIGHTS && light.kind == LIGHT_DIRECTIONAL {
        // A disk of the bounding sphere's radius, perpendicular to the light, just outside the
        // sphere (pbrt-v4 DirectionalLight::SampleLe).
        let r = light.radius;
        let frame = basis(light.direction);
        let d = r * sample_concentric_disk(u_lead);
        e.p = light.position - light.direction * r + frame[0] * d.x + frame[1] * d.y;
        e.dir = light.direction;
        e.le = light.emission;
        e.pdf_pos = light.pmf;
        e.pdf_emit = light.pmf / (PI * r * r);
        e.cos_l = 1.0;
        e.is_delta = true;
        e.is_infinite = true;
        e.ok = light.pmf > 0.0;
        return e;
    }
    if HAS_AREA_LIGHTS && light.kind == LIGHT_AREA {
        let ap = sample_area_point(light.tri, u.xy);
        let b = ap.b;
        e.p = ap.p;
        e.p_err = ap.p_err;
        var n = ap.n;
        var ud = u_lead;
        var face_pdf = 1.0;
        e.double_sided = light.double_sided != 0u;
        if e.double_sided {
            face_pdf = 0.5;
            if ud.x < 0.5 {
                ud.x = 2.0 * ud.x;
            } else {
                ud.x = 2.0 * ud.x - 1.0;
                n = -n;
            }
        }
        let local = sample_cosine_hemisphere(ud);
        e.n = n;
        e.dir = normalize(basis(n) * local);
        e.cos_l = dot(n, e.dir);
        e.le = light.emission * emission_scale(load_material(tri_material(light.tri)), light.tri, b.x, b.y) * light_coverage(light.tri, b.x, b.y);
        e.pdf_pos = light.pmf / light.area;
        e.pdf_emit = e.pdf_pos * face_pdf * e.cos_l * INV_PI;
        e.ok = e.cos_l > 0.0 && e.pdf_emit > 0.0 && light.area > 0.0;
    }
    return e;
}

// Directional pdf (solid angle, no pmf, no position pdf) of area light `id` emitting along w
// from a point with geometric normal n_l.
fn pdf_le_dir_area(id: u32, n_l: vec3f, w: vec3f) -> f32 {
    let light = load_light(id);
    let c = dot(n_l, w);
    if light.double_sided != 0u {
        return 0.5 * abs(c) * INV_PI;
    }
    return max(c, 0.0) * INV_PI;
}

// The environment as seen by a ray escaping along w after a non-delta bounce: its radiance,
// and the pdfs its light would have used (pmf included): next-event estimation's solid-angle
// pdf, and the light subpath's emission pdf (direction × disk).
struct EnvHit {
    le: vec3f,
    pdf_li: f32,
    pdf_emit: f32,
}

fn env_hit(w: vec3f) -> EnvHit {
    var h = EnvHit(vec3f(0.0), 0.0, 0.0);
    if HAS_ENVIRONMENT && HAS_ENV_LIGHT {
        let light = load_light(globals.env_light);
        h.le = env_le(w);
        h.pdf_li = light.pmf * env_pdf(w);
        h.pdf_emit = h.pdf_li / (PI * light.radius * light.radius);
    }
    return h;
}
