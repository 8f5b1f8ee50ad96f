// shadow: any-hit test of each shadow ray; unoccluded ones add their contribution to the path.
@compute @workgroup_size(WORKGROUP)
fn shadow(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i >= atomicLoad(&counters[Q_SHADOW]) {
        return;
    }
    let r = shadow_rays[i];
    if trace(r.origin, r.dir, r.t_max, true).tri == MISS {
        paths[r.path].radiance += r.contrib;
    }
}
