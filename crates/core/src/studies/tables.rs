//! CSV text of the results that are tables of samples: a Mach sweep's
//! branches and a response series, and the writer every CSV of both
//! front-ends goes through (the `csv` crate: RFC 4180 quoting, `\n`
//! records). Rendering text is not I/O: the front-ends write these strings
//! (`aeroplate sweep|response|frequencies|flutter|buckling|study --format
//! csv`, the CSV files of `aeroplate reproduce` and `aeroplate.reproduce`).
//!
//! Numbers are written as Rust's `Display` writes an `f64` (the shortest
//! text that reads back to the same double, without an exponent: `3`,
//! `0.00001`), through [`Num`]; a missing value is an empty field.

use crate::analysis::series::ResponseRun;
use crate::analysis::sweep::TrackedSweep;
use serde::{Serialize, Serializer};
use std::f64::consts::PI;

/// An `f64` field written as `Display` writes it (`3`, not the `3.0` of
/// the csv crate's own float format), so the CSV and the aligned tables
/// print a number alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.collect_str(&self.0)
    }
}

/// An optional number as a field: [`Num`], or empty.
pub fn num(v: Option<f64>) -> Option<Num> {
    v.map(Num)
}

/// A CSV table: `header` (skipped when empty), then one record per row,
/// each row any `Serialize` value the csv crate writes as a record (a
/// struct of scalar fields, a tuple, a sequence). Writing into memory
/// cannot fail, and the rows of this crate's tables are of fixed shapes;
/// a row that could not be written would be left out.
pub fn csv_table<H, F, R>(header: H, rows: impl IntoIterator<Item = R>) -> String
where
    H: IntoIterator<Item = F>,
    F: AsRef<[u8]>,
    R: Serialize,
{
    let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(Vec::new());
    let header: Vec<F> = header.into_iter().collect();
    if !header.is_empty() {
        let _ = w.write_record(&header);
    }
    for r in rows {
        let _ = w.serialize(r);
    }
    finish(w)
}

/// A CSV table whose header is the field names of `R` (a struct; a field
/// skipped by `skip_serializing_if` is left out of both), one record per
/// row. An empty `rows` gives no text at all.
pub fn csv_records<R: Serialize>(rows: impl IntoIterator<Item = R>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        let _ = w.serialize(r);
    }
    finish(w)
}

/// One CSV record (with its line end) of the text fields `fields`: quoted
/// (inner quotes doubled) where a field holds a comma, a quote or a line
/// break. For rows written one at a time (a study's, as its points finish).
pub fn csv_record<F: AsRef<[u8]>>(fields: impl IntoIterator<Item = F>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record(fields);
    finish(w)
}

fn finish(w: csv::Writer<Vec<u8>>) -> String {
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

/// A row of a sweep's CSV: the branch's eigenvalue at one Mach number.
#[derive(Serialize)]
struct SweepRow<'a> {
    #[serde(skip_serializing_if = "Option::is_none")]
    series: Option<&'a str>,
    mach: Num,
    branch: usize,
    p: usize,
    q: usize,
    real: Num,
    imag: Num,
    frequency_hz: Num,
}

/// Header of a sweep's CSV, `mach,branch,p,q,real,imag,frequency_hz`, with
/// a leading `series` column when `series` is true.
pub fn sweep_header(series: bool) -> String {
    let cols = ["mach", "branch", "p", "q", "real", "imag", "frequency_hz"];
    csv_record(series.then_some("series").into_iter().chain(cols))
}

/// A sweep's CSV rows, one per Mach number and branch (the lowest
/// `branches`): Re and Im of lambda (1/s) and Im/2 pi (Hz), optionally
/// prefixed by a series label.
pub fn sweep_rows(d: &TrackedSweep, series: Option<&str>, branches: usize) -> String {
    let rows = d.sweep.mach.iter().enumerate().flat_map(|(k, &m)| {
        d.sweep.branches.iter().enumerate().take(branches).map(move |(i, b)| {
            let v = b.values[k];
            SweepRow {
                series,
                mach: Num(m),
                branch: i,
                p: b.label.0,
                q: b.label.1,
                real: Num(v.re),
                imag: Num(v.im),
                frequency_hz: Num(v.im / (2.0 * PI)),
            }
        })
    });
    csv_table(std::iter::empty::<&str>(), rows)
}

/// A response series' CSV: one row per sample; `time`, then per run a
/// column per probe (`w_X_Y`, m), the pressure (Pa, with a load) and the
/// voltage (V, with one patch; `voltage_1`, `voltage_2`, ... with several).
/// With several runs each column is prefixed by the run's name.
pub fn response_csv(runs: &[ResponseRun]) -> String {
    let multi = runs.len() > 1;
    // Whether each run has a pressure column, decided once (not per row:
    // that made the text quadratic in the samples).
    let pressure: Vec<bool> = runs.iter().map(|r| r.response.pressure.iter().any(|&q| q != 0.0)).collect();
    let mut head = vec!["time".to_string()];
    for (r, &has_pressure) in runs.iter().zip(&pressure) {
        let prefix = if multi { format!("{}: ", r.name()) } else { String::new() };
        for p in &r.response.probes {
            head.push(format!("{prefix}w_{}_{}", p.x, p.y));
        }
        if has_pressure {
            head.push(format!("{prefix}pressure"));
        }
        if r.response.voltage.is_some() {
            head.push(format!("{prefix}voltage"));
        }
        for k in 0..r.response.voltages.as_ref().map_or(0, Vec::len) {
            head.push(format!("{prefix}voltage_{}", k + 1));
        }
    }
    let n = runs.first().map_or(0, |r| r.response.time.len());
    let rows = (0..n).map(|k| {
        let mut row = vec![Num(runs[0].response.time[k])];
        for (r, &has_pressure) in runs.iter().zip(&pressure) {
            let resp = &r.response;
            row.extend(resp.probes.iter().map(|p| Num(p.w[k])));
            if has_pressure {
                row.push(Num(resp.pressure[k]));
            }
            if let Some(v) = &resp.voltage {
                row.push(Num(v[k]));
            }
            row.extend(resp.voltages.iter().flatten().map(|v| Num(v[k])));
        }
        row
    });
    csv_table(head, rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_written_as_display_writes_them() {
        let t = csv_table(["a", "b", "c"], [(Num(3.0), Num(1e-5), Num(-0.25)), (Num(1e21), Num(f64::NAN), Num(0.0))]);
        assert_eq!(t, "a,b,c\n3,0.00001,-0.25\n1000000000000000000000,NaN,0\n");
    }

    #[test]
    fn fields_with_separators_are_quoted() {
        assert_eq!(
            csv_record(["plain", "a,b", "say \"hi\"", "two\nlines", ""]),
            "plain,\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",\n"
        );
    }

    #[test]
    fn a_skipped_field_leaves_header_and_rows_alike() {
        #[derive(Serialize)]
        struct R {
            #[serde(skip_serializing_if = "Option::is_none")]
            s: Option<&'static str>,
            x: Option<Num>,
            n: usize,
        }
        assert_eq!(
            csv_records([R { s: None, x: num(Some(2.5)), n: 1 }, R { s: None, x: None, n: 2 }]),
            "x,n\n2.5,1\n,2\n"
        );
        assert_eq!(csv_records([R { s: Some("a,b"), x: None, n: 1 }]), "s,x,n\n\"a,b\",,1\n");
    }
}
