//! The validated model: what [`crate::Config::validate`] returns and every
//! analysis takes. Holding a `Model` means every input passed its checks;
//! its fields are private, so it cannot be changed into one that did not.

pub mod compensator;
pub mod control;
pub mod flow;
pub mod geometry;
pub mod laminate;
pub mod limits;
pub mod material;
pub mod patch;
pub mod piston;
pub mod ply;
pub mod prestress;
pub mod search;
pub mod structure;
pub mod theory;

use crate::discretization::Discretization;
use crate::input::config::Config;
use crate::model::compensator::Compensator;
use crate::model::control::Control;
use crate::model::geometry::Rect;
use crate::model::laminate::Laminate;
use crate::model::limits::Limits;
use crate::model::patch::Patch;
use crate::model::structure::Structure;
use crate::model::theory::Theory;
use std::sync::Arc;

pub use flow::Flow;
pub use search::{ConvergenceTarget, Search};

/// A validated case: structure, flow, discretization and search settings.
#[derive(Debug, Clone)]
pub struct Model {
    config: Config,
    structure: Structure,
    flow: Flow,
    discretization: Arc<dyn Discretization>,
    search: Search,
    retained: Option<usize>,
    target: Option<ConvergenceTarget>,
    limits: Limits,
    compensator: Option<Arc<Compensator>>,
}

impl PartialEq for Model {
    /// Two models are equal when they come from equal configurations and
    /// use the same discretization.
    fn eq(&self, other: &Self) -> bool {
        self.config == other.config
            && self.structure == other.structure
            && self.retained == other.retained
            && crate::discretization::same(self.discretization.as_ref(), other.discretization.as_ref())
    }
}

impl Model {
    /// Build a model from validated parts (the validation's last step).
    pub(crate) fn new(
        config: Config,
        structure: Structure,
        flow: Flow,
        discretization: Arc<dyn Discretization>,
        search: Search,
        retained: Option<usize>,
        target: Option<ConvergenceTarget>,
    ) -> Self {
        Model {
            config,
            structure,
            flow,
            discretization,
            search,
            retained,
            target,
            limits: Limits::default(),
            compensator: None,
        }
    }

    /// This model with the memory and work limits `limits`
    /// ([`crate::system::cost`] checks every request against them before
    /// any assembly; [`Limits::default`] when not given).
    pub fn with_limits(&self, limits: Limits) -> Model {
        Model { limits, ..self.clone() }
    }

    /// This model with its LQG controller designed: `compensator` joins
    /// every analysis of it (and of its copies on other discretizations).
    pub fn with_compensator(&self, compensator: Arc<Compensator>) -> Model {
        Model { compensator: Some(compensator), ..self.clone() }
    }

    /// This model without a designed compensator (the open loop of an LQG case).
    pub(crate) fn without_compensator(&self) -> Model {
        Model { compensator: None, ..self.clone() }
    }

    /// The designed LQG compensator, once [`crate::system::lqg`] has
    /// designed it (`None` for the static law, and before the design).
    pub fn compensator(&self) -> Option<&Arc<Compensator>> {
        self.compensator.as_ref()
    }

    /// The LQG settings of the case's `control.kind = "lqg"`, if any.
    pub fn lqg(&self) -> Option<&crate::model::control::Lqg> {
        self.control().and_then(|c| c.lqg.as_ref())
    }

    /// The memory and work limits of its requests.
    pub fn limits(&self) -> Limits {
        self.limits
    }

    /// This model on another discretization of the same structure (a
    /// coarser level of a convergence report, or a user's own basis), with
    /// `retained` structural modes kept (all when `None`).
    pub fn with_discretization(&self, discretization: Arc<dyn Discretization>, retained: Option<usize>) -> Model {
        Model { discretization, retained, ..self.clone() }
    }

    /// The configuration it was built from (validated), as given: a
    /// `kind = "auto"` stays `auto` (so a changed copy chooses its basis
    /// again), with the thickness shorthand's defaults filled in. The basis
    /// chosen is [`Model::discretization`], the convergence target used
    /// [`Model::target`].
    pub fn config(&self) -> &Config {
        &self.config
    }
    /// The convergence target the critical Mach number is grown to: the
    /// case's `modes.target`, or under `kind = "auto"` on a patch case's
    /// spline basis [`crate::input::discretization::AUTO_TARGET`]; `None`:
    /// the basis as given.
    pub fn target(&self) -> Option<ConvergenceTarget> {
        self.target
    }
    /// Whether the growth to the convergence target starts one step grown,
    /// its first report skipped: under `kind = "auto"` with no spline key
    /// and no `modes.target` of the case's own, on a sparse (spline)
    /// basis. The default space's report cannot meet 1e-5 on a patch case
    /// (the patch corners limit its levels to an order near 1.4: the
    /// built-in case and every patch preset report 1.1e-4 there), so the
    /// first growth is taken unmeasured (0.17 s of 0.9 s on the built-in
    /// case; the final report is the same). Read by the growth
    /// ([`crate::studies::convergence`]) and by its cost estimate.
    pub fn starts_grown(&self) -> bool {
        let c = &self.config;
        self.target.is_some()
            && c.discretization.kind == crate::input::discretization::Kind::Auto
            && !c.discretization.has_spline_keys()
            && c.modes.target.is_none()
            && self.discretization.shape(&self.structure).sparse
    }
    /// The structure: plate, laminate, patch, control, theory.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }
    /// The plate's extent [0, a] x [0, b].
    pub fn plate(&self) -> &Rect {
        &self.structure.plate
    }
    /// Plate thickness h (m).
    pub fn thickness(&self) -> f64 {
        self.structure.thickness
    }
    /// Laminate resultants of the base plate.
    pub fn laminate(&self) -> &Laminate {
        &self.structure.laminate
    }
    /// The piezoelectric patches, in the case's order.
    pub fn patches(&self) -> &[Patch] {
        &self.structure.patches
    }
    /// The first piezoelectric patch, if any (the one patch of the paper's
    /// cases).
    pub fn patch(&self) -> Option<&Patch> {
        self.structure.patches.first()
    }
    /// The feedback law of the patches, if any.
    pub fn control(&self) -> Option<&Control> {
        self.structure.control.as_ref()
    }
    /// Plate theory of the structural model.
    pub fn theory(&self) -> Theory {
        self.structure.theory
    }
    /// The air.
    pub fn flow(&self) -> &Flow {
        &self.flow
    }
    /// The discretization the analyses assemble.
    pub fn discretization(&self) -> &dyn Discretization {
        self.discretization.as_ref()
    }
    /// The discretization, shared.
    pub fn discretization_arc(&self) -> Arc<dyn Discretization> {
        self.discretization.clone()
    }
    /// The flutter-search settings of `[analysis]`.
    pub fn search(&self) -> Search {
        self.search
    }
    /// Structural modes kept in the aeroelastic analyses (all when `None`).
    pub fn retained(&self) -> Option<usize> {
        self.retained
    }
    /// Plate length a along the flow (m).
    pub fn length(&self) -> f64 {
        self.structure.length()
    }
    /// Plate width b (m).
    pub fn width(&self) -> f64 {
        self.structure.width()
    }
    /// Bending stiffness D11 of the base plate (N m), the scale of lambda = zeta a^3 / D11.
    pub fn d11(&self) -> f64 {
        self.structure.laminate.d[(0, 0)]
    }
    /// Remarks on how far the discretization represents the structure,
    /// for the flutter report ([`crate::Discretization::notes`]).
    pub fn notes(&self) -> Vec<String> {
        self.discretization.notes(&self.structure)
    }
    /// omega_bar = omega h sqrt(rho_M / E_M), the paper's dimensionless frequency.
    pub fn omega_bar(&self, omega: f64) -> f64 {
        let m = &self.config.matrix;
        omega * self.structure.thickness * (m.density / m.youngs_modulus).sqrt()
    }
}
