//! One module per paper figure. Each owns its scene (a committed TOML in
//! `figures/scenes/`), turns the solver's record into Parquet, computes its
//! key numbers and draws itself.

pub mod common;
pub mod fig1;

/// A figure target of the registry.
pub struct FigureTarget {
    /// Target id (`cargo xtask <id>`).
    pub id: &'static str,
    /// What the paper's figure shows.
    pub caption: &'static str,
}

/// Every figure target, in the order `cargo xtask figures` runs them.
pub const FIGURES: &[FigureTarget] = &[FigureTarget {
    id: fig1::ID,
    caption: "Regular oscillations of the droplet's position with antisymmetric regulator oscillations (Pe 6, γ 1e-5 kg/s)",
}];
