//! Shares of a render and their merge: four processes render samples 0..4, 4..8, 8..12, 12..16
//! (`--sample-offset`), `duality merge` combines them, and the result equals one 16-spp render
//! to float rounding, for PT and BDPT; every EXR carries its metadata; merge refuses shares of
//! different renders and overlapping samples.

use duality::film::exr_io::read_exr_file;
use std::path::{Path, PathBuf};
use std::process::{Child, Command};

const SCENE: &str = "scenes/cornell-box/cornell-box.gltf";

fn duality() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_duality"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn render(out: &Path, extra: &[&str]) -> Child {
    let depth = if extra.contains(&"--max-depth") { &[][..] } else { &["--max-depth", "6"][..] };
    duality()
        .args(["render", SCENE, "-o", out.to_str().unwrap(), "--width", "24", "--height", "16"])
        .args(depth)
        .args(extra)
        .spawn()
        .unwrap()
}

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("duality-shares-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn merge(out: &Path, inputs: &[PathBuf]) -> std::process::Output {
    duality().arg("merge").arg(out).args(inputs).output().unwrap()
}

#[test]
fn four_shares_merge_into_one_render() {
    for integrator in ["pt", "bdpt"] {
        let d = dir(integrator);
        // Four processes at once, as four array-job tasks would run.
        let shares: Vec<PathBuf> = (0..4).map(|k| d.join(format!("share{k}.exr"))).collect();
        let mut children: Vec<Child> = shares
            .iter()
            .enumerate()
            .map(|(k, p)| render(p, &["--integrator", integrator, "--spp", "4", "--sample-offset", &(4 * k).to_string()]))
            .collect();
        let full = d.join("full.exr");
        children.push(render(&full, &["--integrator", integrator, "--spp", "16"]));
        for c in &mut children {
            assert!(c.wait().unwrap().success(), "{integrator}: a render failed");
        }
        let merged = d.join("merged.exr");
        let r = merge(&merged, &shares);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let (m, f) = (read_exr_file(&merged).unwrap(), read_exr_file(&full).unwrap());
        let (mp, fp) = (m.rgb(&merged).unwrap(), f.rgb(&full).unwrap());
        let peak = fp.iter().map(|p| p.max_element()).fold(0.0f32, f32::max);
        assert!(peak > 0.0);
        for (i, (a, b)) in mp.iter().zip(&fp).enumerate() {
            // The GPU sums 16 samples in f32; merge sums 4 means of 4 in f64.
            assert!((*a - *b).abs().max_element() <= 1e-5 * peak, "{integrator}: pixel {i}: merged {a} vs one render {b}");
        }
        assert_eq!(m.meta["spp"], "16");
        assert_eq!(m.meta["samples"], "0..16");
        assert!(m.meta["two_half_rel_mse"].parse::<f64>().unwrap() > 0.0);
        for key in ["spp", "samples", "seed", "integrator", "settings", "scene_hash", "adapter", "version", "render_seconds"] {
            assert!(f.meta.contains_key(key), "{integrator}: the EXR header lacks duality:{key}");
        }
        assert_eq!(read_exr_file(&shares[2]).unwrap().meta["samples"], "8..12");
    }
}

#[test]
fn merge_refuses_what_does_not_belong_together() {
    let d = dir("refuse");
    let a = d.join("a.exr");
    let b = d.join("b.exr");
    let deeper = d.join("deeper.exr");
    let other = d.join("other.exr");
    for mut c in [
        render(&a, &["--spp", "2"]),
        render(&b, &["--spp", "2", "--sample-offset", "1"]),
        render(&deeper, &["--spp", "2", "--sample-offset", "2", "--max-depth", "7"]),
        duality().args(["render", "scenes/point-box/point-box.gltf", "-o", other.to_str().unwrap(), "--width", "24", "--height", "16", "--max-depth", "6", "--spp", "2", "--sample-offset", "4"]).spawn().unwrap(),
    ] {
        assert!(c.wait().unwrap().success());
    }
    let out = d.join("m.exr");
    for (inputs, needle) in [(vec![a.clone(), b.clone()], "overlap"), (vec![a.clone(), deeper.clone()], "settings"), (vec![a.clone(), other.clone()], "scene_hash")] {
        let r = merge(&out, &inputs);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{needle}: {stderr}");
        assert!(stderr.contains(needle), "'{stderr}' does not say {needle}");
        assert!(!out.exists(), "a refused merge wrote {}", out.display());
    }
}

/// Every EXR carries its metadata: a reference (two halves, so no single sample range: merge
/// refuses it) and per-strategy files as well as renders.
#[test]
fn references_and_strategy_files_carry_metadata() {
    let d = dir("meta");
    let reference = d.join("ref.exr");
    let r = duality().args(["reference", SCENE, "-o", reference.to_str().unwrap(), "--width", "12", "--height", "8", "--spp", "4"]).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let strategies = d.join("strategies");
    let out = d.join("img.exr");
    let r = duality()
        .args(["render", SCENE, "-o", out.to_str().unwrap(), "--width", "12", "--height", "8", "--spp", "2", "--integrator", "bdpt"])
        .args(["--max-depth", "2", "--strategies", strategies.to_str().unwrap(), "--strategies-depth", "1"])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    for (path, kind) in [(reference.clone(), "kind"), (strategies.join("s1_t2_weighted.exr"), "strategy")] {
        let f = read_exr_file(&path).unwrap();
        for key in ["spp", "samples", "seed", "integrator", "settings", "scene_hash", "adapter", "version", "render_seconds", kind] {
            assert!(f.meta.contains_key(key), "{}: no duality:{key}", path.display());
        }
    }
    let r = merge(&d.join("m.exr"), &[reference, out]);
    assert_eq!(r.status.code(), Some(1), "a reference is not a share");
}
