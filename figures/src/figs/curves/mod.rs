//! Bifurcation curves in (γ, Pe): the points of one curve on a γ grid
//! ([`points`]).

pub mod chain;
pub mod points;
