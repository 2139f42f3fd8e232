//! Figures 3–7 of the paper as PNG (plotters, bitmap backend, DejaVu Sans embedded through the `dejavu`
//! crate, so no system font or fontconfig is needed).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use super::Trajectories;

const FONT: &str = "sans-serif";
const DESIRED: RGBColor = RGBColor(0, 0, 0);
const BSTSMC: RGBColor = RGBColor(31, 119, 180);
const ABSTSMC: RGBColor = RGBColor(214, 39, 40);

/// Registers the embedded DejaVu Sans (regular and bold) as plotters' "sans-serif".
pub fn register_fonts() -> anyhow::Result<()> {
    plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| anyhow::anyhow!("the embedded DejaVu Sans font could not be loaded"))?;
    plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold())
        .map_err(|_| anyhow::anyhow!("the embedded DejaVu Sans Bold font could not be loaded"))?;
    Ok(())
}

fn plot_error<E: std::error::Error + Send + Sync + 'static>(
    path: &Path,
) -> impl Fn(E) -> anyhow::Error + '_ {
    move |e| anyhow::anyhow!("drawing {}: {e}", path.display())
}

/// One line of a panel.
struct Line<'a> {
    name: &'static str,
    color: RGBColor,
    dashed: bool,
    x: &'a [f64],
    y: Vec<f64>,
}

/// A panel: y-axis label and its lines.
struct Panel<'a> {
    title: String,
    y_label: String,
    lines: Vec<Line<'a>>,
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let margin = if span > 0.0 {
        0.05 * span
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - margin, hi + margin)
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    panel: &Panel,
    path: &Path,
) -> anyhow::Result<()> {
    let x_max = panel
        .lines
        .iter()
        .filter_map(|l| l.x.last().copied())
        .fold(0.0, f64::max);
    let (y_lo, y_hi) = range(panel.lines.iter().flat_map(|l| l.y.iter().copied()));
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, 20).into_font())
        .margin(8)
        .margin_right(30)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..x_max, y_lo..y_hi)
        .map_err(plot_error(path))?;
    chart
        .configure_mesh()
        .x_desc("time t (s)")
        .y_desc(panel.y_label.as_str())
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(RGBColor(240, 240, 240))
        .x_max_light_lines(2)
        .y_max_light_lines(2)
        .draw()
        .map_err(plot_error(path))?;
    for line in &panel.lines {
        // ABSTSMC thinner, on top of BSTSMC, so both stay visible where they overlap.
        let style = line
            .color
            .stroke_width(if line.name == "ABSTSMC" { 1 } else { 2 });
        let points = line.x.iter().copied().zip(line.y.iter().copied());
        let drawn = if line.dashed {
            chart
                .draw_series(DashedLineSeries::new(points, 8, 5, style))
                .map_err(plot_error(path))?
        } else {
            chart
                .draw_series(LineSeries::new(points, style))
                .map_err(plot_error(path))?
        };
        let color = line.color;
        drawn.label(line.name).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2))
        });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .label_font((FONT, 14))
        .draw()
        .map_err(plot_error(path))?;
    Ok(())
}

/// Panels stacked in `rows` × `columns`, with a figure title.
fn panel_figure(
    path: &Path,
    title: &str,
    panels: &[Panel],
    rows: usize,
    columns: usize,
) -> anyhow::Result<()> {
    let width = if columns == 1 {
        1100
    } else {
        800 * columns as u32
    };
    let size = (width, 330 * rows as u32 + 50);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error(path))?;
    let root = root
        .titled(title, (FONT, 26).into_font().style(FontStyle::Bold))
        .map_err(plot_error(path))?;
    for (area, panel) in root.split_evenly((rows, columns)).iter().zip(panels) {
        draw_panel(area, panel, path)?;
    }
    root.present().map_err(plot_error(path))?;
    Ok(())
}

fn three_lines<'a>(
    time: &'a [f64],
    desired: Option<Vec<f64>>,
    bstsmc: Vec<f64>,
    abstsmc: Vec<f64>,
) -> Vec<Line<'a>> {
    // Desired last: dashed, on top of both runs.
    let mut lines = vec![
        Line {
            name: "BSTSMC",
            color: BSTSMC,
            dashed: false,
            x: time,
            y: bstsmc,
        },
        Line {
            name: "ABSTSMC",
            color: ABSTSMC,
            dashed: false,
            x: time,
            y: abstsmc,
        },
    ];
    if let Some(y) = desired {
        lines.push(Line {
            name: "desired",
            color: DESIRED,
            dashed: true,
            x: time,
            y,
        });
    }
    lines
}

/// Fig. 3: the 3-D trajectory, desired vs both controllers (vertical axis: height −z, since z is down).
fn trajectory(path: &Path, b: &Trajectories, a: &Trajectories) -> anyhow::Result<()> {
    let root = BitMapBackend::new(path, (1100, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error(path))?;
    let all = [b, a];
    let xs = range(
        all.iter()
            .flat_map(|r| r.eta[0].iter().chain(&r.eta_d[0]).copied()),
    );
    let ys = range(
        all.iter()
            .flat_map(|r| r.eta[1].iter().chain(&r.eta_d[1]).copied()),
    );
    let hs = range(
        all.iter()
            .flat_map(|r| r.eta[2].iter().chain(&r.eta_d[2]).map(|z| -z)),
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Fig. 3  AUV trajectories for the 3-D spiral (x north, y east, height −z; m)",
            (FONT, 24).into_font(),
        )
        .margin(20)
        .build_cartesian_3d(xs.0..xs.1, hs.0..hs.1, ys.0..ys.1)
        .map_err(plot_error(path))?;
    chart.with_projection(|mut projection| {
        projection.yaw = 0.6;
        projection.pitch = 0.35;
        projection.scale = 0.85;
        projection.into_matrix()
    });
    let x_format = |v: &f64| format!("x {v:.1}");
    let h_format = |v: &f64| format!("−z {v:.1}");
    let y_format = |v: &f64| format!("y {v:.1}");
    chart
        .configure_axes()
        .label_style((FONT, 14))
        .light_grid_style(RGBColor(230, 230, 230))
        .max_light_lines(4)
        .x_formatter(&x_format)
        .y_formatter(&h_format)
        .z_formatter(&y_format)
        .draw()
        .map_err(plot_error(path))?;
    let series = |r: &Trajectories, desired: bool| -> Vec<(f64, f64, f64)> {
        let (x, y, z) = if desired {
            (&r.eta_d[0], &r.eta_d[1], &r.eta_d[2])
        } else {
            (&r.eta[0], &r.eta[1], &r.eta[2])
        };
        x.iter()
            .zip(y)
            .zip(z)
            .map(|((x, y), z)| (*x, -*z, *y))
            .collect()
    };
    for (name, color, points, width) in [
        ("desired", DESIRED, series(b, true), 3),
        ("BSTSMC", BSTSMC, series(b, false), 2),
        ("ABSTSMC", ABSTSMC, series(a, false), 2),
    ] {
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(width)))
            .map_err(plot_error(path))?
            .label(name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .label_font((FONT, 18))
        .draw()
        .map_err(plot_error(path))?;
    root.present().map_err(plot_error(path))?;
    Ok(())
}

/// Writes fig3_trajectory.png … fig7_thrusters_5_8.png into `dir`; `fault` (1-based, 0 = none) marks
/// the failed thruster's panel.
pub fn write_all(
    dir: &Path,
    b: &Trajectories,
    a: &Trajectories,
    fault: usize,
) -> anyhow::Result<Vec<std::path::PathBuf>> {
    register_fonts()?;
    let mut written = Vec::new();
    let path = dir.join("fig3_trajectory.png");
    trajectory(&path, b, a)?;
    written.push(path);

    let position: Vec<Panel> = ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(i, name)| Panel {
            title: format!("({}) position along the {name}-axis", ["a", "b", "c"][i]),
            y_label: format!("{name} (m)"),
            lines: three_lines(
                &b.time,
                Some(b.eta_d[i].clone()),
                b.eta[i].clone(),
                a.eta[i].clone(),
            ),
        })
        .collect();
    let path = dir.join("fig4_position.png");
    panel_figure(
        &path,
        "Fig. 4  AUV position for the 3-D spiral",
        &position,
        3,
        1,
    )?;
    written.push(path);

    let degrees = |v: &[f64]| v.iter().map(|r| r.to_degrees()).collect::<Vec<f64>>();
    let orientation: Vec<Panel> = ["phi", "theta", "psi"]
        .iter()
        .enumerate()
        .map(|(i, name)| Panel {
            title: format!("({}) orientation {name}", ["a", "b", "c"][i]),
            y_label: format!("{name} (deg)"),
            lines: three_lines(
                &b.time,
                Some(degrees(&b.eta_d[3 + i])),
                degrees(&b.eta[3 + i]),
                degrees(&a.eta[3 + i]),
            ),
        })
        .collect();
    let path = dir.join("fig5_orientation.png");
    panel_figure(
        &path,
        "Fig. 5  AUV orientation for the 3-D spiral (psi unwrapped)",
        &orientation,
        3,
        1,
    )?;
    written.push(path);

    for (file, title, first) in [
        (
            "fig6_thrusters_1_4.png",
            "Fig. 6  Thrust forces of thrusters #1 to #4",
            0,
        ),
        (
            "fig7_thrusters_5_8.png",
            "Fig. 7  Thrust forces of thrusters #5 to #8",
            4,
        ),
    ] {
        let panels: Vec<Panel> = (first..first + 4)
            .map(|i| Panel {
                title: format!(
                    "({}) thruster #{}{}",
                    ["a", "b", "c", "d"][i - first],
                    i + 1,
                    if i + 1 == fault { " (failed)" } else { "" }
                ),
                y_label: format!("f{} (N)", i + 1),
                lines: three_lines(&b.time, None, b.thrust[i].clone(), a.thrust[i].clone()),
            })
            .collect();
        let path = dir.join(file);
        panel_figure(&path, title, &panels, 2, 2)?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic pair of runs around the paper's spiral (desired + offsets), enough to draw every figure.
    fn synthetic(offset: f64) -> Trajectories {
        let time: Vec<f64> = (0..=1800).map(|k| k as f64 * 0.1).collect();
        let psi_d: Vec<f64> = time.iter().map(|t| 0.2 * t).collect();
        let eta_d: [Vec<f64>; 6] = [
            psi_d.iter().map(|p| 4.0 * (1.0 - p.cos())).collect(),
            psi_d.iter().map(|p| 4.0 * p.sin()).collect(),
            time.iter().map(|t| 0.2 + 0.06 * t).collect(),
            vec![0.0; time.len()],
            vec![0.0; time.len()],
            psi_d.clone(),
        ];
        let eta = std::array::from_fn(|i| {
            eta_d[i]
                .iter()
                .zip(&time)
                .map(|(d, t)| d + offset * (-t / 20.0).exp() * (1.0 + i as f64 * 0.1))
                .collect()
        });
        let thrust = std::array::from_fn(|i| {
            time.iter()
                .map(|t| {
                    if i == 2 {
                        0.0
                    } else {
                        (10.0 + offset) * (0.3 * t + i as f64).sin()
                    }
                })
                .collect()
        });
        Trajectories {
            time,
            eta,
            eta_d,
            thrust,
        }
    }

    /// Every figure is written as a PNG of the planned size (looked at by eye during development; set
    /// FMU_MASTER_FIGURES=DIR to keep them).
    #[test]
    fn every_figure_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let keep = std::env::var_os("FMU_MASTER_FIGURES").map(std::path::PathBuf::from);
        let out = keep.clone().unwrap_or_else(|| dir.path().to_owned());
        std::fs::create_dir_all(&out).unwrap();
        let written = write_all(&out, &synthetic(0.5), &synthetic(0.2), 3).unwrap();
        let names: Vec<String> = written
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "fig3_trajectory.png",
                "fig4_position.png",
                "fig5_orientation.png",
                "fig6_thrusters_1_4.png",
                "fig7_thrusters_5_8.png"
            ]
        );
        for path in &written {
            let bytes = std::fs::read(path).unwrap();
            assert_eq!(&bytes[1..4], b"PNG", "{} is a PNG", path.display());
            // IHDR width and height (big endian) at bytes 16..24.
            let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
            assert!(width >= 700, "{}: width {width}", path.display());
        }
    }
}
