// connect: any-hit test of each connection ray; unoccluded contributions are splatted.
@compute @workgroup_size(WORKGROUP)
fn connect(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= atomicLoad(&counters[Q_SHADOW]) {
        return;
    }
    let r = shadow_rays[i];
    splat_connection(r, trace(r.origin, r.dir, CONNECTION_T_MAX, true).tri != MISS);
}
