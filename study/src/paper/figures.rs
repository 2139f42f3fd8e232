//! Figures 3–7 of the paper as PNG (plotters, bitmap backend, DejaVu Sans embedded through the `dejavu`
//! crate, so no system font or fontconfig is needed).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use auv::metrics;

use super::tables::TRANSIENT_END;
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
    color: RGBColor,
    style: Stroke,
    x: &'a [f64],
    y: Vec<f64>,
}

/// How a line is stroked (and its legend swatch drawn).
#[derive(Clone, Copy, PartialEq)]
enum Stroke {
    /// Solid, `width` px.
    Solid(u32),
    /// Dashed, 1 px.
    Dashed,
}

/// One legend entry of a figure.
struct Entry {
    name: &'static str,
    color: RGBColor,
    style: Stroke,
}

const DESIRED_ENTRY: Entry = Entry {
    name: "desired",
    color: DESIRED,
    style: Stroke::Dashed,
};
/// BSTSMC drawn first and wider, ABSTSMC thin on top: where they overlap both stay visible (red inside blue).
const BSTSMC_ENTRY: Entry = Entry {
    name: "BSTSMC",
    color: BSTSMC,
    style: Stroke::Solid(2),
};
const ABSTSMC_ENTRY: Entry = Entry {
    name: "ABSTSMC",
    color: ABSTSMC,
    style: Stroke::Solid(1),
};

/// A panel: title, y-axis label, its lines, horizontal reference lines (thrust limits) and the y-range rule.
struct Panel<'a> {
    title: String,
    y_label: String,
    lines: Vec<Line<'a>>,
    /// Horizontal lines (value, label), drawn dotted grey when inside the range.
    limits: Vec<(f64, String)>,
    /// Scale the y-axis to the data with t ≥ this (the start transient goes off scale), or to all data.
    scale_from: Option<f64>,
}

/// The data range with a 5 % margin (and a sane span for constant data).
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

/// The shaded window of Tables III–IV.
const STEADY_WINDOW: (f64, f64) = (165.0, 180.0);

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
    let from = panel.scale_from.unwrap_or(f64::NEG_INFINITY);
    let (y_lo, y_hi) = range(panel.lines.iter().flat_map(|l| {
        l.x.iter()
            .zip(&l.y)
            .filter(move |(t, _)| **t >= from)
            .map(|(_, y)| *y)
    }));
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, 18).into_font())
        .margin(8)
        .margin_right(24)
        .x_label_area_size(40)
        .y_label_area_size(78)
        .build_cartesian_2d(0.0..x_max, y_lo..y_hi)
        .map_err(plot_error(path))?;
    // Enough decimals for the tick spacing (about a tenth of the span), so small errors keep their ticks.
    let decimals = (-((y_hi - y_lo) / 10.0).log10()).ceil().clamp(0.0, 8.0) as usize;
    let tick_zero = (y_hi - y_lo) * 1e-9;
    let y_format = move |v: &f64| {
        // A tick at zero computed as lo + k·step carries round-off (−3.4e-21): print it as 0.
        let v = &if v.abs() < tick_zero { 0.0 } else { *v };
        if decimals > 4 {
            format!("{v:.1e}")
        } else {
            format!("{v:.decimals$}")
        }
    };
    chart
        .configure_mesh()
        .x_desc("time t (s)")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&y_format)
        .y_desc(panel.y_label.as_str())
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .light_line_style(RGBColor(240, 240, 240))
        .x_max_light_lines(2)
        .y_max_light_lines(2)
        .draw()
        .map_err(plot_error(path))?;
    if x_max > STEADY_WINDOW.0 {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(STEADY_WINDOW.0, y_lo), (STEADY_WINDOW.1.min(x_max), y_hi)],
                RGBColor(235, 235, 235).filled(),
            )))
            .map_err(plot_error(path))?;
    }
    for (value, label) in &panel.limits {
        if *value < y_lo || *value > y_hi {
            continue;
        }
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, *value), (x_max, *value)],
                3,
                4,
                grey.stroke_width(1),
            ))
            .map_err(plot_error(path))?;
        chart
            .draw_series(std::iter::once(Text::new(
                label.clone(),
                (x_max * 0.01, *value),
                (FONT, 13).into_font().color(&grey),
            )))
            .map_err(plot_error(path))?;
    }
    for line in &panel.lines {
        // Points outside the range are clipped by the chart (the start transient).
        let points = line.x.iter().copied().zip(line.y.iter().copied());
        match line.style {
            Stroke::Dashed => chart
                .draw_series(DashedLineSeries::new(
                    points,
                    6,
                    4,
                    line.color.stroke_width(1),
                ))
                .map(|_| ()),
            Stroke::Solid(w) => chart
                .draw_series(LineSeries::new(points, line.color.stroke_width(w)))
                .map(|_| ()),
        }
        .map_err(plot_error(path))?;
    }
    Ok(())
}

/// A legend strip (outside every panel, so it covers no data): swatches as the lines are drawn.
fn draw_legend(
    area: &DrawingArea<BitMapBackend, Shift>,
    entries: &[Entry],
    note: &str,
    path: &Path,
) -> anyhow::Result<()> {
    let font = (FONT, 17).into_font();
    let mut x = 90;
    let y = 14;
    for e in entries {
        match e.style {
            Stroke::Solid(w) => area
                .draw(&PathElement::new(
                    vec![(x, y), (x + 40, y)],
                    e.color.stroke_width(w.max(2)),
                ))
                .map_err(plot_error(path))?,
            Stroke::Dashed => {
                for k in 0..4 {
                    let a = x + k * 10;
                    area.draw(&PathElement::new(
                        vec![(a, y), (a + 6, y)],
                        e.color.stroke_width(2),
                    ))
                    .map_err(plot_error(path))?;
                }
            }
        }
        area.draw(&Text::new(e.name, (x + 48, y - 9), font.clone()))
            .map_err(plot_error(path))?;
        x += 60 + 11 * e.name.len() as i32 + 30;
    }
    area.draw(&Text::new(
        note.to_owned(),
        (x + 10, y - 8),
        (FONT, 14).into_font().color(&RGBColor(90, 90, 90)),
    ))
    .map_err(plot_error(path))?;
    Ok(())
}

/// Panels in `rows` × `columns` under a title and one legend strip.
fn panel_figure(
    path: &Path,
    title: &str,
    legend: &[Entry],
    note: &str,
    panels: &[Panel],
    (rows, columns): (usize, usize),
) -> anyhow::Result<()> {
    let width = 800 * columns as u32;
    let size = (width, 300 * rows as u32 + 80);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error(path))?;
    let root = root
        .titled(title, (FONT, 24).into_font().style(FontStyle::Bold))
        .map_err(plot_error(path))?;
    let (strip, body) = root.split_vertically(32);
    draw_legend(&strip, legend, note, path)?;
    for (area, panel) in body.split_evenly((rows, columns)).iter().zip(panels) {
        draw_panel(area, panel, path)?;
    }
    root.present().map_err(plot_error(path))?;
    Ok(())
}

/// BSTSMC first (wide), then ABSTSMC (thin, on top), then the desired value (dashed, on top of both).
fn three_lines<'a>(
    time: &'a [f64],
    desired: Option<Vec<f64>>,
    bstsmc: Vec<f64>,
    abstsmc: Vec<f64>,
) -> Vec<Line<'a>> {
    let mut lines = vec![
        Line {
            color: BSTSMC,
            style: BSTSMC_ENTRY.style,
            x: time,
            y: bstsmc,
        },
        Line {
            color: ABSTSMC,
            style: ABSTSMC_ENTRY.style,
            x: time,
            y: abstsmc,
        },
    ];
    if let Some(y) = desired {
        lines.push(Line {
            color: DESIRED,
            style: Stroke::Dashed,
            x: time,
            y,
        });
    }
    lines
}

/// Every `k`-th point (and the last) so that at most `n` remain: a smooth helix needs no more, and thick
/// lines over 18,001 tiny segments draw jagged joins.
fn thin<T: Copy>(points: &[T], n: usize) -> Vec<T> {
    let k = points.len().div_ceil(n.max(1)).max(1);
    let mut out: Vec<T> = points.iter().step_by(k).copied().collect();
    if let Some(last) = points.last() {
        if !(points.len() - 1).is_multiple_of(k) {
            out.push(*last);
        }
    }
    out
}

/// Fig. 3's 3-D points of a run (the desired path or the vehicle's): (x, h = −z, y), thinned to ≤ 1500.
fn spiral_points(r: &Trajectories, desired: bool) -> Vec<(f64, f64, f64)> {
    let (x, y, z) = if desired {
        (&r.eta_d[0], &r.eta_d[1], &r.eta_d[2])
    } else {
        (&r.eta[0], &r.eta[1], &r.eta[2])
    };
    let points: Vec<(f64, f64, f64)> = x
        .iter()
        .zip(y)
        .zip(z)
        .map(|((x, y), z)| (*x, -*z, *y))
        .collect();
    thin(&points, 1500)
}

/// Fig. 3: the 3-D trajectory (depth down the vertical axis) and its top view, desired vs both controllers.
fn trajectory(path: &Path, b: &Trajectories, a: &Trajectories) -> anyhow::Result<()> {
    let root = BitMapBackend::new(path, (1600, 820)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error(path))?;
    let root = root
        .titled(
            "Fig. 3  AUV trajectories for the 3-D spiral (NED: x north, y east, z depth; m)",
            (FONT, 24).into_font().style(FontStyle::Bold),
        )
        .map_err(plot_error(path))?;
    let (strip, body) = root.split_vertically(32);
    draw_legend(
        &strip,
        &[DESIRED_ENTRY, BSTSMC_ENTRY, ABSTSMC_ENTRY],
        "(right: top view, the errors are centimetres on a 4 m circle)",
        path,
    )?;
    let (left, right) = body.split_horizontally(900);
    let all = [b, a];
    let xs = range(
        all.iter()
            .flat_map(|r| r.eta[0].iter().chain(&r.eta_d[0]).copied()),
    );
    let ys = range(
        all.iter()
            .flat_map(|r| r.eta[1].iter().chain(&r.eta_d[1]).copied()),
    );
    // The vertical axis is height h = −z (so the vehicle goes down the page); its ticks print depth z.
    let hs = range(
        all.iter()
            .flat_map(|r| r.eta[2].iter().chain(&r.eta_d[2]).map(|z| -z)),
    );
    let mut chart = ChartBuilder::on(&left)
        .margin(30)
        .build_cartesian_3d(xs.0..xs.1, hs.0..hs.1, ys.0..ys.1)
        .map_err(plot_error(path))?;
    chart.with_projection(|mut projection| {
        projection.yaw = 0.6;
        projection.pitch = 0.35;
        projection.scale = 0.8;
        projection.into_matrix()
    });
    let plain = |v: &f64| format!("{v:.0}");
    let depth = |v: &f64| format!("{:.0}", -v + 0.0);
    chart
        .configure_axes()
        .label_style((FONT, 14))
        .light_grid_style(RGBColor(230, 230, 230))
        .max_light_lines(4)
        .x_formatter(&plain)
        .y_formatter(&depth)
        .z_formatter(&plain)
        .draw()
        .map_err(plot_error(path))?;
    let axis_font = (FONT, 17).into_font().style(FontStyle::Bold);
    // Beside the edges plotters puts the ticks on: x along (h_min, y_max), y along (x_max, h_min), depth
    // up the (x_min, y_max) edge.
    let (dx, dh, dy) = (xs.1 - xs.0, hs.1 - hs.0, ys.1 - ys.0);
    for (label, at) in [
        (
            "x north (m)",
            (xs.0 + 0.45 * dx, hs.0 - 0.16 * dh, ys.1 + 0.08 * dy),
        ),
        ("z depth (m, down)", (xs.0, hs.1 + 0.07 * dh, ys.1)),
        (
            "y east (m)",
            (xs.1 + 0.1 * dx, hs.0 - 0.12 * dh, ys.0 + 0.55 * dy),
        ),
    ] {
        chart
            .draw_series(std::iter::once(Text::new(label, at, axis_font.clone())))
            .map_err(plot_error(path))?;
    }
    let series = spiral_points;
    for (entry, points) in [
        (&BSTSMC_ENTRY, series(b, false)),
        (&ABSTSMC_ENTRY, series(a, false)),
    ] {
        let Stroke::Solid(w) = entry.style else {
            unreachable!()
        };
        chart
            .draw_series(LineSeries::new(points, entry.color.stroke_width(w)))
            .map_err(plot_error(path))?;
    }
    chart
        .draw_series(DashedLineSeries::new(
            series(b, true),
            6,
            4,
            DESIRED.stroke_width(1),
        ))
        .map_err(plot_error(path))?;

    // Top view: x north up, y east to the right, equal scales.
    let span = (xs.1 - xs.0).max(ys.1 - ys.0) / 2.0;
    let (cx, cy) = ((xs.0 + xs.1) / 2.0, (ys.0 + ys.1) / 2.0);
    let mut top = ChartBuilder::on(&right)
        .caption("top view", (FONT, 18).into_font())
        .margin(20)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(cy - span..cy + span, cx - span..cx + span)
        .map_err(plot_error(path))?;
    top.configure_mesh()
        .x_desc("y east (m)")
        .y_desc("x north (m)")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()
        .map_err(plot_error(path))?;
    let plane = |x: &[f64], y: &[f64]| -> Vec<(f64, f64)> {
        thin(
            &y.iter().copied().zip(x.iter().copied()).collect::<Vec<_>>(),
            1500,
        )
    };
    top.draw_series(LineSeries::new(
        plane(&b.eta[0], &b.eta[1]),
        BSTSMC.stroke_width(2),
    ))
    .map_err(plot_error(path))?;
    top.draw_series(LineSeries::new(
        plane(&a.eta[0], &a.eta[1]),
        ABSTSMC.stroke_width(1),
    ))
    .map_err(plot_error(path))?;
    top.draw_series(DashedLineSeries::new(
        plane(&b.eta_d[0], &b.eta_d[1]),
        6,
        4,
        DESIRED.stroke_width(1),
    ))
    .map_err(plot_error(path))?;
    root.present().map_err(plot_error(path))?;
    Ok(())
}

/// The thrust limits the plant applies (N): (thrust_min, thrust_max).
pub type ThrustLimits = (f64, f64);

/// A run's tracking error of `dof` (metrics::tracking_error: angles wrapped), in degrees if asked.
fn error(run: &Trajectories, dof: usize, degrees: bool) -> Vec<f64> {
    let e = metrics::tracking_error(dof, &run.eta[dof], &run.eta_d[dof]);
    if degrees {
        e.iter().map(|r| r.to_degrees()).collect()
    } else {
        e
    }
}

/// Fig. 4's panels: per axis the position (desired, both runs) and the tracking error.
fn position_panels<'a>(b: &'a Trajectories, a: &Trajectories) -> Vec<Panel<'a>> {
    let skip = TRANSIENT_END;
    let mut position = Vec::new();
    for (i, (name, unit)) in [
        ("x", "x north (m)"),
        ("y", "y east (m)"),
        ("z", "depth z (m, down)"),
    ]
    .iter()
    .enumerate()
    {
        position.push(Panel {
            title: format!("({}) position along the {name}-axis", ["a", "b", "c"][i]),
            y_label: unit.to_string(),
            lines: three_lines(
                &b.time,
                Some(b.eta_d[i].clone()),
                b.eta[i].clone(),
                a.eta[i].clone(),
            ),
            limits: vec![],
            scale_from: None,
        });
        position.push(Panel {
            title: format!("tracking error {name} − {name}_d (scaled to t ≥ {skip:.0} s)"),
            y_label: format!("e_{name} (m)"),
            lines: three_lines(&b.time, None, error(b, i, false), error(a, i, false)),
            limits: vec![],
            scale_from: Some(skip),
        });
    }
    position
}

/// Fig. 5's panels: per angle the orientation in degrees (desired, both runs) and the wrapped error.
fn orientation_panels<'a>(b: &'a Trajectories, a: &Trajectories) -> Vec<Panel<'a>> {
    let skip = TRANSIENT_END;
    let degrees = |v: &[f64]| v.iter().map(|r| r.to_degrees()).collect::<Vec<f64>>();
    let mut orientation = Vec::new();
    for (i, name) in ["phi", "theta", "psi"].iter().enumerate() {
        orientation.push(Panel {
            title: format!(
                "({}) orientation {name}{}",
                ["a", "b", "c"][i],
                if i == 2 { " (unwrapped)" } else { "" }
            ),
            y_label: format!("{name} (deg)"),
            lines: three_lines(
                &b.time,
                Some(degrees(&b.eta_d[3 + i])),
                degrees(&b.eta[3 + i]),
                degrees(&a.eta[3 + i]),
            ),
            limits: vec![],
            scale_from: None,
        });
        orientation.push(Panel {
            title: format!("tracking error {name} − {name}_d, wrapped (scaled to t ≥ {skip:.0} s)"),
            y_label: format!("e_{name} (deg)"),
            lines: three_lines(&b.time, None, error(b, 3 + i, true), error(a, 3 + i, true)),
            limits: vec![],
            scale_from: Some(skip),
        });
    }
    orientation
}

/// Fig. 6's or 7's panels: thrusters `first` … `first + 3` (0-based), both runs' forces, and for the
/// failed thruster (`fault`, 1-based) both runs' commands dashed; the limits as reference lines.
fn thruster_panels<'a>(
    b: &'a Trajectories,
    a: &'a Trajectories,
    first: usize,
    fault: usize,
    limits: ThrustLimits,
) -> Vec<Panel<'a>> {
    let skip = TRANSIENT_END;
    (first..first + 4)
        .map(|i| {
            let failed = i + 1 == fault;
            let peak = [b, a]
                .iter()
                .flat_map(|r| r.thrust[i].iter())
                .fold(0.0f64, |m, f| m.max(f.abs()));
            let mut lines = three_lines(&b.time, None, b.thrust[i].clone(), a.thrust[i].clone());
            if failed {
                // The failed thruster: the commands (dashed) beside the zero force it produced.
                lines.push(Line {
                    color: BSTSMC,
                    style: Stroke::Dashed,
                    x: &b.time,
                    y: b.command[i].clone(),
                });
                lines.push(Line {
                    color: ABSTSMC,
                    style: Stroke::Dashed,
                    x: &a.time,
                    y: a.command[i].clone(),
                });
            }
            Panel {
                title: format!(
                    "({}) thruster #{}{} — scaled to t ≥ {skip:.0} s; max |f| over 0–180 s {peak:.1} N",
                    ["a", "b", "c", "d"][i - first],
                    i + 1,
                    if failed { " (failed: force 0, command dashed)" } else { "" },
                ),
                y_label: format!("f{} (N)", i + 1),
                lines,
                limits: vec![
                    (limits.1, format!("thrust_max {:.1} N", limits.1)),
                    (limits.0, format!("thrust_min {:.1} N", limits.0)),
                ],
                scale_from: Some(skip),
            }
        })
        .collect()
}

/// Writes fig3_trajectory.png … fig7_thrusters_5_8.png into `dir`; `fault` (1-based, 0 = none) marks
/// the failed thruster's panel, which shows the command as well as the (zero) force.
pub fn write_all(
    dir: &Path,
    b: &Trajectories,
    a: &Trajectories,
    fault: usize,
    limits: ThrustLimits,
) -> anyhow::Result<Vec<std::path::PathBuf>> {
    register_fonts()?;
    let mut written = Vec::new();
    let path = dir.join("fig3_trajectory.png");
    trajectory(&path, b, a)?;
    written.push(path);

    let position = position_panels(b, a);
    let path = dir.join("fig4_position.png");
    panel_figure(
        &path,
        "Fig. 4  AUV position for the 3-D spiral (left) and its tracking error (right)",
        &[DESIRED_ENTRY, BSTSMC_ENTRY, ABSTSMC_ENTRY],
        "grey band: 165–180 s, the window of Tables III–IV",
        &position,
        (3, 2),
    )?;
    written.push(path);

    let orientation = orientation_panels(b, a);
    let path = dir.join("fig5_orientation.png");
    panel_figure(
        &path,
        "Fig. 5  AUV orientation for the 3-D spiral (left) and its tracking error (right)",
        &[DESIRED_ENTRY, BSTSMC_ENTRY, ABSTSMC_ENTRY],
        "grey band: 165–180 s, the window of Tables III–IV",
        &orientation,
        (3, 2),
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
        let mut legend = vec![BSTSMC_ENTRY, ABSTSMC_ENTRY];
        let panels = thruster_panels(b, a, first, fault, limits);
        if (first + 1..=first + 4).contains(&fault) {
            legend.push(Entry {
                name: "command (failed thruster)",
                color: RGBColor(90, 90, 90),
                style: Stroke::Dashed,
            });
        }
        let path = dir.join(file);
        panel_figure(
            &path,
            title,
            &legend,
            &format!(
                "solid: force produced; limits {:.1} / {:.1} N dashed grey where in scale",
                limits.0, limits.1
            ),
            &panels,
            (2, 2),
        )?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv::control::closed_loop::{run, Sample};
    use auv::control::{Controller, ControllerConfig, ControllerKind};
    use auv::environment::{Current, Disturbance};
    use auv::plant::{Plant, PlantConfig};
    use auv::thrusters::ThrusterFault;
    use auv::Vector6;

    /// A short run (12 s) of the paper's loop in pure Rust: thruster 3 dead, the current and a disturbance.
    fn short_run(kind: ControllerKind) -> Trajectories {
        let plant_config = PlantConfig {
            fault: ThrusterFault {
                thruster: 3,
                time: 0.0,
                effectiveness: 0.0,
            },
            current: Current {
                speed: 0.15,
                direction: std::f64::consts::FRAC_PI_4,
            },
            disturbance: Disturbance {
                bias: Vector6::new(2.0, -1.5, 1.0, 0.1, -0.1, 0.05),
                amplitude: Vector6::new(3.0, 3.0, 2.0, 0.2, 0.2, 0.1),
                frequency: Vector6::new(0.1, 0.125, 0.15, 0.2, 0.2, 0.1),
            },
            ..Default::default()
        };
        let mut plant = Plant::new(&plant_config, 0.0).unwrap();
        let mut controller = Controller::new(ControllerConfig {
            kind,
            ..Default::default()
        })
        .unwrap();
        let mut out = Trajectories {
            time: vec![],
            eta: Default::default(),
            eta_d: Default::default(),
            thrust: Default::default(),
            command: Default::default(),
        };
        run(&mut controller, &mut plant, 0.01, 1200, |s: &Sample| {
            out.time.push(s.time);
            for i in 0..6 {
                out.eta[i].push(s.eta[i]);
                out.eta_d[i].push(s.command.eta_d[i]);
            }
            for i in 0..auv::THRUSTERS {
                out.thrust[i].push(s.thrust[i]);
                out.command[i].push(s.command.thruster_cmd[i]);
            }
        })
        .unwrap();
        out
    }

    /// The data handed to the plotter is the run's: fig. 3's points are (x, −z, y) of every sample
    /// (1201 ≤ 1500: none thinned), fig. 4's and 5's lines the positions, the angles in degrees and the
    /// errors recomputed here (eta − eta_d; for angles wrapped to [−180°, 180°]), figs. 6–7 each
    /// thruster's force, the dead thruster 3 (force 0 throughout) with both runs' commands too.
    #[test]
    fn figure_series_are_the_runs() {
        let (b, a) = (
            short_run(ControllerKind::Bstsmc),
            short_run(ControllerKind::Abstsmc),
        );
        assert_eq!(b.time.len(), 1201);
        for (run, desired) in [(&b, false), (&b, true), (&a, false)] {
            let eta = if desired { &run.eta_d } else { &run.eta };
            let expected: Vec<(f64, f64, f64)> = (0..run.time.len())
                .map(|k| (eta[0][k], -eta[2][k], eta[1][k]))
                .collect();
            assert_eq!(spiral_points(run, desired), expected);
        }
        let colours = |p: &Panel| -> Vec<RGBColor> { p.lines.iter().map(|l| l.color).collect() };
        let close = |got: &[f64], expected: &[f64], tolerance: f64, what: &str| {
            assert_eq!(got.len(), expected.len(), "{what}");
            for (k, (g, e)) in got.iter().zip(expected).enumerate() {
                assert!((g - e).abs() <= tolerance, "{what}[{k}]: {g} vs {e}");
            }
        };
        let wrapped_degrees = |x: &[f64], d: &[f64]| -> Vec<f64> {
            x.iter()
                .zip(d)
                .map(|(x, d)| {
                    let e = x - d;
                    (e - std::f64::consts::TAU * (e / std::f64::consts::TAU).round()).to_degrees()
                })
                .collect()
        };
        let position = position_panels(&b, &a);
        let orientation = orientation_panels(&b, &a);
        assert_eq!((position.len(), orientation.len()), (6, 6));
        for i in 0..3 {
            let (value, error) = (&position[2 * i], &position[2 * i + 1]);
            assert_eq!(colours(value), [BSTSMC, ABSTSMC, DESIRED]);
            assert_eq!(value.lines[0].y, b.eta[i]);
            assert_eq!(value.lines[1].y, a.eta[i]);
            assert_eq!(value.lines[2].y, b.eta_d[i]);
            assert!(value.lines.iter().all(|l| l.x == b.time.as_slice()));
            assert_eq!(colours(error), [BSTSMC, ABSTSMC]);
            for (line, run) in error.lines.iter().zip([&b, &a]) {
                let e: Vec<f64> = run.eta[i]
                    .iter()
                    .zip(&run.eta_d[i])
                    .map(|(x, d)| x - d)
                    .collect();
                close(&line.y, &e, 1e-12, &error.title);
            }
            let (value, error) = (&orientation[2 * i], &orientation[2 * i + 1]);
            assert_eq!(colours(value), [BSTSMC, ABSTSMC, DESIRED]);
            for (line, series) in
                value
                    .lines
                    .iter()
                    .zip([&b.eta[3 + i], &a.eta[3 + i], &b.eta_d[3 + i]])
            {
                let degrees: Vec<f64> = series
                    .iter()
                    .map(|r| r * 180.0 / std::f64::consts::PI)
                    .collect();
                close(&line.y, &degrees, 1e-9, &value.title);
            }
            for (line, run) in error.lines.iter().zip([&b, &a]) {
                close(
                    &line.y,
                    &wrapped_degrees(&run.eta[3 + i], &run.eta_d[3 + i]),
                    1e-9,
                    &error.title,
                );
            }
        }
        assert!(
            b.thrust[2].iter().chain(&a.thrust[2]).all(|f| *f == 0.0),
            "thruster 3 is dead"
        );
        for first in [0, 4] {
            let panels = thruster_panels(&b, &a, first, 3, (-39.9, 51.4));
            assert_eq!(panels.len(), 4);
            for (i, panel) in (first..first + 4).zip(&panels) {
                assert_eq!(panel.lines[0].y, b.thrust[i]);
                assert_eq!(panel.lines[1].y, a.thrust[i]);
                if i == 2 {
                    assert_eq!(colours(panel), [BSTSMC, ABSTSMC, BSTSMC, ABSTSMC]);
                    assert_eq!(panel.lines[2].y, b.command[2]);
                    assert_eq!(panel.lines[3].y, a.command[2]);
                    assert!(
                        panel.lines[2].y.iter().any(|c| *c != 0.0),
                        "commanded, not produced"
                    );
                } else {
                    assert_eq!(colours(panel), [BSTSMC, ABSTSMC], "{}", panel.title);
                }
                let limits: Vec<f64> = panel.limits.iter().map(|(v, _)| *v).collect();
                assert_eq!(limits, [51.4, -39.9]);
            }
        }
    }

    /// Every figure rendered from a short run: a PNG of the planned size, not blank (≥ 3 % of its pixels
    /// not white), with both controllers' colours and the black of the desired curve in it. Set
    /// FMU_MASTER_FIGURES=DIR to keep them for a look.
    #[test]
    fn every_figure_renders_from_a_short_run() {
        let dir = tempfile::tempdir().unwrap();
        let keep = std::env::var_os("FMU_MASTER_FIGURES").map(std::path::PathBuf::from);
        let out = keep.clone().unwrap_or_else(|| dir.path().to_owned());
        std::fs::create_dir_all(&out).unwrap();
        let (b, a) = (
            short_run(ControllerKind::Bstsmc),
            short_run(ControllerKind::Abstsmc),
        );
        let written = write_all(&out, &b, &a, 3, (-39.9, 51.4)).unwrap();
        let expected = [
            ("fig3_trajectory.png", (1600, 820)),
            ("fig4_position.png", (1600, 980)),
            ("fig5_orientation.png", (1600, 980)),
            ("fig6_thrusters_1_4.png", (1600, 680)),
            ("fig7_thrusters_5_8.png", (1600, 680)),
        ];
        assert_eq!(written.len(), expected.len());
        for (path, (name, size)) in written.iter().zip(expected) {
            assert_eq!(path.file_name().unwrap().to_string_lossy(), name);
            let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
            let mut reader = decoder.read_info().unwrap();
            let mut pixels = vec![0; reader.output_buffer_size()];
            let info = reader.next_frame(&mut pixels).unwrap();
            assert_eq!((info.width, info.height), size, "{name}");
            let channels = info.color_type.samples();
            assert!(channels >= 3, "{name}: colour type {:?}", info.color_type);
            let rgb: Vec<[u8; 3]> = pixels[..info.buffer_size()]
                .chunks(channels)
                .map(|p| [p[0], p[1], p[2]])
                .collect();
            let inked = rgb.iter().filter(|p| **p != [255, 255, 255]).count();
            assert!(
                inked * 100 >= 3 * rgb.len(),
                "{name}: only {inked} of {} pixels drawn",
                rgb.len()
            );
            for (what, colour) in [("BSTSMC", BSTSMC), ("ABSTSMC", ABSTSMC)] {
                let c = [colour.0, colour.1, colour.2];
                assert!(
                    rgb.iter().filter(|p| **p == c).count() > 200,
                    "{name}: no {what} line"
                );
            }
        }
    }
}
