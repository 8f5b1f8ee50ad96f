// Test kernel: next-event light samples from a reference point (mode 0), and the environment's
// pdf toward a direction (mode 1), with the renderer's own functions (tests/light_sampling.rs).
struct LightQuery {
    p: vec3f,
    mode: u32,
    u: vec3f,
    u_sel: f32,
    dir: vec3f,
    pad: u32,
}

struct LightResult {
    dir: vec3f,
    pdf: f32,
    li: vec3f,
    delta: u32,
}

@group(1) @binding(0) var<storage, read> light_queries: array<LightQuery>;
@group(1) @binding(1) var<storage, read_write> light_results: array<LightResult>;

@compute @workgroup_size(WORKGROUP)
fn light_probe(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= arrayLength(&light_queries) {
        return;
    }
    let q = light_queries[i];
    var r = LightResult(vec3f(0.0), 0.0, vec3f(0.0), 0u);
    if q.mode == 0u {
        let s = sample_li(q.p, q.u_sel, q.u);
        if s.pdf > 0.0 {
            r.dir = normalize(s.p - q.p);
            r.pdf = s.pdf;
            r.li = s.li;
            r.delta = select(0u, 1u, s.is_delta);
        }
    } else {
        r.dir = q.dir;
        r.pdf = env_hit(q.dir).pdf_li;
        r.li = env_le(q.dir);
    }
    light_results[i] = r;
}
