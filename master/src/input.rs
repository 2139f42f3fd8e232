//! Driving a unit's inputs from a file: a CSV in the format fmpy and fmusim read — a header row
//! whose first column is `time`, then one column per input variable, named as in the model
//! description; one row per time, times non-decreasing (a time repeated on two rows is a step).
//!
//! Values between rows follow fmpy's `Input.interpolate` (the master sets them "after the event", as
//! fmpy's co-simulation loop does):
//! - a continuous Real input is linear between rows, `w0·v0 + w1·v1` with `w0 = (t1 − t)/(t1 − t0)`;
//!   at a repeated time it takes the last row of that time;
//! - every other input (discrete Real, Integer, Enumeration, Boolean, String) holds the value of
//!   the last row at or before `t`;
//! - before the first row the first row's value holds, after the last row the last one's.
//!
//! Times are compared as fmpy does (`math.isclose`, relative tolerance 1e-9), so a grid point
//! `0 + 88·0.1` meets a row at `8.8`. The table knows variables only by name, type and
//! interpolation, not which FMI version declared them.
//!
//! A column that names no input, a time that goes back, a cell that does not parse as its column's
//! type, a row with too few or too many cells: each an [`InputError`] naming file, line and column.

use std::path::{Path, PathBuf};

use crate::unit::{Unit, UnitError};

/// The type of an input's values as the file holds them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SignalType {
    /// Real (FMI 2.0) or Float64/Float32 (FMI 3.0 through the view).
    Real,
    /// Integer and Enumeration.
    Integer,
    /// Boolean; a cell reads `0`/`1` or `true`/`false`.
    Boolean,
    /// String; a cell is taken as written.
    String,
}

/// How values between rows are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Linear between rows (continuous Real inputs).
    Linear,
    /// The last row at or before the time.
    Hold,
}

/// What an input file's column drives: the caller's answer for a column name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InputVariable {
    /// The value reference the column's values are set through.
    pub value_reference: u32,
    /// How the column's cells parse.
    pub signal_type: SignalType,
    /// How values between rows are found.
    pub interpolation: Interpolation,
}

/// One column's values, one per row.
#[derive(Debug, Clone, PartialEq)]
pub enum Cells {
    /// A [`SignalType::Real`] column.
    Real(Vec<f64>),
    /// A [`SignalType::Integer`] column.
    Integer(Vec<i32>),
    /// A [`SignalType::Boolean`] column.
    Boolean(Vec<bool>),
    /// A [`SignalType::String`] column.
    String(Vec<String>),
}

/// One column of an input file.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// The column's header: the input variable's name.
    pub name: String,
    /// What the column drives.
    pub variable: InputVariable,
    /// The column's values, one per row of [`InputTable::time`].
    pub cells: Cells,
}

/// A parsed input file.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    /// The file read, for messages.
    pub path: PathBuf,
    /// The `time` column, non-decreasing.
    pub time: Vec<f64>,
    /// The other columns, in file order.
    pub signals: Vec<Signal>,
}

/// A problem in an input file: the file, the 1-based line and column, what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: line {line}, column {column}: {message}", path.display())]
pub struct InputError {
    /// The input file.
    pub path: PathBuf,
    /// The 1-based line.
    pub line: usize,
    /// The 1-based column (cell).
    pub column: usize,
    /// What is wrong there.
    pub message: String,
}

/// `math.isclose(a, b)` with Python's default relative tolerance 1e-9 (what fmpy compares times with).
pub fn times_close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// Splits one CSV record (RFC 4180: fields in double quotes may hold commas, `""` is a quote).
/// Returns the fields and, for each, whether it was quoted; `Err(column)` for an unterminated quote.
fn split_record(line: &str) -> Result<Vec<String>, usize> {
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    let mut at_start = true;
    while let Some(c) = chars.next() {
        if quoted {
            match c {
                '"' if chars.peek() == Some(&'"') => {
                    chars.next();
                    field.push('"');
                }
                '"' => quoted = false,
                other => field.push(other),
            }
        } else {
            match c {
                '"' if at_start => {
                    quoted = true;
                    at_start = false;
                }
                ',' => {
                    fields.push(std::mem::take(&mut field));
                    at_start = true;
                }
                other => {
                    field.push(other);
                    at_start = false;
                }
            }
        }
    }
    if quoted {
        return Err(fields.len() + 1);
    }
    fields.push(field);
    Ok(fields)
}

impl InputTable {
    /// Reads and parses `path`; `lookup(name)` tells what a column drives, or why it cannot.
    pub fn read(
        path: &Path,
        lookup: impl Fn(&str) -> Result<InputVariable, String>,
    ) -> Result<InputTable, InputError> {
        let text = std::fs::read_to_string(path).map_err(|e| InputError {
            path: path.to_owned(),
            line: 0,
            column: 0,
            message: format!("cannot read: {e}"),
        })?;
        Self::parse(path, &text, lookup)
    }

    /// Parses input-file text; `path` names it in errors.
    pub fn parse(
        path: &Path,
        text: &str,
        lookup: impl Fn(&str) -> Result<InputVariable, String>,
    ) -> Result<InputTable, InputError> {
        let error = |line: usize, column: usize, message: String| InputError {
            path: path.to_owned(),
            line,
            column,
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
            .filter(|(_, l)| !l.trim().is_empty());
        let (header_line, header) = lines.next().ok_or_else(|| {
            error(
                1,
                1,
                "the file is empty; expected a header `time,NAME,…`".into(),
            )
        })?;
        let names = split_record(header)
            .map_err(|c| error(header_line, c, "a quoted name is not closed".into()))?;
        if names[0].trim() != "time" {
            return Err(error(
                header_line,
                1,
                format!("the first column must be `time`, not `{}`", names[0].trim()),
            ));
        }
        let mut signals = Vec::with_capacity(names.len() - 1);
        for (c, name) in names.iter().enumerate().skip(1) {
            let name = name.trim();
            if signals.iter().any(|s: &Signal| s.name == name) {
                return Err(error(
                    header_line,
                    c + 1,
                    format!("`{name}` is a column twice"),
                ));
            }
            let variable = lookup(name).map_err(|message| error(header_line, c + 1, message))?;
            let cells = match variable.signal_type {
                SignalType::Real => Cells::Real(Vec::new()),
                SignalType::Integer => Cells::Integer(Vec::new()),
                SignalType::Boolean => Cells::Boolean(Vec::new()),
                SignalType::String => Cells::String(Vec::new()),
            };
            signals.push(Signal {
                name: name.to_owned(),
                variable,
                cells,
            });
        }
        let mut time = Vec::new();
        for (line, record) in lines {
            let fields = split_record(record)
                .map_err(|c| error(line, c, "a quoted cell is not closed".into()))?;
            if fields.len() != names.len() {
                return Err(error(
                    line,
                    fields.len().min(names.len()) + 1,
                    format!(
                        "{} cells, but the header has {} columns",
                        fields.len(),
                        names.len()
                    ),
                ));
            }
            let t: f64 = fields[0]
                .trim()
                .parse()
                .ok()
                .filter(|t: &f64| t.is_finite())
                .ok_or_else(|| error(line, 1, format!("`{}` is not a time", fields[0].trim())))?;
            if let Some(&previous) = time.last() {
                if t < previous {
                    return Err(error(
                        line,
                        1,
                        format!("time {t} is before the previous row's {previous}; times must not decrease"),
                    ));
                }
            }
            time.push(t);
            for (c, (signal, field)) in signals.iter_mut().zip(&fields[1..]).enumerate() {
                let cell = field.trim();
                let bad = |what: &str| {
                    error(
                        line,
                        c + 2,
                        format!("`{cell}` is not {what} (column `{}`)", signal.name),
                    )
                };
                match &mut signal.cells {
                    Cells::Real(values) => values.push(
                        cell.parse::<f64>()
                            .ok()
                            .filter(|v| v.is_finite())
                            .ok_or_else(|| bad("a finite number"))?,
                    ),
                    Cells::Integer(values) => {
                        values.push(parse_integer(cell).ok_or_else(|| bad("a 32-bit integer"))?)
                    }
                    Cells::Boolean(values) => values.push(
                        parse_boolean(cell).ok_or_else(|| bad("a Boolean (0, 1, true, false)"))?,
                    ),
                    // Text as written (unquoted), not trimmed.
                    Cells::String(values) => values.push(field.clone()),
                }
            }
        }
        if time.is_empty() {
            return Err(error(header_line, 1, "no rows after the header".into()));
        }
        Ok(InputTable {
            path: path.to_owned(),
            time,
            signals,
        })
    }

    /// The row a held input takes at `t`: the last one at or before it (times compared with
    /// [`times_close`]), the first row before the table.
    pub fn held_row(&self, t: f64) -> usize {
        let first_at_or_after = self.time.partition_point(|&x| x < t);
        if first_at_or_after == 0 {
            return 0;
        }
        let mut i = first_at_or_after - 1;
        while i + 1 < self.time.len() && (self.time[i + 1] < t || times_close(t, self.time[i + 1]))
        {
            i += 1;
        }
        i
    }

    /// Where a linear input is at `t`: one row's value, or two rows and the weight of the first.
    pub fn linear_point(&self, t: f64) -> LinearPoint {
        let n = self.time.len();
        let i0 = self.time.partition_point(|&x| x < t);
        if i0 == 0 {
            return LinearPoint::Row(0);
        }
        if i0 == n {
            return LinearPoint::Row(n - 1);
        }
        if times_close(t, self.time[i0])
            && i0 + 1 < n
            && times_close(self.time[i0], self.time[i0 + 1])
        {
            // A step: the value after it.
            let mut i = i0;
            while i + 1 < n && times_close(self.time[i], self.time[i + 1]) {
                i += 1;
            }
            return LinearPoint::Row(i);
        }
        let (t0, t1) = (self.time[i0 - 1], self.time[i0]);
        LinearPoint::Between {
            first: i0 - 1,
            weight: (t1 - t) / (t1 - t0),
        }
    }
}

/// See [`InputTable::linear_point`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinearPoint {
    /// Exactly this row's value (at or outside the table's ends, or on a row's time).
    Row(usize),
    /// `weight · v[first] + (1 − weight) · v[first + 1]`.
    Between {
        /// The row at or before the time.
        first: usize,
        /// The first row's weight, `(t1 − t)/(t1 − t0)`.
        weight: f64,
    },
}

impl LinearPoint {
    /// The value of `values` at this point (fmpy's formula, for the same bits).
    pub fn value(self, values: &[f64]) -> f64 {
        match self {
            LinearPoint::Row(i) => values[i],
            LinearPoint::Between { first, weight } => {
                weight * values[first] + (1.0 - weight) * values[first + 1]
            }
        }
    }
}

/// An input table prepared for one unit: per type the value references and a buffer, so that
/// setting a communication point's inputs costs one fmi2Set* call per type and no allocation
/// (but for Strings).
pub struct InputDrive {
    table: InputTable,
    reals: (Vec<u32>, Vec<usize>, Vec<f64>),
    integers: (Vec<u32>, Vec<usize>, Vec<i32>),
    booleans: (Vec<u32>, Vec<usize>, Vec<i32>),
    strings: (Vec<u32>, Vec<usize>),
}

impl InputDrive {
    /// Groups the table's columns by type, ready for [`InputDrive`]'s per-step Sets.
    pub fn new(table: InputTable) -> InputDrive {
        let mut drive = InputDrive {
            table,
            reals: Default::default(),
            integers: Default::default(),
            booleans: Default::default(),
            strings: Default::default(),
        };
        for (i, signal) in drive.table.signals.iter().enumerate() {
            let vr = signal.variable.value_reference;
            match signal.cells {
                Cells::Real(_) => {
                    drive.reals.0.push(vr);
                    drive.reals.1.push(i);
                    drive.reals.2.push(0.0);
                }
                Cells::Integer(_) => {
                    drive.integers.0.push(vr);
                    drive.integers.1.push(i);
                    drive.integers.2.push(0);
                }
                Cells::Boolean(_) => {
                    drive.booleans.0.push(vr);
                    drive.booleans.1.push(i);
                    drive.booleans.2.push(0);
                }
                Cells::String(_) => {
                    drive.strings.0.push(vr);
                    drive.strings.1.push(i);
                }
            }
        }
        drive
    }

    /// Sets the inputs' values at `t` on `unit`.
    pub fn apply(&mut self, unit: &mut Unit, t: f64) -> Result<(), UnitError> {
        let held = self.table.held_row(t);
        let linear = self.table.linear_point(t);
        let signals = &self.table.signals;
        if !self.reals.0.is_empty() {
            for (value, &i) in self.reals.2.iter_mut().zip(&self.reals.1) {
                let Cells::Real(values) = &signals[i].cells else {
                    unreachable!("sorted by type in new")
                };
                *value = match signals[i].variable.interpolation {
                    Interpolation::Linear => linear.value(values),
                    Interpolation::Hold => values[held],
                };
            }
            unit.set_real(&self.reals.0, &self.reals.2)?;
        }
        if !self.integers.0.is_empty() {
            for (value, &i) in self.integers.2.iter_mut().zip(&self.integers.1) {
                let Cells::Integer(values) = &signals[i].cells else {
                    unreachable!("sorted by type in new")
                };
                *value = values[held];
            }
            unit.set_integer(&self.integers.0, &self.integers.2)?;
        }
        if !self.booleans.0.is_empty() {
            for (value, &i) in self.booleans.2.iter_mut().zip(&self.booleans.1) {
                let Cells::Boolean(values) = &signals[i].cells else {
                    unreachable!("sorted by type in new")
                };
                *value = i32::from(values[held]);
            }
            unit.set_boolean(&self.booleans.0, &self.booleans.2)?;
        }
        if !self.strings.0.is_empty() {
            let texts: Vec<&str> = self
                .strings
                .1
                .iter()
                .map(|&i| match &signals[i].cells {
                    Cells::String(values) => values[held].as_str(),
                    _ => unreachable!("sorted by type in new"),
                })
                .collect();
            unit.set_string(&self.strings.0, &texts)?;
        }
        Ok(())
    }
}

/// An integer cell: `3`, or a number with an integral value (`3.0`, as a float column writes it).
fn parse_integer(cell: &str) -> Option<i32> {
    cell.parse::<i32>().ok().or_else(|| {
        let v: f64 = cell.parse().ok()?;
        (v.fract() == 0.0 && v >= f64::from(i32::MIN) && v <= f64::from(i32::MAX))
            .then_some(v as i32)
    })
}

/// A Boolean cell: `0`, `1`, `true`, `false` (any case, as fmpy and fmusim write them).
fn parse_boolean(cell: &str) -> Option<bool> {
    match cell.to_ascii_lowercase().as_str() {
        "1" | "true" | "1.0" => Some(true),
        "0" | "false" | "0.0" => Some(false),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lookup(name: &str) -> Result<InputVariable, String> {
        let (signal_type, interpolation) = match name {
            "x" => (SignalType::Real, Interpolation::Linear),
            "d" => (SignalType::Real, Interpolation::Hold),
            "i" => (SignalType::Integer, Interpolation::Hold),
            "b" => (SignalType::Boolean, Interpolation::Hold),
            "s" => (SignalType::String, Interpolation::Hold),
            other => return Err(format!("`{other}` is not an input")),
        };
        Ok(InputVariable {
            value_reference: 0,
            signal_type,
            interpolation,
        })
    }

    fn parse(text: &str) -> Result<InputTable, InputError> {
        InputTable::parse(Path::new("in.csv"), text, lookup)
    }

    /// Values worked by hand from the rows: linear between (0, 0) and (1, 10) at 0.25 is 2.5; the
    /// step at t = 1 takes the second row of that time (20); held values change at their row.
    #[test]
    fn interpolates_as_fmpy_does() {
        let table = parse(
            "time,x,d,i,b,s\n0,0,0,1,0,a\n1,10,1,2,true,\"b,c\"\n1,20,2,3,false,d\n2,20,3,4,1,e\n",
        )
        .unwrap();
        let x = match &table.signals[0].cells {
            Cells::Real(v) => v.clone(),
            _ => unreachable!(),
        };
        assert_eq!(table.linear_point(0.25).value(&x), 2.5);
        assert_eq!(table.linear_point(1.0).value(&x), 20.0);
        assert_eq!(table.linear_point(1.5).value(&x), 20.0);
        assert_eq!(table.linear_point(-1.0).value(&x), 0.0);
        assert_eq!(table.linear_point(3.0).value(&x), 20.0);
        assert_eq!(table.held_row(0.99), 0);
        assert_eq!(table.held_row(1.0), 2);
        assert_eq!(
            table.held_row(1.0 - 1e-12),
            2,
            "within math.isclose of the row"
        );
        assert_eq!(table.held_row(-5.0), 0);
        assert_eq!(table.held_row(9.0), 3);
        assert_eq!(
            table.signals[4].cells,
            Cells::String(vec!["a".into(), "b,c".into(), "d".into(), "e".into()])
        );
        assert_eq!(
            table.signals[3].cells,
            Cells::Boolean(vec![false, true, false, true])
        );
    }

    /// Outside the table a linear input takes the end row's value, as fmpy's `Input.interpolate` does
    /// (the module doc: before the first row the first's, after the last the last's), here on rows
    /// whose last two values differ, so that taking the row before the last shows: 1, 10, 30 at
    /// t = 0, 1, 2; between 1 and 2 at 1.5, (10 + 30) / 2 = 20.
    #[test]
    fn a_linear_input_holds_the_end_rows_outside_the_table() {
        let table = parse("time,x\n0,1\n1,10\n2,30\n").unwrap();
        let Cells::Real(x) = &table.signals[0].cells else {
            unreachable!()
        };
        for (t, expected) in [
            (-1.0, 1.0),
            (0.0, 1.0),
            (1.5, 20.0),
            (2.0, 30.0),
            (2.5, 30.0),
            (1e6, 30.0),
        ] {
            assert_eq!(table.linear_point(t).value(x), expected, "t = {t}");
        }
    }

    #[test]
    fn bad_files_name_line_and_column() {
        let e = parse("time,x,nope\n0,1,2\n").unwrap_err();
        assert_eq!((e.line, e.column), (1, 3));
        assert!(e.message.contains("`nope` is not an input"), "{e}");
        let e = parse("time,x\n0,1\n2,1\n1,1\n").unwrap_err();
        assert_eq!((e.line, e.column), (4, 1));
        assert!(e.message.contains("must not decrease"), "{e}");
        let e = parse("time,x,i\n0,1,2\n1,1,two\n").unwrap_err();
        assert_eq!((e.line, e.column), (3, 3));
        assert!(
            e.to_string()
                .starts_with("in.csv: line 3, column 3: `two` is not a 32-bit integer"),
            "{e}"
        );
        let e = parse("t,x\n0,1\n").unwrap_err();
        assert_eq!((e.line, e.column), (1, 1));
        let e = parse("time,x\n0\n").unwrap_err();
        assert_eq!((e.line, e.column), (2, 2));
        let e = parse("time,x\n0,nan\n").unwrap_err();
        assert_eq!((e.line, e.column), (2, 2));
    }
}
