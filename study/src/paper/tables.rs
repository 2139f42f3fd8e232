//! Tables I–VI of the paper from two runs (design.md §8): tracking MaxAE and MIAE per DOF over
//! [0, 165] s (I, II) and [165, 180] s (III, IV), thrust max |f| and mean integral |f| per thruster over
//! [0, 180] s (V, VI); each as BSTSMC, ABSTSMC and % relative to BSTSMC, with the paper's numbers
//! beside ours where it gives them. Tables whose window starts before [`TRANSIENT_END`] also show the same
//! metric with the first 5 s excluded: the vehicle starts at rest at the origin, 0.2 m from a reference
//! already moving at 0.8 m/s, so Table I's z maximum is the initial offset and Table V's maxima are the
//! thrust limits of the first 0.2 s — the same for both controllers; the late columns show the tracking.

use std::fmt::Write;

use auv::metrics::{self, MetricsError, Window};
use auv::THRUSTERS;

use super::published::{PublishedRow, TABLE_II, TABLE_III, TABLE_V};
use super::Trajectories;

/// A metric of a sampled signal over a window (`metrics::max_abs` or `metrics::mean_integral_abs`).
type Statistic = fn(&[f64], &[f64], Window) -> Result<f64, MetricsError>;

/// The start transient excluded from the late columns (s).
pub const TRANSIENT_END: f64 = 5.0;

/// One row: our BSTSMC and ABSTSMC values, and the same with the start transient excluded.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub label: String,
    pub bstsmc: f64,
    pub abstsmc: f64,
    /// (BSTSMC, ABSTSMC) over the table's window with t < [`TRANSIENT_END`] left out; None when the window
    /// starts after it.
    pub late: Option<(f64, f64)>,
}

/// (a − b) / b in %; None when b is 0.
fn relative(b: f64, a: f64) -> Option<f64> {
    (b != 0.0).then(|| (a - b) / b * 100.0)
}

impl Row {
    /// (ABSTSMC − BSTSMC) / BSTSMC in %, as the paper's last column; None when BSTSMC is 0.
    pub fn relative_percent(&self) -> Option<f64> {
        relative(self.bstsmc, self.abstsmc)
    }

    /// The same for the late columns.
    pub fn late_relative_percent(&self) -> Option<f64> {
        self.late.and_then(|(b, a)| relative(b, a))
    }
}

/// One of Tables I–VI.
pub struct Table {
    pub number: &'static str,
    pub title: &'static str,
    pub row_header: &'static str,
    pub rows: Vec<Row>,
    pub published: Option<&'static [PublishedRow]>,
    /// The window of the late columns, when the table has them.
    pub late: Option<Window>,
}

/// The table's window without the start transient, if it starts before [`TRANSIENT_END`].
fn late_window(window: Window) -> Option<Window> {
    (window.start < TRANSIENT_END).then(|| Window::new(TRANSIENT_END, window.end))
}

/// BSTSMC, ABSTSMC over the window, and both over its late part.
type Both = (f64, f64, Option<(f64, f64)>);

/// A statistic of both runs over `window` and over its late part.
fn both(
    window: Window,
    mut of: impl FnMut(usize, Window) -> Result<f64, MetricsError>,
) -> Result<Both, MetricsError> {
    let late = match late_window(window) {
        Some(w) => Some((of(0, w)?, of(1, w)?)),
        None => None,
    };
    Ok((of(0, window)?, of(1, window)?, late))
}

const DOF_LABELS: [&str; 6] = [
    "x (m)",
    "y (m)",
    "z (m)",
    "phi (deg)",
    "theta (deg)",
    "psi (deg)",
];

/// Tracking-error rows: `statistic` of e_i over `window`, angles in degrees.
fn tracking_rows(
    runs: [&Trajectories; 2],
    window: Window,
    statistic: Statistic,
) -> Result<Vec<Row>, MetricsError> {
    (0..6)
        .map(|dof| {
            let errors =
                runs.map(|run| metrics::tracking_error(dof, &run.eta[dof], &run.eta_d[dof]));
            let (bstsmc, abstsmc, late) = both(window, |k, w| {
                let raw = statistic(&runs[k].time, &errors[k], w)?;
                Ok(if dof >= 3 { raw.to_degrees() } else { raw })
            })?;
            Ok(Row {
                label: DOF_LABELS[dof].to_owned(),
                bstsmc,
                abstsmc,
                late,
            })
        })
        .collect()
}

fn thrust_rows(
    runs: [&Trajectories; 2],
    window: Window,
    fault: usize,
    statistic: Statistic,
) -> Result<Vec<Row>, MetricsError> {
    (0..THRUSTERS)
        .map(|i| {
            let label = if i + 1 == fault {
                format!("{} (Fault)", i + 1)
            } else {
                (i + 1).to_string()
            };
            let (bstsmc, abstsmc, late) = both(window, |k, w| {
                statistic(&runs[k].time, &runs[k].thrust[i], w)
            })?;
            Ok(Row {
                label,
                bstsmc,
                abstsmc,
                late,
            })
        })
        .collect()
}

/// Computes Tables I–VI. `fault` is the failed thruster (1-based, 0 = none) for the row label.
pub fn compute(
    bstsmc: &Trajectories,
    abstsmc: &Trajectories,
    fault: usize,
) -> Result<Vec<Table>, MetricsError> {
    let runs = [bstsmc, abstsmc];
    let (transient, steady, whole) = (
        Window::new(0.0, 165.0),
        Window::new(165.0, 180.0),
        Window::new(0.0, 180.0),
    );
    let mut tables = vec![
        Table {
            number: "I",
            title: "Tracking errors (MaxAE), 0–165 s",
            row_header: "position and orientation",
            rows: tracking_rows(runs, transient, metrics::max_abs)?,
            published: None,
            late: None,
        },
        Table {
            number: "II",
            title: "Tracking errors (MIAE), 0–165 s",
            row_header: "position and orientation",
            rows: tracking_rows(runs, transient, metrics::mean_integral_abs)?,
            published: Some(&TABLE_II),
            late: None,
        },
        Table {
            number: "III",
            title: "Steady-state tracking errors (MaxAE), 165–180 s",
            row_header: "position and orientation",
            rows: tracking_rows(runs, steady, metrics::max_abs)?,
            published: Some(&TABLE_III),
            late: None,
        },
        Table {
            number: "IV",
            title: "Steady-state tracking errors (MIAE), 165–180 s",
            row_header: "position and orientation",
            rows: tracking_rows(runs, steady, metrics::mean_integral_abs)?,
            published: None,
            late: None,
        },
        Table {
            number: "V",
            title: "Max absolute value of thruster forces (N), 0–180 s",
            row_header: "Thruster No.",
            rows: thrust_rows(runs, whole, fault, metrics::max_abs)?,
            published: Some(&TABLE_V),
            late: None,
        },
        Table {
            number: "VI",
            title: "Mean integral absolute value of thruster forces (N), 0–180 s",
            row_header: "Thruster No.",
            rows: thrust_rows(runs, whole, fault, metrics::mean_integral_abs)?,
            published: None,
            late: None,
        },
    ];
    for (table, window) in tables
        .iter_mut()
        .zip([transient, transient, steady, steady, whole, whole])
    {
        table.late = late_window(window);
    }
    Ok(tables)
}

/// 4 decimals as the paper prints; values below 0.01 with 3 significant digits, so that a sub-millimetre
/// error does not read as 0.0000.
fn value(v: f64) -> String {
    if v != 0.0 && v.abs() < 0.01 {
        format!("{v:.2e}")
    } else {
        format!("{v:.4}")
    }
}

fn percent(value: Option<f64>) -> String {
    value
        .map(|p| format!("{p:.2}"))
        .unwrap_or_else(|| "n/a".into())
}

/// The cells of a table: header row, then one row per DOF or thruster.
fn cells(table: &Table) -> Vec<Vec<String>> {
    let mut header = vec![
        table.row_header.to_owned(),
        "BSTSMC".into(),
        "ABSTSMC".into(),
        "% rel. BSTSMC".into(),
    ];
    if let Some(w) = table.late {
        let span = format!("{:.0}–{:.0} s", w.start, w.end);
        header.extend([
            format!("BSTSMC {span}"),
            format!("ABSTSMC {span}"),
            format!("% {span}"),
        ]);
    }
    if table.published.is_some() {
        header.extend([
            "paper BSTSMC".into(),
            "paper ABSTSMC".into(),
            "paper %".into(),
        ]);
    }
    let mut rows = vec![header];
    for (i, row) in table.rows.iter().enumerate() {
        let mut cells = vec![
            row.label.clone(),
            value(row.bstsmc),
            value(row.abstsmc),
            percent(row.relative_percent()),
        ];
        if table.late.is_some() {
            match row.late {
                Some((b, a)) => {
                    cells.extend([value(b), value(a), percent(row.late_relative_percent())])
                }
                None => cells.extend(["—".to_owned(), "—".to_owned(), "—".to_owned()]),
            }
        }
        if let Some(published) = table.published {
            match published.get(i).and_then(|p| p.values) {
                Some((b, a, p)) => cells.extend([b.to_owned(), a.to_owned(), p.to_owned()]),
                None => cells.extend(["—".to_owned(), "—".to_owned(), "—".to_owned()]),
            }
        }
        rows.push(cells);
    }
    rows
}

fn note(table: &Table) -> String {
    let mut notes = Vec::new();
    if let Some(w) = table.late {
        notes.push(format!(
            "Columns \"{:.0}–{:.0} s\": the same metric with the start transient (t < {:.0} s) excluded.",
            w.start, w.end, w.start
        ));
    }
    if table.published.is_none() {
        notes.push(
            "The paper's text (our copy) has no numbers for this table; only ours are shown."
                .into(),
        );
    }
    notes.join(" ")
}

/// Plain-text layout for the terminal.
pub fn to_text(tables: &[Table]) -> String {
    let mut out = String::new();
    for table in tables {
        let rows = cells(table);
        let widths: Vec<usize> = (0..rows[0].len())
            .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
            .collect();
        let _ = writeln!(out, "TABLE {}  {}", table.number, table.title);
        for (r, row) in rows.iter().enumerate() {
            let line: Vec<String> = row
                .iter()
                .zip(&widths)
                .enumerate()
                .map(|(c, (cell, w))| {
                    let pad = w - cell.chars().count();
                    if c == 0 {
                        format!("{cell}{}", " ".repeat(pad))
                    } else {
                        format!("{}{cell}", " ".repeat(pad))
                    }
                })
                .collect();
            let _ = writeln!(out, "  {}", line.join("  "));
            if r == 0 {
                let rule: Vec<String> = widths.iter().map(|w| "-".repeat(*w)).collect();
                let _ = writeln!(out, "  {}", rule.join("  "));
            }
        }
        let text = note(table);
        if !text.is_empty() {
            let _ = writeln!(out, "  ({text})");
        }
        out.push('\n');
    }
    out
}

/// Markdown for tables.md.
pub fn to_markdown(tables: &[Table], preamble: &str) -> String {
    let mut out = String::from(preamble);
    for table in tables {
        let rows = cells(table);
        let _ = writeln!(out, "\n## Table {}: {}\n", table.number, table.title);
        let _ = writeln!(out, "| {} |", rows[0].join(" | "));
        let align: Vec<&str> = (0..rows[0].len())
            .map(|c| if c == 0 { ":--" } else { "--:" })
            .collect();
        let _ = writeln!(out, "| {} |", align.join(" | "));
        for row in &rows[1..] {
            let _ = writeln!(out, "| {} |", row.join(" | "));
        }
        let text = note(table);
        if !text.is_empty() {
            let _ = writeln!(out, "\n{text}");
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_percent_is_the_papers_column() {
        // Table II, x: (0.0119 − 0.0299) / 0.0299 = −60.20 %.
        let row = Row {
            label: "x".into(),
            bstsmc: 0.0299,
            abstsmc: 0.0119,
            late: Some((2.0, 1.5)),
        };
        assert_eq!(percent(row.late_relative_percent()), "-25.00");
        assert_eq!(percent(row.relative_percent()), "-60.20");
        assert_eq!(
            Row {
                label: "3".into(),
                bstsmc: 0.0,
                abstsmc: 0.0,
                late: None,
            }
            .relative_percent(),
            None
        );
    }

    /// The late columns leave out exactly t < 5 s: a tracking error of 0.01 m with a 0.2 m spike at t = 1 s
    /// (BSTSMC) / 0.3 m (ABSTSMC) has MaxAE 0.2 / 0.3 over [0, 165] s but 0.01 over [5, 165] s; MIAE over
    /// [5, 165] s is 0.01 exactly (a constant), over [0, 165] s the spike's trapezoid adds
    /// (0.19 or 0.29 m × 1 s sample spacing) / 165 s. Table III/IV windows start at 165 s: no late columns.
    #[test]
    fn late_columns_exclude_the_first_five_seconds() {
        let run = |spike: f64| {
            let time: Vec<f64> = (0..=180).map(f64::from).collect();
            let eta_d: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; time.len()]);
            let mut eta = eta_d.clone();
            for e in eta.iter_mut().take(3) {
                e.iter_mut().for_each(|v| *v = 0.01);
                e[1] = spike;
            }
            let thrust: [Vec<f64>; THRUSTERS] = std::array::from_fn(|_| vec![1.0; time.len()]);
            Trajectories {
                time,
                eta,
                eta_d,
                command: thrust.clone(),
                thrust,
            }
        };
        let tables = compute(&run(0.2), &run(0.3), 3).unwrap();
        let x = &tables[0].rows[0];
        assert_eq!((x.bstsmc, x.abstsmc), (0.2, 0.3));
        assert_eq!(x.late, Some((0.01, 0.01)));
        let miae = &tables[1].rows[0];
        assert!((miae.bstsmc - (0.01 + 0.19 / 165.0)).abs() < 1e-15);
        assert!((miae.abstsmc - (0.01 + 0.29 / 165.0)).abs() < 1e-15);
        let (b, a) = miae.late.unwrap();
        assert!((b - 0.01).abs() < 1e-15 && (a - 0.01).abs() < 1e-15);
        assert_eq!(tables[0].late, Some(Window::new(5.0, 165.0)));
        assert!(tables[2].late.is_none() && tables[2].rows[0].late.is_none());
        assert_eq!(tables[4].late, Some(Window::new(5.0, 180.0)));
        let text = to_text(&tables);
        assert!(text.contains("BSTSMC 5–165 s"), "{text}");
    }

    #[test]
    fn published_percentages_agree_with_published_values() {
        // A transcription check: each printed % must follow from the printed values (to the rounding
        // of 4-decimal inputs).
        for row in TABLE_II.iter().chain(&TABLE_III).chain(&TABLE_V) {
            if let Some((b, a, p)) = row.values {
                let (b, a, p): (f64, f64, f64) =
                    (b.parse().unwrap(), a.parse().unwrap(), p.parse().unwrap());
                let computed = (a - b) / b * 100.0;
                assert!(
                    (computed - p).abs() < 0.2,
                    "{}: {computed} vs printed {p}",
                    row.label
                );
            }
        }
    }
}
