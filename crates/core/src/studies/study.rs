//! Parameter studies: the cartesian product of value lists over dotted
//! config keys (e.g. `gpl.weight_fraction` x `gpl.pattern`, the paper's
//! Fig. 4), each point built as the base [`Config`] with the values set
//! ([`Config::with_toml_value`]), validated and analysed.
//!
//! Points run in parallel on a rayon pool (the thread count is a setting)
//! and each finished point is handed to a caller-supplied callback, in
//! completion order, with its index in the product: the core does no I/O,
//! the caller writes rows as they come. A point that fails (an invalid
//! value, a solver failure) is reported as an error in its own row and
//! does not stop the others.
//!
//! Product order: the first axis varies slowest (nested loops in the order
//! the axes are given), so point `i` has axis `k` at index
//! `(i / prod_{l>k} n_l) mod n_k`.
//!
//! Reuse (on unless [`Study::with_reuse`] turns it off): points that
//! differ only in keys the structure does not depend on (the feedback
//! gains, the air's density and speed of sound, the search settings) share
//! one assembly, one buckling check, one structural solve per pattern of
//! independent blocks and the gain-free projections, on every level of
//! their convergence reports ([`crate::studies::reuse`]). Each point's
//! result is to the bit the one computed alone ([`Study::point_without_reuse`]).
//! The points run in the order of [`Schedule`]: the axes that enter the
//! structure slowest, so the points sharing a structure run together and
//! each structure is dropped once its last point is done; with one worker
//! thread the rows then come in that order (the index order when the
//! structural axes come first, as usual).
//!
//! No warm start: every point's search scans from `mach_min`, even when a
//! neighbouring point (another gain, another air density) has found its
//! critical Mach number. The scan from `mach_min` is what guarantees that
//! no crossing below the one reported is missed
//! ([`crate::analysis::search`]); a neighbour's Ma_c bounds nothing about
//! a new point's lower crossings (a gain can move a crossing down, or open
//! a new one below), so starting there could report a higher crossing
//! than the first. It would also change `eigen_solves` and the last digits
//! of the result, which must not depend on what else a study holds.

use crate::analysis::flutter::FlutterResult;
use crate::analysis::spectrum::NaturalMode;
use crate::error::{Error, Result};
use crate::input::config::Config;
use crate::input::overrides::{apply, parse_value, Override};
use crate::model::limits::{show_bytes, Limits};
use crate::model::Model;
use crate::studies::convergence::{grown_to_target_with, Build, FlutterConvergence, Fresh};
use crate::studies::reuse::{GroupCaches, Schedule, StructureCache};
use crate::system::cost::Request;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Largest worker-thread count a study accepts.
pub const MAX_THREADS: usize = 1024;

/// Largest number of values one range may expand to, and of points in a study.
pub const MAX_POINTS: usize = 1_000_000;

/// One varied key and its values, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted config key, e.g. `gpl.weight_fraction`.
    pub key: String,
    /// The values taken, as typed TOML values.
    pub values: Vec<toml::Value>,
}

impl Axis {
    /// Parse `KEY=START:STOP:STEP` (an inclusive arithmetic range; STOP is
    /// reached when it lies on the grid, to within 1e-9 steps) or
    /// `KEY=v1,v2,...` (a list of TOML values; bare words are strings, e.g.
    /// `gpl.pattern=X,O`). Errors name the key (or `--vary` when there is
    /// none), the text and what is wrong.
    pub fn parse(spec: &str) -> Result<Axis> {
        if spec.contains(['\n', '\r']) {
            return Err(Error::invalid("--vary", spec.escape_debug(), "a value must be on one line"));
        }
        let (key, list) = spec
            .split_once('=')
            .ok_or_else(|| Error::invalid("--vary", spec, "expected KEY=START:STOP:STEP or KEY=v1,v2,..."))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(Error::invalid("--vary", spec, "the key before `=` is empty"));
        }
        let list = list.trim();
        let values = if list.contains(':') && !list.starts_with('[') {
            parse_range(key, list)?.into_iter().map(toml::Value::Float).collect()
        } else {
            split_list(list)
                .into_iter()
                .map(
                    |v| if v.is_empty() { Err(Error::invalid(key, list, "an empty value in the list")) } else { Ok(v) },
                )
                .map(|v| v.map(|v| parse_value(&v)))
                .collect::<Result<Vec<_>>>()?
        };
        if values.is_empty() {
            return Err(Error::invalid(key, list, "no values given"));
        }
        Ok(Axis { key: key.to_string(), values })
    }
}

/// Split a comma-separated list at bracket depth 0 (so `[0.1,0.3],[0.2,0.4]`
/// is two array values).
fn split_list(s: &str) -> Vec<String> {
    let (mut out, mut cur, mut depth) = (Vec::new(), String::new(), 0i32);
    for ch in s.chars() {
        match ch {
            '[' => depth += 1,
            ']' => depth -= 1,
            ',' if depth == 0 => {
                out.push(cur.trim().to_string());
                cur.clear();
                continue;
            }
            _ => {}
        }
        cur.push(ch);
    }
    out.push(cur.trim().to_string());
    out
}

/// Expand `START:STOP:STEP` into its values start + i step, i = 0..n, with
/// STOP included when it lies on the grid (to within 1e-9 steps). A
/// negative STEP counts down. Each value is rounded to 12 significant
/// digits, so 0:0.01:0.0005 gives 0.0015, not 0.0015000000000000002.
/// Errors (naming `key`): not three numbers, a non-finite number, a step
/// of zero, a step pointing away from STOP, more than [`MAX_POINTS`] values.
pub fn parse_range(key: &str, spec: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = spec.split(':').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(Error::invalid(key, spec, "a range is START:STOP:STEP, e.g. 0:0.01:0.0005"));
    }
    let mut num = [0.0; 3];
    for (i, (p, name)) in parts.iter().zip(["START", "STOP", "STEP"]).enumerate() {
        num[i] = p.parse::<f64>().map_err(|_| Error::invalid(key, spec, format!("{name} `{p}` is not a number")))?;
        if !num[i].is_finite() {
            return Err(Error::invalid(key, spec, format!("{name} must be finite")));
        }
    }
    let [start, stop, step] = num;
    if step == 0.0 {
        return Err(Error::invalid(key, spec, "STEP must not be zero"));
    }
    let span = (stop - start) / step;
    if span < -1e-9 {
        return Err(Error::invalid(key, spec, "STEP points away from STOP (use a negative STEP to count down)"));
    }
    let n = (span + 1e-9).floor() + 1.0;
    if n > MAX_POINTS as f64 {
        return Err(Error::invalid(key, spec, format!("expands to {n:.0} values, more than {MAX_POINTS}")));
    }
    Ok((0..n as usize).map(|i| round12(start + i as f64 * step)).collect())
}

/// A range of whole numbers over an integer key (`modes.x=10:12:1`): its
/// float values become integers when the key refuses the float and takes
/// the integer.
fn integral_axis(base: &Config, axis: &mut Axis) {
    let whole = |v: &toml::Value| v.as_float().filter(|f| f.fract() == 0.0 && f.abs() < 9.0e15);
    if !axis.values.iter().all(|v| whole(v).is_some()) {
        return;
    }
    let Some(first) = axis.values.first().cloned() else { return };
    let as_int = |v: &toml::Value| toml::Value::Integer(whole(v).map_or(0, |f| f as i64));
    if base.with_toml_value(&axis.key, first.clone()).is_err()
        && base.with_toml_value(&axis.key, as_int(&first)).is_ok()
    {
        axis.values = axis.values.iter().map(as_int).collect();
    }
}

fn round12(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

/// What each point of a study computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compute {
    /// The critical flutter Mach number ([`crate::AeroelasticSystem::critical_mach`]).
    CriticalMach,
    /// The structure's natural frequencies ([`crate::AeroelasticSystem::natural_modes`]).
    Frequencies,
    /// Both.
    Both,
}

impl Compute {
    /// Whether the flutter search runs.
    pub fn flutter(self) -> bool {
        matches!(self, Compute::CriticalMach | Compute::Both)
    }
    /// Whether the natural frequencies are reported.
    pub fn frequencies(self) -> bool {
        matches!(self, Compute::Frequencies | Compute::Both)
    }
}

/// The results of one successful point.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    /// The flutter search's result, when computed.
    pub flutter: Option<FlutterResult>,
    /// The natural modes, ascending (when computed; with `CriticalMach` alone
    /// this is `None`).
    pub frequencies: Option<Vec<NaturalMode>>,
    /// Lowest Mach number searched (the paper plots Ma_c <= mach_min as mach_min).
    pub mach_min: f64,
    /// The critical Mach number's convergence report
    /// ([`crate::studies::convergence::critical_mach_to_target`]), when the study asks
    /// for one ([`Study::with_convergence`]) and the flutter search runs.
    pub convergence: Option<FlutterConvergence>,
}

/// One finished point of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyPoint {
    /// Index in the product (see the module docs for the order).
    pub index: usize,
    /// The value of each axis at this point, in axis order.
    pub values: Vec<toml::Value>,
    /// The results, or why this point failed.
    pub outcome: Result<PointResult>,
}

/// A parameter study: a base case, the varied axes and what to compute.
#[derive(Debug, Clone)]
pub struct Study {
    /// The case every point starts from.
    pub base: Config,
    /// The varied keys; the points are their product.
    pub axes: Vec<Axis>,
    /// What each point computes.
    pub compute: Compute,
    /// Worker threads (`None`: rayon's default, one per core).
    pub threads: Option<usize>,
    /// Attach a convergence report to each critical Mach number (the
    /// coarser basis levels at the same x:y ratio, the extrapolated value and
    /// its estimated error; `modes.target` is honoured). Off after
    /// [`Study::new`]; it multiplies the cost of a point by about the number
    /// of levels.
    pub convergence: bool,
    /// Share the structure among points that differ only in keys it does
    /// not depend on (see the module docs). On after [`Study::new`]; the
    /// results are the same to the bit either way.
    pub reuse: bool,
    /// The memory and work limits of the base model: each point is checked
    /// against them, and the points running at once share the memory limit
    /// ([`Study::thread_plan`]).
    pub limits: Limits,
}

/// Most points a study's memory estimate samples ([`Study::thread_plan`]).
const COST_SAMPLES: usize = 64;

impl Study {
    /// Build a study, checking that every axis names a key the config has
    /// (by setting its first value on `base`) and that the product is not
    /// larger than [`MAX_POINTS`]. Values a key rejects are reported per point.
    pub fn new(base: &Model, axes: Vec<Axis>, compute: Compute, threads: Option<usize>) -> Result<Study> {
        let limits = base.limits();
        let base = base.config().clone();
        let mut total: usize = 1;
        let mut axes = axes;
        for (i, a) in axes.iter().enumerate() {
            if axes[..i].iter().any(|b| b.key == a.key) {
                return Err(Error::invalid(&a.key, "(varied twice)", "each key may be varied only once"));
            }
        }
        for a in &mut axes {
            integral_axis(&base, a);
        }
        for a in &axes {
            let Some(first) = a.values.first() else {
                return Err(Error::invalid(&a.key, "[]", "no values given"));
            };
            if let Err(e) = apply(&base, &[Override::new(&a.key, first.clone())]) {
                // An unknown key fails for every value: the study cannot run.
                let unknown = match &e {
                    Error::UnknownKey { .. } => true,
                    Error::InvalidParameter { reason, .. } => reason.contains("table.field"),
                    _ => true,
                };
                if unknown {
                    return Err(e);
                }
            }
            total = total.saturating_mul(a.values.len());
        }
        if total > MAX_POINTS {
            return Err(Error::invalid("--vary", total, format!("the product has more than {MAX_POINTS} points")));
        }
        if threads == Some(0) {
            return Err(Error::invalid("threads", 0, "must be at least 1"));
        }
        if let Some(t) = threads.filter(|&t| t > MAX_THREADS) {
            return Err(Error::invalid("threads", t, format!("must not exceed {MAX_THREADS}")));
        }
        Ok(Study { base, axes, compute, threads, convergence: false, reuse: true, limits })
    }

    /// What one point asks of its model.
    fn request(&self) -> Request {
        if self.compute.flutter() {
            Request::Flutter { convergence: self.convergence }
        } else {
            Request::System
        }
    }

    /// The model of point `index`: its config validated, with the study's limits.
    fn model_at(&self, index: usize) -> Result<Model> {
        Ok(self.config_at(index)?.validate()?.with_limits(self.limits))
    }

    /// The worker threads the study runs on, and why they are fewer than
    /// asked when they are: each running point holds its own working set,
    /// so the threads are at most the memory limit over the largest
    /// estimated memory of a point (sampled at up to 64 points spread over
    /// the study, first and last included). Asked: `threads`, else rayon's
    /// default (one per core, or `RAYON_NUM_THREADS`). An error naming `threads` when not even one point fits (the
    /// sampled point's own refusal, naming the key that drives its cost).
    pub fn thread_plan(&self) -> Result<(usize, Option<String>)> {
        let asked = self.threads.unwrap_or_else(rayon::current_num_threads);
        let n = self.len();
        let samples = n.clamp(1, COST_SAMPLES);
        let mut largest: Option<(f64, usize)> = None;
        for s in 0..samples {
            let index = if samples == 1 { 0 } else { s * (n - 1) / (samples - 1) };
            let Ok(model) = self.model_at(index) else { continue };
            let memory = model.cost(&self.request()).memory;
            if largest.is_none_or(|l| memory > l.0) {
                largest = Some((memory, index));
            }
        }
        let Some((per_point, index)) = largest else { return Ok((asked, None)) };
        let fit = (self.limits.max_memory as f64 / per_point.max(1.0)).floor() as usize;
        if fit == 0 {
            self.model_at(index)?.check_cost(&self.request())?;
            return Err(Error::invalid("threads", asked, "not even one point of the study fits the memory limit"));
        }
        if fit >= asked {
            return Ok((asked, None));
        }
        let note = format!(
            "running {fit} thread{} instead of {asked}: each point needs an estimated {} of memory and the limit \
             is {} (max_memory)",
            if fit == 1 { "" } else { "s" },
            show_bytes(per_point),
            show_bytes(self.limits.max_memory as f64)
        );
        Ok((fit, Some(note)))
    }

    /// This study with convergence reports on (`true`) or off.
    pub fn with_convergence(mut self, on: bool) -> Study {
        self.convergence = on;
        self
    }

    /// This study with the structure shared among its points (`true`, the
    /// default) or built again for every point and level (`false`).
    pub fn with_reuse(mut self, on: bool) -> Study {
        self.reuse = on;
        self
    }

    /// The order the points run in ([`Schedule`]).
    pub fn schedule(&self) -> Schedule {
        let axes: Vec<(&str, usize)> = self.axes.iter().map(|a| (a.key.as_str(), a.values.len())).collect();
        Schedule::new(&axes)
    }

    /// Number of points (the product of the axes' lengths; 1 with no axes).
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Whether the study has no points (never: an axis has at least one value).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The axis values of point `index`, first axis slowest.
    pub fn values_at(&self, index: usize) -> Vec<toml::Value> {
        let mut rest = index;
        let mut out = vec![toml::Value::Boolean(false); self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            out[k] = a.values[rest % a.values.len()].clone();
            rest /= a.values.len();
        }
        out
    }

    /// The config of point `index`: the base with each axis value set.
    pub fn config_at(&self, index: usize) -> Result<Config> {
        let overrides: Vec<Override> =
            self.axes.iter().zip(self.values_at(index)).map(|(a, v)| Override::new(&a.key, v)).collect();
        apply(&self.base, &overrides)
    }

    /// Compute point `index` (sequentially, in the calling thread): with
    /// reuse on, its levels share their structures among themselves (the
    /// retained-mode check and the result share one assembly).
    pub fn point(&self, index: usize) -> StudyPoint {
        if self.reuse {
            self.point_in(index, &StructureCache::default())
        } else {
            self.point_without_reuse(index)
        }
    }

    /// Compute point `index` building every system from scratch
    /// ([`Model::system`]): the reference the reusing path equals to the bit.
    pub fn point_without_reuse(&self, index: usize) -> StudyPoint {
        self.point_with(index, &Fresh)
    }

    /// Compute point `index` with its systems from `cache` (shared with the
    /// other points of its group).
    pub fn point_in(&self, index: usize, cache: &StructureCache) -> StudyPoint {
        self.point_with(index, cache)
    }

    fn point_with(&self, index: usize, build: Build) -> StudyPoint {
        let outcome = self.config_at(index).and_then(|cfg| {
            let model = cfg.validate()?.with_limits(self.limits);
            let mach_min = model.search().mach_min;
            if self.convergence && self.compute.flutter() {
                let (grown, flutter, conv) = grown_to_target_with(&model, build)?;
                let frequencies = if self.compute.frequencies() {
                    // On the basis the flutter result used (grown to a target, if any).
                    Some(build.system(&grown)?.natural_modes())
                } else {
                    None
                };
                return Ok(PointResult { flutter: Some(flutter), frequencies, mach_min, convergence: Some(conv) });
            }
            let sys = build.system(&model)?;
            let flutter = if self.compute.flutter() { Some(sys.critical_mach()?) } else { None };
            let frequencies = if self.compute.frequencies() { Some(sys.natural_modes()) } else { None };
            Ok(PointResult { flutter, frequencies, mach_min, convergence: None })
        });
        StudyPoint { index, values: self.values_at(index), outcome }
    }

    /// Run every point in parallel and hand each to `on_point` as it
    /// finishes (from the worker threads, in completion order; the points
    /// start in the order of [`Study::schedule`]). Fails only when the
    /// thread pool cannot be built.
    pub fn run<F>(&self, on_point: F) -> Result<()>
    where
        F: Fn(StudyPoint) + Sync + Send,
    {
        self.run_while(|p| {
            on_point(p);
            true
        })
    }

    /// As [`Study::run`], stopping early once `on_point` returns `false`
    /// (e.g. its reader has gone away): no point starts after that; points
    /// already running finish and are still handed over.
    pub fn run_while<F>(&self, on_point: F) -> Result<()>
    where
        F: Fn(StudyPoint) -> bool + Sync + Send,
    {
        let stop = AtomicBool::new(false);
        let on_point = |p: StudyPoint| {
            if !on_point(p) {
                stop.store(true, Ordering::Relaxed);
            }
        };
        let (threads, _) = self.thread_plan()?;
        let builder = rayon::ThreadPoolBuilder::new().num_threads(threads);
        let pool = builder.build().map_err(|e| Error::Solver(format!("cannot start the worker threads: {e}")))?;
        let n = self.len();
        let schedule = self.schedule();
        let groups = GroupCaches::default();
        // Each worker takes the next position: the points start in schedule
        // order, so a group's points run together and its cache is dropped
        // soon after its first point.
        let next = AtomicUsize::new(0);
        let work = || loop {
            let pos = next.fetch_add(1, Ordering::Relaxed);
            if pos >= n || stop.load(Ordering::Relaxed) {
                break;
            }
            let i = schedule.index_at(pos);
            if self.reuse {
                let g = schedule.group_at(pos);
                let cache = groups.acquire(g, schedule.group_size());
                let p = self.point_in(i, &cache);
                drop(cache);
                groups.release(g);
                on_point(p);
            } else {
                on_point(self.point_without_reuse(i));
            }
        };
        let workers = pool.current_num_threads().clamp(1, n.max(1));
        pool.scope(|s| {
            for _ in 0..workers {
                s.spawn(|_| work());
            }
        });
        Ok(())
    }
}

/// Lowest natural frequencies a study row reports.
pub const ROW_FREQUENCIES: usize = 6;

/// A study point as one record (a JSON Lines row of `aeroplate study`):
/// `index`, each axis key with its value, `status` (`error`, `ok` or the
/// flutter status), and, as the study computes them, `critical_mach`,
/// `flutter_frequency_hz`, `basis` with `convergence`, `modes` (the lowest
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
        for (a, v) in study.axes.iter().zip(&p.values) {
            map.serialize_entry(&a.key, v)?;
        }
        map.serialize_entry("status", self.status())?;
        if study.compute.flutter() {
            map.serialize_entry("critical_mach", &flutter.and_then(|f| f.critical_mach))?;
            map.serialize_entry("flutter_frequency_hz", &flutter.and_then(|f| f.flutter_frequency_hz))?;
            if study.convergence {
                map.serialize_entry("basis", &flutter.map(|f| f.modes))?;
                let conv = ok.and_then(|r| r.convergence.as_ref()).map(FlutterConvergence::report);
                map.serialize_entry("convergence", &conv)?;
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
        if let Err(e) = &p.outcome {
            map.serialize_entry("error", &e.to_string())?;
        }
        map.end()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    fn small() -> Config {
        let mut c = Config::default();
        c.modes.x = Some(4);
        c.modes.y = Some(2);
        c.modes.retained = None;
        c
    }

    #[test]
    fn ranges_include_stop_and_round() {
        assert_eq!(parse_range("k", "0:0.002:0.0005").unwrap(), vec![0.0, 0.0005, 0.001, 0.0015, 0.002]);
        assert_eq!(parse_range("k", "3:1:-1").unwrap(), vec![3.0, 2.0, 1.0]);
        assert_eq!(parse_range("k", "1:1:0.1").unwrap(), vec![1.0]);
        // STOP off the grid: the last value is below it.
        assert_eq!(parse_range("k", "0:1:0.3").unwrap(), vec![0.0, 0.3, 0.6, 0.9]);
    }

    #[test]
    fn bad_ranges_name_the_key_and_the_fault() {
        for (spec, needle) in [
            ("0:1:0", "zero"),
            ("0:1:-0.1", "away"),
            ("0:1", "START:STOP:STEP"),
            ("0:x:1", "STOP `x`"),
            ("0:inf:1", "finite"),
            ("0:1e9:1e-3", "more than"),
        ] {
            let e = parse_range("gpl.weight_fraction", spec).unwrap_err();
            let msg = e.to_string();
            assert!(msg.contains("gpl.weight_fraction") && msg.contains(needle), "{spec}: {msg}");
        }
    }

    #[test]
    fn lists_and_arrays() {
        let a = Axis::parse("gpl.pattern=X,O").unwrap();
        assert_eq!(a.values, vec![toml::Value::String("X".into()), toml::Value::String("O".into())]);
        let a = Axis::parse("patch.x=[0.1,0.3],[0.2,0.4]").unwrap();
        assert_eq!(a.values.len(), 2);
        assert!(a.values[1].is_array());
        assert!(Axis::parse("gpl.pattern").is_err());
        assert!(Axis::parse("=1,2").is_err());
        assert!(Axis::parse("control.kd=1,,2").is_err());
    }

    #[test]
    fn product_order_first_axis_slowest() {
        let axes =
            vec![Axis::parse("gpl.pattern=X,O").unwrap(), Axis::parse("gpl.weight_fraction=0,0.005,0.01").unwrap()];
        let s = Study::new(&small().validate().unwrap(), axes, Compute::Frequencies, Some(2)).unwrap();
        assert_eq!(s.len(), 6);
        let v = s.values_at(4);
        assert_eq!(v[0].as_str(), Some("O"));
        assert_eq!(v[1].as_float(), Some(0.005));
        let cfg = s.config_at(4).unwrap();
        assert_eq!(cfg.gpl.pattern, crate::Pattern::O);
        assert_eq!(cfg.gpl.weight_fraction, 0.005);
    }

    #[test]
    fn a_key_varied_twice_or_a_value_of_several_lines_is_refused() {
        let axes = vec![Axis::parse("control.kd=0,1").unwrap(), Axis::parse("control.kd=2,3").unwrap()];
        let e = Study::new(&small().validate().unwrap(), axes, Compute::Frequencies, None).unwrap_err();
        assert!(e.key() == Some("control.kd") && e.to_string().contains("only once"), "{e}");
        let e = Axis::parse("control.kd=1\n[patch]").unwrap_err();
        assert!(e.to_string().contains("one line"), "{e}");
    }

    #[test]
    fn an_integer_key_takes_an_integral_range() {
        let s = Study::new(
            &small().validate().unwrap(),
            vec![Axis::parse("modes.x=3:5:1").unwrap()],
            Compute::Frequencies,
            None,
        )
        .unwrap();
        assert_eq!(s.axes[0].values, vec![toml::Value::Integer(3), toml::Value::Integer(4), toml::Value::Integer(5)]);
        assert_eq!(s.config_at(2).unwrap().modes.x, Some(5));
        // A float key keeps its floats.
        let s = Study::new(
            &small().validate().unwrap(),
            vec![Axis::parse("control.kd=0:2:1").unwrap()],
            Compute::Frequencies,
            None,
        )
        .unwrap();
        assert_eq!(s.axes[0].values[1], toml::Value::Float(1.0));
    }

    #[test]
    fn unknown_key_is_refused_before_running() {
        let e =
            Study::new(&small().validate().unwrap(), vec![Axis::parse("gpl.weight=0,1").unwrap()], Compute::Both, None)
                .unwrap_err();
        assert!(e.is_input_error() && e.to_string().contains("gpl.weight"), "{e}");
        let e =
            Study::new(&small().validate().unwrap(), vec![Axis::parse("nosuch.key=0,1").unwrap()], Compute::Both, None)
                .unwrap_err();
        assert!(e.to_string().contains("nosuch"), "{e}");
    }

    #[test]
    fn every_point_reported_once_and_a_bad_point_is_an_error_row() {
        // g = -0.01 is refused by validation; the other points still run.
        let axes = vec![Axis::parse("gpl.weight_fraction=0,-0.01,0.01").unwrap()];
        let s = Study::new(&small().validate().unwrap(), axes, Compute::Both, Some(2)).unwrap();
        let seen = Mutex::new(Vec::new());
        s.run(|p| seen.lock().unwrap().push(p)).unwrap();
        let mut seen = seen.into_inner().unwrap();
        seen.sort_by_key(|p| p.index);
        assert_eq!(seen.iter().map(|p| p.index).collect::<Vec<_>>(), vec![0, 1, 2]);
        let e = seen[1].outcome.as_ref().unwrap_err();
        assert_eq!(e.key(), Some("gpl.weight_fraction"));
        // Each good point equals the same case computed on its own.
        for p in [&seen[0], &seen[2]] {
            let r = p.outcome.as_ref().unwrap();
            let direct = s.config_at(p.index).unwrap().validate().unwrap().system().unwrap();
            assert_eq!(r.flutter.as_ref().unwrap(), &direct.critical_mach().unwrap());
            assert_eq!(r.frequencies.as_ref().unwrap()[0].omega, direct.natural_modes()[0].omega);
        }
        // More GPL, stiffer plate.
        let f = |i: usize| seen[i].outcome.as_ref().unwrap().frequencies.as_ref().unwrap()[0].omega;
        assert!(f(2) > f(0));
    }

    #[test]
    fn convergence_reports_ride_on_each_point() {
        // 12 x 4 with the patch: one aligned unit of the periods (6, 4), so
        // the plain levels 3x1 ... 12x4.
        let mut base = small();
        (base.modes.x, base.modes.y) = (Some(12), Some(4));
        let axes = vec![Axis::parse("gpl.pattern=X,O").unwrap()];
        let s = Study::new(&base.validate().unwrap(), axes, Compute::Both, Some(2)).unwrap().with_convergence(true);
        let seen = Mutex::new(Vec::new());
        s.run(|p| seen.lock().unwrap().push(p)).unwrap();
        for p in seen.into_inner().unwrap() {
            let r = p.outcome.unwrap();
            let (direct, conv) = crate::studies::convergence::critical_mach_converged(
                &s.config_at(p.index).unwrap().validate().unwrap(),
            )
            .unwrap();
            assert_eq!(r.flutter.as_ref(), Some(&direct));
            assert_eq!(r.convergence.as_ref(), Some(&conv));
            assert!(conv.sequence.len() >= 3 && conv.extrapolation.is_some(), "{conv:?}");
            assert_eq!(r.frequencies.unwrap().len(), 48);
        }
        // Off by default: no report, same result.
        let plain = Study::new(
            &small().validate().unwrap(),
            vec![Axis::parse("gpl.pattern=X").unwrap()],
            Compute::CriticalMach,
            None,
        )
        .unwrap()
        .point(0);
        assert_eq!(plain.outcome.unwrap().convergence, None);
    }
}
