//! The wavefront integrators. `Renderer` owns the GPU scene and the wavefront state, and renders
//! whole samples per pixel as a list of named stages (see `wavefront.rs`).

mod profiler;
mod scene_gpu;
pub mod trace;
mod wavefront;

pub use profiler::StageTimes;
pub use scene_gpu::SceneGpu;
pub use wavefront::Renderer;

use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Integrator {
    /// Path tracing from the camera (radiance), next-event estimation with MIS.
    Pt,
}

impl fmt::Display for Integrator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Integrator::Pt => "pt",
        })
    }
}

#[derive(Clone, Debug)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub integrator: Integrator,
    /// Maximum number of scattering events (pbrt's maxdepth: 1 is direct lighting only).
    pub max_depth: u32,
    /// Russian roulette from this depth on; `u32::MAX` disables it.
    pub rr_depth: u32,
    pub seed: u32,
    pub camera: Option<String>,
    /// Paths in flight per batch; `None` sizes it to the image and the device.
    pub batch_size: Option<u32>,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            width: 512,
            height: 512,
            integrator: Integrator::Pt,
            max_depth: 32,
            rr_depth: 3,
            seed: 0,
            camera: None,
            batch_size: None,
        }
    }
}

/// Counters the GPU keeps while rendering.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stats {
    pub rays: u64,
    pub shadow_rays: u64,
    pub nonfinite_samples: u64,
}
