//! The row schema of a parameter study: one finished point as one record
//! (a JSON Lines row of `aeroplate study`), the keys users read.

use crate::studies::convergence::FlutterConvergence;
use crate::studies::study::{Study, StudyPoint};

/// Lowest natural frequencies a study row reports.
pub const ROW_FREQUENCIES: usize = 6;

/// A study point as one record (a JSON Lines row of `aeroplate study`):
/// `index`, each axis key with its value, `status` (`error`, `ok` or the
/// flutter status), and, as the study computes them, `critical_mach`,
/// `flutter_frequency_hz`, `basis` with `convergence` and `method`
/// ([`FlutterConvergence::method`]), `modes` (the lowest
/// [`ROW_FREQUENCIES`] natural modes: p, q, frequency_hz, omega_bar) and
/// `error`.
#[derive(Debug, Clone, Copy)]
pub struct StudyRow<'a> {
    /// The study the point belongs to.
    pub study: &'a Study,
    /// The finished point.
    pub point: &'a StudyPoint,
}

impl StudyRow<'_> {
    /// `error` for a failed point, else the flutter status, else `ok`.
    pub fn status(&self) -> &'static str {
        match &self.point.outcome {
            Err(_) => "error",
            Ok(r) => r.flutter.as_ref().map(|f| f.status.as_str()).unwrap_or("ok"),
        }
    }
}

impl serde::Serialize for StudyRow<'_> {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        #[derive(serde::Serialize)]
        struct Mode {
            p: usize,
            q: usize,
            frequency_hz: f64,
            omega_bar: f64,
        }
        let (study, p) = (self.study, self.point);
        let ok = p.outcome.as_ref().ok();
        let flutter = ok.and_then(|r| r.flutter.as_ref());
        let mut map = ser.serialize_map(None)?;
        map.serialize_entry("index", &p.index)?;
        for (k, v) in study.keys_at(p.index).into_iter().zip(&p.values) {
            map.serialize_entry(k, v)?;
        }
        map.serialize_entry("status", self.status())?;
        if study.compute.flutter() {
            map.serialize_entry("critical_mach", &flutter.and_then(|f| f.critical_mach))?;
            map.serialize_entry("flutter_frequency_hz", &flutter.and_then(|f| f.flutter_frequency_hz))?;
            if study.convergence {
                map.serialize_entry("basis", &flutter.map(|f| f.modes))?;
                let conv = ok.and_then(|r| r.convergence.as_ref()).map(FlutterConvergence::report);
                map.serialize_entry("convergence", &conv)?;
                let method = ok.and_then(|r| r.convergence.as_ref()).map(FlutterConvergence::method);
                map.serialize_entry("method", &method)?;
            }
            // With a nonzero gain: the closed loop's stability without flow.
            if let Some(sp) = flutter.and_then(|f| f.spillover.as_ref()) {
                map.serialize_entry("spillover", sp)?;
            }
        }
        if study.compute.frequencies() {
            let modes: Vec<Mode> = ok
                .and_then(|r| r.frequencies.as_ref())
                .map(|m| {
                    m.iter()
                        .take(ROW_FREQUENCIES)
                        .map(|m| Mode { p: m.p, q: m.q, frequency_hz: m.frequency_hz, omega_bar: m.omega_bar })
                        .collect()
                })
                .unwrap_or_default();
            map.serialize_entry("modes", &modes)?;
        }
        if study.compute == crate::studies::study::Compute::Lco {
            map.serialize_entry("lco", &ok.and_then(|r| r.lco.as_ref()))?;
        }
        if let Err(e) = &p.outcome {
            map.serialize_entry("error", &e.to_string())?;
        }
        map.end()
    }
}
