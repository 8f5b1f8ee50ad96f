// MIS for light tracing and BDPT: SmallVCM's recursive quantities dVCM and dVC (Georgiev,
// "Implementing Vertex Connection and Merging", 2012), vertex merging off. Each pdf or pdf ratio
// passes through mis(): the balance heuristic, or the power heuristic with β = 2.

override MIS_POWER: bool = false;
override BDPT: bool = true;

fn mis(x: f32) -> f32 {
    if MIS_POWER {
        return x * x;
    }
    return x;
}

// 1 / (sum of relative strategy weights), guarded: a non-finite sum gives weight 0, never NaN.
fn mis_weight(w_light: f32, w_camera: f32) -> f32 {
    let s = w_light + 1.0 + w_camera;
    if !(s < F32_MAX) || !(s >= 1.0) {
        return select(0.0, 1.0, s == 1.0);
    }
    return 1.0 / s;
}
