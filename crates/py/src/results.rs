//! Result objects: immutable, picklable records holding the core's results,
//! with numpy arrays for the columns. Their dicts are the core's serde form
//! (the CLI's JSON), and they pickle through it too.

use crate::convert::vec_f64;
use crate::frames::convert;
use aeroplate::analysis::buckling::Buckling;
use aeroplate::analysis::sweep::TrackedSweep;
use aeroplate::analysis::tracking::{Branch, BranchSweep};
use aeroplate::studies::convergence::{Extrapolation, FlutterConvergence};
use aeroplate::{c64, FlutterResult, FlutterStatus, NaturalMode};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pythonize::{depythonize, pythonize};
use serde::Serialize;

/// `v`'s JSON form (what the CLI writes) as plain Python data: tuples as lists.
pub fn json_form<'py>(py: Python<'py>, v: &impl Serialize) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(pythonize(py, &value)?)
}

/// `__reduce__` through the serde form: `(cls._from_state, (state,))`.
pub fn reduce<'py, T: pyo3::PyClass>(
    slf: &Bound<'py, T>,
    state: &impl Serialize,
) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
    Ok((slf.as_any().get_type().getattr("_from_state")?, (pythonize(slf.py(), state)?,)))
}

/// The structure's natural modes (plate + patch, no flow, no control),
/// ascending in frequency: one entry per retained structural mode.
///
/// Columns (numpy arrays of equal length): ``p``, ``q`` (the dominant sine
/// half-wave numbers along x and y), ``omega`` (rad/s), ``frequency_hz``
/// and ``omega_bar`` (the paper's omega h sqrt(rho_M / E_M)).
#[pyclass(frozen, eq, module = "aeroplate", name = "NaturalModes")]
#[derive(Debug, Clone, PartialEq)]
pub struct PyNaturalModes(pub Vec<NaturalMode>);

impl PyNaturalModes {
    fn col(&self, f: fn(&NaturalMode) -> f64) -> Vec<f64> {
        self.0.iter().map(f).collect()
    }
}

#[pymethods]
impl PyNaturalModes {
    #[staticmethod]
    fn _from_state(state: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(PyNaturalModes(depythonize(state)?))
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        reduce(slf, &slf.get().0)
    }

    /// Dominant half-wave number along x (flow direction) of each mode.
    #[getter]
    fn p<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_iter(py, self.0.iter().map(|m| m.p as i64))
    }
    /// Dominant half-wave number along y of each mode.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_iter(py, self.0.iter().map(|m| m.q as i64))
    }
    /// Circular frequency omega (rad/s).
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.col(|m| m.omega))
    }
    /// Frequency omega / 2 pi (Hz).
    #[getter]
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.col(|m| m.frequency_hz))
    }
    /// Dimensionless frequency omega h sqrt(rho_M / E_M).
    #[getter]
    fn omega_bar<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.col(|m| m.omega_bar))
    }

    /// The modes as a list of dicts with keys p, q, omega, frequency_hz,
    /// omega_bar (the shape of the CLI's ``frequencies --format json``).
    fn to_list<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_form(py, &self.0)
    }

    fn __len__(&self) -> usize {
        self.0.len()
    }

    fn __repr__(&self) -> String {
        let first = self.0.first().map(|m| format!(", omega_bar[0]={:.5}", m.omega_bar)).unwrap_or_default();
        format!("NaturalModes({} modes{first})", self.0.len())
    }
}

type ModePair = ((usize, usize), (usize, usize));

/// The critical flutter point of a model, as found by the core's search
/// over ``[analysis.mach_min, analysis.mach_max]``.
///
/// ``status`` is ``"flutter"`` (a crossing in the range; ``critical_mach``
/// is set), ``"below_range"`` (already unstable at ``mach_min``; the paper
/// plots this as Ma_c = mach_min), ``"none_in_range"`` (stable up to
/// ``mach_max``) or ``"divergence"`` (static divergence in the range: a
/// real eigenvalue through zero; ``critical_mach`` is its Mach number, the
/// frequency 0 and ``coalescing_modes`` ``None``). The other fields are
/// ``None`` unless ``status`` is ``"flutter"`` or ``"divergence"``.
#[pyclass(frozen, eq, module = "aeroplate", name = "FlutterResult")]
#[derive(Debug, Clone, PartialEq)]
pub struct PyFlutterResult {
    /// The core's result.
    pub r: FlutterResult,
    /// Its convergence report, when computed.
    pub conv: Option<FlutterConvergence>,
}

type FlutterState = (FlutterResult, Option<c64>, Option<FlutterConvergence>);

impl PyFlutterResult {
    /// The extrapolated Ma_c and its estimated error, when a report is attached.
    pub fn extrapolation(&self) -> Option<Extrapolation> {
        self.conv.as_ref().and_then(|c| c.extrapolation)
    }
    // The core's serde form skips the eigenvalue: the state carries it.
    fn state(&self) -> (&FlutterResult, Option<c64>, &Option<FlutterConvergence>) {
        (&self.r, self.r.critical_eigenvalue, &self.conv)
    }
    fn from_state((mut r, eigenvalue, conv): FlutterState) -> Self {
        r.critical_eigenvalue = eigenvalue;
        PyFlutterResult { r, conv }
    }
}

#[pymethods]
impl PyFlutterResult {
    #[staticmethod]
    fn _from_state(state: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self::from_state(depythonize(state)?))
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        reduce(slf, &slf.get().state())
    }

    /// ``"flutter"``, ``"below_range"``, ``"none_in_range"`` or ``"divergence"``.
    #[getter]
    fn status(&self) -> &'static str {
        self.r.status.as_str()
    }
    /// Critical Mach number Ma_c (within ``analysis.tolerance``), or None.
    #[getter]
    fn critical_mach(&self) -> Option<f64> {
        self.r.critical_mach
    }
    /// Flutter frequency Im(lambda_c) / 2 pi (Hz), or None.
    #[getter]
    fn flutter_frequency_hz(&self) -> Option<f64> {
        self.r.flutter_frequency_hz
    }
    /// Dimensionless dynamic pressure lambda_cr = zeta_cr a^3 / D11, or None.
    #[getter]
    fn critical_lambda(&self) -> Option<f64> {
        self.r.critical_lambda
    }
    /// The critical eigenvalue lambda_c (1/s, Im >= 0), or None.
    #[getter]
    fn critical_eigenvalue(&self) -> Option<c64> {
        self.r.critical_eigenvalue
    }
    /// The two structural modes ((p, q), (p, q)) carrying most of the
    /// flutter mode's energy, lower-frequency first, or None.
    #[getter]
    fn coalescing_modes(&self) -> Option<ModePair> {
        self.r.coalescing_modes.map(|[a, b]| (a, b))
    }
    /// Sine modes of the basis, (x, y).
    #[getter]
    fn modes(&self) -> (usize, usize) {
        self.r.modes
    }
    /// Number of eigenvalue solves the search spent.
    #[getter]
    fn eigen_solves(&self) -> usize {
        self.r.eigen_solves
    }
    /// On a basis refined in the whole space: Ma_c of the reduction to
    /// ``modes.retained`` structural modes, from which ``critical_mach`` was
    /// refined to the critical point of every coordinate (with a
    /// convergence report: the coarsest level's reduction, whose refined
    /// point every finer level continues); None when not refined.
    #[getter]
    fn modal_mach(&self) -> Option<f64> {
        self.r.modal_mach
    }
    /// Why the whole-space refinement was tried and not taken
    /// (``"no_convergence"``, ``"another_branch"``, ``"outside_range"``):
    /// the result is then the reduction's. None otherwise.
    #[getter]
    fn refinement_failure(&self) -> Option<&'static str> {
        use aeroplate::analysis::flutter::RefinementFailure as F;
        self.r.refinement_failure.map(|f| match f {
            F::NoConvergence => "no_convergence",
            F::AnotherBranch => "another_branch",
            F::OutsideRange => "outside_range",
        })
    }
    /// dMa_c/dp of every design parameter of the control (gains, patch
    /// edges, sensor coordinates), keyed as the case names it
    /// (``"control.kd"``, ``"patch.x[1]"``, ``"patch.2.kv"``, ...), with
    /// None where Ma_c is not differentiable in it; None unless asked for
    /// (``Model.critical_mach(sensitivities=True)``).
    #[getter]
    fn sensitivities(&self) -> Option<std::collections::BTreeMap<String, Option<f64>>> {
        self.r.sensitivities.clone()
    }
    /// What the sensitivities leave out, and why (empty when nothing).
    #[getter]
    fn sensitivity_notes(&self) -> Vec<String> {
        self.r.sensitivity_notes.clone()
    }
    /// Crossings the search passed over because the basis does not resolve
    /// their coalescing pair (its in-vacuo split is below the two
    /// frequencies' estimated errors, and its growth rate stayed below
    /// them): one dict each, with ``mach``, ``modes``, ``split_hz`` and
    /// ``accuracy_hz``; empty when none.
    #[getter]
    fn unresolved_pairs<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        self.r.unresolved_pairs.iter().map(|u| json_form(py, u)).collect()
    }
    /// True when the search found a crossing in the range.
    #[getter]
    fn is_flutter(&self) -> bool {
        self.r.status == FlutterStatus::Flutter
    }
    /// How converged ``critical_mach`` is in the size of the sine basis (the
    /// coarser levels, the extrapolated value, its estimated error, the
    /// fitted order, the ``retained`` check), or None when not computed
    /// (``critical_mach(convergence=False)``).
    #[getter]
    fn convergence(&self) -> Option<PyConvergence> {
        let conv = self.conv.clone()?;
        Some(PyConvergence { result: PyFlutterResult { r: self.r.clone(), conv: None }, conv })
    }
    /// The extrapolated critical Mach number (the converged estimate), or None.
    #[getter]
    fn extrapolated_mach(&self) -> Option<f64> {
        self.extrapolation().map(|e| e.limit)
    }
    /// Estimated error of ``extrapolated_mach``, or None.
    #[getter]
    fn estimated_error(&self) -> Option<f64> {
        self.extrapolation().map(|e| e.error)
    }

    /// The result as a dict with the keys of the CLI's ``flutter --format
    /// json`` (without its ``mach_range``); ``coalescing_modes`` as lists.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_form(py, &self.r)
    }

    fn __repr__(&self) -> String {
        let mut s = format!("FlutterResult(status={:?}", self.status());
        if let Some(m) = self.r.critical_mach {
            s += &format!(", critical_mach={m:.6}");
        }
        if let Some(f) = self.r.flutter_frequency_hz {
            s += &format!(", flutter_frequency_hz={f:.3}");
        }
        if let Some([(a, b), (c, d)]) = self.r.coalescing_modes {
            s += &format!(", coalescing_modes=(({a}, {b}), ({c}, {d}))");
        }
        if let Some(e) = self.extrapolation() {
            s += &format!(", extrapolated_mach={:.6} +- {:.2e}", e.limit, e.error);
        }
        s + ")"
    }
}

/// Eigenvalue branches tracked over a Mach sweep (the paper's Figs. 5, 8,
/// 11, 14): one branch per retained structural mode, each followed from
/// one Mach number to the next by eigenvector correlation (the core's
/// tracking), so a branch is one physical mode, not the k-th eigenvalue.
///
/// ``values`` is a complex array of shape ``(len(mach), n_branches)``
/// (Im >= 0 member of each pair), so ``plt.plot(s.mach, s.values.imag)``
/// draws every branch; ``labels`` gives the (p, q) of the structural mode
/// each branch starts as, ``start_mode`` its index.
#[pyclass(frozen, eq, module = "aeroplate", name = "Sweep")]
#[derive(Debug, Clone, PartialEq)]
pub struct PySweep {
    s: BranchSweep,
    crossing: Option<(f64, usize)>,
    flutter: PyFlutterResult,
}

// The branches' serde form is the CLI's (real, imag, frequency_hz): the
// state keeps the complex values instead.
type SweepState = (Vec<f64>, Vec<(usize, (usize, usize), Vec<c64>)>, Option<(f64, usize)>, FlutterState);

impl PySweep {
    /// From the core's tracked sweep and its flutter marker.
    pub fn from_core(t: TrackedSweep) -> Self {
        PySweep {
            crossing: t.sweep.first_crossing(),
            flutter: PyFlutterResult { r: t.flutter, conv: None },
            s: t.sweep,
        }
    }
    fn grid<'py, T: numpy::Element>(&self, py: Python<'py>, f: fn(&c64) -> T) -> Bound<'py, PyArray2<T>> {
        let b = &self.s.branches;
        Array2::from_shape_fn((self.s.mach.len(), b.len()), |(k, i)| f(&b[i].values[k])).into_pyarray(py)
    }
}

#[pymethods]
impl PySweep {
    #[staticmethod]
    fn _from_state(state: &Bound<'_, PyAny>) -> PyResult<Self> {
        Self::from_state(depythonize(state)?)
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        let s = slf.get();
        let b: Vec<_> = s.s.branches.iter().map(|b| (b.start_mode, b.label, &b.values)).collect();
        reduce(slf, &(&s.s.mach, b, s.crossing, s.flutter.state()))
    }

    /// The Mach numbers, in the order given.
    #[getter]
    fn mach<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.s.mach)
    }
    /// lambda (1/s), shape ``(len(mach), n_branches)``.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<c64>> {
        self.grid(py, |z| *z)
    }
    /// Frequency Im(lambda) / 2 pi (Hz), shape ``(len(mach), n_branches)``.
    #[getter]
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.grid(py, |z| z.im / (2.0 * std::f64::consts::PI))
    }
    /// (p, q) of the structural mode each branch starts as.
    #[getter]
    fn labels(&self) -> Vec<(usize, usize)> {
        self.s.branches.iter().map(|b| b.label).collect()
    }
    /// Index (0 = lowest) of the structural mode each branch starts as.
    #[getter]
    fn start_mode(&self) -> Vec<usize> {
        self.s.branches.iter().map(|b| b.start_mode).collect()
    }

    /// The first sampled Mach number at which a branch turns unstable,
    /// linearly interpolated between samples, with that branch's index;
    /// None if no branch crosses within the sweep. (``Model.critical_mach``
    /// gives the crossing to tolerance; ``flutter`` is the sweep's marker.)
    fn first_crossing(&self) -> Option<(f64, usize)> {
        self.crossing
    }

    /// The sweep as a pandas DataFrame in long form, one row per Mach
    /// number and branch (the CLI's ``sweep --format csv``): ``mach``,
    /// ``branch``, ``p``, ``q``, ``start_mode``, ``real``, ``imag`` (1/s),
    /// ``frequency_hz``. Needs pandas (``pip install 'aeroplate[pandas]'``).
    fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        convert(slf.as_any(), "sweep_to_pandas")
    }
    /// The sweep as an xarray Dataset on dimensions ``(mach, branch)``:
    /// variables ``real``, ``imag`` (1/s) and ``frequency_hz`` (Hz), the
    /// branches' ``p``, ``q``, ``label`` and ``start_mode`` as coordinates,
    /// units in each variable's attrs; it writes to netCDF (``to_netcdf``).
    /// Needs xarray (``pip install 'aeroplate[xarray]'``).
    fn to_xarray<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        convert(slf.as_any(), "sweep_to_xarray")
    }

    /// The sweep's flutter marker: the critical-Mach search over the
    /// sweep's range (lowest to highest Mach number given), to the search's
    /// tolerance, on the same matrices. It is what ``aeroplate sweep``
    /// marks on its plot and reports as ``critical_mach``, from the same
    /// core function.
    #[getter]
    fn flutter(&self) -> PyFlutterResult {
        self.flutter.clone()
    }

    /// Number of branches.
    fn __len__(&self) -> usize {
        self.s.branches.len()
    }

    fn __repr__(&self) -> String {
        let m = &self.s.mach;
        let range = m.first().zip(m.last()).map(|(a, b)| format!(", Mach {a}..{b}")).unwrap_or_default();
        format!("Sweep({} branches x {} Mach numbers{range})", self.s.branches.len(), m.len())
    }
}

impl PySweep {
    fn from_state((mach, b, crossing, flutter): SweepState) -> PyResult<Self> {
        if b.iter().any(|(_, _, v)| v.len() != mach.len()) {
            return Err(PyValueError::new_err("Sweep: the fields differ in length"));
        }
        let branches = b.into_iter().map(|(start_mode, label, values)| Branch { start_mode, label, values }).collect();
        let flutter = PyFlutterResult::from_state(flutter);
        Ok(PySweep { s: BranchSweep { mach, branches }, crossing, flutter })
    }
}

type Level = ((usize, usize), f64);
type RetainedTuple = (usize, usize, f64);

/// A critical Mach number with its convergence report in the size of the
/// sine basis (the core's ``convergence`` module): Ma_c on coarser bases
/// at the same x:y ratio, the fitted order p of v(m) = L + C m^-p and the
/// extrapolated limit L with an error estimate.
///
/// ``result`` is the ``FlutterResult`` on the requested basis (grown to
/// ``modes.target`` when the case sets one); ``sequence`` lists
/// ``((x, y), Ma_c)`` per level, coarsest first; ``extrapolated``,
/// ``estimated_error`` and ``order`` are None when the sequence allows no
/// extrapolation.
#[pyclass(frozen, eq, module = "aeroplate", name = "Convergence")]
#[derive(Debug, Clone, PartialEq)]
pub struct PyConvergence {
    result: PyFlutterResult,
    conv: FlutterConvergence,
}

impl PyConvergence {
    /// From the core's pair.
    pub fn from_core(r: &FlutterResult, c: &FlutterConvergence) -> Self {
        PyConvergence { result: PyFlutterResult { r: r.clone(), conv: None }, conv: c.clone() }
    }
}

#[pymethods]
impl PyConvergence {
    #[staticmethod]
    fn _from_state(state: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (result, conv): (FlutterState, FlutterConvergence) = depythonize(state)?;
        Ok(PyConvergence { result: PyFlutterResult::from_state(result), conv })
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        reduce(slf, &(slf.get().result.state(), &slf.get().conv))
    }

    /// The flutter result on the requested (or target-grown) basis.
    #[getter]
    fn result(&self) -> PyFlutterResult {
        self.result.clone()
    }
    /// ``((x, y), Ma_c)`` of each basis level, coarsest first.
    #[getter]
    fn sequence(&self) -> Vec<Level> {
        self.conv.sequence.clone()
    }
    /// The extrapolated limit of Ma_c as the basis grows, or None.
    #[getter]
    fn extrapolated(&self) -> Option<f64> {
        self.conv.extrapolation.map(|e| e.limit)
    }
    /// Estimated error of ``extrapolated``, or None.
    #[getter]
    fn estimated_error(&self) -> Option<f64> {
        self.conv.extrapolation.map(|e| e.error)
    }
    /// Fitted convergence order p, or None.
    #[getter]
    fn order(&self) -> Option<f64> {
        self.conv.extrapolation.and_then(|e| e.order)
    }
    /// ``(x, y)`` periods of the basis in the patch edges' sine phase, or None.
    #[getter]
    fn periods(&self) -> Option<(usize, usize)> {
        self.conv.periods
    }
    /// Whether every level is a whole multiple of ``periods`` (a smooth sequence).
    #[getter]
    fn aligned(&self) -> bool {
        self.conv.aligned
    }
    /// How the finer levels were found: ``"search"`` (from this point's
    /// own coarsest level, as a single run) or ``"continuation"`` (from a
    /// neighbouring study point's critical points).
    #[getter]
    fn method(&self) -> &'static str {
        self.conv.method()
    }
    /// ``(retained, doubled, Ma_c with doubled)``: the truncation check of
    /// ``modes.retained``, or None without a reduction.
    #[getter]
    fn retained_check(&self) -> Option<RetainedTuple> {
        self.conv.retained_check.map(|c| (c.retained, c.doubled, c.critical_mach))
    }
    /// Relative change |Ma(2k) - Ma(k)| / Ma(k) when the retained modes are doubled, or None.
    #[getter]
    fn retained_effect(&self) -> Option<f64> {
        self.conv.retained_effect()
    }
    /// ``((x, y), Ma_c)`` at the next smaller basis, or None.
    #[getter]
    fn previous(&self) -> Option<Level> {
        self.conv.previous()
    }
    /// Estimated relative error |v - L| / L of the requested basis's value, or None.
    #[getter]
    fn relative_error_of_value(&self) -> Option<f64> {
        self.conv.relative_error_of_value()
    }

    fn __repr__(&self) -> String {
        let e = match self.conv.extrapolation {
            Some(x) => format!(", extrapolated={:.6} +- {:.2e}", x.limit, x.error),
            None => String::new(),
        };
        format!("Convergence({} levels{e}; {})", self.conv.sequence.len(), self.result.__repr__())
    }
}

/// Linear buckling under the case's ``[load]`` (MODEL.md section 11): the
/// smallest load factor s > 0 at which K_elastic + s Kg is singular.
///
/// ``load_factor`` is s (s < 1: the given load is already past buckling),
/// ``mode`` the dominant (p, q) half-waves of the buckling mode,
/// ``critical`` the critical resultants s (Nx, Ny, Nxy) as a dict
/// ``{"nx", "ny", "nxy"}`` (N/m, tension positive), ``modes`` the basis
/// size (x, y) and ``residual`` the eigen-solver's relative residual.
/// ``to_dict()`` gives the keys of ``aeroplate buckling --json``.
#[pyclass(frozen, eq, module = "aeroplate", name = "Buckling")]
#[derive(Debug, Clone, PartialEq)]
pub struct PyBuckling(pub Buckling);

#[pymethods]
impl PyBuckling {
    #[staticmethod]
    fn _from_state(state: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(PyBuckling(depythonize(state)?))
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        reduce(slf, &slf.get().0)
    }

    /// Load factor s: the plate buckles under s times the whole ``[load]``.
    #[getter]
    fn load_factor(&self) -> f64 {
        self.0.load_factor
    }
    /// Dominant sine half-wave numbers (p along x, q along y) of the buckling mode.
    #[getter]
    fn mode(&self) -> (usize, usize) {
        self.0.mode
    }
    /// The critical resultants s (Nx, Ny, Nxy) (N/m, tension positive), as
    /// ``{"nx": ..., "ny": ..., "nxy": ...}``.
    #[getter]
    fn critical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_form(py, &self.0.critical)
    }
    /// Size of the discretization used, (x, y) (the sine basis: half-waves).
    #[getter]
    fn modes(&self) -> (usize, usize) {
        self.0.modes
    }
    /// The eigen-solver's relative residual ||K_e v + s Kg v|| / ||K_e v||.
    #[getter]
    fn residual(&self) -> f64 {
        self.0.residual
    }

    /// The result as a dict with the keys of ``aeroplate buckling --json``.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_form(py, &self.0)
    }

    fn __repr__(&self) -> String {
        let c = &self.0.critical;
        format!(
            "Buckling(load_factor={:.6}, mode=({}, {}), critical=(nx={:.6e}, ny={:.6e}, nxy={:.6e}))",
            self.0.load_factor, self.0.mode.0, self.0.mode.1, c.nx, c.ny, c.nxy
        )
    }
}
