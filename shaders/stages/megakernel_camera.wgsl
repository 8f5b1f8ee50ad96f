// megakernel_camera (BDPT, VCM and PPM's camera subpaths): generate_camera, intersect,
// shade_camera and connect in one loop per invocation (subpaths.wgsl), after the light subpaths
// (`megakernel_light`) have stored their vertices: the subpath stays in registers, a vertex's
// light sample (s = 1) is traced in one loop with the next extension ray (as path tracing's
// shadow rays are, `trace_pair`) and its connections to light vertices where they are made
// (INLINE_CONNECTIONS). Same arithmetic as the wavefront (camera_path.wgsl), so the same bits
// (tests/megakernel.rs).
@compute @workgroup_size(WORKGROUP)
fn megakernel_camera() {
    trace_subpaths(true);
}
