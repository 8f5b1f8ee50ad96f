//! The viewer end to end under Xvfb with lavapipe: it opens a window on the Cornell box, runs a
//! number of frames, captures the image it presents, and that image is the converging render —
//! not black, and within noise of `duality render` of the same view (8×8-pixel block means of the
//! sRGB images). Also: a scene that fails to load fails before any window, like `render`.

mod common;

use std::process::Command;

fn png(path: &std::path::Path) -> image::RgbImage {
    image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).into_rgb8()
}

#[test]
fn viewer_shows_the_converging_render() {
    let xvfb = ["/usr/bin/xvfb-run", "/usr/local/bin/xvfb-run"].into_iter().find(|p| std::path::Path::new(p).exists());
    let xvfb = xvfb.expect("the viewer test needs Xvfb (apt-get install -y xvfb; .ci/run installs it)");
    let dir = std::env::temp_dir().join(format!("duality-viewer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = common::repo_path("scenes/cornell-box/cornell-box.gltf");
    let (shown, window, rendered) = (dir.join("shown.png"), dir.join("window.png"), dir.join("render.png"));
    let size = ["--width", "48", "--height", "48", "--max-depth", "8"];
    let out = Command::new(xvfb)
        .args(["-a", "-s", "-screen 0 1024x768x24", env!("CARGO_BIN_EXE_duality"), "view", scene.to_str().unwrap()])
        .args(size)
        .args(["--frames", "40", "--capture", shown.to_str().unwrap(), "--capture-window", window.to_str().unwrap()])
        .args(["--window-width", "800", "--window-height", "500"])
        .output()
        .unwrap();
    assert!(out.status.success(), "viewer failed: {}", String::from_utf8_lossy(&out.stderr));
    let out = Command::new(env!("CARGO_BIN_EXE_duality"))
        .args(["render", scene.to_str().unwrap(), "-o", rendered.to_str().unwrap(), "--spp", "256"])
        .args(size)
        .output()
        .unwrap();
    assert!(out.status.success(), "render failed: {}", String::from_utf8_lossy(&out.stderr));
    let (a, b) = (png(&shown), png(&rendered));
    assert_eq!(a.dimensions(), b.dimensions());
    let mean = |img: &image::RgbImage| img.pixels().map(|p| p.0.iter().map(|c| *c as f64).sum::<f64>()).sum::<f64>() / (3 * img.width() * img.height()) as f64;
    assert!(mean(&a) > 20.0, "the viewer showed a (nearly) black image");
    // Block means in sRGB units (0–255): the light's edge and noise stay well inside 12.
    for by in 0..6 {
        for bx in 0..6 {
            let block = |img: &image::RgbImage, c: usize| {
                let mut s = 0.0;
                for y in 0..8 {
                    for x in 0..8 {
                        s += img.get_pixel(bx * 8 + x, by * 8 + y).0[c] as f64;
                    }
                }
                s / 64.0
            };
            for c in 0..3 {
                let (va, vb) = (block(&a, c), block(&b, c));
                assert!((va - vb).abs() < 12.0, "block ({bx}, {by}) channel {c}: viewer {va:.1} vs render {vb:.1}");
            }
        }
    }
    // The presented window holds the UI and the image: not one flat colour.
    let w = png(&window);
    assert_eq!(w.dimensions(), (800, 500), "window capture size");
    let first = w.get_pixel(0, 0).0;
    assert!(w.pixels().filter(|p| p.0 != first).count() > 10_000, "the window shows nothing");
}

#[test]
fn viewer_reports_a_bad_scene_before_opening_a_window() {
    let out = Command::new(env!("CARGO_BIN_EXE_duality"))
        .args(["view", "/nonexistent/scene.gltf"])
        .env_remove("DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("error:") && stderr.contains("/nonexistent/scene.gltf") && !stderr.contains("panicked"), "{stderr}");
}
