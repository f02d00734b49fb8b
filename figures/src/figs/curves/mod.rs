//! Bifurcation curves in (γ, Pe): the points of one curve on a γ grid
//! ([`points`]), read back from Parquet ([`read`]), drawn over Fig. 3 and
//! the attractor map ([`draw`]) and paired with Fig. 3's region boundaries
//! ([`boundaries`]).

pub mod boundaries;
pub mod draw;
pub mod points;
pub mod read;
