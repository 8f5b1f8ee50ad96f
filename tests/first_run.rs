//! A newcomer's first commands: an empty WGPU_BACKEND counts as unset, a missing
//! XDG_RUNTIME_DIR prints nothing alarming, `converge --reference` takes the reference's
//! resolution when none is given, and `bench` or `converge` with `--integrator X` runs X alone.

use std::process::Command;

fn duality() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_duality"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

const SCENE: &str = "scenes/cornell-box/cornell-box.gltf";

#[test]
fn empty_wgpu_backend_is_unset() {
    let r = duality().args(["info", SCENE]).env("WGPU_BACKEND", "").output().unwrap();
    let out = String::from_utf8_lossy(&r.stdout);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let adapter = out.lines().find(|l| l.starts_with("adapter")).expect("an adapter line");
    assert!(!adapter.contains("none"), "WGPU_BACKEND= found no adapter: {adapter}");
}

#[test]
fn no_runtime_dir_no_noise() {
    let dir = std::env::temp_dir().join(format!("duality-first-run-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("tiny.png");
    let r = duality()
        .args(["render", SCENE, "-o", out.to_str().unwrap(), "--width", "8", "--height", "8", "--spp", "1"])
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{stderr}");
    assert!(!stderr.contains("XDG_RUNTIME_DIR"), "noise on a successful run:\n{stderr}");
    assert!(!stderr.lines().any(|l| l.starts_with("error")), "an error line on a successful run:\n{stderr}");
}

#[test]
fn converge_takes_the_reference_resolution() {
    let dir = std::env::temp_dir().join(format!("duality-converge-ref-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let reference = dir.join("ref.exr");
    let r = duality().args(["reference", SCENE, "-o", reference.to_str().unwrap(), "--width", "20", "--height", "14", "--spp", "8"]).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let out = dir.join("conv");
    let r = duality()
        .args(["converge", SCENE, "--reference", reference.to_str().unwrap(), "--integrators", "pt", "--seconds", "0.5", "--max-spp", "16", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(r.status.success(), "converge without --width/--height: {}", String::from_utf8_lossy(&r.stderr));
    assert!(out.join("convergence.csv").exists());
    // An explicit, different size is still refused with a clear message.
    let r = duality()
        .args(["converge", SCENE, "--reference", reference.to_str().unwrap(), "--width", "32", "--integrators", "pt", "--seconds", "0.5", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&r.stderr).contains("20×14"));
}

#[test]
fn bench_integrator_measures_that_one() {
    let integrators = |args: &[&str]| {
        let r = duality().args(["bench", SCENE, "--width", "8", "--height", "8", "--spp", "1"]).args(args).output().unwrap();
        assert!(r.status.success(), "bench {args:?}: {}", String::from_utf8_lossy(&r.stderr));
        let out = String::from_utf8_lossy(&r.stdout).into_owned();
        out.lines().filter_map(|l| l.strip_prefix("integrator").map(|v| v.trim().to_string())).collect::<Vec<_>>()
    };
    assert_eq!(integrators(&["--integrator", "lt"]), ["lt"]);
    assert_eq!(integrators(&["--integrators", "bdpt,pt"]), ["bdpt", "pt"]);
    assert_eq!(integrators(&[]), ["pt", "lt", "bdpt"]);
    // Both at once is ambiguous: refused.
    let r = duality().args(["bench", SCENE, "--integrator", "lt", "--integrators", "pt"]).output().unwrap();
    assert_eq!(r.status.code(), Some(2), "--integrator with --integrators: {}", String::from_utf8_lossy(&r.stderr));
}

#[test]
fn converge_integrator_runs_that_one() {
    let out = std::env::temp_dir().join(format!("duality-converge-one-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let r = duality()
        .args(["converge", SCENE, "--integrator", "lt", "--width", "16", "--height", "16", "--seconds", "0.3", "--max-spp", "8", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let csv = std::fs::read_to_string(out.join("convergence.csv")).unwrap();
    let series: std::collections::BTreeSet<&str> = csv.lines().skip(1).filter_map(|l| l.split(',').next()).collect();
    assert_eq!(series.into_iter().collect::<Vec<_>>(), ["lt"]);
}
