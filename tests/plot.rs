//! Plots: convergence plots are drawn by plotters on log axes with the shipped font.

use duality::plot::{log_log_plot, Series};

#[test]
fn log_log_plot_draws_power_laws_as_straight_lines_with_text() {
    let dir = std::env::temp_dir().join(format!("duality-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("p.png");
    // relMSE ∝ 1/t: a straight line of slope −1 on log-log axes (a curve on linear ones).
    let series = [Series { label: "one over t", points: (0..=12).map(|k| 10f64.powf(k as f64 / 4.0)).map(|t| (t, 0.5 / t)).collect() }];
    log_log_plot(&path, "power law", "time (s)", "relMSE", &series).unwrap();
    let img = image::open(&path).unwrap().into_rgb8();
    assert_eq!(img.dimensions(), (900, 600));
    // The first palette colour (31, 119, 180) marks the series: outside the legend (upper right)
    // its pixels lie on one straight line.
    let pts: Vec<(f64, f64)> = img
        .enumerate_pixels()
        .filter(|(x, y, p)| p.0 == [31, 119, 180] && !(*x > 700 && *y < 150))
        .map(|(x, y, _)| (x as f64, y as f64))
        .collect();
    assert!(pts.len() > 500, "the series is hardly drawn ({} pixels)", pts.len());
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    let worst = pts.iter().map(|p| (p.1 - my - slope * (p.0 - mx)).abs()).fold(0.0, f64::max);
    assert!(worst < 5.0, "the 1/t series is not a straight line on the plot (worst deviation {worst:.1} px)");
    assert!(slope > 0.0, "relMSE should fall to the right (image y grows downwards)");
    // Text: dark anti-aliased pixels in the title band and in a vertical strip (the rotated
    // y-axis label) at the far left.
    let dark = |x0: u32, x1: u32, y0: u32, y1: u32| (x0..x1).flat_map(|x| (y0..y1).map(move |y| (x, y))).filter(|&(x, y)| img.get_pixel(x, y).0[0] < 100).count();
    assert!(dark(300, 600, 0, 40) > 100, "no title");
    let strip = dark(0, 30, 150, 450);
    assert!(strip > 50, "no rotated y-axis label");
    assert!(dark(0, 30, 0, 600) < 2 * strip + 10);
}
