const PI: f32 = 3.14159265358979;
const INV_PI: f32 = 0.318309886183791;
const F32_MAX: f32 = 3.40282347e38;

fn max3(v: vec3f) -> f32 {
    return max(v.x, max(v.y, v.z));
}

// min and max as compare-and-select, for operands that are never NaN. WGSL's min and max must
// return the other operand for a NaN, which lavapipe's x86 code does in three instructions (max,
// an unordered compare, a masked move); `a > b ? a : b` is x86's max itself, one instruction. In
// the traversal's slab and triangle tests they cut 6–7 % of PT's instructions, not measurably
// its time (docs/performance.md, session 11).
fn max_sel(a: vec4f, b: vec4f) -> vec4f {
    return select(b, a, a > b);
}

fn min_sel(a: vec4f, b: vec4f) -> vec4f {
    return select(b, a, a < b);
}

fn max3_sel(v: vec3f) -> f32 {
    let m = select(v.y, v.x, v.x > v.y);
    return select(v.z, m, m > v.z);
}

// (a / b, a % b) for any a and 1 ≤ b < 2³⁰, the same integers as `/` and `%`: a CPU adapter has
// no vector integer division, and LLVM divides a u32 vector lane by lane (about ten cycles a
// lane on x86). The f32 quotient q0 is within a·2⁻²¹/b + 1 of a/b (Vulkan lets 1/b be off by
// 2.5 ulp), so the remainder r0 stays within a·2⁻²¹ + 2b of the range; one more step by r0/b
// brings q within 1 of ⌊a/b⌋ (wrapping u32 products are exact modulo 2³², so as i32 the
// remainders are too), and one correction either way makes it exact.
fn div_mod(a: u32, b: u32) -> vec2u {
    let inv = 1.0 / f32(b);
    let bi = bitcast<i32>(b);
    var q = u32(min(f32(a) * inv, 4294967040.0));
    let r0 = bitcast<i32>(a - q * b);
    q = bitcast<u32>(bitcast<i32>(q) + i32(f32(r0) * inv));
    var r = bitcast<i32>(a - q * b);
    let over = r >= bi;
    let under = r < 0;
    q = select(select(q, q - 1u, under), q + 1u, over);
    r = select(select(r, r + bi, under), r - bi, over);
    return vec2u(q, bitcast<u32>(r));
}

fn average(v: vec3f) -> f32 {
    return (v.x + v.y + v.z) / 3.0;
}

fn is_finite3(v: vec3f) -> bool {
    // NaN fails every comparison; ±Inf fails the bound.
    return all(abs(v) <= vec3f(F32_MAX));
}

// pbrt's γ(n) = nε/(1 − nε), ε = 2⁻²⁴.
fn gamma(n: f32) -> f32 {
    let e = 5.9604645e-8;
    return n * e / (1.0 - n * e);
}

// a·b − c·d with one rounding error (Kahan via FMA).
fn difference_of_products(a: f32, b: f32, c: f32, d: f32) -> f32 {
    let cd = c * d;
    let err = fma(-c, d, cd);
    return fma(a, b, -cd) + err;
}

// The next float above each component (pbrt-v4 NextFloatUp): +∞ stays, −0 counts as +0.
fn next_float_up(v: vec3f) -> vec3f {
    let x = select(v, vec3f(0.0), v == vec3f(0.0));
    let b = bitcast<vec3u>(x);
    let up = bitcast<vec3f>(select(b - 1u, b + 1u, x >= vec3f(0.0)));
    return select(up, v, v > vec3f(F32_MAX));
}

// The next float below each component: −∞ stays, +0 counts as −0.
fn next_float_down(v: vec3f) -> vec3f {
    let x = select(v, vec3f(-0.0), v == vec3f(0.0));
    let b = bitcast<vec3u>(x);
    let down = bitcast<vec3f>(select(b + 1u, b - 1u, x > vec3f(0.0)));
    return select(down, v, v < vec3f(-F32_MAX));
}

// pbrt-v4 OffsetRayOrigin: move p past its rounding error box along n, to the side of w, then
// round away so the offset point is outside the box for certain. No epsilon in scene units.
fn offset_ray_origin(p: vec3f, p_err: vec3f, n: vec3f, w: vec3f) -> vec3f {
    let d = dot(abs(n), p_err);
    var offset = d * n;
    if dot(w, n) < 0.0 {
        offset = -offset;
    }
    // Per component by selects: a loop over the components would cost gallivm (lavapipe) a
    // masked fourth pass and a per-lane vector index in each.
    let po = p + offset;
    return select(select(po, next_float_down(po), offset < vec3f(0.0)), next_float_up(po), offset > vec3f(0.0));
}

// Orthonormal basis around unit n (Duff et al. 2017).
fn basis(n: vec3f) -> mat3x3f {
    let s = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    let t = vec3f(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
    let bt = vec3f(b, s + n.y * n.y * a, -n.y);
    return mat3x3f(t, bt, n);
}

fn power_heuristic(pf: f32, pg: f32) -> f32 {
    let f = pf * pf;
    let g = pg * pg;
    if f > F32_MAX {
        return 1.0;
    }
    if f + g <= 0.0 {
        return 0.0;
    }
    return f / (f + g);
}

// ⌊a · b / 2³²⌋ exactly (16-bit limbs): a uniform 32-bit a gives an index in [0, b) with every
// value's probability within 2⁻³² · b of 1 / b (no 24-bit float granularity).
fn mul_hi(a: u32, b: u32) -> u32 {
    let a_lo = a & 0xffffu;
    let a_hi = a >> 16u;
    let b_lo = b & 0xffffu;
    let b_hi = b >> 16u;
    let lo_lo = a_lo * b_lo;
    let mid1 = a_hi * b_lo;
    let mid2 = a_lo * b_hi;
    let carry = ((lo_lo >> 16u) + (mid1 & 0xffffu) + (mid2 & 0xffffu)) >> 16u;
    return a_hi * b_hi + (mid1 >> 16u) + (mid2 >> 16u) + carry;
}
