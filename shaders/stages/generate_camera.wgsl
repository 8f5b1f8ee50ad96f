// generate_camera: BDPT's (VCM's) camera subpaths, one per slot, with dVCM = N_L / p_camera and
// dVC = dVM = 0 [tech. rep. (31)-(33)]: the camera pdf is per pixel sample, N_L light subpaths
// per pass (light tracing's t = 1 splats them all into every pass).
@compute @workgroup_size(WORKGROUP)
fn generate_camera(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if i == 0u {
        start_queues(batch.batch_size);
    }
    if i >= batch.batch_size {
        return;
    }
    let slot = batch.batch_start + i;
    var rng = 0u;
    let ray = camera_sample(slot, &rng);
    let pdf_w = camera_pdf_w(dot(ray.d, globals.cam_forward));
    paths[i] = SubpathState(ray.o, slot, ray.d, 1u, vec3f(1.0), mis(globals.light_paths / pdf_w), 0.0, rng, SUBPATH_SPECULAR, 1.0, 0.0, 0u, 0u, 0u);
    queue_in[i] = i;
}
