//! Linear buckling under the in-plane prestress (MODEL.md section 11), the
//! analysis: [`Model::buckling`], the smallest load factor s > 0 with
//! det(K_e + s Kg) = 0 of the model's whole `[load]`. The eigen-solve
//! (dense and sparse paths) and the check that refuses a buckled plate
//! before any other analysis are the system stage's
//! ([`crate::system::buckling`]).

use crate::error::{Error, Result};
use crate::model::Model;
pub use crate::system::buckling::{
    assemble_unbuckled, check_not_buckled, solve, solve_by, Buckling, Path, BUCKLING_RESIDUAL, MAX_LOAD_FACTOR,
};
use crate::system::cost::Request;

impl Model {
    /// The linear buckling point of this model's `[load]` (MODEL.md section
    /// 11, module docs): assembles the discretization and solves
    /// det(K_e + s Kg) = 0 for the smallest s > 0. Errors name `load` when
    /// there is no load or it compresses nowhere.
    pub fn buckling(&self) -> Result<Buckling> {
        let prestress = self.structure().prestress;
        if prestress.is_zero() {
            return Err(Error::invalid(
                "load",
                "absent or zero",
                "there is no in-plane load to buckle under: give [load] nx, ny or nxy (N/m, tension positive)",
            ));
        }
        self.check_cost(&Request::Buckling)?;
        let mats = self.discretization().assemble(self.structure())?;
        let mut b = solve(&mats, &prestress)?;
        b.modes = self.discretization().size();
        Ok(b)
    }
}
