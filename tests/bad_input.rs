//! Malformed scenes give an error that names the file and the problem (exit code 1, no panic,
//! no output file), through the library and through the `duality` binary.

mod common;

use duality::scene::load_gltf;
use std::path::{Path, PathBuf};
use std::process::Command;

fn temp_copy(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("duality-bad-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for f in ["cornell-box.gltf", "cornell-box.bin"] {
        std::fs::copy(common::repo_path("scenes/cornell-box").join(f), dir.join(f)).unwrap();
    }
    dir.join("cornell-box.gltf")
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn expect_error(path: &Path, needle: &str) {
    let e = load_gltf(path).expect_err("malformed scene loaded");
    let msg = e.to_string();
    assert!(msg.contains(&path.display().to_string()), "error does not name the file: {msg}");
    assert!(msg.to_lowercase().contains(needle), "error '{msg}' does not say '{needle}'");
    cli_fails(path, needle);
}

/// The binary exits with 1, prints one clear error, never panics, writes no image.
fn cli_fails(scene: &Path, needle: &str) {
    let out = scene.with_file_name("out.png");
    let r = Command::new(env!("CARGO_BIN_EXE_duality"))
        .args(["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--width", "8", "--height", "8", "--spp", "1"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "exit code for {needle}: {stderr}");
    assert!(stderr.contains("error:") && stderr.to_lowercase().contains(needle), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "the binary panicked: {stderr}");
    assert!(!out.exists(), "an output image was written for a bad scene");
}

#[test]
fn missing_file() {
    let p = std::env::temp_dir().join("duality-no-such-scene.gltf");
    expect_error(&p, "no such file");
}

#[test]
fn truncated_json() {
    let p = temp_copy("trunc-json");
    let text = std::fs::read(&p).unwrap();
    std::fs::write(&p, &text[..text.len() / 2]).unwrap();
    expect_error(&p, "cannot read gltf");
}

#[test]
fn truncated_glb() {
    // A GLB (JSON chunk + BIN chunk) cut in the middle of its binary chunk.
    let p = temp_copy("trunc-glb");
    let mut doc = json(&p);
    let bin = std::fs::read(p.with_extension("bin")).unwrap();
    doc["buffers"][0].as_object_mut().unwrap().remove("uri");
    let mut j = serde_json::to_vec(&doc).unwrap();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let total = 12 + 8 + j.len() + 8 + bin.len();
    let mut glb = Vec::new();
    glb.extend(b"glTF");
    glb.extend(2u32.to_le_bytes());
    glb.extend((total as u32).to_le_bytes());
    glb.extend((j.len() as u32).to_le_bytes());
    glb.extend(b"JSON");
    glb.extend(&j);
    glb.extend((bin.len() as u32).to_le_bytes());
    glb.extend(b"BIN\0");
    glb.extend(&bin);
    let glb_path = p.with_extension("glb");
    std::fs::write(&glb_path, &glb).unwrap();
    assert!(load_gltf(&glb_path).is_ok(), "the intact GLB must load");
    std::fs::write(&glb_path, &glb[..glb.len() - bin.len() / 2]).unwrap();
    expect_error(&glb_path, "cannot read gltf");
}

#[test]
fn missing_buffer_file() {
    let p = temp_copy("no-bin");
    std::fs::remove_file(p.with_extension("bin")).unwrap();
    expect_error(&p, "does not exist");
}

#[test]
fn truncated_buffer_file() {
    let p = temp_copy("short-bin");
    let bin = std::fs::read(p.with_extension("bin")).unwrap();
    std::fs::write(p.with_extension("bin"), &bin[..bin.len() - 10]).unwrap();
    expect_error(&p, "truncated");
}

#[test]
fn out_of_range_index() {
    let p = temp_copy("bad-index");
    let doc = json(&p);
    let acc = doc["meshes"][0]["primitives"][0]["indices"].as_u64().unwrap() as usize;
    let view = &doc["bufferViews"][doc["accessors"][acc]["bufferView"].as_u64().unwrap() as usize];
    let offset = view["byteOffset"].as_u64().unwrap_or(0) as usize;
    let mut bin = std::fs::read(p.with_extension("bin")).unwrap();
    bin[offset..offset + 4].copy_from_slice(&1_000_000u32.to_le_bytes());
    std::fs::write(p.with_extension("bin"), &bin).unwrap();
    expect_error(&p, "out of range");
}

#[test]
fn accessor_overruns_its_buffer_view() {
    let p = temp_copy("overrun");
    let mut doc = json(&p);
    doc["accessors"][0]["count"] = serde_json::json!(1_000_000);
    std::fs::write(&p, serde_json::to_vec(&doc).unwrap()).unwrap();
    expect_error(&p, "elements need");
}

#[test]
fn impossible_options_are_refused() {
    let scene = common::repo_path("scenes/cornell-box/cornell-box.gltf");
    for args in [
        vec!["--width", "0"],
        vec!["--spp", "0"],
        vec!["--max-depth", "5000"],
        vec!["--camera", "nope"],
        vec!["--integrator", "bdpt", "--connections", "cache", "--connection-density", "0"],
        vec!["--integrator", "bdpt", "--connections", "cache", "--connection-density", "NaN"],
        vec!["--integrator", "bdpt", "--connections", "paired", "--connection-density", "0.5"],
        vec!["--integrator", "vcm", "--connections", "cache", "--connection-density", "0.5"],
    ] {
        let out = std::env::temp_dir().join(format!("duality-opt-{}.png", std::process::id()));
        let r = Command::new(env!("CARGO_BIN_EXE_duality"))
            .args(["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()])
            .args(&args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains("error:") && !stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(!out.exists());
    }
}

#[test]
fn missing_texture_image() {
    let dir = std::env::temp_dir().join(format!("duality-bad-tex-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let src = common::repo_path("scenes/textured-box");
    for f in ["textured-box.gltf", "textured-box.bin", "checker.png", "gradient.png", "roughness.png"] {
        std::fs::copy(src.join(f), dir.join(f)).unwrap();
    }
    // stripes.png (the light's emissive texture) is missing.
    expect_error(&dir.join("textured-box.gltf"), "cannot load texture image");
}
