//! CSV text of the results that are tables of samples: a Mach sweep's
//! branches and a response series. Rendering text is not I/O: the
//! front-ends write these strings (`aeroplate sweep|response --format
//! csv`, the CSV files of `aeroplate reproduce` and `aeroplate.reproduce`).

use crate::analysis::series::ResponseRun;
use crate::analysis::sweep::TrackedSweep;
use std::f64::consts::PI;
use std::fmt::Write;

/// A CSV field: quoted (with inner quotes doubled) when it holds a comma,
/// a quote or a line break.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Header of a sweep's CSV, `mach,branch,p,q,real,imag,frequency_hz`, with
/// a leading `series` column when `series` is true.
pub fn sweep_header(series: bool) -> String {
    format!("{}mach,branch,p,q,real,imag,frequency_hz\n", if series { "series," } else { "" })
}

/// A sweep's CSV rows, one per Mach number and branch (the lowest
/// `branches`): Re and Im of lambda (1/s) and Im/2 pi (Hz), optionally
/// prefixed by a series label.
pub fn sweep_rows(d: &TrackedSweep, series: Option<&str>, branches: usize) -> String {
    let mut s = String::new();
    let prefix = series.map(|l| format!("{},", csv_field(l))).unwrap_or_default();
    for (k, m) in d.sweep.mach.iter().enumerate() {
        for (i, b) in d.sweep.branches.iter().enumerate().take(branches) {
            let v = b.values[k];
            let _ = writeln!(s, "{prefix}{m},{i},{},{},{},{},{}", b.label.0, b.label.1, v.re, v.im, v.im / (2.0 * PI));
        }
    }
    s
}

/// A response series' CSV: one row per sample; `time`, then per run a
/// column per probe (`w_X_Y`, m), the pressure (Pa, with a load) and the
/// voltage (V, with one patch; `voltage_1`, `voltage_2`, ... with several).
/// With several runs each column is prefixed by the run's name.
pub fn response_csv(runs: &[ResponseRun]) -> String {
    let multi = runs.len() > 1;
    let mut head = vec!["time".to_string()];
    for r in runs {
        let prefix = if multi { format!("{}: ", r.name()) } else { String::new() };
        for p in &r.response.probes {
            head.push(csv_field(&format!("{prefix}w_{}_{}", p.x, p.y)));
        }
        if r.response.pressure.iter().any(|&q| q != 0.0) {
            head.push(csv_field(&format!("{prefix}pressure")));
        }
        if r.response.voltage.is_some() {
            head.push(csv_field(&format!("{prefix}voltage")));
        }
        for k in 0..r.response.voltages.as_ref().map_or(0, Vec::len) {
            head.push(csv_field(&format!("{prefix}voltage_{}", k + 1)));
        }
    }
    let mut s = head.join(",");
    s.push('\n');
    let n = runs.first().map_or(0, |r| r.response.time.len());
    // Whether each run has a pressure column, decided once (not per row:
    // that made the text quadratic in the samples).
    let pressure: Vec<bool> = runs.iter().map(|r| r.response.pressure.iter().any(|&q| q != 0.0)).collect();
    for k in 0..n {
        let _ = write!(s, "{}", runs[0].response.time[k]);
        for (r, &has_pressure) in runs.iter().zip(&pressure) {
            let resp = &r.response;
            for p in &resp.probes {
                let _ = write!(s, ",{}", p.w[k]);
            }
            if has_pressure {
                let _ = write!(s, ",{}", resp.pressure[k]);
            }
            if let Some(v) = &resp.voltage {
                let _ = write!(s, ",{}", v[k]);
            }
            for v in resp.voltages.iter().flatten() {
                let _ = write!(s, ",{}", v[k]);
            }
        }
        s.push('\n');
    }
    s
}
