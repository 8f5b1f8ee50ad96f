// shade (path tracing): emission with MIS, next-event estimation (a shadow ray to a light
// chosen ∝ power), BSDF sampling and Russian roulette (path.wgsl); continuing paths enter the
// next queue. The path is stored once, after every branch: a CPU adapter runs both sides of a
// branch under a mask and lavapipe stores lane by lane, so each store site costs every
// invocation (one site per early return had cost 20 % of this stage there).
@compute @workgroup_size(WORKGROUP)
fn shade(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= atomicLoad(&counters[Q_RAYS]) {
        return;
    }
    let p = queue_in[i];
    var path = paths[p];
    let hit = hits[p];
    var shadow = no_shadow_ray();
    let alive = shade_path(&path, p, hit, &shadow);
    paths[p] = path;
    if shadow.t_max > 0.0 {
        let k = atomicAdd(&counters[Q_SHADOW_NEXT], 1u);
        shadow_rays[k] = shadow;
    }
    if alive {
        let k = atomicAdd(&counters[Q_RAYS_NEXT], 1u);
        queue_out[k] = p;
    }
}
