//! Renders in shares and their exact merge: every EXR carries its settings, sample range, scene
//! hash, adapter, version and render time in its header (`duality:` attributes), and `merge`
//! combines shares of one render into the spp-weighted mean, refusing what does not belong
//! together.

use crate::film::exr_io::{read_exr_file, rgb_channels, write_exr, ExrFile};
use crate::metrics::two_half_rel_mse;
use crate::render::RenderSettings;
use anyhow::{bail, Context, Result};
use clap::Args;
use glam::Vec3;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// FNV-1a (64-bit) of the scene file and of every file it references by a relative `uri`
/// (buffers, images, the environment map), in order: equal scenes, equal hash.
pub fn scene_hash(path: &Path) -> Result<String> {
    let mut h: u64 = 0xcbf29ce484222325;
    let mut eat = |bytes: &[u8]| {
        for b in bytes {
            h ^= *b as u64;
            h = h.wrapping_mul(0x100000001b3);
        }
    };
    let main = std::fs::read(path).with_context(|| format!("{}: cannot read", path.display()))?;
    eat(&main);
    if let Ok(json) = serde_json::from_slice::<serde_json::Value>(&main) {
        let mut uris = Vec::new();
        collect_uris(&json, &mut uris);
        let dir = path.parent().unwrap_or(Path::new("."));
        for u in uris {
            if !u.starts_with("data:") {
                if let Ok(b) = std::fs::read(dir.join(&u)) {
                    eat(u.as_bytes());
                    eat(&b);
                }
            }
        }
    }
    Ok(format!("{h:016x}"))
}

fn collect_uris(v: &serde_json::Value, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                match (k.as_str(), x) {
                    ("uri", serde_json::Value::String(s)) => out.push(s.clone()),
                    _ => collect_uris(x, out),
                }
            }
        }
        serde_json::Value::Array(a) => a.iter().for_each(|x| collect_uris(x, out)),
        _ => {}
    }
}

/// The settings that decide which samples a render computes: shares must agree on all of them.
pub fn settings_key(s: &RenderSettings) -> String {
    format!(
        "integrator={} mis={} connections={} max_depth={} rr_depth={} size={}x{} seed={} camera={} batch={}",
        s.integrator,
        s.mis,
        s.connections(),
        s.max_depth,
        if s.rr_depth == u32::MAX { "off".to_string() } else { s.rr_depth.to_string() },
        s.width,
        s.height,
        s.seed,
        s.camera.as_deref().unwrap_or("-"),
        s.batch_size.map(|b| b.to_string()).unwrap_or_else(|| "auto".into()),
    ) + &if s.connection_density() != 1.0 {
        format!(" connection_density={}", s.connection_density())
    } else {
        String::new()
    } + &if s.integrator.merges() {
        format!(" radius={} radius_alpha={}", s.radius.map(|r| r.to_string()).unwrap_or_else(|| "auto".into()), s.radius_alpha)
    } else {
        String::new()
    }
}

/// The header of a render's EXR.
pub fn render_meta(scene: &Path, s: &RenderSettings, spp: u32, seconds: f64, adapter: &str) -> Result<BTreeMap<String, String>> {
    let mut m = BTreeMap::new();
    m.insert("version".into(), env!("CARGO_PKG_VERSION").into());
    m.insert("scene".into(), scene.display().to_string());
    m.insert("scene_hash".into(), scene_hash(scene)?);
    m.insert("settings".into(), settings_key(s));
    m.insert("integrator".into(), s.integrator.to_string());
    m.insert("seed".into(), s.seed.to_string());
    m.insert("spp".into(), spp.to_string());
    m.insert("samples".into(), format!("{}..{}", s.sample_offset, s.sample_offset as u64 + spp as u64));
    m.insert("adapter".into(), adapter.into());
    m.insert("render_seconds".into(), format!("{seconds:.3}"));
    Ok(m)
}

#[derive(Args)]
pub struct MergeArgs {
    /// The merged image (.exr).
    output: PathBuf,
    /// Shares of one render (EXRs written by `duality render`), in any order.
    #[arg(required = true, num_args = 1..)]
    inputs: Vec<PathBuf>,
}

/// Sample ranges "a..b" (several joined by ",").
fn ranges(text: &str, path: &Path) -> Result<Vec<(u64, u64)>> {
    text.split(',')
        .map(|r| {
            let (a, b) = r.split_once("..").with_context(|| format!("{}: bad sample range '{r}'", path.display()))?;
            let (a, b): (u64, u64) = (a.parse()?, b.parse()?);
            if b <= a {
                bail!("{}: empty sample range '{r}'", path.display());
            }
            Ok((a, b))
        })
        .collect()
}

fn field<'a>(f: &'a ExrFile, key: &str, path: &Path) -> Result<&'a str> {
    f.meta.get(key).map(String::as_str).with_context(|| format!("{}: no duality:{key} in its header (not a Duality render?)", path.display()))
}

pub fn merge(a: MergeArgs) -> Result<()> {
    if a.output.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("exr")) != Some(true) {
        bail!("{}: merge writes an .exr", a.output.display());
    }
    struct Share {
        path: PathBuf,
        file: ExrFile,
        ranges: Vec<(u64, u64)>,
        spp: u64,
        rgb: Vec<Vec3>,
    }
    let mut shares = Vec::new();
    for p in &a.inputs {
        let file = read_exr_file(p)?;
        let ranges = ranges(field(&file, "samples", p)?, p)?;
        let spp: u64 = ranges.iter().map(|(a, b)| b - a).sum();
        let rgb = file.rgb(p)?;
        shares.push(Share { path: p.clone(), file, ranges, spp, rgb });
    }
    let first = &shares[0];
    for s in &shares[1..] {
        for key in ["scene_hash", "settings"] {
            let (x, y) = (field(&first.file, key, &first.path)?, field(&s.file, key, &s.path)?);
            if x != y {
                bail!("{} and {}: different {key} ({x} vs {y}): not shares of one render", first.path.display(), s.path.display());
            }
        }
        if (s.file.width, s.file.height) != (first.file.width, first.file.height) {
            bail!("{}: {}×{}, but {} is {}×{}", s.path.display(), s.file.width, s.file.height, first.path.display(), first.file.width, first.file.height);
        }
    }
    let mut all: Vec<(u64, u64, usize)> = shares.iter().enumerate().flat_map(|(i, s)| s.ranges.iter().map(move |&(a, b)| (a, b, i))).collect();
    all.sort();
    for w in all.windows(2) {
        if w[1].0 < w[0].1 {
            bail!(
                "{} and {}: sample ranges {}..{} and {}..{} overlap (the same samples twice)",
                shares[w[0].2].path.display(),
                shares[w[1].2].path.display(),
                w[0].0,
                w[0].1,
                w[1].0,
                w[1].1
            );
        }
    }
    let total: u64 = shares.iter().map(|s| s.spp).sum();
    // The spp-weighted mean, summed in f64: equal to one render of all the samples up to float
    // rounding (that render sums in f32 on the GPU).
    let weighted = |group: &[&Share]| -> Vec<Vec3> {
        let n: u64 = group.iter().map(|s| s.spp).sum();
        (0..first.rgb.len())
            .map(|i| {
                let mut acc = [0f64; 3];
                for s in group {
                    for (c, v) in acc.iter_mut().enumerate() {
                        *v += s.rgb[i][c] as f64 * s.spp as f64;
                    }
                }
                Vec3::new((acc[0] / n as f64) as f32, (acc[1] / n as f64) as f32, (acc[2] / n as f64) as f32)
            })
            .collect()
    };
    let refs: Vec<&Share> = shares.iter().collect();
    let merged = weighted(&refs);
    let mut meta = first.file.meta.clone();
    meta.insert("spp".into(), total.to_string());
    // Contiguous ranges are joined.
    let mut joined: Vec<(u64, u64)> = Vec::new();
    for &(a, b, _) in &all {
        match joined.last_mut() {
            Some(last) if last.1 == a => last.1 = b,
            _ => joined.push((a, b)),
        }
    }
    meta.insert("samples".into(), joined.iter().map(|(a, b)| format!("{a}..{b}")).collect::<Vec<_>>().join(","));
    let secs: f64 = shares.iter().filter_map(|s| s.file.meta.get("render_seconds")?.parse::<f64>().ok()).sum();
    meta.insert("render_seconds".into(), format!("{secs:.3}"));
    meta.insert("merged_from".into(), shares.len().to_string());
    let adapters: std::collections::BTreeSet<&str> = shares.iter().filter_map(|s| s.file.meta.get("adapter").map(String::as_str)).collect();
    meta.insert("adapter".into(), adapters.into_iter().collect::<Vec<_>>().join("; "));
    // Reference-free noise: even against odd shares (in sample order), as `reference` does.
    let mut order: Vec<&Share> = shares.iter().collect();
    order.sort_by_key(|s| s.ranges[0].0);
    if order.len() >= 2 {
        let even: Vec<&Share> = order.iter().step_by(2).copied().collect();
        let odd: Vec<&Share> = order.iter().skip(1).step_by(2).copied().collect();
        let noise = two_half_rel_mse(&weighted(&even), &weighted(&odd));
        meta.insert("two_half_rel_mse".into(), format!("{noise:.6e}"));
        eprintln!("merge: relMSE estimate from even against odd shares ≈ {noise:.3e}");
    }
    write_exr(&a.output, first.file.width, first.file.height, rgb_channels("", &merged, ["R", "G", "B"]), &meta)?;
    eprintln!("merged {} shares ({total} spp) into {}", shares.len(), a.output.display());
    Ok(())
}
