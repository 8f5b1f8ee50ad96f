// BVH traversal and the watertight ray–triangle test (Woop, Benthin, Wald 2013; pbrt-v4 §6.5.3).
// The CPU twin is src/bvh/triangle.rs and src/bvh/traverse.rs: same operations, same order.

const STACK_SIZE: u32 = 64u;

fn tri_vertex(tri: u32, k: u32) -> vec3f {
    return tri_verts[3u * tri + k].xyz;
}

fn permute3(v: vec3f, kx: u32, ky: u32, kz: u32) -> vec3f {
    return vec3f(v[kx], v[ky], v[kz]);
}

// Returns (t, b1, b2) with t > 0, or t < 0 for a miss.
fn intersect_triangle(o: vec3f, d_in: vec3f, t_max: f32, p0: vec3f, p1: vec3f, p2: vec3f) -> vec3f {
    let miss = vec3f(-1.0, 0.0, 0.0);
    let ad = abs(d_in);
    var kz = 2u;
    if ad.x > ad.y {
        if ad.x > ad.z { kz = 0u; }
    } else if ad.y > ad.z {
        kz = 1u;
    }
    let kx = (kz + 1u) % 3u;
    let ky = (kx + 1u) % 3u;
    let d = permute3(d_in, kx, ky, kz);
    var p0t = permute3(p0 - o, kx, ky, kz);
    var p1t = permute3(p1 - o, kx, ky, kz);
    var p2t = permute3(p2 - o, kx, ky, kz);
    if d.z == 0.0 {
        return miss;
    }
    let sx = -d.x / d.z;
    let sy = -d.y / d.z;
    let sz = 1.0 / d.z;
    p0t.x += sx * p0t.z;
    p0t.y += sy * p0t.z;
    p1t.x += sx * p1t.z;
    p1t.y += sy * p1t.z;
    p2t.x += sx * p2t.z;
    p2t.y += sy * p2t.z;
    let e0 = difference_of_products(p1t.x, p2t.y, p1t.y, p2t.x);
    let e1 = difference_of_products(p2t.x, p0t.y, p2t.y, p0t.x);
    let e2 = difference_of_products(p0t.x, p1t.y, p0t.y, p1t.x);
    // Edge functions of exactly 0 count as inside on both triangles of an edge: watertight.
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return miss;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 {
        return miss;
    }
    p0t.z *= sz;
    p1t.z *= sz;
    p2t.z *= sz;
    let t_scaled = e0 * p0t.z + e1 * p1t.z + e2 * p2t.z;
    if det < 0.0 && (t_scaled >= 0.0 || t_scaled < t_max * det) {
        return miss;
    }
    if det > 0.0 && (t_scaled <= 0.0 || t_scaled > t_max * det) {
        return miss;
    }
    let inv_det = 1.0 / det;
    let t = t_scaled * inv_det;
    // t must exceed its own rounding error bound: never a hit behind the origin.
    let max_zt = max3(abs(vec3f(p0t.z, p1t.z, p2t.z)));
    let delta_z = gamma(3.0) * max_zt;
    let max_xt = max3(abs(vec3f(p0t.x, p1t.x, p2t.x)));
    let max_yt = max3(abs(vec3f(p0t.y, p1t.y, p2t.y)));
    let delta_x = gamma(5.0) * (max_xt + max_zt);
    let delta_y = gamma(5.0) * (max_yt + max_zt);
    let delta_e = 2.0 * (gamma(2.0) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    let max_e = max3(abs(vec3f(e0, e1, e2)));
    let delta_t = 3.0 * (gamma(3.0) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * abs(inv_det);
    if t <= delta_t {
        return miss;
    }
    return vec3f(t, e1 * inv_det, e2 * inv_det);
}

// Slab test; t_far widened by 1 + 2γ(3) (pbrt-v4) so rounding never culls a box that is hit.
// Returns the entry distance, or -1 for a miss.
fn intersect_box(n: BvhNode, o: vec3f, inv_d: vec3f, t_max: f32) -> f32 {
    let t0 = (n.lo - o) * inv_d;
    let t1 = (n.hi - o) * inv_d;
    let tnear = min(t0, t1);
    let tfar = max(t0, t1) * (1.0 + 2.0 * gamma(3.0));
    let enter = max(max(tnear.x, tnear.y), max(tnear.z, 0.0));
    let exit = min(min(tfar.x, tfar.y), min(tfar.z, t_max));
    return select(-1.0, enter, enter <= exit);
}

// 1/d with ±F32_MAX for zero components: 0·∞ would give NaN in the slab test (a ray in a slab's
// plane), and NaN in min/max is undefined on GPUs.
fn safe_inverse(d: vec3f) -> vec3f {
    let big = select(vec3f(-F32_MAX), vec3f(F32_MAX), d >= vec3f(0.0));
    return select(1.0 / d, big, d == vec3f(0.0));
}

// Closest hit along o + t·d, t in (0, t_max); any_hit returns at the first one found.
fn trace(o: vec3f, d: vec3f, t_max_in: f32, any_hit: bool) -> Hit {
    var best = Hit(t_max_in, MISS, 0.0, 0.0);
    if arrayLength(&nodes) == 0u || globals.tri_count == 0u {
        return best;
    }
    let inv_d = safe_inverse(d);
    var stack: array<u32, STACK_SIZE>;
    var sp = 0u;
    var node = 0u;
    if intersect_box(nodes[0], o, inv_d, best.t) < 0.0 {
        return best;
    }
    loop {
        let n = nodes[node];
        if n.count > 0u {
            for (var i = n.left_or_first; i < n.left_or_first + n.count; i++) {
                let h = intersect_triangle(o, d, best.t, tri_vertex(i, 0u), tri_vertex(i, 1u), tri_vertex(i, 2u));
                if h.x > 0.0 {
                    best = Hit(h.x, i, h.y, h.z);
                    if any_hit {
                        return best;
                    }
                }
            }
        } else {
            let a = node + 1u;
            let b = n.left_or_first;
            let ta = intersect_box(nodes[a], o, inv_d, best.t);
            let tb = intersect_box(nodes[b], o, inv_d, best.t);
            if ta >= 0.0 && tb >= 0.0 {
                if ta <= tb {
                    stack[sp] = b;
                    node = a;
                } else {
                    stack[sp] = a;
                    node = b;
                }
                sp += 1u;
                continue;
            } else if ta >= 0.0 {
                node = a;
                continue;
            } else if tb >= 0.0 {
                node = b;
                continue;
            }
        }
        if sp == 0u {
            break;
        }
        sp -= 1u;
        node = stack[sp];
    }
    return best;
}
