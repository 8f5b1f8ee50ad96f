// The light and camera megakernels' loop (BDPT, VCM, PPM; light tracing): `camera` is a
// constant at each entry point, so each pipeline keeps only its own branch.
fn trace_subpaths(camera: bool) {
    let run = claim_slots();
    var p = run.x;
    var rays = 0u;
    if p < run.y {
        var path = start_subpath(camera, p);
        // Once the run's last subpath has ended, one more pass traces the connections still
        // waiting (no extension ray then).
        var live = true;
        loop {
            let hit = trace_extension(path.origin, path.dir, select(0.0, F32_MAX, live));
            if !live {
                break;
            }
            rays += 1u;
            var alive = false;
            if camera {
                alive = camera_vertex(&path, p, hit);
            } else {
                alive = light_vertex(&path, p, hit);
            }
            if !alive {
                if next_slot(&p, run.y) {
                    path = start_subpath(camera, p);
                } else {
                    live = false;
                }
            }
        }
    }
    count_rays(rays, inline_connections);
}

// A subpath's extension ray (t_max 0: none) and the connections waiting for it (connection.wgsl),
// traced in one loop: a SIMD group runs a loop until its last lane is done, so one loop over each
// lane's rays costs less than a loop per ray (`trace_pair`). What waits: a light vertex's camera
// connection (t = 1), a camera vertex's light sample (s = 1), and light tracing's light point
// connection of a subpath just started; so BDPT's and VCM's subpaths need one shadow ray.
fn trace_extension(o: vec3f, d: vec3f, t_max: f32) -> Hit {
    let tv = vertex_connection_t;
    let tl = light_point_connection_t;
    vertex_connection_t = 0.0;
    light_point_connection_t = 0.0;
    var h: HitTriple;
    // Light tracing's light points wait only where area lights are (start_light_path).
    if BDPT || !HAS_AREA_LIGHTS {
        let pair = trace_pair(o, d, t_max, vertex_connection.origin, vertex_connection.dir, tv);
        h = HitTriple(pair.hit, pair.occluded, false);
    } else {
        h = trace_triple(o, d, t_max, vertex_connection.origin, vertex_connection.dir, tv, light_point_connection.origin, light_point_connection.dir, tl);
    }
    if tv > 0.0 {
        inline_connections += 1u;
        splat_connection(vertex_connection, h.occluded1);
    }
    if !BDPT && HAS_AREA_LIGHTS && tl > 0.0 {
        inline_connections += 1u;
        splat_connection(light_point_connection, h.occluded2);
    }
    return h.hit;
}

fn start_subpath(camera: bool, p: u32) -> SubpathState {
    if camera {
        return start_camera_path(p);
    }
    return start_light_path(p);
}
