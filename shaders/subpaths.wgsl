// The light and camera megakernels' loop (BDPT, VCM, PPM; light tracing): `camera` is a
// constant at each entry point, so each pipeline keeps only its own branch.
fn trace_subpaths(camera: bool, lane: u32) {
    inline_lane = lane;
    let run = claim_slots();
    var p = run.x;
    var rays = 0u;
    if p < run.y {
        var path = start_subpath(camera, p);
        loop {
            let hit = trace(path.origin, path.dir, F32_MAX, false, lane);
            rays += 1u;
            var alive = false;
            if camera {
                alive = camera_vertex(&path, p, hit);
            } else {
                alive = light_vertex(&path, p, hit);
            }
            if !alive {
                if !next_slot(&p, run.y) {
                    break;
                }
                path = start_subpath(camera, p);
            }
        }
    }
    count_rays(rays, inline_connections);
}

fn start_subpath(camera: bool, p: u32) -> SubpathState {
    if camera {
        return start_camera_path(p);
    }
    return start_light_path(p);
}
