// megakernel_light (light tracing, and the light subpaths of BDPT, VCM and PPM): generate_light,
// intersect, shade_light and connect in one loop per invocation (subpaths.wgsl), as path
// tracing's `megakernel` does: the subpath stays in registers and each camera connection is
// traced in one loop with the next extension ray and splatted (INLINE_CONNECTIONS, connection.wgsl
// `CONNECT_WITH_VERTEX`). Same arithmetic as the wavefront
// (light_path.wgsl); the splats are integer sums, so the image is the same bits
// (tests/megakernel.rs).
@compute @workgroup_size(WORKGROUP)
fn megakernel_light() {
    trace_subpaths(false);
}
