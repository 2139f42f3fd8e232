//! Tables I–VI of the paper from two runs (design.md §8): tracking MaxAE and MIAE per DOF over
//! [0, 165] s (I, II) and [165, 180] s (III, IV), thrust max |f| and mean integral |f| per thruster over
//! [0, 180] s (V, VI); each as BSTSMC, ABSTSMC and % relative to BSTSMC, with the paper's numbers
//! beside ours where it gives them.

use std::fmt::Write;

use auv::metrics::{self, MetricsError, Window};
use auv::THRUSTERS;

use super::published::{PublishedRow, TABLE_II, TABLE_III, TABLE_V};
use super::Trajectories;

/// A metric of a sampled signal over a window (`metrics::max_abs` or `metrics::mean_integral_abs`).
type Statistic = fn(&[f64], &[f64], Window) -> Result<f64, MetricsError>;

/// One row: our BSTSMC and ABSTSMC values.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub label: String,
    pub bstsmc: f64,
    pub abstsmc: f64,
}

impl Row {
    /// (ABSTSMC − BSTSMC) / BSTSMC in %, as the paper's last column; None when BSTSMC is 0.
    pub fn relative_percent(&self) -> Option<f64> {
        (self.bstsmc != 0.0).then(|| (self.abstsmc - self.bstsmc) / self.bstsmc * 100.0)
    }
}

/// One of Tables I–VI.
pub struct Table {
    pub number: &'static str,
    pub title: &'static str,
    pub row_header: &'static str,
    pub rows: Vec<Row>,
    pub published: Option<&'static [PublishedRow]>,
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
            let mut values = [0.0; 2];
            for (value, run) in values.iter_mut().zip(runs) {
                let error = metrics::tracking_error(dof, &run.eta[dof], &run.eta_d[dof]);
                let raw = statistic(&run.time, &error, window)?;
                *value = if dof >= 3 { raw.to_degrees() } else { raw };
            }
            Ok(Row {
                label: DOF_LABELS[dof].to_owned(),
                bstsmc: values[0],
                abstsmc: values[1],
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
            Ok(Row {
                label,
                bstsmc: statistic(&runs[0].time, &runs[0].thrust[i], window)?,
                abstsmc: statistic(&runs[1].time, &runs[1].thrust[i], window)?,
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
    Ok(vec![
        Table {
            number: "I",
            title: "Tracking errors (MaxAE), 0–165 s",
            row_header: "position and orientation",
            rows: tracking_rows(runs, transient, metrics::max_abs)?,
            published: None,
        },
        Table {
            number: "II",
            title: "Tracking errors (MIAE), 0–165 s",
            row_header: "position and orientation",
            rows: tracking_rows(runs, transient, metrics::mean_integral_abs)?,
            published: Some(&TABLE_II),
        },
        Table {
            number: "III",
            title: "Steady-state tracking errors (MaxAE), 165–180 s",
            row_header: "position and orientation",
            rows: tracking_rows(runs, steady, metrics::max_abs)?,
            published: Some(&TABLE_III),
        },
        Table {
            number: "IV",
            title: "Steady-state tracking errors (MIAE), 165–180 s",
            row_header: "position and orientation",
            rows: tracking_rows(runs, steady, metrics::mean_integral_abs)?,
            published: None,
        },
        Table {
            number: "V",
            title: "Max absolute value of thruster forces (N), 0–180 s",
            row_header: "Thruster No.",
            rows: thrust_rows(runs, whole, fault, metrics::max_abs)?,
            published: Some(&TABLE_V),
        },
        Table {
            number: "VI",
            title: "Mean integral absolute value of thruster forces (N), 0–180 s",
            row_header: "Thruster No.",
            rows: thrust_rows(runs, whole, fault, metrics::mean_integral_abs)?,
            published: None,
        },
    ])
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
            format!("{:.4}", row.bstsmc),
            format!("{:.4}", row.abstsmc),
            percent(row.relative_percent()),
        ];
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

fn note(table: &Table) -> &'static str {
    if table.published.is_some() {
        ""
    } else {
        "The paper's text (our copy) has no numbers for this table; only ours are shown."
    }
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
        };
        assert_eq!(percent(row.relative_percent()), "-60.20");
        assert_eq!(
            Row {
                label: "3".into(),
                bstsmc: 0.0,
                abstsmc: 0.0
            }
            .relative_percent(),
            None
        );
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
