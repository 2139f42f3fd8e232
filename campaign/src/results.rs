//! `runs.csv`: one row per run, sorted by run id once the campaign is complete.
//!
//! ```text
//! run,sample,<factor names…>,[<paired name>,arm,]status,unit,time,message,<metric names…>
//! ```
//!
//! - `run`, `sample`: integers; the paired factor's value and the arm's label when there is one.
//! - `status`: `ok`, `error` (the run stopped: `unit` and `time` say where, `message` what the unit or
//!   the scenario said) or `diverged` (it finished, but its signals left a sensible range: `time` is
//!   the first bad sample). The metric fields are empty for `error` rows.
//! - Numbers are written in the shortest form that reads back to the same f64 (as `results.csv`);
//!   text fields are quoted as RFC 4180 says.
//!
//! Nothing in a row depends on the machine, the number of workers or the order they finish in, so the
//! same campaign gives the same file, bit for bit. Wall times, which do, go to `timing.csv`
//! (`run,worker,wall_s`).

// 14 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::fmt::Write as _;

use crate::file::{Campaign, CampaignError};

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    Ok,
    Error {
        unit: Option<String>,
        time: Option<f64>,
        message: String,
    },
    Diverged {
        time: Option<f64>,
        message: String,
    },
}

impl Status {
    pub fn name(&self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Error { .. } => "error",
            Status::Diverged { .. } => "diverged",
        }
    }

    /// The row's `unit`, `time` and `message` fields (each absent where the status has none).
    pub fn fields(&self) -> (Option<&str>, Option<f64>, Option<&str>) {
        match self {
            Status::Ok => (None, None, None),
            Status::Error {
                unit,
                time,
                message,
            } => (unit.as_deref(), *time, Some(message.as_str())),
            Status::Diverged { time, message } => (None, *time, Some(message.as_str())),
        }
    }
}

/// One run's row.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    pub id: usize,
    pub sample: usize,
    pub arm: usize,
    /// The factors' values.
    pub values: Vec<f64>,
    pub paired: Option<f64>,
    pub status: Status,
    /// One per metric name (NaN for `error` rows, whose metric fields are written empty).
    pub metrics: Vec<f64>,
    /// Wall time of the run in s (not in runs.csv: see the module doc).
    pub wall_time: f64,
}

/// The fixed columns between the factors and the metrics.
const STATUS_COLUMNS: [&str; 4] = ["status", "unit", "time", "message"];

/// The header line of runs.csv (with its newline).
pub fn header(campaign: &Campaign, metric_names: &[String]) -> String {
    let mut columns: Vec<String> = vec!["run".into(), "sample".into()];
    columns.extend(campaign.factors.iter().map(|f| f.name.clone()));
    if let Some(paired) = &campaign.paired {
        columns.push(paired.name.clone());
        columns.push("arm".into());
    }
    columns.extend(STATUS_COLUMNS.map(String::from));
    columns.extend(metric_names.iter().map(|n| quote(n)));
    let mut line = columns.join(",");
    line.push('\n');
    line
}

fn quote(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

fn number(out: &mut String, buffer: &mut zmij::Buffer, value: f64) {
    out.push_str(buffer.format(value));
}

/// One row of runs.csv (with its newline). `labels` are the campaign's arm labels.
pub fn format_row(row: &RunRow, labels: &[String]) -> String {
    let mut out = String::with_capacity(64 + 24 * (row.values.len() + row.metrics.len()));
    let mut buffer = zmij::Buffer::new();
    let _ = write!(out, "{},{}", row.id, row.sample);
    for &v in &row.values {
        out.push(',');
        number(&mut out, &mut buffer, v);
    }
    if let Some(p) = row.paired {
        out.push(',');
        number(&mut out, &mut buffer, p);
        out.push(',');
        out.push_str(labels.get(row.arm).map_or("", String::as_str));
    }
    out.push(',');
    out.push_str(row.status.name());
    let (unit, time, message) = row.status.fields();
    out.push(',');
    out.push_str(&quote(unit.unwrap_or("")));
    out.push(',');
    if let Some(t) = time {
        number(&mut out, &mut buffer, t);
    }
    out.push(',');
    // One line per row: a multi-line message is joined.
    out.push_str(&quote(&message.unwrap_or("").replace(['\r', '\n'], " ")));
    let error = matches!(row.status, Status::Error { .. });
    for &m in &row.metrics {
        out.push(',');
        if !error {
            number(&mut out, &mut buffer, m);
        }
    }
    out.push('\n');
    out
}

/// Splits one CSV line into fields (RFC 4180 quoting).
fn split_line(line: &str) -> Option<Vec<String>> {
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (false, ',') => fields.push(std::mem::take(&mut field)),
            (false, '"') if field.is_empty() => quoted = true,
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            (true, '"') => quoted = false,
            (_, c) => field.push(c),
        }
    }
    if quoted {
        return None;
    }
    fields.push(field);
    Some(fields)
}

/// Reads the rows of a runs.csv written for `campaign` with these metric names. The header must be
/// the campaign's (else the file belongs to another campaign); a last line without its newline (a run
/// killed mid-write) is dropped. Errors name `file` and the line.
pub fn parse_rows(
    campaign: &Campaign,
    metric_names: &[String],
    file: &std::path::Path,
    text: &str,
) -> Result<Vec<RunRow>, CampaignError> {
    let wrong =
        |line: usize, message: String| CampaignError::new(file, format!("line {line}"), message);
    let expected = header(campaign, metric_names);
    let Some(first) = text.split_inclusive('\n').next() else {
        return Ok(Vec::new());
    };
    if first != expected {
        return Err(wrong(
            1,
            format!(
                "the header is not this campaign's (factors, paired factor or metrics differ):\n    found    {}\n    expected {}",
                first.trim_end(),
                expected.trim_end()
            ),
        ));
    }
    let factors = campaign.factors.len();
    let paired = campaign.paired.is_some();
    let mut rows = Vec::new();
    for (n, line) in text.split_inclusive('\n').enumerate().skip(1) {
        let Some(line) = line.strip_suffix('\n') else {
            break; // cut short by a kill: the run is redone
        };
        let fields =
            split_line(line).ok_or_else(|| wrong(n + 1, "an unterminated quote".into()))?;
        let expected_fields = 2 + factors + 2 * usize::from(paired) + 4 + metric_names.len();
        if fields.len() != expected_fields {
            return Err(wrong(
                n + 1,
                format!("{} fields, the header has {expected_fields}", fields.len()),
            ));
        }
        let float = |i: usize| -> Result<f64, CampaignError> {
            fields[i].parse::<f64>().map_err(|_| {
                wrong(
                    n + 1,
                    format!("field {}: `{}` is not a number", i + 1, fields[i]),
                )
            })
        };
        let integer = |i: usize| -> Result<usize, CampaignError> {
            fields[i].parse::<usize>().map_err(|_| {
                wrong(
                    n + 1,
                    format!("field {}: `{}` is not a run number", i + 1, fields[i]),
                )
            })
        };
        let id = integer(0)?;
        let sample = integer(1)?;
        let values = (2..2 + factors).map(float).collect::<Result<Vec<_>, _>>()?;
        let mut at = 2 + factors;
        let (paired_value, arm) = if paired {
            let value = float(at)?;
            let labels = campaign.arm_labels();
            let arm = labels
                .iter()
                .position(|l| *l == fields[at + 1])
                .ok_or_else(|| {
                    wrong(
                        n + 1,
                        format!("`{}` is not an arm of this campaign", fields[at + 1]),
                    )
                })?;
            at += 2;
            (Some(value), arm)
        } else {
            (None, 0)
        };
        let time = if fields[at + 2].is_empty() {
            None
        } else {
            Some(float(at + 2)?)
        };
        let message = fields[at + 3].clone();
        let status = match fields[at].as_str() {
            "ok" => Status::Ok,
            "error" => Status::Error {
                unit: (!fields[at + 1].is_empty()).then(|| fields[at + 1].clone()),
                time,
                message,
            },
            "diverged" => Status::Diverged { time, message },
            other => return Err(wrong(n + 1, format!("`{other}` is not a status"))),
        };
        at += 4;
        let metrics = if matches!(status, Status::Error { .. }) {
            vec![f64::NAN; metric_names.len()]
        } else {
            (at..at + metric_names.len())
                .map(float)
                .collect::<Result<Vec<_>, _>>()?
        };
        rows.push(RunRow {
            id,
            sample,
            arm,
            values,
            paired: paired_value,
            status,
            metrics,
            wall_time: f64::NAN,
        });
    }
    Ok(rows)
}

/// The whole runs.csv of a complete (or partial) campaign: header, then the rows by run id.
pub fn format_file(campaign: &Campaign, metric_names: &[String], rows: &[RunRow]) -> String {
    let mut sorted: Vec<&RunRow> = rows.iter().collect();
    sorted.sort_by_key(|r| r.id);
    let labels = campaign.arm_labels();
    let mut out = header(campaign, metric_names);
    for row in sorted {
        out.push_str(&format_row(row, &labels));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn campaign() -> Campaign {
        Campaign::parse(
            Path::new("c.toml"),
            r#"
base = "s.toml"
plan = "factorial"
metrics = "signals"
[[factors]]
target = "a.k"
values = [1, 2]
[paired]
target = "a.m"
values = [0, 1]
labels = ["off", "on"]
"#,
        )
        .unwrap()
    }

    #[test]
    fn rows_round_trip_bit_exactly() {
        let c = campaign();
        let names = vec!["y:final".to_owned(), "y,max".to_owned()];
        let rows = vec![
            RunRow {
                id: 0,
                sample: 0,
                arm: 0,
                values: vec![0.1],
                paired: Some(0.0),
                status: Status::Ok,
                metrics: vec![1.0 / 3.0, -2.5e-300],
                wall_time: 0.5,
            },
            RunRow {
                id: 1,
                sample: 0,
                arm: 1,
                values: vec![0.1],
                paired: Some(1.0),
                status: Status::Error {
                    unit: Some("a".into()),
                    time: Some(0.30000000000000004),
                    message: "doStep returned \"fmi2Error\",\nline two".into(),
                },
                metrics: vec![f64::NAN; 2],
                wall_time: 0.5,
            },
            RunRow {
                id: 2,
                sample: 1,
                arm: 0,
                values: vec![2.0],
                paired: Some(0.0),
                status: Status::Diverged {
                    time: Some(1.5),
                    message: "a.y is not finite".into(),
                },
                metrics: vec![f64::INFINITY, 7.0],
                wall_time: 0.5,
            },
        ];
        let text = format_file(&c, &names, &rows);
        assert!(
            text.starts_with("run,sample,a.k,a.m,arm,status,unit,time,message,y:final,\"y,max\"\n")
        );
        assert!(text.contains("\n1,0,0.1,1.0,on,error,a,0.30000000000000004,\"doStep returned \"\"fmi2Error\"\", line two\",,\n"));
        let back = parse_rows(&c, &names, Path::new("runs.csv"), &text).unwrap();
        assert_eq!(back.len(), 3);
        assert_eq!(back[0].metrics[0].to_bits(), (1.0f64 / 3.0).to_bits());
        assert_eq!(back[0].metrics[1].to_bits(), (-2.5e-300f64).to_bits());
        assert_eq!(back[2].metrics[0], f64::INFINITY);
        assert_eq!(
            back[1].status,
            Status::Error {
                unit: Some("a".into()),
                time: Some(0.30000000000000004),
                message: "doStep returned \"fmi2Error\", line two".into(),
            }
        );
        assert_eq!(format_file(&c, &names, &back), text);
        // A line cut short by a kill is dropped, not an error.
        let cut = &text[..text.len() - 3];
        assert_eq!(
            parse_rows(&c, &names, Path::new("runs.csv"), cut)
                .unwrap()
                .len(),
            2
        );
        // Another campaign's file is refused, naming the file and the line.
        let error = parse_rows(&c, &names[..1], Path::new("runs.csv"), &text).unwrap_err();
        assert_eq!(error.key, "line 1");
    }
}
