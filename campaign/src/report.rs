//! What a sweep leaves beside runs.csv: `summary.md` (tables for people), `summary.json` (the same
//! numbers for programs and tests) and PNG figures (plotters, DejaVu Sans embedded):
//! - `distributions.png`: per headline metric, each arm's box (quartiles, median) and whiskers to the
//!   best and worst run;
//! - `paired.png`: per headline metric, the mean paired difference of each arm against the first, in %
//!   of the first arm's mean, with its 95 % bootstrap interval;
//! - `sensitivity_<metric>.png`: the metric against each factor, one colour per arm (a log axis for
//!   log-uniform factors and lists of positive values spanning more than two decades), the arms'
//!   legend in a strip above the panels (never on the data).
//!
//! Axes and the metric tables carry the [`Units`] the caller gives: `miae_x [m]`, `omega1` (no unit
//! known), `damping_scale [×]`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::file::{Campaign, CampaignError};
use crate::results::{RunRow, Status};
use crate::stats::{summarize, Summary};
use crate::units::{label, Units};

const FONT: &str = "sans-serif";
const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
];

fn fonts() -> Result<(), String> {
    plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "the embedded DejaVu Sans font could not be loaded".to_owned())?;
    plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold())
        .map_err(|_| "the embedded DejaVu Sans Bold font could not be loaded".to_owned())
}

fn num(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e4).contains(&a) {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

fn percent(v: f64) -> String {
    if v.is_finite() {
        format!("{:.0} %", v * 100.0)
    } else {
        "–".into()
    }
}

/// summary.md.
pub fn markdown(
    campaign: &Campaign,
    summary: &Summary,
    rows: &[RunRow],
    headline: &[String],
    units: &Units,
    figures: &[PathBuf],
) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Campaign summary: {}\n", campaign.path.display());
    let _ = writeln!(
        md,
        "{} runs ({} samples × {} arm{}), plan {:?}, seed {}. Lower is better for every metric. Paired \
         differences are over the samples where both runs are ok; the interval is the 95 % percentile \
         bootstrap of the mean ({} resamples).\n",
        summary.runs,
        summary.samples,
        summary.counts.len(),
        if summary.counts.len() == 1 { "" } else { "s" },
        campaign.plan,
        campaign.seed,
        summary.bootstrap_resamples
    );
    md.push_str("| arm | runs | ok | error | diverged |\n|---|---:|---:|---:|---:|\n");
    for c in &summary.counts {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            c.arm, c.runs, c.ok, c.error, c.diverged
        );
    }
    let unit = |metric: &str| {
        let m = summary.metrics.iter().position(|s| s.metric == metric);
        m.and_then(|m| units.metric(m)).unwrap_or_default()
    };
    let table = |md: &mut String, names: &[&crate::stats::MetricStats]| {
        md.push_str("\n| metric | unit |");
        let arms = &names[0].arms;
        for a in arms {
            let _ = write!(md, " {} median [IQR] worst |", a.arm);
        }
        for p in &names[0].paired {
            let _ = write!(
                md,
                " {} mean [95 % CI] | median rel. | wins |",
                p.comparison
            );
        }
        md.push_str("\n|---|---|");
        for _ in arms {
            md.push_str("---|");
        }
        for _ in &names[0].paired {
            md.push_str("---|---:|---:|");
        }
        md.push('\n');
        for m in names {
            let _ = write!(md, "| {} | {} |", m.metric, unit(&m.metric));
            for a in &m.arms {
                let _ = write!(
                    md,
                    " {} [{}, {}] {} |",
                    num(a.median),
                    num(a.q25),
                    num(a.q75),
                    num(a.worst)
                );
            }
            for p in &m.paired {
                let rel = if p.median_relative_percent.is_finite() {
                    format!("{:+.1} %", p.median_relative_percent)
                } else {
                    "–".into()
                };
                let _ = write!(
                    md,
                    " {} [{}, {}] | {} | {} |",
                    num(p.mean),
                    num(p.ci_low),
                    num(p.ci_high),
                    rel,
                    percent(p.wins)
                );
            }
            md.push('\n');
        }
    };
    if !summary.metrics.is_empty() {
        let head: Vec<&crate::stats::MetricStats> = summary
            .metrics
            .iter()
            .filter(|m| headline.contains(&m.metric))
            .collect();
        if !head.is_empty() {
            md.push_str("\n## Headline metrics\n");
            table(&mut md, &head);
        }
        md.push_str("\n## All metrics\n");
        let all: Vec<&crate::stats::MetricStats> = summary.metrics.iter().collect();
        table(&mut md, &all);
    }
    let failures: Vec<&RunRow> = rows.iter().filter(|r| r.status != Status::Ok).collect();
    if !failures.is_empty() {
        let _ = writeln!(
            md,
            "\n## Runs that are not ok ({}; first 20)\n",
            failures.len()
        );
        md.push_str("| run | status | unit | time | message |\n|---:|---|---|---:|---|\n");
        for r in failures.iter().take(20) {
            let (unit, time, message) = match &r.status {
                Status::Error {
                    unit,
                    time,
                    message,
                } => (unit.clone().unwrap_or_default(), *time, message.as_str()),
                Status::Diverged { time, message } => (String::new(), *time, message.as_str()),
                Status::Ok => unreachable!(),
            };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} |",
                r.id,
                r.status.name(),
                unit,
                time.map(num).unwrap_or_default(),
                message.replace('|', "\\|")
            );
        }
    }
    if !figures.is_empty() {
        md.push_str("\n## Figures\n\n");
        for f in figures {
            let name = f
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let _ = writeln!(md, "![{name}]({name})");
        }
    }
    md
}

/// Writes runs.parquet (the rows, typed), summary.md, summary.json and the figures into `out`; returns
/// the summary. `units` label the axes and the tables (per metric name and per factor; see
/// [`Units::load`]).
pub fn write(
    out: &Path,
    campaign: &Campaign,
    names: &[String],
    rows: &[RunRow],
    headline: &[String],
    units: &Units,
) -> Result<Summary, CampaignError> {
    crate::parquet::write(&out.join("runs.parquet"), campaign, names, rows)?;
    let summary = summarize(campaign, names, rows);
    let io = |path: &Path, e: String| CampaignError::new(path, "", e);
    let json = serde_json::to_string_pretty(&summary).map_err(|e| io(out, e.to_string()))?;
    let json_path = out.join("summary.json");
    std::fs::write(&json_path, json + "\n").map_err(|e| io(&json_path, e.to_string()))?;
    let headline: Vec<String> = headline
        .iter()
        .filter(|h| names.contains(h))
        .cloned()
        .collect();
    let figures =
        figures(out, campaign, names, rows, &summary, &headline, units).map_err(|e| io(out, e))?;
    let md_path = out.join("summary.md");
    std::fs::write(
        &md_path,
        markdown(campaign, &summary, rows, &headline, units, &figures),
    )
    .map_err(|e| io(&md_path, e.to_string()))?;
    Ok(summary)
}

fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> String + '_ {
    move |e| format!("drawing {}: {e}", path.display())
}

fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let margin = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-9)
    };
    (lo - margin, hi + margin)
}

fn grid(n: usize) -> (usize, usize) {
    let columns = (n as f64).sqrt().ceil().max(1.0) as usize;
    (n.div_ceil(columns).max(1), columns)
}

fn figures(
    out: &Path,
    campaign: &Campaign,
    names: &[String],
    rows: &[RunRow],
    summary: &Summary,
    headline: &[String],
    units: &Units,
) -> Result<Vec<PathBuf>, String> {
    if headline.is_empty() || rows.is_empty() {
        return Ok(Vec::new());
    }
    fonts()?;
    let mut written = Vec::new();
    let labels = campaign.arm_labels();
    let stats: Vec<&crate::stats::MetricStats> = headline
        .iter()
        .filter_map(|h| summary.metrics.iter().find(|m| &m.metric == h))
        .collect();
    let metric_label = |metric: &str| {
        let m = names.iter().position(|n| n == metric);
        label(metric, m.and_then(|m| units.metric(m)))
    };

    // Distributions: box per arm.
    let path = out.join("distributions.png");
    {
        let (r, c) = grid(stats.len());
        let root = BitMapBackend::new(&path, (420 * c as u32, 340 * r as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(err(&path))?;
        for (area, m) in root.split_evenly((r, c)).iter().zip(&stats) {
            box_panel(area, m, &metric_label(&m.metric), &labels, &path)?;
        }
        root.present().map_err(err(&path))?;
        drop(root);
    }
    written.push(path);

    // Paired differences in % of the first arm's mean.
    if labels.len() > 1 {
        let path = out.join("paired.png");
        paired_figure(&path, &stats, &labels)?;
        written.push(path);
    }

    // Sensitivity: metric against each factor.
    if !campaign.factors.is_empty() {
        for name in headline {
            let m = names.iter().position(|n| n == name).expect("filtered");
            let path = out.join(format!(
                "sensitivity_{}.png",
                name.replace(|c: char| !c.is_ascii_alphanumeric() && c != '_', "_")
            ));
            let (r, c) = grid(campaign.factors.len());
            let strip = if labels.len() > 1 { LEGEND_STRIP } else { 0 };
            let root = BitMapBackend::new(&path, (400 * c as u32, 320 * r as u32 + strip))
                .into_drawing_area();
            root.fill(&WHITE).map_err(err(&path))?;
            let (top, panels) = root.split_vertically(strip);
            if strip > 0 {
                let title = campaign.paired.as_ref().map(|p| p.name.as_str());
                legend_strip(&top, title, &labels, &path)?;
            }
            let y_label = metric_label(name);
            for (f, area) in panels
                .split_evenly((r, c))
                .iter()
                .enumerate()
                .take(campaign.factors.len())
            {
                let x_label = label(&campaign.factors[f].name, units.factor(f));
                sensitivity_panel(area, campaign, rows, f, m, &x_label, &y_label, &path)?;
            }
            root.present().map_err(err(&path))?;
            drop((root, top, panels));
            written.push(path);
        }
    }
    Ok(written)
}

fn box_panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    m: &crate::stats::MetricStats,
    y_label: &str,
    labels: &[String],
    path: &Path,
) -> Result<(), String> {
    let (lo, hi) = span(
        m.arms
            .iter()
            .flat_map(|a| [a.worst, a.q25, a.median, a.q75])
            .chain(std::iter::once(0.0)),
    );
    let n = labels.len();
    let mut chart = ChartBuilder::on(area)
        .caption(&m.metric, (FONT, 18).into_font())
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(75)
        .build_cartesian_2d(-0.5f64..n as f64 - 0.5, lo..hi)
        .map_err(err(path))?;
    let names = labels.to_vec();
    chart
        .configure_mesh()
        .x_labels(n)
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < names.len() {
                names[i as usize].clone()
            } else {
                String::new()
            }
        })
        .disable_x_mesh()
        .y_desc(y_label)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(err(path))?;
    for (i, a) in m.arms.iter().enumerate() {
        if a.n == 0 {
            continue;
        }
        let x = i as f64;
        let color = COLORS[i % COLORS.len()];
        chart
            .draw_series([
                Rectangle::new(
                    [(x - 0.25, a.q25), (x + 0.25, a.q75)],
                    color.mix(0.3).filled(),
                ),
                Rectangle::new(
                    [(x - 0.25, a.q25), (x + 0.25, a.q75)],
                    color.stroke_width(2),
                ),
            ])
            .map_err(err(path))?;
        chart
            .draw_series([
                PathElement::new(
                    vec![(x - 0.25, a.median), (x + 0.25, a.median)],
                    BLACK.stroke_width(2),
                ),
                PathElement::new(vec![(x, a.q75), (x, a.worst)], color.stroke_width(1)),
                PathElement::new(
                    vec![(x - 0.1, a.worst), (x + 0.1, a.worst)],
                    color.stroke_width(1),
                ),
            ])
            .map_err(err(path))?;
    }
    Ok(())
}

fn paired_figure(
    path: &Path,
    stats: &[&crate::stats::MetricStats],
    labels: &[String],
) -> Result<(), String> {
    let rows = stats.len();
    let root = BitMapBackend::new(
        path,
        (900, 120 + 60 * rows as u32 * (labels.len() as u32 - 1)),
    )
    .into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    // Each (metric, comparison) a row; values in % of the first arm's mean.
    let mut items = Vec::new();
    for m in stats {
        let base = m.arms[0].mean;
        for (k, p) in m.paired.iter().enumerate() {
            let scale = if base != 0.0 && base.is_finite() {
                100.0 / base
            } else {
                f64::NAN
            };
            items.push((
                format!("{} ({})", m.metric, p.comparison),
                k + 1,
                p.mean * scale,
                p.ci_low * scale,
                p.ci_high * scale,
            ));
        }
    }
    let (lo, hi) = span(
        items
            .iter()
            .flat_map(|i| [i.2, i.3, i.4])
            .chain(std::iter::once(0.0)),
    );
    let count = items.len();
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "paired difference, % of the first arm's mean (95 % bootstrap CI)",
            (FONT, 18).into_font(),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(300)
        .build_cartesian_2d(lo..hi, -0.5f64..count as f64 - 0.5)
        .map_err(err(path))?;
    let names: Vec<String> = items.iter().map(|i| i.0.clone()).collect();
    chart
        .configure_mesh()
        .y_labels(count)
        .y_label_formatter(&|y| {
            let i = y.round();
            if (y - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < names.len() {
                names[count - 1 - i as usize].clone()
            } else {
                String::new()
            }
        })
        .x_desc("%")
        .disable_y_mesh()
        .label_style((FONT, 13))
        .draw()
        .map_err(err(path))?;
    chart
        .draw_series([PathElement::new(
            vec![(0.0, -0.5), (0.0, count as f64 - 0.5)],
            BLACK.stroke_width(1),
        )])
        .map_err(err(path))?;
    for (i, (_, arm, mean, low, high)) in items.iter().enumerate() {
        let y = (count - 1 - i) as f64;
        let color = COLORS[arm % COLORS.len()];
        if !mean.is_finite() {
            continue;
        }
        chart
            .draw_series([
                PathElement::new(vec![(*low, y), (*high, y)], color.stroke_width(3)),
                PathElement::new(
                    vec![(*low, y - 0.15), (*low, y + 0.15)],
                    color.stroke_width(2),
                ),
                PathElement::new(
                    vec![(*high, y - 0.15), (*high, y + 0.15)],
                    color.stroke_width(2),
                ),
            ])
            .map_err(err(path))?;
        chart
            .draw_series([Circle::new((*mean, y), 5, color.filled())])
            .map_err(err(path))?;
    }
    root.present().map_err(err(path))?;
    Ok(())
}

/// The height (px) of the legend strip above the sensitivity panels.
const LEGEND_STRIP: u32 = 34;

/// One legend for the whole figure, centred in `area` (a strip outside every panel): `title:` then a
/// marker and the label of each arm in its colour (the panels' markers, larger).
fn legend_strip(
    area: &DrawingArea<BitMapBackend, Shift>,
    title: Option<&str>,
    labels: &[String],
    path: &Path,
) -> Result<(), String> {
    let anchor = plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Left,
        plotters::style::text_anchor::VPos::Center,
    );
    let font = TextStyle::from((FONT, 14).into_font()).pos(anchor);
    let bold = TextStyle::from((FONT, 14).into_font().style(FontStyle::Bold)).pos(anchor);
    let width = |text: &str, font: &TextStyle| -> Result<i32, String> {
        Ok(area.estimate_text_size(text, font).map_err(err(path))?.0 as i32)
    };
    const MARKER: i32 = 14; // the marker and the gap after it
    const GAP: i32 = 24; // between entries
    let title = title.map(|t| format!("{t}:"));
    let mut total = 0;
    if let Some(t) = &title {
        total += width(t, &bold)? + GAP / 2;
    }
    for l in labels {
        total += MARKER + width(l, &font)? + GAP;
    }
    total -= GAP;
    let (w, h) = area.dim_in_pixel();
    let y = h as i32 / 2;
    let mut x = (w as i32 - total).max(0) / 2;
    if let Some(t) = &title {
        area.draw(&Text::new(t.clone(), (x, y), bold.clone()))
            .map_err(err(path))?;
        x += width(t, &bold)? + GAP / 2;
    }
    for (a, l) in labels.iter().enumerate() {
        let color = COLORS[a % COLORS.len()];
        area.draw(&Circle::new((x + 4, y), 5, color.filled()))
            .map_err(err(path))?;
        x += MARKER;
        area.draw(&Text::new(l.clone(), (x, y), font.clone()))
            .map_err(err(path))?;
        x += width(l, &font)? + GAP;
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn sensitivity_panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    campaign: &Campaign,
    rows: &[RunRow],
    f: usize,
    m: usize,
    x_label: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), String> {
    // A non-finite factor value has no place on an axis (an infinite log axis never ends drawing).
    let points: Vec<(usize, f64, f64)> = rows
        .iter()
        .filter(|r| r.status == Status::Ok && r.metrics[m].is_finite() && r.values[f].is_finite())
        .map(|r| (r.arm, r.values[f], r.metrics[m]))
        .collect();
    let (xlo, xhi) = span(points.iter().map(|p| p.1));
    let (ylo, yhi) = span(points.iter().map(|p| p.2));
    let positive = points.iter().all(|p| p.1 > 0.0);
    let (min, max) = points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
        (a.min(p.1), b.max(p.1))
    });
    // A log axis for log-uniform factors and for lists of positive values spanning over two decades
    // (not for a uniform range that merely starts near 0).
    let log = positive
        && !points.is_empty()
        && match &campaign.factors[f].distribution {
            crate::plan::Distribution::LogUniform { .. } => true,
            crate::plan::Distribution::Values(_) => max / min > 100.0,
            _ => false,
        };
    let arms = campaign.arms();
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(8)
        .margin_right(16)
        .x_label_area_size(45)
        .y_label_area_size(75);
    macro_rules! scatter {
        ($chart:expr) => {{
            let chart = &mut $chart;
            chart
                .configure_mesh()
                .x_desc(x_label)
                .y_desc(y_label)
                .label_style((FONT, 12))
                .axis_desc_style((FONT, 13))
                .draw()
                .map_err(err(path))?;
            for a in 0..arms {
                let color = COLORS[a % COLORS.len()];
                chart
                    .draw_series(
                        points
                            .iter()
                            .filter(|p| p.0 == a)
                            .map(|p| Circle::new((p.1, p.2), 2, color.mix(0.6).filled())),
                    )
                    .map_err(err(path))?;
            }
        }};
    }
    if log {
        let mut chart = builder
            .build_cartesian_2d((min * 0.8..max * 1.25).log_scale(), ylo..yhi)
            .map_err(err(path))?;
        scatter!(chart);
    } else {
        let mut chart = builder
            .build_cartesian_2d(xlo..xhi, ylo..yhi)
            .map_err(err(path))?;
        scatter!(chart);
    }
    Ok(())
}
