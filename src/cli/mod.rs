//! The `duality` command line: render, info, bench, reference, converge.

mod accuracy;
mod host;
pub mod shares;

use crate::film::exr_io::rgb_channels;
use crate::film::{write_image, ImageFormat};
use crate::gpu::Gpu;
use crate::render::{Connections, Integrator, Kernel, MisHeuristic, RenderSettings, Renderer, StageTimes};
use crate::scene::{load_gltf, Scene};
use anyhow::{bail, Result};
use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(name = "duality", version, about = "Physically based wavefront GPU renderer: path tracing on wgpu")]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Build shaders with naga's runtime checks (index clamping, loop counters): slower, for
    /// debugging; the same as DUALITY_SHADER_CHECKS=1.
    #[arg(long, global = true)]
    shader_checks: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Render a glTF scene to an EXR (linear float) or PNG (sRGB) file.
    Render(RenderArgs),
    /// Print the scene's contents, features record, BVH statistics and the adapter.
    Info { scene: PathBuf },
    /// Measure rays/s, paths/s and per-stage GPU time on the adapter in use.
    Bench(BenchArgs),
    /// Render a long reference (two independent halves) with its own noise estimate (REF.json).
    Reference(accuracy::ReferenceArgs),
    /// Error against time for each integrator (or a knob sweep): CSV, log-log plot, equal-time images.
    Converge(accuracy::ConvergeArgs),
    /// Merge shares of one render (EXRs from `render --sample-offset`) into their spp-weighted mean.
    Merge(shares::MergeArgs),
    /// Open a window that shows the render converging (egui on the same GPU pipeline).
    View(crate::viewer::ViewArgs),
}

#[derive(Args, Clone)]
pub struct SettingsArgs {
    /// Image width in pixels [default: 512; converge: the reference's].
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels [default: 512; converge: the reference's].
    #[arg(long)]
    pub height: Option<u32>,
    #[arg(long, value_enum, default_value_t = Integrator::Pt)]
    pub integrator: Integrator,
    /// Maximum number of scattering events per path (1 = direct lighting only).
    #[arg(long, default_value_t = 32)]
    pub max_depth: u32,
    /// Russian roulette starts at this depth.
    #[arg(long, default_value_t = 3)]
    pub rr_depth: u32,
    /// Disable Russian roulette (paths run to --max-depth).
    #[arg(long)]
    pub no_rr: bool,
    #[arg(long, default_value_t = 0)]
    pub seed: u32,
    /// Camera by name (default: the first camera node of the scene).
    #[arg(long)]
    pub camera: Option<String>,
    /// Paths in flight per batch (default: the whole image, as far as the device allows); with
    /// `--connections cache`, whole cache groups of 4096 pixels.
    #[arg(long)]
    pub batch: Option<u32>,
    /// MIS heuristic of BDPT: balance, or power (β = 2).
    #[arg(long, value_enum, default_value_t = MisHeuristic::Balance)]
    pub mis: MisHeuristic,
    /// BDPT and VCM connections: `paired` (each camera vertex to every vertex of its own light
    /// subpath) or `cache` (to N_c vertices drawn from the light subpaths of its cache group)
    /// [default: cache for bdpt, paired for vcm].
    #[arg(long, value_enum)]
    pub connections: Option<Connections>,
    /// With `--connections cache` (bdpt): the connection density n_c, how many times each light
    /// subpath is connected per camera vertex in expectation; a camera vertex connects to
    /// n_c × (the mean light subpath's vertex count) cached vertices (1: as many as paired)
    /// [default: 0.25].
    #[arg(long)]
    pub connection_density: Option<f32>,
    /// How subpaths are dispatched: `wavefront` (a dispatch per stage and bounce, per-stage GPU
    /// times), `megakernel` (one loop per invocation, the subpath in registers), `mixed` (light
    /// subpaths by the megakernel, camera subpaths by the wavefront) or `auto` (on CPU adapters
    /// such as lavapipe, for images of 64² pixels and up, the megakernel for path tracing, light
    /// tracing and BDPT; the wavefront otherwise). Same image either way.
    #[arg(long, value_enum, default_value_t = Kernel::Auto)]
    pub kernel: Kernel,
    /// Vertex merging's initial radius in scene units (vcm, ppm) [default: 0.003 × the radius
    /// of the scene's bounding sphere].
    #[arg(long)]
    pub radius: Option<f32>,
    /// The merge radius of iteration i is r₀ · i^((α − 1)/2) (vcm, ppm).
    #[arg(long, default_value_t = 0.75)]
    pub radius_alpha: f32,
    /// Rows per layer of the scene's data textures, a power of two [default: the device's largest
    /// 2D texture]. Tables larger than a layer are split across layers; small values split small
    /// scenes too (what the tests use to check the split).
    #[arg(long)]
    pub data_layer_rows: Option<u32>,
}

impl SettingsArgs {
    pub fn settings(&self) -> Result<RenderSettings> {
        let (width, height) = (self.width.unwrap_or(512), self.height.unwrap_or(512));
        if width == 0 || height == 0 || width > 16384 || height > 16384 {
            bail!("--width and --height must be between 1 and 16384 (got {width}×{height})");
        }
        if self.max_depth > 1024 {
            bail!("--max-depth {} is over the limit of 1024", self.max_depth);
        }
        if self.batch == Some(0) {
            bail!("--batch must be at least 1");
        }
        if let Some(r) = self.radius {
            if !(r.is_finite() && r >= 0.0) {
                bail!("--radius {r}: the merge radius must be a finite length ≥ 0 (0 turns merging off)");
            }
        }
        if !(self.radius_alpha > 0.0 && self.radius_alpha <= 1.0) {
            bail!("--radius-alpha {}: α must be in (0, 1] (1 keeps the radius fixed: biased, not consistent)", self.radius_alpha);
        }
        let settings = RenderSettings {
            width,
            height,
            integrator: self.integrator,
            max_depth: self.max_depth,
            rr_depth: if self.no_rr { u32::MAX } else { self.rr_depth },
            seed: self.seed,
            camera: self.camera.clone(),
            batch_size: self.batch,
            mis: self.mis,
            connections: self.connections,
            connection_density: self.connection_density,
            kernel: self.kernel,
            general_pipelines: false,
            strategy_depth: None,
            count_traversal: false,
            // Nothing the command line writes reads the squared sums (shares merge by their means).
            variance: false,
            sample_offset: 0,
            aovs: false,
            radius: self.radius,
            radius_alpha: self.radius_alpha,
            data_layer_rows: self.data_layer_rows,
        };
        if let Some(e) = settings.connection_density_error() {
            bail!("--connection-density: {e}");
        }
        Ok(settings)
    }
}

#[derive(Args)]
struct RenderArgs {
    scene: PathBuf,
    /// Output image (.exr or .png).
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    settings: SettingsArgs,
    /// Samples per pixel (default 64).
    #[arg(long, conflicts_with = "time")]
    spp: Option<u32>,
    /// Render until this many seconds are spent, then report the spp reached.
    #[arg(long)]
    time: Option<f64>,
    /// PNG exposure in stops (PNG = clamp(2^exposure × value), sRGB-encoded).
    #[arg(long, default_value_t = 0.0)]
    exposure: f32,
    /// Also write every (s, t) strategy's image, MIS-weighted and unweighted, into DIR (lt,
    /// bdpt), or, for a path ending in .exr, as the layers of one multi-layer EXR.
    #[arg(long, value_name = "DIR|FILE.exr")]
    strategies: Option<PathBuf>,
    /// Path depth (s + t − 2) up to which --strategies writes images.
    #[arg(long, default_value_t = 3)]
    strategies_depth: u32,
    /// Index of the first sample: renders samples K .. K + spp of the sequence (a share of a
    /// bigger render, for `duality merge`).
    #[arg(long, default_value_t = 0, value_name = "K")]
    sample_offset: u32,
    /// First-hit buffers to write as layers of the EXR (albedo.RGB, normal.XYZ, depth.Z), for
    /// denoisers (Open Image Denoise) and inspection (tev).
    #[arg(long, value_enum, value_delimiter = ',')]
    aov: Vec<Aov>,
    /// Stream the image to a running tev while rendering (tev's TCP protocol, as pbrt-v4's
    /// --display-server); default address 127.0.0.1:14158.
    #[arg(long, value_name = "HOST:PORT", num_args = 0..=1, default_missing_value = "127.0.0.1:14158")]
    tev: Option<String>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, clap::ValueEnum)]
enum Aov {
    Albedo,
    Normal,
    Depth,
}

#[derive(Args)]
struct BenchArgs {
    scene: PathBuf,
    #[command(flatten)]
    settings: SettingsArgs,
    /// Samples per pixel to time (after one warm-up sample).
    #[arg(long, default_value_t = 16)]
    spp: u32,
    /// Integrators to measure, in turn [default: --integrator's when given, else pt,lt,bdpt].
    #[arg(long, value_enum, value_delimiter = ',', conflicts_with = "integrator")]
    integrators: Option<Vec<Integrator>>,
}

pub fn run() -> Result<()> {
    let matches = Cli::command().get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    // `bench` and `converge` with `--integrator X` run X alone (`integrator_list`).
    let integrator_given = matches
        .subcommand()
        .filter(|(name, _)| matches!(*name, "bench" | "converge"))
        .is_some_and(|(_, m)| m.value_source("integrator") == Some(clap::parser::ValueSource::CommandLine));
    if cli.shader_checks {
        crate::gpu::context::force_shader_checks();
    }
    match cli.command {
        Command::Render(a) => render(a),
        Command::Info { scene } => info(&scene),
        Command::Bench(a) => bench(a, integrator_given),
        Command::Reference(a) => accuracy::reference(a),
        Command::Merge(a) => shares::merge(a),
        Command::Converge(a) => accuracy::converge_cmd(a, integrator_given),
        Command::View(a) => crate::viewer::run(a),
    }
}

pub fn load_scene(path: &Path) -> Result<Scene> {
    let scene = load_gltf(path)?;
    for w in &scene.warnings {
        eprintln!("warning: {}: {w}", path.display());
    }
    Ok(scene)
}

/// Progress on stderr: a bar on a terminal, plain lines every few seconds otherwise.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    last_line: Instant,
    start: Instant,
    pixels: u64,
}

impl Progress {
    fn new(total: u64, unit: &str, pixels: u64) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total);
            b.set_style(
                indicatif::ProgressStyle::with_template(&format!("{{bar:40}} {{pos}}/{{len}} {unit} {{elapsed}} {{msg}}"))
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        });
        Progress { bar, last_line: Instant::now(), start: Instant::now(), pixels }
    }
    fn update(&mut self, pos: u64, spp: u32) {
        let rate = self.pixels as f64 * spp as f64 / self.start.elapsed().as_secs_f64().max(1e-9);
        match &self.bar {
            Some(b) => {
                b.set_position(pos);
                b.set_message(format!("{} samples/s", si(rate)));
            }
            None if self.last_line.elapsed() >= Duration::from_secs(2) => {
                eprintln!("progress: {spp} spp, {:.1} s, {} samples/s", self.start.elapsed().as_secs_f64(), si(rate));
                self.last_line = Instant::now();
            }
            None => {}
        }
    }
    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

pub fn si(x: f64) -> String {
    let (v, p) = if x >= 1e9 { (x / 1e9, "G") } else if x >= 1e6 { (x / 1e6, "M") } else if x >= 1e3 { (x / 1e3, "k") } else { (x, "") };
    format!("{v:.2} {p}")
}

fn render(a: RenderArgs) -> Result<()> {
    let format = ImageFormat::from_path(&a.output)?;
    if let Some(t) = a.time {
        if !(t > 0.0 && t.is_finite()) {
            bail!("--time must be a positive number of seconds (got {t})");
        }
    }
    if a.spp == Some(0) {
        bail!("--spp must be at least 1");
    }
    let mut settings = a.settings.settings()?;
    settings.sample_offset = a.sample_offset;
    let mut aovs = a.aov.clone();
    aovs.sort();
    aovs.dedup();
    settings.aovs = !aovs.is_empty();
    if settings.aovs && format != ImageFormat::Exr {
        bail!("--aov needs an .exr output (the buffers are layers of one multi-layer EXR)");
    }
    if a.time.is_some() && a.sample_offset > 0 {
        bail!("--sample-offset needs --spp: a share must know which samples it holds before it starts");
    }
    if let Some(dir) = &a.strategies {
        if settings.integrator == Integrator::Pt {
            bail!("--strategies needs --integrator lt, bdpt, vcm or ppm (path tracing has one strategy per depth)");
        }
        let one_file = dir.extension().is_some_and(|e| e.eq_ignore_ascii_case("exr"));
        if !one_file && !dir.is_dir() {
            std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("{}: cannot create directory: {e}", dir.display()))?;
        }
        if a.strategies_depth > 8 {
            bail!("--strategies-depth {} is over the limit of 8", a.strategies_depth);
        }
        settings.strategy_depth = Some(a.strategies_depth);
    }
    let scene = load_scene(&a.scene)?;
    let gpu = Gpu::new()?;
    let mut r = Renderer::new(&gpu, &scene, settings.clone())?;
    let pixels = settings.width as u64 * settings.height as u64;
    let mut tev = match &a.tev {
        Some(addr) => {
            let name = a.output.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "duality".into());
            match crate::film::tev::Tev::connect(addr, &name, settings.width, settings.height) {
                Ok(t) => Some(t),
                Err(e) => {
                    eprintln!("warning: {e:#}; rendering without it");
                    None
                }
            }
        }
        None => None,
    };
    // The current mean to tev (between chunks; a lost connection ends the stream, not the render).
    let mut show = |r: &Renderer| -> Result<()> {
        if let Some(t) = &mut tev {
            let film = r.film()?;
            if let Err(e) = t.update(&film.mean()) {
                eprintln!("warning: {e:#}; no more updates to tev");
                tev = None;
            }
        }
        Ok(())
    };
    let start = Instant::now();
    // Chunks sized to about a quarter second, so progress and --time stay responsive.
    let mut chunk = 1u32;
    match a.time {
        Some(budget) => {
            let mut p = Progress::new(budget.ceil() as u64, "s", pixels);
            while start.elapsed().as_secs_f64() < budget {
                let t0 = Instant::now();
                r.render_samples(chunk);
                r.wait()?;
                chunk = next_chunk(chunk, t0.elapsed(), u32::MAX);
                p.update(start.elapsed().as_secs() as u64, r.samples);
                show(&r)?;
            }
            p.finish();
        }
        None => {
            let spp = a.spp.unwrap_or(64);
            let mut p = Progress::new(spp as u64, "spp", pixels);
            while r.samples < spp {
                let t0 = Instant::now();
                let n = chunk.min(spp - r.samples);
                r.render_samples(n);
                r.wait()?;
                chunk = next_chunk(n, t0.elapsed(), spp);
                p.update(r.samples as u64, r.samples);
                show(&r)?;
            }
            p.finish();
        }
    }
    let secs = start.elapsed().as_secs_f64();
    let film = r.film()?;
    let stats = r.stats()?;
    if stats.overflows > 0 {
        bail!("{} splat sums or connection queues overflowed: the image would be wrong, so none was written", stats.overflows);
    }
    if settings.sample_offset as u64 + film.spp as u64 > u32::MAX as u64 {
        bail!("--sample-offset {} + {} spp runs past the sample index range", settings.sample_offset, film.spp);
    }
    // One header for every EXR this render writes (hashing the scene reads its files).
    let wants_meta = format == ImageFormat::Exr || a.strategies.is_some();
    let meta = if wants_meta { shares::render_meta(&a.scene, &settings, film.spp, secs, &gpu.describe())? } else { Default::default() };
    match format {
        ImageFormat::Exr => {
            let mut channels = rgb_channels("", &film.mean(), ["R", "G", "B"]);
            if let Some([albedo, normal, depth]) = r.aov_images()? {
                for aov in &aovs {
                    channels.extend(match aov {
                        Aov::Albedo => rgb_channels("albedo", &albedo, ["R", "G", "B"]),
                        Aov::Normal => rgb_channels("normal", &normal, ["X", "Y", "Z"]),
                        Aov::Depth => vec![crate::film::exr_io::Channel { name: "depth.Z".into(), data: depth.iter().map(|d| d.x).collect() }],
                    });
                }
            }
            crate::film::exr_io::write_exr(&a.output, film.width, film.height, channels, &meta)?;
        }
        ImageFormat::Png => write_image(&a.output, film.width, film.height, &film.mean(), a.exposure)?,
    }
    if let Some(dir) = &a.strategies {
        let images = r.strategy_images()?;
        if dir.extension().is_some_and(|e| e.eq_ignore_ascii_case("exr")) {
            // One file: the combined image, then a layer per strategy and weighting.
            let mut channels = rgb_channels("", &film.mean(), ["R", "G", "B"]);
            for (st, weighted, unweighted) in &images {
                channels.extend(rgb_channels(&format!("{}_weighted", st.name()), &weighted.mean(), ["R", "G", "B"]));
                channels.extend(rgb_channels(&format!("{}_unweighted", st.name()), &unweighted.mean(), ["R", "G", "B"]));
            }
            crate::film::exr_io::write_exr(dir, film.width, film.height, channels, &meta)?;
        } else {
            for (st, weighted, unweighted) in images {
                for (kind, f) in [("weighted", weighted), ("unweighted", unweighted)] {
                    let mut m = meta.clone();
                    m.insert("strategy".into(), format!("{}s={} t={} {kind}", if st.merge { "merge " } else { "" }, st.s, st.t));
                    let channels = rgb_channels("", &f.mean(), ["R", "G", "B"]);
                    crate::film::exr_io::write_exr(&dir.join(format!("{}_{kind}.exr", st.name())), film.width, film.height, channels, &m)?;
                }
            }
        }
        eprintln!("strategy images (s + t − 2 ≤ {}) written to {}", a.strategies_depth, dir.display());
    }
    eprintln!(
        "rendered {} ({}×{}, {} spp, {}) in {:.2} s: {} samples/s, {} rays/s on {}",
        a.output.display(),
        film.width,
        film.height,
        film.spp,
        settings.integrator,
        secs,
        si(pixels as f64 * film.spp as f64 / secs),
        si((stats.rays + stats.shadow_rays) as f64 / secs),
        gpu.info.name
    );
    eprintln!("largest pixel sample {:.4e} = {:.1}× the image mean (fireflies)", stats.max_sample, film.firefly_ratio(stats.max_sample));
    if stats.nonfinite_samples > 0 {
        eprintln!("warning: {} non-finite samples were dropped", stats.nonfinite_samples);
    }
    Ok(())
}

fn next_chunk(n: u32, took: Duration, cap: u32) -> u32 {
    let per = took.as_secs_f64() / n.max(1) as f64;
    let want = if per > 0.0 { (0.25 / per) as u32 } else { n * 2 };
    want.clamp(1, (n * 2).max(1)).min(cap).max(1)
}

fn info(path: &Path) -> Result<()> {
    let scene = load_scene(path)?;
    let f = scene.features();
    let bvh = crate::bvh::build_owned(crate::bvh::Triangles::new(scene.triangles.iter().map(|t| t.p)));
    println!("scene       {}", path.display());
    println!("triangles   {}", scene.triangles.len());
    println!("materials   {}", scene.materials.len());
    println!(
        "lights      {} ({} emissive triangles, {} point)",
        scene.emissive_triangle_count() + scene.point_lights.len(),
        scene.emissive_triangle_count(),
        scene.point_lights.len()
    );
    println!("cameras     {}", scene.cameras.len().max(1));
    let (lo, hi) = scene.bounds();
    println!("bounds      {lo:.3} .. {hi:.3}");
    println!("features    {f}");
    println!(
        "bvh         {} binary nodes, depth {}, SAH cost {:.2}; built in {:.1} ms: {:.2} M triangles/s",
        bvh.binary_nodes,
        bvh.depth(),
        bvh.sah_cost(),
        bvh.build_seconds * 1e3,
        bvh.order.len() as f64 / bvh.build_seconds.max(1e-9) / 1e6
    );
    let wide = bvh.wide();
    println!(
        "gpu bvh     4-wide: {} nodes ({} KiB), depth {}, traversal stack {} of {}, {}",
        wide.nodes.len(),
        wide.nodes.len() * std::mem::size_of::<crate::bvh::wide::Bvh4Node>() / 1024,
        wide.depth,
        wide.stack_need,
        crate::bvh::wide::STACK_SIZE,
        crate::bvh::wide::traversal_kind(wide.depth),
    );
    match Gpu::new() {
        Ok(g) => {
            println!("adapter     {}", g.describe());
            if let Ok(dl) = crate::render::DataLayout::new(&g, None) {
                println!(
                    "data tables {} texels a row, {} rows a layer, up to {} layers: {} MiB a table",
                    crate::render::DATA_ROW,
                    1u32 << dl.layer_shift,
                    dl.max_layers,
                    dl.capacity() >> 20
                );
            }
        }
        Err(e) => println!("adapter     none: {e:#}"),
    }
    Ok(())
}

/// The integrators a command runs in turn: `--integrators`, else `--integrator` when given, else
/// all three.
pub(crate) fn integrator_list(list: Option<Vec<Integrator>>, integrator: Integrator, given: bool) -> Vec<Integrator> {
    match list {
        Some(list) => list,
        None if given => vec![integrator],
        None => vec![Integrator::Pt, Integrator::Lt, Integrator::Bdpt],
    }
}

fn bench(a: BenchArgs, integrator_given: bool) -> Result<()> {
    if a.spp == 0 {
        bail!("--spp must be at least 1");
    }
    let base = a.settings.settings()?;
    let scene = load_scene(&a.scene)?;
    let gpu = Gpu::new()?;
    println!("adapter        {}", gpu.describe());
    println!("host           {}", host::describe());
    println!("scene          {} ({} triangles)", a.scene.display(), scene.triangles.len());
    for integrator in integrator_list(a.integrators, base.integrator, integrator_given) {
        let settings = RenderSettings { integrator, ..base.clone() };
        let mut r = Renderer::new(&gpu, &scene, settings.clone())?;
        let pixels = settings.width as f64 * settings.height as f64;
        r.render_samples(1);
        r.wait()?;
        // Throughput without timestamps.
        let before = r.stats()?;
        let t0 = Instant::now();
        r.render_samples(a.spp);
        r.wait()?;
        let wall = t0.elapsed().as_secs_f64();
        let after = r.stats()?;
        let rays = (after.rays + after.shadow_rays - before.rays - before.shadow_rays) as f64;
        println!();
        println!("integrator     {integrator}");
        println!(
            "settings       {}×{}, {} spp, max depth {}, batch {} paths, {}",
            settings.width,
            settings.height,
            a.spp,
            settings.max_depth,
            r.batch_size,
            r.kernel_name()
        );
        println!("wall time      {wall:.3} s");
        println!("paths/s        {} (one camera and/or light path per pixel sample)", si(pixels * a.spp as f64 / wall));
        println!("rays/s         {} ({} rays, {} of them shadow/connection rays)", si(rays / wall), rays, after.shadow_rays - before.shadow_rays);
        // Node visits and triangle tests per ray: one sample with a counting build of the stages.
        let mut counting = Renderer::new(&gpu, &scene, RenderSettings { count_traversal: true, ..settings.clone() })?;
        counting.render_samples(1);
        counting.wait()?;
        let c = counting.stats()?;
        if c.traversals > 0 {
            println!(
                "traversal      {:.2} node visits, {:.2} triangle tests per ray ({} rays counted; 4-wide BVH, {} nodes, depth {}, {})",
                c.node_visits as f64 / c.traversals as f64,
                c.tri_tests as f64 / c.traversals as f64,
                c.traversals,
                counting.scene.wide_nodes,
                counting.scene.wide_depth,
                crate::bvh::wide::traversal_kind(counting.scene.wide_depth)
            );
        }
        drop(counting);
        // Per-stage GPU time, one sample at a time so the query set never fills.
        if gpu.timestamps {
            r.enable_profiling(&gpu)?;
            let mut times = StageTimes::default();
            for _ in 0..a.spp {
                r.render_samples(1);
                r.wait()?;
                times.add(&r.stage_times()?);
            }
            println!("GPU time per stage (timestamp queries, {} spp):", a.spp);
            let total = times.total();
            for (name, t) in &times.0 {
                println!("  {name:<16} {:>9.3} ms/spp  {:>5.1} %", t * 1e3 / a.spp as f64, 100.0 * t / total.max(1e-12));
            }
            println!("  {:<16} {:>9.3} ms/spp", "total", total * 1e3 / a.spp as f64);
        } else {
            println!("GPU time per stage: unavailable (adapter has no timestamp queries)");
        }
    }
    Ok(())
}
