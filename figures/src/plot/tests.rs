use std::path::Path;

use super::*;

/// Synthetic 2-panel figure: travelling-front position (top) and a kymograph
/// of a moving Gaussian bump on a Chebyshev-like grid (bottom).
pub(crate) fn demo_figure(signed: bool) -> Figure {
    let nt = 900; // > 600: exercises downsampling
    let nx = 65;
    let t: Vec<f64> = (0..nt).map(|i| i as f64 * 0.1).collect();
    let x: Vec<f64> = (0..nx)
        .map(|j| -50.0 * (std::f64::consts::PI * j as f64 / (nx - 1) as f64).cos())
        .collect();
    let front: Vec<f64> = t.iter().map(|&t| 30.0 * (t / 20.0).sin()).collect();
    let speed: Vec<f64> = t.iter().map(|&t| 1.5 * (t / 20.0).cos()).collect();
    let mut z = Vec::with_capacity(nt * nx);
    for (i, &ti) in t.iter().enumerate() {
        for &xj in &x {
            let d = (xj - front[i]) / 8.0;
            let bump = (-d * d).exp();
            z.push(if signed {
                bump * (ti / 10.0).cos()
            } else {
                2.0 * bump + 0.1
            });
        }
    }
    let top = LinePanel::new("time t (s)", "position (µm)")
        .title("Droplet front")
        .with(Series::new("front x_f", t.clone(), front))
        .with(Series::new("speed (µm/s)", t.clone(), speed).style(LineStyle::Dashed))
        .legend(Legend::UpperRight);
    let mut bottom = HeatmapPanel::new(
        t,
        x,
        z,
        "time t (s)",
        "position x (µm)",
        "concentration c (µM)",
    )
    .title("Kymograph");
    if signed {
        bottom = bottom.colormap(Colormap::Diverging);
        bottom.z_label = "velocity v (µm/s)".into();
    }
    Figure::new().panel(top, 1.0).panel(bottom, 1.3)
}

fn loglog_panel() -> LinePanel {
    let k: Vec<f64> = (1..200).map(|i| i as f64 * 0.05).collect();
    let a: Vec<f64> = k.iter().map(|k| k.powi(-2)).collect();
    let b: Vec<f64> = k.iter().map(|k| 3e-3 * k.powi(2)).collect();
    LinePanel::new("wavenumber k (1/µm)", "growth rate σ (1/s)")
        .title("log-log")
        .with(Series::new("k⁻²", k.clone(), a))
        .with(Series::new("3·10⁻³ k²", k, b).style(LineStyle::LineMarkers))
        .log_log()
        .legend(Legend::LowerRight)
}

fn check_png(path: &Path, size: (u32, u32)) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "not a PNG: {path:?}"
    );
    let img = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png).unwrap();
    assert_eq!((img.width(), img.height()), size);
}

#[test]
fn two_panel_figure_png_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let size = (1200, 900);
    let (png, svg) =
        save_png_svg(&dir.path().join("sub/fig_demo"), size, &demo_figure(false)).unwrap();
    assert_eq!(png.file_name().unwrap(), "fig_demo.png");
    check_png(&png, size);
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.starts_with("<svg"), "{}", &s[..s.len().min(80)]);
    assert!(s.contains("concentration c (µM)"));
    assert!(s.contains("position (µm)"));
    // Deterministic output.
    let again = render_png_bytes(&demo_figure(false), size).unwrap();
    assert_eq!(again, std::fs::read(&png).unwrap());
}

#[test]
fn diverging_and_loglog_render() {
    let dir = tempfile::tempdir().unwrap();
    let size = (800, 600);
    let (png, _) = save_png_svg(&dir.path().join("div"), size, &demo_figure(true)).unwrap();
    check_png(&png, size);
    let (png, svg) = save_png_svg(&dir.path().join("loglog"), size, &loglog_panel()).unwrap();
    check_png(&png, size);
    assert!(std::fs::metadata(svg).unwrap().len() > 0);
}

#[test]
fn bad_data_is_an_error_not_a_panic() {
    let p = HeatmapPanel::new(vec![0.0, 1.0], vec![0.0], vec![1.0], "t", "x", "z");
    assert!(matches!(
        render_png_bytes(&p, (300, 200)),
        Err(PlotError::Data(_))
    ));
    let l = LinePanel::new("x", "y").with(Series::new("s", vec![0.0, 1.0], vec![1.0]));
    assert!(matches!(
        render_svg_string(&l, (300, 200)),
        Err(PlotError::Data(_))
    ));
}

#[test]
fn downsample_keeps_bounds_and_means() {
    let t: Vec<f64> = (0..10).map(|i| i as f64).collect();
    let x = vec![0.0, 1.0, 3.0];
    let z: Vec<f64> = (0..30).map(|k| k as f64).collect();
    let (te, xe, zc) = downsample_grid(&t, &x, &z, 4, 3);
    assert_eq!(te.len(), 4 + 1); // blocks of 3 rows → 4 rows
    assert_eq!(xe, vec![-0.5, 0.5, 2.0, 4.0]);
    assert_eq!(te[0], -0.5);
    assert_eq!(*te.last().unwrap(), 9.5);
    assert_eq!(zc.len(), (te.len() - 1) * 3);
    assert_eq!(zc[0], (0.0 + 3.0 + 6.0) / 3.0);
}

#[test]
fn tick_format() {
    assert_eq!(fmt_tick(0.1 + 0.2), "0.3");
    assert_eq!(fmt_tick(-0.0), "0");
    assert_eq!(fmt_tick(2.5e-5), "2.5e-5");
    assert_eq!(fmt_tick(12.0), "12");
    assert_eq!(fmt_log_tick(1e-4), "10⁻⁴");
    assert_eq!(fmt_log_tick(100.0), "100");
}

/// Writes the demo figures to /tmp for eyeballing (`cargo test -- --ignored`).
#[test]
#[ignore]
fn write_demo_to_tmp() {
    save_png(
        Path::new("/tmp/plot_demo.png"),
        DEFAULT_SIZE,
        &demo_figure(false),
    )
    .unwrap();
    save_svg(
        Path::new("/tmp/plot_demo.svg"),
        DEFAULT_SIZE,
        &demo_figure(false),
    )
    .unwrap();
    save_png(
        Path::new("/tmp/plot_demo_div.png"),
        DEFAULT_SIZE,
        &demo_figure(true),
    )
    .unwrap();
    save_png(
        Path::new("/tmp/plot_demo_loglog.png"),
        DEFAULT_SIZE,
        &loglog_panel(),
    )
    .unwrap();
}
