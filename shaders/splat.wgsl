// Splatting without float atomics (Debian's lavapipe has none): each pixel channel is a 64-bit
// fixed-point counter (two u32, lo + carry into hi) at scale globals.splat_scale. Integer adds
// are associative, so the result does not depend on scheduling: deterministic. The scale is
// 2^24 / L (L the scene's radiance scale as a power of two): resolution 2⁻²⁴ L, range 2³⁹ L per
// pixel and pass, so a scene whose lights are 10⁻⁶ or 10⁶ as bright gives the image times that
// factor; a contribution or sum beyond the range is counted in stats[S_OVERFLOW] and the host
// refuses the image, never a silent wrap. Rounding is stochastic (floor(x + u), E = x), so even
// contributions far below the resolution (a wall lit at grazing 10⁻⁶ rad) average without bias;
// u hashes the value, pixel and channel, so the image stays independent of scheduling.

const TWO32: f32 = 4294967296.0;

// Whether strategy images are kept (`--strategies`): without them their splats are compiled
// out (globals.strategy_depth is then u32::MAX, which every depth test would pass).
override STRATEGY_IMAGES: bool = false;

const ACC_SPLAT: u32 = 0u;
const ACC_STRATEGY: u32 = 1u;

fn acc_add(acc: u32, i: u32, v: u32) -> u32 {
    if acc == ACC_SPLAT {
        return atomicAdd(&splat_accum[i], v);
    }
    return atomicAdd(&strategy_accum[i], v);
}

// One channel's value v ≥ 0 as fixed-point words: x the low word, y the high one, z = 1 where v is
// beyond the range (nothing added then); all 0 for v ≤ 0 (or NaN). key: the dither's hash key of
// this pixel channel (splat_rgb).
fn fixed_words(key: u32, v: f32) -> vec3u {
    if !(v > 0.0) {
        return vec3u(0u);
    }
    let x = v * globals.splat_scale;
    if !(x < 0.5 * TWO32 * TWO32) {
        return vec3u(0u, 0u, 1u);
    }
    let hi = floor(x / TWO32);
    let u = f32(pcg_hash(bitcast<u32>(x) ^ pcg_hash(key)) >> 8u) * (1.0 / 16777216.0);
    let f = x - hi * TWO32;
    // Above 2^24 units f is an integer already (and f + u could round up).
    let lo = u32(min(select(f, floor(f + u), f < 16777216.0), TWO32 - 1.0));
    return vec3u(lo, u32(hi), 0u);
}

// Adds low word w.x to counter k; returns the high word to add to k + 1: w.y, plus the carry.
fn fixed_add_low(acc: u32, k: u32, w: vec3u) -> u32 {
    var h = w.y;
    if w.x > 0u {
        let old = acc_add(acc, k, w.x);
        if old + w.x < old {
            h += 1u; // carry
        }
    }
    return h;
}

// A non-finite contribution and overflowing channels are counted by one atomic at the end: a
// CPU adapter runs every atomic site as a loop over its lanes, taken or not. For the same reason
// the three high words, rarely any but 0 (a carry, or a value of 2³² units or more), are added
// at one site in a loop run as often as the busiest lane has high words (once at least), not at
// a site per channel. Integer adds in any order give the same sums.
fn splat_rgb(acc: u32, slot: u32, c: vec3f) {
    var counter = S_NONFINITE;
    var n = 1u;
    if is_finite3(c) {
        // The dither hashes the value, pixel and channel, never the pass layer (slot / W·H) the
        // batch size decides: the same contribution rounds alike in any batch. One division
        // per splat, not per channel (math.wgsl div_mod: a CPU adapter has no vector division).
        let key = div_mod(slot, globals.width * globals.height).y * 6u + acc * 0x9e3779b9u;
        let base = 6u * slot;
        let wx = fixed_words(key, c.x);
        let wy = fixed_words(key + 2u, c.y);
        let wz = fixed_words(key + 4u, c.z);
        counter = S_OVERFLOW;
        n = wx.z + wy.z + wz.z;
        var h = vec3u(fixed_add_low(acc, base, wx), fixed_add_low(acc, base + 2u, wy), fixed_add_low(acc, base + 4u, wz));
        if any(h > vec3u(0u)) {
            loop {
                // The first channel k with a high word left, added to counter base + 2k + 1.
                let k = select(select(2u, 1u, h.y > 0u), 0u, h.x > 0u);
                acc_add(acc, base + 2u * k + 1u, select(select(h.z, h.y, k == 1u), h.x, k == 0u));
                h = select(h, vec3u(0u), vec3u(k) == vec3u(0u, 1u, 2u));
                if !any(h > vec3u(0u)) {
                    break;
                }
            }
        }
    }
    if n > 0u {
        atomicAdd(&stats[counter], n);
    }
}

// Connection strategy images kept: Σ_{d ≤ depth} (d + 2).
// None when strategy_depth is u32::MAX (selected, not branched on the uniform: bvh.wgsl
// HAS_TRIANGLES).
fn strategy_image_count() -> u32 {
    let d = globals.strategy_depth;
    return select((d + 1u) * (d + 4u) / 2u, 0u, d == 0xffffffffu);
}

// All strategy images kept: the connections', then (vertex merging) Σ_{1 ≤ d ≤ depth} d merges'.
fn strategy_image_total() -> u32 {
    let n = strategy_image_count();
    if !VERTEX_MERGING {
        return n;
    }
    let d = globals.strategy_depth;
    return select(n + d * (d + 1u) / 2u, 0u, n == 0u);
}

fn add_sample(px: FilmPixel, v: vec3f) -> FilmPixel {
    return FilmPixel(px.sum + vec4f(v, 1.0), px.sum_sq + vec4f(v * v, 1.0));
}

// Strategy (s, t) → image index: depth d = s + t − 2 has s = 0 … d + 1.
fn strategy_index(s: u32, t: u32) -> u32 {
    let d = s + t - 2u;
    return d * (d + 3u) / 2u + s;
}

// Strategy image k's counter for splat slot `slot` (layer · W·H + pixel).
fn strategy_slot(k: u32, slot: u32) -> u32 {
    let n = globals.width * globals.height;
    let layer = div_mod(slot, n);
    return (k * globals.max_passes + layer.x) * n + layer.y;
}

// Merge strategy (s, t), s ≥ 1, t ≥ 2 → image index, after all connection images: depth
// d = s + t − 2 has s = 1 … d (src/render/mod.rs `strategy_of`).
fn merge_index(s: u32, t: u32) -> u32 {
    let d = s + t - 2u;
    return strategy_image_count() + (d - 1u) * d / 2u + s - 1u;
}

// A contribution with MIS weight w to splat slot `slot`, and to strategy image k's pair.
fn splat_strategy(slot: u32, c: vec3f, k: u32, w: f32) {
    splat_rgb(ACC_STRATEGY, strategy_slot(2u * k, slot), c);
    if w > 0.0 {
        splat_rgb(ACC_STRATEGY, strategy_slot(2u * k + 1u, slot), c / w);
    }
}

// A contribution of connection strategy (s, t) with MIS weight w to splat slot `slot`.
fn splat_contribution(slot: u32, c: vec3f, s: u32, t: u32, w: f32) {
    splat_rgb(ACC_SPLAT, slot, c);
    if STRATEGY_IMAGES && s + t >= 2u && s + t - 2u <= globals.strategy_depth {
        splat_strategy(slot, c, strategy_index(s, t), w);
    }
}

// A contribution of merge strategy (s, t) (merging.wgsl).
fn splat_merge(slot: u32, c: vec3f, s: u32, t: u32, w: f32) {
    splat_rgb(ACC_SPLAT, slot, c);
    if STRATEGY_IMAGES && s + t - 2u <= globals.strategy_depth {
        splat_strategy(slot, c, merge_index(s, t), w);
    }
}
