//! Where recorded values go: a CSV file (design.md §3: `time`, then one column per `unit.variable`),
//! or memory (for the paper's tables). Floats are written in the shortest form that reads back to the
//! same f64 (zmij, a Ryu-family algorithm), so a CSV round trip is bit-exact.

// 3 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::io::{self, BufWriter, Write};

mod background;
pub use background::{BackgroundRecorder, BLOCKS_IN_FLIGHT, ROWS_PER_BLOCK};

/// A sink for samples at communication points. `sample` is called in the hot loop: implementations
/// must not allocate there.
pub trait Recorder {
    /// Called once with the column names (without `time`).
    fn begin(&mut self, columns: &[String]) -> io::Result<()>;
    /// One row: the time and one value per column.
    fn sample(&mut self, time: f64, values: &[f64]) -> io::Result<()>;
    /// Flushes; called at the end of a run and also when a run stops on an error.
    fn finish(&mut self) -> io::Result<()>;
    /// Declares that the columns at `positions` (of those given to `begin`, ascending) hold text
    /// (String variables); called after `begin` and before any sample. Rows then come through
    /// [`Recorder::sample_with_text`]. A sink that keeps numbers only refuses (the default).
    fn text_columns(&mut self, positions: &[usize]) -> io::Result<()> {
        let _ = positions;
        Err(io::Error::new(
            io::ErrorKind::Unsupported,
            "this recorder keeps numbers only, and String variables are recorded",
        ))
    }
    /// One row with text columns: `values` the numeric columns in order, `texts` the text ones.
    fn sample_with_text(&mut self, time: f64, values: &[f64], texts: &[String]) -> io::Result<()> {
        let _ = (time, values, texts);
        Err(io::Error::new(
            io::ErrorKind::Unsupported,
            "this recorder keeps numbers only",
        ))
    }
}

/// Quotes a CSV field if it needs it (RFC 4180).
pub fn csv_field(name: &str) -> String {
    if name.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", name.replace('"', "\"\""))
    } else {
        name.to_owned()
    }
}

/// Streams rows to a writer (buffered).
pub struct CsvRecorder<W: Write> {
    out: BufWriter<W>,
    float: zmij::Buffer,
    /// For each column after `time`, whether it holds text (see [`Recorder::text_columns`]).
    text: Vec<bool>,
}

impl<W: Write> CsvRecorder<W> {
    pub fn new(out: W) -> Self {
        CsvRecorder {
            out: BufWriter::with_capacity(1 << 16, out),
            float: zmij::Buffer::new(),
            text: Vec::new(),
        }
    }

    /// Gives the writer back, flushed.
    pub fn into_inner(self) -> io::Result<W> {
        self.out.into_inner().map_err(|e| e.into_error())
    }

    #[inline]
    fn write_number(&mut self, value: f64) -> io::Result<()> {
        self.out.write_all(self.float.format(value).as_bytes())
    }
}

impl<W: Write> Recorder for CsvRecorder<W> {
    fn begin(&mut self, columns: &[String]) -> io::Result<()> {
        self.text = vec![false; columns.len()];
        self.out.write_all(b"time")?;
        for column in columns {
            self.out.write_all(b",")?;
            self.out.write_all(csv_field(column).as_bytes())?;
        }
        self.out.write_all(b"\n")
    }

    fn sample(&mut self, time: f64, values: &[f64]) -> io::Result<()> {
        self.write_number(time)?;
        for &value in values {
            self.out.write_all(b",")?;
            self.write_number(value)?;
        }
        self.out.write_all(b"\n")
    }

    fn finish(&mut self) -> io::Result<()> {
        self.out.flush()
    }

    fn text_columns(&mut self, positions: &[usize]) -> io::Result<()> {
        for &p in positions {
            match self.text.get_mut(p) {
                Some(cell) => *cell = true,
                None => {
                    return Err(io::Error::new(
                        io::ErrorKind::InvalidInput,
                        format!("text column {p} of {}", self.text.len()),
                    ))
                }
            }
        }
        Ok(())
    }

    /// Text cells are always quoted (RFC 4180), so that an empty String is `""`, not a missing value.
    fn sample_with_text(&mut self, time: f64, values: &[f64], texts: &[String]) -> io::Result<()> {
        self.write_number(time)?;
        let (mut numbers, mut strings) = (values.iter(), texts.iter());
        for c in 0..self.text.len() {
            self.out.write_all(b",")?;
            if self.text[c] {
                let text = strings.next().map_or("", String::as_str);
                self.out.write_all(b"\"")?;
                self.out.write_all(text.replace('"', "\"\"").as_bytes())?;
                self.out.write_all(b"\"")?;
            } else {
                let value = numbers.next().copied().unwrap_or(f64::NAN);
                self.write_number(value)?;
            }
        }
        self.out.write_all(b"\n")
    }
}

/// Keeps every sample in memory, column by column.
#[derive(Debug, Clone, Default)]
pub struct MemoryRecorder {
    pub columns: Vec<String>,
    pub time: Vec<f64>,
    /// `values[c][k]`: column `c` at sample `k`.
    pub values: Vec<Vec<f64>>,
    capacity: usize,
}

impl MemoryRecorder {
    /// Reserves room for `rows` samples up front, so that sampling does not allocate.
    pub fn with_capacity(rows: usize) -> Self {
        MemoryRecorder {
            capacity: rows,
            time: Vec::with_capacity(rows),
            ..Default::default()
        }
    }

    /// The samples of column `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .position(|c| c == name)
            .map(|i| self.values[i].as_slice())
    }

    /// Writes everything as CSV (same format as [`CsvRecorder`]).
    pub fn write_csv<W: Write>(&self, out: W) -> io::Result<()> {
        let mut csv = CsvRecorder::new(out);
        csv.begin(&self.columns)?;
        let mut row = vec![0.0; self.columns.len()];
        for (k, &time) in self.time.iter().enumerate() {
            for (value, column) in row.iter_mut().zip(&self.values) {
                *value = column[k];
            }
            csv.sample(time, &row)?;
        }
        csv.finish()
    }
}

impl Recorder for MemoryRecorder {
    /// Starts a new recording. The same columns again (a campaign worker's next run) keep the buffers:
    /// no allocation and no fresh pages per run.
    fn begin(&mut self, columns: &[String]) -> io::Result<()> {
        self.time.clear();
        if self.columns == columns {
            self.values.iter_mut().for_each(Vec::clear);
            return Ok(());
        }
        self.columns = columns.to_vec();
        self.values = columns
            .iter()
            .map(|_| Vec::with_capacity(self.capacity))
            .collect();
        Ok(())
    }

    fn sample(&mut self, time: f64, values: &[f64]) -> io::Result<()> {
        self.time.push(time);
        for (column, &value) in self.values.iter_mut().zip(values) {
            column.push(value);
        }
        Ok(())
    }

    fn finish(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Discards samples (benchmarks of the stepping alone).
pub struct NoRecorder;

impl Recorder for NoRecorder {
    fn begin(&mut self, _columns: &[String]) -> io::Result<()> {
        Ok(())
    }
    fn sample(&mut self, _time: f64, _values: &[f64]) -> io::Result<()> {
        Ok(())
    }
    fn finish(&mut self) -> io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_bit_exactly() {
        let samples = [
            0.1,
            1.0 / 3.0,
            -2.5e-300,
            6.02214076e23,
            f64::MIN_POSITIVE,
            0.0,
            -0.0,
            123456789.125,
        ];
        let mut csv = CsvRecorder::new(Vec::new());
        csv.begin(&["a.x".into(), "b,y".into()]).unwrap();
        for pair in samples.chunks(2) {
            csv.sample(pair[0], pair).unwrap();
        }
        csv.finish().unwrap();
        let text = String::from_utf8(csv.into_inner().unwrap()).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("time,a.x,\"b,y\""));
        for (line, pair) in lines.zip(samples.chunks(2)) {
            let parsed: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
            assert_eq!(parsed.len(), 3);
            assert_eq!(parsed[0].to_bits(), pair[0].to_bits());
            assert_eq!(parsed[1].to_bits(), pair[0].to_bits());
            assert_eq!(parsed[2].to_bits(), pair[1].to_bits());
        }
    }
}
