// The megakernels trace each connection themselves and splat it (at once, or with the next
// extension ray: `wait` below); the wavefront queues it for `connect`, which does the same.
override INLINE_CONNECTIONS: bool = false;
// The connection rays a megakernel invocation has traced.
var<private> inline_connections: u32;

// Where a megakernel's connection is traced (push_connection's `wait`): at once, or with the
// subpath's next extension ray in one traversal loop (subpaths.wgsl `trace_extension`): a light
// vertex's camera connection (t = 1) and a camera vertex's light sample (s = 1) wait in the
// vertex slot, light tracing's light point (s = 1, t = 1) of a subpath just started in its own.
// Each waits for one pass of the loop at most; t = 0 when empty.
const CONNECT_NOW: u32 = 0u;
const CONNECT_WITH_VERTEX: u32 = 1u;
const CONNECT_WITH_LIGHT_POINT: u32 = 2u;
var<private> vertex_connection: ConnectionRay;
var<private> vertex_connection_t: f32;
var<private> light_point_connection: ConnectionRay;
var<private> light_point_connection_t: f32;

// Connection rays of light tracing and BDPT: queued by the shade stages, traced by `connect`.
// A non-finite contribution and a full queue (sized on the host so that it never fills) are
// counted at one atomic site: a CPU adapter runs each site as a loop over its lanes, taken or not.
fn push_connection(r: ConnectionRay, wait: u32) {
    var counter = S_NONFINITE;
    if is_finite3(r.contrib) {
        if !(max3(r.contrib) > 0.0) {
            return;
        }
        if INLINE_CONNECTIONS && wait == CONNECT_WITH_VERTEX {
            vertex_connection = r;
            vertex_connection_t = CONNECTION_T_MAX;
            return;
        }
        if INLINE_CONNECTIONS && wait == CONNECT_WITH_LIGHT_POINT {
            light_point_connection = r;
            light_point_connection_t = CONNECTION_T_MAX;
            return;
        }
        if INLINE_CONNECTIONS {
            inline_connections += 1u;
            splat_connection(r, trace(r.origin, r.dir, CONNECTION_T_MAX, true).tri != MISS);
            return;
        }
        let k = atomicAdd(&counters[Q_SHADOW_NEXT], 1u);
        if k < arrayLength(&shadow_rays) {
            // Member by member: lavapipe stores each member written (a lane loop per word), and
            // only the strategy images read s, t and the weight.
            shadow_rays[k].origin = r.origin;
            shadow_rays[k].dir = r.dir;
            shadow_rays[k].pixel = r.pixel;
            shadow_rays[k].contrib = r.contrib;
            if STRATEGY_IMAGES {
                shadow_rays[k].strategy = r.strategy;
                shadow_rays[k].mis_weight = r.mis_weight;
            }
            return;
        }
        counter = S_OVERFLOW;
    }
    atomicAdd(&stats[counter], 1u);
}

// A traced connection ray's contribution, splatted where it was not occluded.
fn splat_connection(r: ConnectionRay, occluded: bool) {
    if !occluded {
        splat_contribution(r.pixel, r.contrib, r.strategy & 0xffffu, r.strategy >> 16u, r.mis_weight);
    }
}

// Unnormalised direction from p (offset off its surface) to q (offset off its own): t in (0, 1).
fn connection_between(p: vec3f, p_err: vec3f, n_p: vec3f, q: vec3f, q_err: vec3f, n_q: vec3f) -> array<vec3f, 2> {
    let o = offset_ray_origin(p, p_err, n_p, q - p);
    let t = offset_ray_origin(q, q_err, n_q, o - q);
    return array<vec3f, 2>(o, t - o);
}

// Extends subpath p past vertex si and queues the continuation ray (`continue_subpath`).
fn extend_subpath(p: u32, path_in: SubpathState, m: Material, si: Interaction, wo: vec3f, importance: bool) {
    var path = path_in;
    if continue_subpath(&path, m, si, wo, importance) {
        queue_subpath(p, path);
    }
}

// Subpath p continues: stored, and queued for the next bounce. Member by member, without those
// no vertex changes (pixel, rr_norm: set at the start) and dVM without merging: lavapipe stores
// each member written, a lane loop per word.
fn queue_subpath(p: u32, path: SubpathState) {
    paths[p].origin = path.origin;
    paths[p].dir = path.dir;
    paths[p].length = path.length;
    paths[p].beta = path.beta;
    paths[p].dvcm = path.dvcm;
    paths[p].dvc = path.dvc;
    paths[p].rng = path.rng;
    paths[p].flags = path.flags;
    if VERTEX_MERGING {
        paths[p].dvm = path.dvm;
    }
    let n = atomicAdd(&counters[Q_RAYS_NEXT], 1u);
    queue_out[n] = p;
}

// Continues *path past vertex si: samples the BSDF (importance transport for light subpaths),
// updates the MIS quantities and applies Russian roulette; true when it goes on.
fn continue_subpath(path: ptr<function, SubpathState>, m: Material, si: Interaction, wo: vec3f, importance: bool) -> bool {
    var rng = (*path).rng;
    let u_lobe = rng_next(&rng);
    let bs = bsdf_sample(m, wo, si.ng, si.ns, vec3f(u_lobe, rng_next2(&rng)), importance);
    if !bs.ok {
        return false;
    }
    advance_mis(path, m, si, wo, bs);
    (*path).beta *= bs.weight;
    if (*path).length >= globals.rr_depth {
        // Survive with probability the max component of the throughput relative to the
        // subpath's start (pbrt-v4 uses the absolute throughput, which for light subpaths scales
        // with the light's area and brightness: a 10⁻⁴ m scene then kills nearly every light
        // subpath, unbiased but with hardly any of them surviving to carry the light).
        let q = max(0.0, 1.0 - max3((*path).beta) * (*path).rr_norm);
        if rng_next(&rng) < q {
            return false;
        }
        (*path).beta /= 1.0 - q;
    }
    if !(max3((*path).beta) > 0.0) || !is_finite3((*path).beta) {
        return false;
    }
    (*path).rng = rng;
    (*path).origin = offset_ray_origin(si.p, si.p_err, si.ng, bs.wi);
    (*path).dir = bs.wi;
    (*path).length += 1u;
    return true;
}
