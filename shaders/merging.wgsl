// Vertex merging (Georgiev, Křivánek, Davidovič, Slusallek 2012; SmallVCM's HashGrid and
// RangeQuery): the batch's light vertices in a hash grid of cubic cells 2r wide, so the sphere
// of radius r about a camera vertex overlaps at most 2×2×2 cells. The grid is built by a
// counting sort (grid_count, grid_scan, grid_scatter) whose atomics place a cell's vertices in
// any order, then grid_sort orders each cell by vertex index: a camera vertex sums its photons
// in a fixed order and the image does not depend on scheduling.
//
// merge_grid: [0, H) per-cell counts (fill cursors while scattering, 0 between batches),
// [H, 2H] cell starts (start of cell c at H + c, the total at 2H), [2H + 1, …) light vertex
// indices (slot · max_light_vertices + j).

fn grid_start(c: u32) -> u32 {
    return atomicLoad(&merge_grid[globals.merge_cells + c]);
}

fn grid_entry(e: u32) -> u32 {
    return atomicLoad(&merge_grid[2u * globals.merge_cells + 1u + e]);
}

// Integer cell of p for cells of size 1 / inv_cell (clamped so the conversion is defined).
fn grid_cell(p: vec3f, inv_cell: f32) -> vec3i {
    return vec3i(clamp(floor(p * inv_cell), vec3f(-1073741824.0), vec3f(1073741824.0)));
}

// Teschner et al. 2003's spatial hash (SmallVCM's GetCellIndex), H a power of two.
fn grid_bucket(c: vec3i) -> u32 {
    let u = bitcast<vec3u>(c);
    return ((u.x * 73856093u) ^ (u.y * 19349663u) ^ (u.z * 83492791u)) & (globals.merge_cells - 1u);
}

fn light_vertex_index(slot: u32, j: u32) -> u32 {
    return slot * globals.max_light_vertices + j;
}

// Merges camera vertex si (t vertices: camera … si) with every light vertex within r: the
// density estimate β_c · f · β_l / (π r² N_VM) [tech. rep. (38)], each weighted by VCM's MIS
// [(39)] (PPM: weight 1) and splatted as strategy "merge (s, t)", s = the light vertex's length.
// f is the camera-side BSDF without the cosine toward the photon: the photon's throughput is
// flux per geometric area, so f·|cos θ_s| / |cos θ_g| keeps the integrand of the connections
// (pbrt's shading-normal convention) and the merges consistent with them under MIS.
fn merge_vertices(path: SubpathState, si: Interaction, m: Material, wo: vec3f, t: u32, mp: MergeParams) {
    let inv_cell = 0.5 / mp.radius;
    let q = si.p * inv_cell;
    let c0 = grid_cell(si.p, inv_cell);
    // The neighbour on each axis is the one on q's nearer side (SmallVCM).
    let side = select(vec3i(1), vec3i(-1), q - floor(q) < vec3f(0.5));
    var buckets: array<u32, 8>;
    let r2 = mp.radius * mp.radius;
    for (var j = 0u; j < 8u; j++) {
        let c = c0 + vec3i(select(0, side.x, (j & 1u) != 0u), select(0, side.y, (j & 2u) != 0u), select(0, side.z, (j & 4u) != 0u));
        let h = grid_bucket(c);
        buckets[j] = h;
        // Two cells may share a bucket: visit each bucket once.
        var seen = false;
        for (var k = 0u; k < j; k++) {
            seen = seen || buckets[k] == h;
        }
        if seen {
            continue;
        }
        let end = grid_start(h + 1u);
        for (var e = grid_start(h); e < end; e++) {
            let lv = load_light_vertex(grid_entry(e));
            if lv.length + path.length > globals.max_depth + 1u {
                continue;
            }
            let d = lv.p - si.p;
            if dot(d, d) > r2 {
                continue;
            }
            let cos_g = abs(dot(si.ng, lv.wo));
            if !(cos_g > 0.0) {
                continue;
            }
            let e = bsdf_evaluate(m, wo, lv.wo, si.ng, si.ns, false);
            let f = e.f / cos_g;
            if !any(f > vec3f(0.0)) {
                continue;
            }
            var w = 1.0;
            if !ppm() {
                let pdf_dir = e.pdf_dir;
                let pdf_rev = e.pdf_rev;
                let w_light = lv.dvcm * mp.vc_weight + lv.dvm * mis(pdf_dir);
                let w_camera = path.dvcm * mp.vc_weight + path.dvm * mis(pdf_rev);
                w = mis_weight(w_light, w_camera);
            }
            splat_merge(path.pixel, path.beta * f * lv.beta * (w * mp.vm_norm), lv.length, t, w);
        }
    }
}
