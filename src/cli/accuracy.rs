//! `duality reference` and `duality converge`: what accuracy costs in time.

use super::{load_scene, SettingsArgs};
use crate::converge::{converge, time_to_reach, Budget, Series};
use crate::film::{read_exr, write_atomic};
use crate::plot;
use crate::gpu::Gpu;
use crate::metrics;
use crate::render::{Connections, Integrator, MisHeuristic, RenderSettings, Renderer};
use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct ReferenceArgs {
    scene: PathBuf,
    /// Output EXR; REF.json beside it records the settings and the noise estimate.
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    settings: SettingsArgs,
    /// Samples per pixel in all (two independent halves of spp/2 each; default 1024).
    #[arg(long, conflicts_with = "time")]
    spp: Option<u32>,
    /// Render for this many seconds instead.
    #[arg(long)]
    time: Option<f64>,
}

pub fn reference(a: ReferenceArgs) -> Result<()> {
    if !a.output.extension().is_some_and(|e| e.eq_ignore_ascii_case("exr")) {
        bail!("{}: a reference must be an .exr file (linear float)", a.output.display());
    }
    let settings = a.settings.settings()?;
    let scene = load_scene(&a.scene)?;
    let gpu = Gpu::new()?;
    let mut halves = [
        Renderer::new(&gpu, &scene, settings.clone())?,
        Renderer::new(&gpu, &scene, RenderSettings { seed: settings.seed.wrapping_add(1), ..settings.clone() })?,
    ];
    let start = Instant::now();
    let target = a.spp.unwrap_or(1024).max(2);
    loop {
        for h in halves.iter_mut() {
            h.render_samples(1);
        }
        for h in &halves {
            h.wait()?;
        }
        let done = 2 * halves[1].samples;
        let elapsed = start.elapsed().as_secs_f64();
        if a.time.map_or(done >= target, |t| elapsed >= t) {
            break;
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    let (fa, fb) = (halves[0].film()?, halves[1].film()?);
    for h in &halves {
        if h.stats()?.overflows > 0 {
            bail!("splat overflow while rendering the reference");
        }
    }
    let (ma, mb) = (fa.mean(), fb.mean());
    let image: Vec<_> = ma.iter().zip(&mb).map(|(x, y)| 0.5 * (*x + *y)).collect();
    let noise = metrics::two_half_rel_mse(&ma, &mb);
    // Two independent halves (seeds s and s + 1), so no single sample range: `merge` refuses it.
    let mut meta = super::shares::render_meta(&a.scene, &settings, fa.spp + fb.spp, seconds, &gpu.describe())?;
    meta.insert("kind".into(), "reference".into());
    meta.insert("samples".into(), format!("two halves of {} with seeds {} and {}", fa.spp, settings.seed, settings.seed.wrapping_add(1)));
    meta.insert("rel_mse_estimate".into(), format!("{noise:.6e}"));
    crate::film::exr_io::write_exr(&a.output, settings.width, settings.height, crate::film::exr_io::rgb_channels("", &image, ["R", "G", "B"]), &meta)?;
    let sidecar = serde_json::json!({
        "scene": a.scene.display().to_string(),
        "integrator": settings.integrator.to_string(),
        "width": settings.width,
        "height": settings.height,
        "spp": fa.spp + fb.spp,
        "seconds": seconds,
        "max_depth": settings.max_depth,
        "seed": settings.seed,
        "adapter": gpu.describe(),
        "rel_mse_estimate": noise,
        "rel_mse_epsilon": metrics::REL_MSE_EPSILON,
    });
    let json_path = a.output.with_extension("json");
    write_atomic(&json_path, serde_json::to_string_pretty(&sidecar)?.as_bytes())?;
    eprintln!(
        "reference {} ({} spp, {:.1} s): its own relMSE ≈ {noise:.3e} (two halves); settings in {}",
        a.output.display(),
        fa.spp + fb.spp,
        seconds,
        json_path.display()
    );
    Ok(())
}

#[derive(Args)]
pub struct ConvergeArgs {
    scene: PathBuf,
    /// Reference EXR (from `duality reference`); without it, the two-half-buffer estimate.
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Integrators, one series each [default: --integrator's when given, else pt,lt,bdpt].
    #[arg(long, value_enum, value_delimiter = ',', conflicts_with = "integrator")]
    integrators: Option<Vec<Integrator>>,
    /// Time budget per series (GPU render time; error evaluation is not counted).
    #[arg(long, default_value_t = 10.0)]
    seconds: f64,
    /// Upper bound on samples per pixel per series.
    #[arg(long, default_value_t = 1 << 16)]
    max_spp: u32,
    /// Output directory for convergence.csv, convergence.png and equal_time.png.
    #[arg(long, default_value = "converge")]
    out: PathBuf,
    /// Sweep one knob with the first integrator: max-depth, rr-depth, mis, batch, resolution
    /// (scale, reference-free only), pipelines (specialised,general), connections (paired,cache),
    /// connection-density (through the cache). E.g. max-depth=1,2,4,8,inf
    #[arg(long)]
    sweep: Option<String>,
    /// Exposure (stops) of the side-by-side PNG.
    #[arg(long, default_value_t = 0.0)]
    exposure: f32,
    #[command(flatten)]
    settings: SettingsArgs,
}

/// (label, settings) for each series to run.
fn series_settings(a: &ConvergeArgs, integrators: &[Integrator], base: &RenderSettings) -> Result<Vec<(String, RenderSettings)>> {
    let Some(sweep) = &a.sweep else {
        return Ok(integrators.iter().map(|&i| (i.to_string(), RenderSettings { integrator: i, ..base.clone() })).collect());
    };
    let (knob, values) = sweep.split_once('=').with_context(|| format!("--sweep '{sweep}': expected KNOB=v1,v2,..."))?;
    let integrator = integrators[0];
    let mut out = Vec::new();
    for v in values.split(',').map(str::trim) {
        let mut s = RenderSettings { integrator, ..base.clone() };
        let num = |v: &str| -> Result<u32> {
            if v == "inf" {
                Ok(u32::MAX)
            } else {
                v.parse().with_context(|| format!("--sweep {knob}: '{v}' is not a number or inf"))
            }
        };
        match knob {
            "max-depth" => s.max_depth = num(v)?.min(1024),
            "rr-depth" => s.rr_depth = num(v)?,
            "mis" => {
                s.mis = match v {
                    "balance" => MisHeuristic::Balance,
                    "power" => MisHeuristic::Power,
                    _ => bail!("--sweep mis: '{v}' is not balance or power"),
                }
            }
            "batch" => s.batch_size = Some(num(v)?.max(1)),
            "resolution" => {
                let f: f64 = v.parse().with_context(|| format!("--sweep resolution: '{v}' is not a scale"))?;
                if a.reference.is_some() {
                    bail!("--sweep resolution changes the image size: use it without --reference");
                }
                s.width = ((base.width as f64 * f).round() as u32).max(1);
                s.height = ((base.height as f64 * f).round() as u32).max(1);
            }
            "pipelines" => {
                s.general_pipelines = match v {
                    "specialised" | "specialized" => false,
                    "general" => true,
                    _ => bail!("--sweep pipelines: '{v}' is not specialised or general"),
                }
            }
            "connections" => {
                s.connections = Some(match v {
                    "paired" => Connections::Paired,
                    "cache" => Connections::Cache,
                    _ => bail!("--sweep connections: '{v}' is not paired or cache"),
                })
            }
            "connection-density" => {
                s.connections = Some(Connections::Cache);
                s.connection_density = Some(v.parse().with_context(|| format!("--sweep connection-density: '{v}' is not a number"))?);
                if let Some(e) = s.connection_density_error() {
                    bail!("--sweep {e}");
                }
            }
            _ => bail!("--sweep: unknown knob '{knob}' (max-depth, rr-depth, mis, batch, resolution, pipelines, connections, connection-density)"),
        }
        out.push((format!("{integrator} {knob}={v}"), s));
    }
    Ok(out)
}

pub fn converge_cmd(a: ConvergeArgs, integrator_given: bool) -> Result<()> {
    if !(a.seconds > 0.0 && a.seconds.is_finite()) {
        bail!("--seconds must be a positive number");
    }
    let integrators = super::integrator_list(a.integrators.clone(), a.settings.integrator, integrator_given);
    if integrators.is_empty() {
        bail!("--integrators: name at least one of pt, lt, bdpt");
    }
    let mut base = a.settings.settings()?;
    let reference = match &a.reference {
        Some(p) => {
            let (w, h, px) = read_exr(p)?;
            // Without --width/--height the series render at the reference's resolution.
            if a.settings.width.is_none() && a.settings.height.is_none() {
                (base.width, base.height) = (w, h);
            }
            if (w, h) != (base.width, base.height) {
                bail!("{}: the reference is {w}×{h}; render at --width {w} --height {h}", p.display());
            }
            Some(px)
        }
        None => None,
    };
    let scene = load_scene(&a.scene)?;
    let gpu = Gpu::new()?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("{}: cannot create directory", a.out.display()))?;
    let budget = Budget { seconds: a.seconds, max_spp: a.max_spp };
    let mut all: Vec<(Series, RenderSettings)> = Vec::new();
    for (label, s) in series_settings(&a, &integrators, &base)? {
        eprintln!("converge: {label} for {:.1} s", a.seconds);
        let series = converge(&gpu, &scene, &s, reference.as_deref(), &budget, &label)?;
        all.push((series, s));
    }
    // CSV.
    let mut csv = String::from("series,seconds,spp,rel_mse,rmse,mae,mean_ratio_r,mean_ratio_g,mean_ratio_b\n");
    for (s, _) in &all {
        for c in &s.checkpoints {
            let e = &c.errors;
            csv += &format!(
                "{},{:.6},{},{:.6e},{:.6e},{:.6e},{:.6},{:.6},{:.6}\n",
                s.label, c.seconds, c.spp, e.rel_mse, e.rmse, e.mae, e.mean_ratio[0], e.mean_ratio[1], e.mean_ratio[2]
            );
        }
    }
    write_atomic(&a.out.join("convergence.csv"), csv.as_bytes())?;
    // Plot.
    let what = if reference.is_some() { "relMSE vs reference" } else { "relMSE (two-half estimate)" };
    let series: Vec<plot::Series> = all
        .iter()
        .map(|(s, _)| plot::Series { label: &s.label, points: s.checkpoints.iter().map(|c| (c.seconds, c.errors.rel_mse)).collect() })
        .collect();
    let scene_name = a.scene.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
    plot::log_log_plot(&a.out.join("convergence.png"), &format!("{scene_name}: {what}"), "time (s)", "relMSE", &series)?;
    // Equal-time images, side by side (a resolution sweep has different sizes: skipped).
    if all.iter().all(|(_, s)| (s.width, s.height) == (base.width, base.height)) {
        let mut imgs: Vec<(String, &[glam::Vec3])> = all.iter().map(|(s, _)| (s.label.clone(), s.image.as_slice())).collect();
        if let Some(r) = &reference {
            imgs.push(("reference".into(), r.as_slice()));
        }
        plot::side_by_side(&a.out.join("equal_time.png"), base.width, base.height, &imgs, a.exposure)?;
    }
    // Table.
    println!("{:<28} {:>10} {:>10} {:>10} {:>8} {:>14}", "series", "t(1e-1)", "t(1e-2)", "t(1e-3)", "spp", format!("relMSE@{:.3}s", a.seconds));
    for (s, _) in &all {
        let t = |th: f64| time_to_reach(s, th).map(|t| format!("{t:.3}s")).unwrap_or_else(|| "-".into());
        let last = s.checkpoints.last();
        println!(
            "{:<28} {:>10} {:>10} {:>10} {:>8} {:>14}",
            s.label,
            t(1e-1),
            t(1e-2),
            t(1e-3),
            last.map(|c| c.spp).unwrap_or(0),
            format!("{:.3e}", crate::converge::error_at(s, a.seconds))
        );
    }
    eprintln!("converge: wrote {}/convergence.csv, convergence.png, equal_time.png", a.out.display());
    Ok(())
}
