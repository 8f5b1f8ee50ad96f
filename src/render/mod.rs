//! The wavefront integrators. `Renderer` owns the GPU scene and the wavefront state, and renders
//! whole samples per pixel as a list of named stages (see `wavefront.rs`).

mod profiler;
mod scene_gpu;
pub mod trace;
mod wavefront;

pub use profiler::StageTimes;
pub use scene_gpu::{DataLayout, SceneGpu, DATA_ROW, STRATIFY_SELECTION_LIGHTS};
pub use scene_gpu::gpu_material as scene_gpu_material;
pub use wavefront::{aov_modules, stage_modules, Renderer, CACHE_GROUP};

use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Integrator {
    /// Path tracing from the camera (radiance), next-event estimation with MIS.
    Pt,
    /// Light tracing from the lights (importance): every vertex splatted to the camera.
    Lt,
    /// Bidirectional path tracing: every (s, t) strategy, combined by MIS.
    Bdpt,
    /// Vertex connection and merging (Georgiev et al. 2012): BDPT's strategies and photon
    /// density estimation at every camera vertex, combined by MIS.
    Vcm,
    /// Progressive photon mapping (merging only, at the first non-specular camera vertex), the
    /// radius shrinking as VCM's: for comparison.
    Ppm,
}

impl Integrator {
    /// Traces light subpaths, stores their vertices and traces camera subpaths against them.
    pub fn bidirectional_camera(self) -> bool {
        matches!(self, Integrator::Bdpt | Integrator::Vcm | Integrator::Ppm)
    }

    /// Merges camera vertices with the light vertices near them (photon density estimation).
    pub fn merges(self) -> bool {
        matches!(self, Integrator::Vcm | Integrator::Ppm)
    }
}

impl fmt::Display for Integrator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Integrator::Pt => "pt",
            Integrator::Lt => "lt",
            Integrator::Bdpt => "bdpt",
            Integrator::Vcm => "vcm",
            Integrator::Ppm => "ppm",
        })
    }
}

/// The MIS heuristic of BDPT (Veach's balance heuristic, or the power heuristic with β = 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MisHeuristic {
    Balance,
    Power,
}

impl fmt::Display for MisHeuristic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            MisHeuristic::Balance => "balance",
            MisHeuristic::Power => "power",
        })
    }
}

/// Number of (s, t) connection strategies with s + t − 2 ≤ depth (s = 0 … d + 1 at each depth d).
pub fn strategy_count(depth: u32) -> u32 {
    (0..=depth).map(|d| d + 2).sum()
}

/// Number of merging strategies with s + t − 2 ≤ depth (s = 1 … d at each depth d ≥ 1).
pub fn merge_strategy_count(depth: u32) -> u32 {
    depth * (depth + 1) / 2
}

/// One strategy of the strategy images. A connection (s, t) joins s light subpath vertices to t
/// camera subpath vertices by an edge; a merge (s, t) ends the light subpath's s-th edge at the
/// camera subpath's t-th vertex (a photon found there: s + t vertices, depth s + t − 2 as well).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Strategy {
    pub s: u32,
    pub t: u32,
    pub merge: bool,
}

impl Strategy {
    /// Path depth (scattering events) of the paths it samples.
    pub fn depth(&self) -> u32 {
        self.s + self.t - 2
    }

    /// File and layer name: `s1_t2` for a connection, `merge_s1_t2` for a merge.
    pub fn name(&self) -> String {
        format!("{}s{}_t{}", if self.merge { "merge_" } else { "" }, self.s, self.t)
    }
}

/// Strategy image `k` (the inverse of `strategy_index` / `merge_index` in shaders/splat.wgsl):
/// the connections up to `depth` first, then the merges.
pub fn strategy_of(k: u32, depth: u32) -> Strategy {
    let connections = strategy_count(depth);
    if k >= connections {
        let m = k - connections;
        let mut d = 1;
        while d * (d + 1) / 2 <= m {
            d += 1;
        }
        let s = m - (d - 1) * d / 2 + 1;
        return Strategy { s, t: d + 2 - s, merge: true };
    }
    let mut d = 0;
    while (d + 1) * (d + 4) / 2 <= k {
        d += 1;
    }
    let s = k - d * (d + 3) / 2;
    Strategy { s, t: d + 2 - s, merge: false }
}

/// How subpaths' bounces are dispatched, per subpath pass (camera paths, light subpaths).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Kernel {
    /// On CPU adapters (lavapipe), for images of 64² pixels and up, the megakernels for path
    /// tracing, light tracing and BDPT, the wavefront for VCM and PPM; the wavefront everywhere
    /// else (where each measured faster).
    Auto,
    /// One dispatch per stage and bounce (generate, intersect, shade, advance, shadow), the state
    /// in storage between them: what a GPU wants, and per-stage GPU times.
    Wavefront,
    /// One loop per invocation over its subpaths' bounces, the subpath in registers.
    Megakernel,
    /// Light subpaths by the megakernel, camera subpaths (and path tracing's paths) by the
    /// wavefront.
    Mixed,
}

/// How BDPT's camera vertices find light vertices to connect to (s ≥ 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Connections {
    /// Every stored vertex of the light subpath traced for the same slot (Veach).
    Paired,
    /// N_c vertices drawn uniformly from all light vertices of the batch (Davidovič et al. 2014).
    Cache,
}

impl fmt::Display for Connections {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Connections::Paired => "paired",
            Connections::Cache => "cache",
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
    pub mis: MisHeuristic,
    /// BDPT's and VCM's connections: paired light subpaths or the light vertex cache; `None`:
    /// the integrator's default (`RenderSettings::connections`).
    pub connections: Option<Connections>,
    /// With the light vertex cache: the connection density n_c = E[N_c] · N_L / |C|, the times
    /// each light subpath is connected per camera vertex in expectation (1: as often as paired);
    /// `None`: the integrator's default (`RenderSettings::connection_density`).
    pub connection_density: Option<f32>,
    /// Wavefront, megakernel or mixed, per subpath pass (`Kernel::Auto`: by the adapter's kind, the
    /// image size and the integrator).
    pub kernel: Kernel,
    /// Build pipelines for every feature instead of the scene's own (for measuring what
    /// specialisation buys).
    pub general_pipelines: bool,
    /// Keep the image of every (s, t) strategy with s + t − 2 ≤ this depth (LT and BDPT).
    pub strategy_depth: Option<u32>,
    /// Index of the first sample (`--sample-offset`): a render of N samples from K computes exactly
    /// samples K .. K + N of the sequence a render from 0 would (each is a hash of pixel, sample
    /// index and seed), so shares merge into one render.
    pub sample_offset: u32,
    /// Also accumulate first-hit albedo, normal and depth per pixel (`aov` stage).
    pub aovs: bool,
    /// Vertex merging's initial radius r₀ in scene units (VCM, PPM); `None`: 0.003 × the
    /// radius of the scene's bounding sphere (SmallVCM's default).
    pub radius: Option<f32>,
    /// The radius of iteration i is r₀ · i^((α − 1)/2) (Knaus & Zwicker 2011; α = 0.75).
    pub radius_alpha: f32,
    /// Build the stages with traversal counters (node visits, triangle tests: `Stats`).
    pub count_traversal: bool,
    /// Also sum each pixel's squared samples (`Film::sum_sq`, for `Film::sample_variance`);
    /// without, `sum_sq` stays 0 and the film stages move half the words (shaders/types.wgsl
    /// `FILM_VARIANCE`).
    pub variance: bool,
    /// Rows per layer of the scene's data textures (`--data-layer-rows`, a power of two); `None`:
    /// the device's largest. Smaller layers split even small tables across layers (for tests).
    pub data_layer_rows: Option<u32>,
}

/// BDPT's default connection density through the light vertex cache: at equal time it gave
/// lower error than paired connections and than n_c = 1 on the Cornell box, door-ajar and
/// sky-courtyard, and about the same on the other scenes measured (docs/performance.md,
/// session 16).
pub const DEFAULT_CONNECTION_DENSITY: f32 = 0.25;
/// The largest connection density: the connection queue holds ⌈n_c · max_lv⌉ rays per vertex.
pub const MAX_CONNECTION_DENSITY: f32 = 16.0;

impl RenderSettings {
    /// The connections in use: as set, else the light vertex cache for BDPT (the faster at equal
    /// error) and paired ones for VCM (as before; its cache was not compared at equal time).
    pub fn connections(&self) -> Connections {
        self.connections.unwrap_or(if self.integrator == Integrator::Bdpt { Connections::Cache } else { Connections::Paired })
    }

    /// The connection density in use: as set, else DEFAULT_CONNECTION_DENSITY for BDPT through
    /// the cache and 1 otherwise (paired connections and VCM connect each light subpath once).
    pub fn connection_density(&self) -> f32 {
        self.connection_density.unwrap_or(if self.bdpt_cache() { DEFAULT_CONNECTION_DENSITY } else { 1.0 })
    }

    /// Why the connection density in use cannot be rendered, if it cannot: one check for the
    /// renderer, the CLI and `converge --sweep`.
    pub fn connection_density_error(&self) -> Option<String> {
        let n_c = self.connection_density();
        if !(n_c > 0.0 && n_c <= MAX_CONNECTION_DENSITY) {
            return Some(format!("connection density {n_c}: it must be in (0, {MAX_CONNECTION_DENSITY}]"));
        }
        if n_c != 1.0 && !self.bdpt_cache() {
            return Some(format!("connection density {n_c}: other than 1 only for --integrator bdpt with --connections cache (paired connections, VCM and PPM connect each light subpath once)"));
        }
        None
    }

    fn bdpt_cache(&self) -> bool {
        self.integrator == Integrator::Bdpt && self.connections() == Connections::Cache
    }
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
            mis: MisHeuristic::Balance,
            connections: None,
            connection_density: None,
            kernel: Kernel::Auto,
            general_pipelines: false,
            strategy_depth: None,
            sample_offset: 0,
            aovs: false,
            count_traversal: false,
            variance: true,
            data_layer_rows: None,
            radius: None,
            radius_alpha: 0.75,
        }
    }
}

/// Counters the GPU keeps while rendering.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stats {
    pub rays: u64,
    pub shadow_rays: u64,
    pub nonfinite_samples: u64,
    /// Splat sums or queues that would have overflowed (the image is then refused).
    pub overflows: u64,
    /// With `count_traversal`: rays traced, BVH nodes visited, triangles tested.
    pub traversals: u64,
    pub node_visits: u64,
    pub tri_tests: u64,
    /// The largest pixel sample (max channel): fireflies, against the image's mean.
    pub max_sample: f32,
}
