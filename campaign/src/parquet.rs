//! `runs.parquet`: the rows of `runs.csv`, typed, for tools that read columns (pandas, polars, DuckDB,
//! Spark) without parsing text. Same columns in the same order, one row group:
//!
//! - `run`, `sample`: INT64; each factor and the paired factor: DOUBLE; `arm`: STRING (the label);
//! - `status`: STRING; `unit`, `time`, `message`: optional (null where runs.csv has an empty field; the
//!   message on one line, as there);
//! - each metric: optional DOUBLE (null for `error` rows, as the empty fields of runs.csv).
//!
//! Written with the Apache `parquet` crate's column writer (no Arrow), uncompressed, with the same
//! determinism as runs.csv: the same rows give the same bytes.

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use ::parquet::basic::{LogicalType, Repetition, Type as PhysicalType};
use ::parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use ::parquet::file::properties::WriterProperties;
use ::parquet::file::writer::SerializedFileWriter;
use ::parquet::schema::types::Type;

use crate::file::{Campaign, CampaignError};
use crate::results::{RunRow, Status};

/// One column's values, with nulls where a row has none.
enum Column {
    Int(Vec<i64>),
    Double(Vec<Option<f64>>),
    Text(Vec<Option<String>>),
}

/// The columns of runs.csv for these rows: (name, required, values).
fn columns(
    campaign: &Campaign,
    metric_names: &[String],
    rows: &[RunRow],
) -> Vec<(String, bool, Column)> {
    let mut out = vec![
        (
            "run".to_owned(),
            true,
            Column::Int(rows.iter().map(|r| r.id as i64).collect()),
        ),
        (
            "sample".to_owned(),
            true,
            Column::Int(rows.iter().map(|r| r.sample as i64).collect()),
        ),
    ];
    for (f, factor) in campaign.factors.iter().enumerate() {
        out.push((
            factor.name.clone(),
            true,
            Column::Double(rows.iter().map(|r| Some(r.values[f])).collect()),
        ));
    }
    if let Some(paired) = &campaign.paired {
        let labels = campaign.arm_labels();
        out.push((
            paired.name.clone(),
            true,
            Column::Double(rows.iter().map(|r| r.paired).collect()),
        ));
        out.push((
            "arm".to_owned(),
            true,
            Column::Text(
                rows.iter()
                    .map(|r| Some(labels.get(r.arm).cloned().unwrap_or_default()))
                    .collect(),
            ),
        ));
    }
    out.push((
        "status".to_owned(),
        true,
        Column::Text(
            rows.iter()
                .map(|r| Some(r.status.name().to_owned()))
                .collect(),
        ),
    ));
    // unit, time and message of each row, split once into their three columns.
    let (mut units, mut times, mut messages) = (Vec::new(), Vec::new(), Vec::new());
    for row in rows {
        let (unit, time, message) = row.status.fields();
        units.push(unit.map(str::to_owned));
        times.push(time);
        messages.push(message.map(one_line));
    }
    out.push(("unit".to_owned(), false, Column::Text(units)));
    out.push(("time".to_owned(), false, Column::Double(times)));
    out.push(("message".to_owned(), false, Column::Text(messages)));
    for (m, name) in metric_names.iter().enumerate() {
        out.push((
            name.clone(),
            false,
            Column::Double(
                rows.iter()
                    .map(|r| (!matches!(r.status, Status::Error { .. })).then(|| r.metrics[m]))
                    .collect(),
            ),
        ));
    }
    out
}

/// The message as runs.csv has it (a multi-line message joined).
fn one_line(message: &str) -> String {
    message.replace(['\r', '\n'], " ")
}

/// Definition levels of an optional column (1 = present, 0 = null) and its present values.
fn split<T: Clone>(values: &[Option<T>]) -> (Vec<i16>, Vec<T>) {
    let levels = values.iter().map(|v| i16::from(v.is_some())).collect();
    (levels, values.iter().flatten().cloned().collect())
}

/// Writes `path` (through a temporary file renamed into place, like runs.csv). Errors name the file.
pub fn write(
    path: &Path,
    campaign: &Campaign,
    metric_names: &[String],
    rows: &[RunRow],
) -> Result<(), CampaignError> {
    let error =
        |e: &dyn std::fmt::Display| CampaignError::new(path, "", format!("cannot write: {e}"));
    let columns = columns(campaign, metric_names, rows);
    let fields = columns
        .iter()
        .map(|(name, required, column)| {
            let (physical, logical) = match column {
                Column::Int(_) => (PhysicalType::INT64, None),
                Column::Double(_) => (PhysicalType::DOUBLE, None),
                Column::Text(_) => (PhysicalType::BYTE_ARRAY, Some(LogicalType::String)),
            };
            let repetition = if *required {
                Repetition::REQUIRED
            } else {
                Repetition::OPTIONAL
            };
            Type::primitive_type_builder(name, physical)
                .with_repetition(repetition)
                .with_logical_type(logical)
                .build()
                .map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| error(&e))?;
    let schema = Type::group_type_builder("runs")
        .with_fields(fields)
        .build()
        .map_err(|e| error(&e))?;
    let temporary = path.with_extension("parquet.partial");
    let file = File::create(&temporary).map_err(|e| error(&e))?;
    let properties = WriterProperties::builder()
        .set_created_by(format!("auv-fmu campaign {}", env!("CARGO_PKG_VERSION")))
        .build();
    let mut writer = SerializedFileWriter::new(file, Arc::new(schema), Arc::new(properties))
        .map_err(|e| error(&e))?;
    let mut group = writer.next_row_group().map_err(|e| error(&e))?;
    for (_, required, column) in &columns {
        let mut out = group
            .next_column()
            .map_err(|e| error(&e))?
            .ok_or_else(|| error(&"fewer columns than the schema"))?;
        let written = match column {
            Column::Int(values) => out.typed::<Int64Type>().write_batch(values, None, None),
            Column::Double(values) => {
                let (levels, present) = split(values);
                let levels = (!required).then_some(levels.as_slice());
                out.typed::<DoubleType>()
                    .write_batch(&present, levels, None)
            }
            Column::Text(values) => {
                let (levels, present) = split(values);
                let present: Vec<ByteArray> = present
                    .into_iter()
                    .map(|s| ByteArray::from(s.as_str()))
                    .collect();
                let levels = (!required).then_some(levels.as_slice());
                out.typed::<ByteArrayType>()
                    .write_batch(&present, levels, None)
            }
        };
        written.map_err(|e| error(&e))?;
        out.close().map_err(|e| error(&e))?;
    }
    group.close().map_err(|e| error(&e))?;
    writer.close().map_err(|e| error(&e))?;
    std::fs::rename(&temporary, path).map_err(|e| error(&e))
}
