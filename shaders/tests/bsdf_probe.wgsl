// Test kernel: sample, evaluate and take pdfs of one material's BSDF at many (wo, u) or
// (wo, wi), with the renderer's own functions (tests/bsdf.rs).
struct BsdfQuery {
    wo: vec3f,
    // 0: sample with u (then also eval and pdf at the sampled wi); 1: eval and pdf at wi.
    mode: u32,
    wi: vec3f,
    importance: u32,
    u: vec3f,
    pad0: u32,
    ng: vec3f,
    pad1: u32,
    ns: vec3f,
    pad2: u32,
}

struct BsdfResult {
    wi: vec3f,
    pdf: f32,
    weight: vec3f,
    // bit 0: ok, bit 1: delta
    flags: u32,
    f: vec3f,
    pdf_eval: f32,
}

@group(0) @binding(0) var<storage, read> probe_material: array<Material>;
@group(0) @binding(1) var<storage, read> queries: array<BsdfQuery>;
@group(0) @binding(2) var<storage, read_write> results: array<BsdfResult>;

@compute @workgroup_size(WORKGROUP)
fn bsdf_probe(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= arrayLength(&queries) {
        return;
    }
    let q = queries[i];
    let m = probe_material[0];
    let imp = q.importance != 0u;
    var r = BsdfResult(q.wi, 0.0, vec3f(0.0), 0u, vec3f(0.0), 0.0);
    if q.mode == 0u {
        let s = bsdf_sample(m, q.wo, q.ng, q.ns, q.u, imp);
        r.wi = s.wi;
        r.pdf = s.pdf;
        r.weight = s.weight;
        r.flags = select(0u, 1u, s.ok) | select(0u, 2u, s.delta);
    }
    let e = bsdf_evaluate(m, q.wo, r.wi, q.ng, q.ns, imp);
    r.f = e.f;
    r.pdf_eval = e.pdf_dir;
    results[i] = r;
}
