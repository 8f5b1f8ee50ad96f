// BVH traversal and the watertight ray–triangle test (Woop, Benthin, Wald 2013; pbrt-v4 §6.5.3).
// The CPU twin is src/bvh/triangle.rs and src/bvh/traverse.rs: same operations, same order.

const STACK_SIZE: u32 = 64u; // src/bvh/wide.rs STACK_SIZE
// The top STACK_REGS entries of the traversal stack live in registers (two vec4u, shifted on
// push and pop), the rest in a private array, only touched by deep traversals. A function-scope
// array would be zero-initialised on every call (WGSL semantics), which costs more than the
// traversal of a small scene on lavapipe; a private one is initialised once per invocation (a
// megakernel invocation traces a run of paths). lavapipe indexes a private array with unrolled
// per-lane loads and stores, where each workgroup-memory access was a loop over the SIMD lanes
// (−5 to −8 % instructions on the deep trees, docs/performance.md session 28); a GPU keeps it
// in its cached local memory, where Aila and Laine (2009) kept their traversal stacks.
const STACK_REGS: u32 = 8u; // src/bvh/wide.rs STACK_REGS
// Whether this scene's tree can need more than STACK_REGS entries (the host knows its
// `stack_need`): without, the spill code is compiled out, which a CPU adapter would otherwise
// run under a mask on every push and pop.
override STACK_SPILL: bool = true;
var<private> stack_spill: array<u32, STACK_SIZE - STACK_REGS>;
// A slot's count when it holds nothing, as load_node decodes it (src/bvh/wide.rs GPU_EMPTY).
const EMPTY_SLOT: u32 = 15u;

fn tri_vertex(tri: u32, k: u32) -> vec3f {
    return tri_texel(tri, k).xyz;
}

fn tri_material(tri: u32) -> u32 {
    return bitcast<u32>(tri_texel(tri, 0u).w);
}

// (v[kx], v[ky], v[kz]) with kx = (kz + 1) % 3, ky = (kz + 2) % 3: a rotation, done with selects
// because a per-invocation vector index costs far more on some drivers (lavapipe) than it should.
fn permute3(v: vec3f, kz: u32) -> vec3f {
    return select(select(v.zxy, v.yzx, kz == 0u), v, kz == 2u);
}

// What the watertight test needs of the ray alone, computed once per ray instead of once per
// triangle (pbrt-v4 recomputes it per triangle; the arithmetic is the same, so are the results).
struct RayPre {
    o: vec3f,
    d: vec3f,
    // sx, sy, sz of the shear (Woop et al. 2013, eq. 5).
    s: vec3f,
    // The axis along which the ray's direction is largest.
    kz: u32,
}

fn ray_pre(o: vec3f, d_in: vec3f) -> RayPre {
    let ad = abs(d_in);
    var kz = 2u;
    if ad.x > ad.y {
        if ad.x > ad.z { kz = 0u; }
    } else if ad.y > ad.z {
        kz = 1u;
    }
    let d = permute3(d_in, kz);
    // d.z = 0 only for a zero direction: s = 0 then, and every edge function is 0 → det = 0, miss.
    var s = vec3f(0.0);
    if d.z != 0.0 {
        s = vec3f(-d.x / d.z, -d.y / d.z, 1.0 / d.z);
    }
    return RayPre(o, d_in, s, kz);
}

// Returns (t, b1, b2) with t > 0, or t < 0 for a miss. pbrt-v4's early returns become one
// mask and one select at the end: a CPU adapter runs every branch of an invocation's code under
// a mask anyway (gallivm has no branch around an `if`), and each return's mask bookkeeping cost
// more than the arithmetic it would skip. The values computed for a miss (det = 0 included: an
// infinite inv_det) are discarded by the select, so the hits are pbrt's, bit for bit.
fn intersect_triangle(r: RayPre, t_max: f32, p0: vec3f, p1: vec3f, p2: vec3f) -> vec3f {
    var p0t = permute3(p0 - r.o, r.kz);
    var p1t = permute3(p1 - r.o, r.kz);
    var p2t = permute3(p2 - r.o, r.kz);
    let sx = r.s.x;
    let sy = r.s.y;
    let sz = r.s.z;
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
    let outside = (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0);
    let det = e0 + e1 + e2;
    p0t.z *= sz;
    p1t.z *= sz;
    p2t.z *= sz;
    let t_scaled = e0 * p0t.z + e1 * p1t.z + e2 * p2t.z;
    // t_scaled / det in (0, t_max]; det = 0 fails both.
    let in_range = (det < 0.0 && t_scaled < 0.0 && t_scaled >= t_max * det)
        || (det > 0.0 && t_scaled > 0.0 && t_scaled <= t_max * det);
    let inv_det = 1.0 / det;
    let t = t_scaled * inv_det;
    // t must exceed its own rounding error bound: never a hit behind the origin. (A finite t
    // means finite edge functions and coordinates: no NaN for max3_sel.)
    let max_zt = max3_sel(abs(vec3f(p0t.z, p1t.z, p2t.z)));
    let delta_z = gamma(3.0) * max_zt;
    let max_xt = max3_sel(abs(vec3f(p0t.x, p1t.x, p2t.x)));
    let max_yt = max3_sel(abs(vec3f(p0t.y, p1t.y, p2t.y)));
    let delta_x = gamma(5.0) * (max_xt + max_zt);
    let delta_y = gamma(5.0) * (max_yt + max_zt);
    let delta_e = 2.0 * (gamma(2.0) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    let max_e = max3_sel(abs(vec3f(e0, e1, e2)));
    let delta_t = 3.0 * (gamma(3.0) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * abs(inv_det);
    let hit = !outside && in_range && t > delta_t;
    return select(vec3f(-1.0, 0.0, 0.0), vec3f(t, e1 * inv_det, e2 * inv_det), hit);
}

// 1/d with ±F32_MAX for zero components: 0·∞ would give NaN in the slab test (a ray in a slab's
// plane), and NaN in min/max is undefined on GPUs.
fn safe_inverse(d: vec3f) -> vec3f {
    let big = select(vec3f(-F32_MAX), vec3f(F32_MAX), d >= vec3f(0.0));
    return select(1.0 / d, big, d == vec3f(0.0));
}

// Traversal statistics (node visits, triangle tests): `bench` builds a counting variant.
override COUNT_TRAVERSAL: bool = false;

// Whether the scene has triangles (the host's `tri_count > 0`). Per-scene facts that guard code
// are override constants, never branches on a uniform alone: Mesa 22.3's lavapipe inlines the
// uniforms such a branch reads and may then build and compile a new shader at every pipeline
// bind (lvp_execute.c `update_inline_shader_state`), the whole megakernel once per batch
// (docs/performance.md, session 21; tests/uniform_branches.rs checks every stage for them).
override HAS_TRIANGLES: bool = true;

// Closest hit along o + t·d, t in (0, t_max); any_hit returns at the first one found.
// 4-wide nodes (src/bvh/wide.rs): one fetch tests four child boxes (slab test with t_far widened
// by 1 + 2γ(3) as in pbrt-v4, so rounding never culls a box that is hit); leaf children are
// intersected at once, interior ones pushed far to near. The stack bound is checked on the host
// (`WideBvh::stack_need` ≤ STACK_SIZE).
fn trace(o: vec3f, d: vec3f, t_max_in: f32, any_hit: bool) -> Hit {
    var best = Hit(t_max_in, MISS, 0.0, 0.0);
    if !HAS_TRIANGLES {
        return best;
    }
    let r = ray_pre(o, d);
    let inv_d = safe_inverse(d);
    // Stack: top0.x is the top; sp entries in all, those past STACK_REGS spilled below.
    var top0 = vec4u(0u);
    var top1 = vec4u(0u);
    var sp = 1u;
    var pend = no_pending();
    var visits = 0u;
    var tests = 0u;
    loop {
        traverse_round(r, inv_d, any_hit, &best, &top0, &top1, &sp, &pend, &visits, &tests);
        if traversal_done(sp, pend) {
            break;
        }
    }
    count_traversal(1u, visits, tests);
    return best;
}

// What `trace_pair` finds: the closest hit of its first ray, whether its second is occluded.
struct HitPair {
    hit: Hit,
    occluded: bool,
}

// `trace` of two rays one after the other in one loop: ray 0 for its closest hit in
// (0, t0), then ray 1 (a shadow ray) for any hit in (0, t1); a ray with t ≤ 0 is not traced.
// A SIMD group (a CPU adapter's lanes, a GPU's warp) runs a loop until its last invocation is
// done: in one loop an invocation whose first ray ended early starts its second while the
// others finish, instead of idling through two loops of max-over-lanes passes each.
fn trace_pair(o0: vec3f, d0: vec3f, t0: f32, o1: vec3f, d1: vec3f, t1: f32) -> HitPair {
    var closest = Hit(t0, MISS, 0.0, 0.0);
    if !HAS_TRIANGLES {
        return HitPair(closest, false);
    }
    let r1 = ray_pre(o1, d1);
    let inv_d1 = safe_inverse(d1);
    var r = ray_pre(o0, d0);
    var inv_d = safe_inverse(d0);
    var best = closest;
    var any_hit = false;
    var second = t1 > 0.0;
    var top0 = vec4u(0u);
    var top1 = vec4u(0u);
    var sp = select(0u, 1u, t0 > 0.0);
    var pend = no_pending();
    var rays = sp;
    var visits = 0u;
    var tests = 0u;
    // The exit test at the bottom: gallivm (lavapipe) runs a loop's body to its end under a mask
    // after its last lane has left, so a test at the top cost a whole masked round per call
    // (docs/performance.md, session 27). With nothing to trace the loop is not entered.
    if sp > 0u || second {
        loop {
            if traversal_done(sp, pend) {
                // Ray 0 is done (or absent): its hit is kept, ray 1 starts at the root.
                closest = best;
                best = Hit(t1, MISS, 0.0, 0.0);
                r = r1;
                inv_d = inv_d1;
                any_hit = true;
                second = false;
                top0 = vec4u(0u);
                top1 = vec4u(0u);
                sp = 1u;
                rays += 1u;
            }
            traverse_round(r, inv_d, any_hit, &best, &top0, &top1, &sp, &pend, &visits, &tests);
            if !second && traversal_done(sp, pend) {
                break;
            }
        }
    }
    count_traversal(rays, visits, tests);
    if any_hit {
        return HitPair(closest, best.tri != MISS);
    }
    return HitPair(best, false);
}

// What `trace_triple` finds: ray 0's closest hit, whether rays 1 and 2 are occluded.
struct HitTriple {
    hit: Hit,
    occluded1: bool,
    occluded2: bool,
}

// `trace_pair` with two shadow rays: ray 0 for its closest hit in (0, t0), then rays 1 and 2 for
// any hit in (0, t1) and (0, t2), one after the other in one loop; a ray with t ≤ 0 is not traced.
fn trace_triple(o0: vec3f, d0: vec3f, t0: f32, o1: vec3f, d1: vec3f, t1: f32, o2: vec3f, d2: vec3f, t2: f32) -> HitTriple {
    var closest = Hit(t0, MISS, 0.0, 0.0);
    if !HAS_TRIANGLES {
        return HitTriple(closest, false, false);
    }
    // The shadow rays present, in order, in (ra, ta) then (rb, tb): ray 2 moves up when ray 1 is absent.
    let swap = !(t1 > 0.0);
    var ra = ray_pre(select(o1, o2, swap), select(d1, d2, swap));
    var inv_da = safe_inverse(ra.d);
    var ta = select(t1, t2, swap);
    let rb = ray_pre(o2, d2);
    let inv_db = safe_inverse(d2);
    var tb = select(t2, 0.0, swap);
    var r = ray_pre(o0, d0);
    var inv_d = safe_inverse(d0);
    var best = closest;
    var any_hit = false;
    var first_occluded = false;
    var top0 = vec4u(0u);
    var top1 = vec4u(0u);
    var sp = select(0u, 1u, t0 > 0.0);
    var pend = no_pending();
    var rays = sp;
    var shadows = 0u;
    var visits = 0u;
    var tests = 0u;
    // The exit test at the bottom (see trace_pair).
    if sp > 0u || ta > 0.0 {
        loop {
            if traversal_done(sp, pend) {
                // The ray just done keeps its result; the next shadow ray starts at the root.
                if any_hit {
                    first_occluded = best.tri != MISS;
                } else {
                    closest = best;
                }
                best = Hit(ta, MISS, 0.0, 0.0);
                r = ra;
                inv_d = inv_da;
                any_hit = true;
                ra = rb;
                inv_da = inv_db;
                ta = tb;
                tb = 0.0;
                top0 = vec4u(0u);
                top1 = vec4u(0u);
                sp = 1u;
                rays += 1u;
                shadows += 1u;
            }
            traverse_round(r, inv_d, any_hit, &best, &top0, &top1, &sp, &pend, &visits, &tests);
            if !(ta > 0.0) && traversal_done(sp, pend) {
                break;
            }
        }
    }
    count_traversal(rays, visits, tests);
    if shadows == 0u {
        return HitTriple(best, false, false);
    }
    let last_occluded = best.tri != MISS;
    if shadows == 1u {
        // One shadow ray: ray 1, or ray 2 moved up.
        return HitTriple(closest, last_occluded && !swap, last_occluded && swap);
    }
    return HitTriple(closest, first_occluded, last_occluded);
}

// While-while traversal (Aila and Laine 2009, §3): a round visits nodes until the invocation has
// leaf triangles to test (or nothing left), then tests them. A CPU adapter runs every loop body
// under a mask until its last lane leaves, at least once: testing each visit's triangles in a
// loop inside the node loop cost a pass of the whole triangle test at every visit, though at
// three visits in five no lane of the 8 had a triangle (glass-sphere; docs/performance.md,
// session 25). Here the triangle loop runs once a round, when most lanes have triangles.
// What a visit leaves to its round: the run of its hit leaf children's triangles, and its hit
// interior children, pushed only once those triangles are tested (at the next visit's start),
// so that a hit among them culls them first: the same nodes in the same order as one visit at
// a time (tests/bvh.rs holds both to the same hits, bit for bit).
struct Pending {
    child: vec4u,
    // p1, p2, p3: prefix sums of the hit leaf children's counts (j → child k); w: the run.
    run: vec4u,
    // Entry distances of the hit interior children, −1 for the others.
    inner: vec4f,
}

// Rounds (true) or one visit at a time with its triangles (false): on a shallow tree (the
// host's choice, src/render/scene_gpu.rs) most visits reach leaves, and rounds cost more than
// they save (docs/performance.md, session 25).
override WHILE_WHILE: bool = true;

fn no_pending() -> Pending {
    return Pending(vec4u(0u), vec4u(0u), vec4f(-1.0));
}

// Nothing on the stack and nothing still to push: the ray's traversal is over.
fn traversal_done(sp: u32, pend: Pending) -> bool {
    return sp == 0u && !any(pend.inner >= vec4f(0.0));
}

// One round (see Pending); counts visits and tests (COUNT_TRAVERSAL). An any-hit ray that
// found its hit ends its traversal here.
fn traverse_round(
    r: RayPre, inv_d: vec3f, any_hit: bool, best: ptr<function, Hit>,
    top0: ptr<function, vec4u>, top1: ptr<function, vec4u>, sp: ptr<function, u32>, pend: ptr<function, Pending>,
    visits: ptr<function, u32>, tests: ptr<function, u32>,
) {
    if WHILE_WHILE {
        loop {
            push_pending(pend, (*best).t, top0, top1, sp);
            if *sp == 0u {
                break;
            }
            visit_boxes(r, inv_d, (*best).t, pend, top0, top1, sp, visits);
            if (*pend).run.w > 0u {
                break;
            }
        }
    } else {
        // One visit, its triangles, then its interior children (never called when done).
        visit_boxes(r, inv_d, (*best).t, pend, top0, top1, sp, visits);
    }
    if test_leaves(r, any_hit, best, *pend, tests) {
        *sp = 0u;
        (*pend).inner = vec4f(-1.0);
    }
    (*pend).run = vec4u(0u);
    if !WHILE_WHILE {
        push_pending(pend, (*best).t, top0, top1, sp);
    }
}

// Pops the top node and tests its four child boxes (slab test with t_far widened by 1 + 2γ(3)
// as in pbrt-v4, so rounding never culls a box that is hit): the hit leaf children's run and
// the hit interior children go to *pend.
fn visit_boxes(
    r: RayPre, inv_d: vec3f, best_t: f32, pend: ptr<function, Pending>,
    top0: ptr<function, vec4u>, top1: ptr<function, vec4u>, sp: ptr<function, u32>, visits: ptr<function, u32>,
) {
    if COUNT_TRAVERSAL {
        *visits += 1u;
    }
    let o = r.o;
    let n = load_node((*top0).x);
    var refill = 0u;
    if STACK_SPILL && *sp > STACK_REGS {
        refill = stack_spill[*sp - STACK_REGS - 1u];
    }
    *top0 = vec4u((*top0).yzw, (*top1).x);
    *top1 = vec4u((*top1).yzw, refill);
    *sp -= 1u;
    let widen = 1.0 + 2.0 * gamma(3.0);
    let tx0 = (n.lo_x - o.x) * inv_d.x;
    let tx1 = (n.hi_x - o.x) * inv_d.x;
    let ty0 = (n.lo_y - o.y) * inv_d.y;
    let ty1 = (n.hi_y - o.y) * inv_d.y;
    let tz0 = (n.lo_z - o.z) * inv_d.z;
    let tz1 = (n.hi_z - o.z) * inv_d.z;
    // No NaN reaches here (safe_inverse; built boxes are finite), so each slab's near and far
    // planes are picked by the direction's sign instead of min and max of the two (pbrt's swap),
    // and the remaining min and max are compare-and-select (math.wgsl `max_sel`).
    let pos = inv_d >= vec3f(0.0);
    let near_x = select(tx1, tx0, pos.x);
    let far_x = select(tx0, tx1, pos.x);
    let near_y = select(ty1, ty0, pos.y);
    let far_y = select(ty0, ty1, pos.y);
    let near_z = select(tz1, tz0, pos.z);
    let far_z = select(tz0, tz1, pos.z);
    let enter = max_sel(max_sel(near_x, near_y), max_sel(near_z, vec4f(0.0)));
    let exit = min_sel(min_sel(far_x, far_y), far_z) * widen;
    let hit = enter <= min_sel(exit, vec4f(best_t)) & (n.count != vec4u(EMPTY_SLOT));
    // The triangles of all hit leaf children form one run per invocation, so invocations that
    // run in lockstep (a SIMD group on a CPU adapter, a warp on a GPU) test their own leaves
    // together instead of one child slot at a time.
    let c = select(vec4u(0u), n.count, hit & (n.count != vec4u(0u)));
    let p1 = c.x;
    let p2 = p1 + c.y;
    let p3 = p2 + c.z;
    (*pend).child = n.child;
    (*pend).run = vec4u(p1, p2, p3, p3 + c.w);
    (*pend).inner = select(vec4f(-1.0), enter, hit & (n.count == vec4u(0u)));
}

// The pending run's triangles against *best (the closest so far, or the first found when
// any_hit); true when an any-hit ray found its hit.
fn test_leaves(r: RayPre, any_hit: bool, best: ptr<function, Hit>, pend: Pending, tests: ptr<function, u32>) -> bool {
    let p1 = pend.run.x;
    let p2 = pend.run.y;
    let p3 = pend.run.z;
    let run = pend.run.w;
    var found = false;
    // The exit test at the bottom: a test at the top would cost one more pass of the whole
    // triangle test after the last lane's last triangle (~8 % of PT's time on the Cornell box,
    // docs/performance.md).
    var j = 0u;
    loop {
        if j < run {
            let in1 = j >= p1;
            let in2 = j >= p2;
            let in3 = j >= p3;
            let start = select(select(select(0u, p1, in1), p2, in2), p3, in3);
            let first = select(select(select(pend.child.x, pend.child.y, in1), pend.child.z, in2), pend.child.w, in3);
            let i = first + j - start;
            if COUNT_TRAVERSAL {
                *tests += 1u;
            }
            let h = intersect_triangle(r, (*best).t, tri_vertex(i, 0u), tri_vertex(i, 1u), tri_vertex(i, 2u));
            if h.x > 0.0 && alpha_present(i, h.y, h.z, r.o, r.d) {
                *best = Hit(h.x, i, h.y, h.z);
                found = true;
                if any_hit {
                    break;
                }
            }
        }
        j += 1u;
        if j >= run {
            break;
        }
    }
    return any_hit && found;
}

// The pending interior children still in reach of best_t, sorted far to near by a sorting
// network (no per-invocation indexing), pushed farthest first so the nearest is popped next.
fn push_pending(
    pend: ptr<function, Pending>, best_t: f32,
    top0: ptr<function, vec4u>, top1: ptr<function, vec4u>, sp: ptr<function, u32>,
) {
    let dist = select(vec4f(-1.0), (*pend).inner, (*pend).inner <= vec4f(best_t));
    (*pend).inner = vec4f(-1.0);
    // Skips the sorting network when nothing is pushed, on a GPU. lavapipe runs the block
    // either way, and there the test only adds masked stores of the stack registers: left out
    // on trees without spill code (−1.2 to −1.9 % instructions, docs/performance.md session
    // 29); kept with it (dropped, +0.3 % on glass-sphere).
    if !STACK_SPILL || any(dist >= vec4f(0.0)) {
        var d0 = dist.x; var c0 = (*pend).child.x;
        var d1 = dist.y; var c1 = (*pend).child.y;
        var d2 = dist.z; var c2 = (*pend).child.z;
        var d3 = dist.w; var c3 = (*pend).child.w;
        sort_pair(&d0, &c0, &d1, &c1);
        sort_pair(&d2, &c2, &d3, &c3);
        sort_pair(&d0, &c0, &d2, &c2);
        sort_pair(&d1, &c1, &d3, &c3);
        sort_pair(&d1, &c1, &d2, &c2);
        // The valid children come first (distances ≥ 0 sort before −1). The j-th push moves the
        // register part's bottom entry, top1[3 − j], to slot sp + j − STACK_REGS once the
        // registers are full: all spills in one store site in a loop, run as often as its
        // busiest lane spills (once at least), where a site per push cost a CPU adapter four
        // masked per-lane stores per visit.
        if STACK_SPILL {
            let k = select(0u, 1u, d0 >= 0.0) + select(0u, 1u, d1 >= 0.0) + select(0u, 1u, d2 >= 0.0) + select(0u, 1u, d3 >= 0.0);
            var j = select(STACK_REGS - *sp, 0u, *sp >= STACK_REGS);
            if j < k {
                let base = *sp - STACK_REGS;
                let bottom = *top1;
                loop {
                    stack_spill[base + j] = select(select(bottom.w, bottom.z, j == 1u), select(bottom.y, bottom.x, j == 3u), j >= 2u);
                    j += 1u;
                    if j >= k {
                        break;
                    }
                }
            }
        }
        push_node(top0, top1, sp, c0, d0 >= 0.0);
        push_node(top0, top1, sp, c1, d1 >= 0.0);
        push_node(top0, top1, sp, c2, d2 >= 0.0);
        push_node(top0, top1, sp, c3, d3 >= 0.0);
    }
}

// Compare-exchange: the larger distance first.
fn sort_pair(da: ptr<function, f32>, ca: ptr<function, u32>, db: ptr<function, f32>, cb: ptr<function, u32>) {
    let swap = *da < *db;
    let d = *da;
    let c = *ca;
    *da = select(d, *db, swap);
    *ca = select(c, *cb, swap);
    *db = select(*db, d, swap);
    *cb = select(*cb, c, swap);
}

// Pushes node x when `valid`: the register part shifts down (its bottom entry spilled before).
fn push_node(top0: ptr<function, vec4u>, top1: ptr<function, vec4u>, sp: ptr<function, u32>, x: u32, valid: bool) {
    *top1 = select(*top1, vec4u((*top0).w, (*top1).xyz), valid);
    *top0 = select(*top0, vec4u(x, (*top0).xyz), valid);
    *sp += select(0u, 1u, valid);
}
