//! Many analyses of related models: the convergence report over a
//! discretization's refinement sequence, parameter studies, and what the
//! points of a study share; the paper's tables and figures reproduced, with
//! the data of their plots and the text of their tables.

pub mod axis;
pub mod chart;
pub mod compute;
pub mod convergence;
pub mod design;
pub mod design_study;
pub mod extrapolation;
pub mod frequency_convergence;
pub mod preset_info;
pub mod preset_response;
pub mod preset_study;
pub mod reproduce;
pub mod reuse;
pub mod row;
pub mod seeds;
pub mod study;
pub mod tables;
