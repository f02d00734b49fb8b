//! One module per paper figure. Each owns its scene (a committed TOML in
//! `figures/scenes/`), turns the solver's record into Parquet, computes its
//! key numbers and draws itself. Runs go through the content-addressed
//! [`cache`], so targets with equal scenes share one run (Fig. 2, Fig. 5 and
//! Appendix B all use Fig. 1's scene). [`report`] writes
//! `paper/REPRODUCTION.md` from the summaries and `paper/claims.toml`.

pub mod appendix_b;
pub mod attractors;
pub mod bifurcation;
pub mod branch_rows;
pub mod cache;
pub mod common;
pub mod curves;
pub mod fig1;
pub mod fig2;
pub mod fig3;
pub mod fig4;
pub mod fig5;
pub mod frames;
pub mod paths;
pub mod report;
pub mod sensitivity;
pub mod shard;
pub mod transition;

/// A figure target of the registry.
pub struct FigureTarget {
    /// Target id (`cargo xtask <id>`).
    pub id: &'static str,
    /// What the paper's figure shows.
    pub caption: &'static str,
}

/// Every figure target, in the order `cargo xtask figures` runs them.
/// (`report` is not a figure: `figures` writes it after all of these.)
pub const FIGURES: &[FigureTarget] = &[
    FigureTarget {
        id: fig1::ID,
        caption: "Regular oscillations of the droplet's position with antisymmetric regulator oscillations (Pe 6, γ 1e-5 kg/s)",
    },
    FigureTarget {
        id: fig2::ID,
        caption: "Snapshots of the symmetric and antisymmetric regulator oscillations of Fig. 1's run",
    },
    FigureTarget {
        id: fig3::ID,
        caption: "Phase diagram over substrate friction γ and Pe: mode of motion (HSS, non-moving, regular, irregular) and mean speed, with Pe_cr(γ)",
    },
    FigureTarget {
        id: fig4::ID,
        caption: "Irregular oscillations at Pe 9.5 (γ 1e-5 kg/s), with the position's power spectrum",
    },
    FigureTarget {
        id: fig5::ID,
        caption: "Gel velocity U(x, t) in the body frame (Fig. 1's run, saturated regime)",
    },
    FigureTarget {
        id: appendix_b::ID,
        caption: "Regulator in the body reference frame and in the lab frame (Fig. 1's run)",
    },
    FigureTarget {
        id: bifurcation::ID,
        caption: "Periodic-orbit branches (symmetric, antisymmetric) against Pe for γ 1e-5 and 1e-4 kg/s: period, amplitude, Floquet stability, Hopf and secondary bifurcations",
    },
    FigureTarget {
        id: transition::ID,
        caption: "Fig. 1's transition time against the seeded antisymmetric amplitude, predicted by the symmetric orbit's leading antisymmetric Floquet exponent",
    },
    FigureTarget {
        id: sensitivity::ID,
        caption: "Not a paper figure: elasticities of the key numbers in the Appendix C parameters, the single-parameter fix of each differing claim, the model variants",
    },
];

/// Targets `cargo xtask figures` does not run (too costly cold for its
/// budget; each is cached and built by `cargo xtask <id>`).
pub const STANDALONE: &[FigureTarget] = &[
    FigureTarget {
        id: attractors::ID,
        caption: "Fig. 3's cells as attractors: which of the symmetric and antisymmetric periodic orbits is stable at each cell, and the cells still switching inside the analysis window",
    },
    FigureTarget {
        id: curves::target::ID,
        caption: "Not a paper figure: Fig. 3's boundaries as bifurcation curves over (γ, Pe) — Hopf points, the symmetric orbit's torus and period-doubling points, the moving orbit's first fold — drawn over Fig. 3 and the attractor map",
    },
];
