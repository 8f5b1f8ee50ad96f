// megakernel_camera (BDPT, VCM and PPM's camera subpaths, the default on CPU adapters):
// generate_camera, intersect, shade_camera and connect in one loop per invocation, as path
// tracing's `megakernel` does, after the light subpaths (`megakernel_light`) have stored their
// vertices: the subpath stays in registers and each connection is traced and splatted where it
// is made (INLINE_CONNECTIONS). Same arithmetic as the wavefront (camera_path.wgsl); the splats
// are integer sums, so the image is the same bits (tests/megakernel.rs).
@compute @workgroup_size(WORKGROUP)
fn megakernel_camera(
    @builtin(global_invocation_id) gid: vec3u,
    @builtin(num_workgroups) groups: vec3u,
    @builtin(local_invocation_index) lane: u32,
) {
    inline_lane = lane;
    let stride = groups.x * WORKGROUP;
    var p = gid.x;
    var rays = 0u;
    if p < batch.batch_size {
        var path = start_camera_path(p);
        loop {
            let hit = trace(path.origin, path.dir, F32_MAX, false, lane);
            rays += 1u;
            if !camera_vertex(&path, p, hit) {
                if !next_slot(&p, stride) {
                    break;
                }
                path = start_camera_path(p);
            }
        }
    }
    count_rays(rays, inline_connections);
}
