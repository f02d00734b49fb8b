//! Bifurcation curves in (γ, Pe): the points of one curve at one γ
//! ([`points`]), a curve traced over a γ grid by tracking each event from
//! one γ to the next ([`chain`]), where a torus curve ends ([`ends`]), read back from Parquet ([`read`]), drawn
//! over Fig. 3 and the attractor map ([`draw`]) and paired with Fig. 3's
//! region boundaries ([`boundaries`]).

pub mod boundaries;
pub mod chain;
pub mod draw;
pub mod ends;
pub mod points;
pub mod read;
pub mod target;
