//! Which periodic orbits are attractors at a cell.

use super::orbits::{ClassOrbit, Status};

/// The attractor verdict of a cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Verdict {
    /// The HSS is stable (nothing computed).
    Hss,
    /// Only the symmetric orbit is stable: a non-moving attractor.
    Symmetric,
    /// Only the antisymmetric orbit is stable: regular motion.
    Antisymmetric,
    /// Both are stable: bistable.
    Both,
    /// Both classes settled (found unstable, no branch, or beyond a fold of
    /// the branch followed along the row) and neither stable.
    Neither,
    /// Neither found stable and at least one branch that should exist not found.
    NotFound,
}

impl Verdict {
    /// Every verdict, in legend order.
    pub const ALL: [Verdict; 6] = [
        Verdict::Hss,
        Verdict::Symmetric,
        Verdict::Antisymmetric,
        Verdict::Both,
        Verdict::Neither,
        Verdict::NotFound,
    ];

    /// The label in the Parquet file and the legend.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Hss => "hss",
            Verdict::Symmetric => "symmetric",
            Verdict::Antisymmetric => "antisymmetric",
            Verdict::Both => "both",
            Verdict::Neither => "neither",
            Verdict::NotFound => "not_found",
        }
    }
}

fn settled(c: &ClassOrbit) -> bool {
    matches!(
        c.status,
        Status::Stable | Status::Unstable | Status::NoBranch | Status::BeyondFold
    )
}

/// The verdict and whether it is complete (both classes settled). A stable
/// orbit found is an attractor whatever happened to the other class, so
/// `symmetric`/`antisymmetric` can be incomplete (the other class not
/// found: a second attractor may be missed).
pub fn verdict(sym: &ClassOrbit, anti: &ClassOrbit) -> (Verdict, bool) {
    if sym.status == Status::NotComputed && anti.status == Status::NotComputed {
        return (Verdict::Hss, true);
    }
    let complete = settled(sym) && settled(anti);
    let v = match (sym.stable(), anti.stable()) {
        (true, true) => Verdict::Both,
        (true, false) => Verdict::Symmetric,
        (false, true) => Verdict::Antisymmetric,
        (false, false) if complete => Verdict::Neither,
        (false, false) => Verdict::NotFound,
    };
    (v, complete)
}
