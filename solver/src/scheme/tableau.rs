//! IMEX Runge–Kutta tableaux as checked values.
//!
//! An additive scheme for `y' = F_E(y) + F_I(y)` with `s` stages:
//!
//! ```text
//!   Y_i = y_n + h Σ_{j<i} aE_ij F_E(Y_j) + h Σ_{j<=i} aI_ij F_I(Y_j)
//!   y_{n+1} = y_n + h Σ_j (bE_j F_E(Y_j) + bI_j F_I(Y_j))
//! ```
//!
//! In porodrop `F_I = [0; D L_N c]` (linear diffusion, implicit) and
//! `F_E = [U; -D1 (w∘c)]` (mechanics and advection, explicit, with `w`
//! computed from the stage's own `(u, c)`).

use crate::error::{Error, Result};

/// One IMEX Runge–Kutta scheme: its name, design order and coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct ImexTableau {
    /// Registry name, e.g. `"ars443"`.
    pub name: &'static str,
    /// Design order of accuracy.
    pub order: u32,
    /// Where the coefficients come from.
    pub source: &'static str,
    /// Number of stages `s`.
    pub stages: usize,
    /// Abscissae `c_i`.
    pub c: Vec<f64>,
    /// Explicit matrix `aE` (row-major `s × s`, strictly lower triangular).
    pub ae: Vec<f64>,
    /// Implicit matrix `aI` (row-major `s × s`, lower triangular).
    pub ai: Vec<f64>,
    /// Explicit weights.
    pub be: Vec<f64>,
    /// Implicit weights.
    pub bi: Vec<f64>,
    /// Embedded explicit weights (adaptive schemes), if any.
    pub be_hat: Option<Vec<f64>>,
    /// Embedded implicit weights, if any.
    pub bi_hat: Option<Vec<f64>>,
    /// Order of the embedded solution, if any.
    pub embedded_order: Option<u32>,
}

impl ImexTableau {
    /// `aE[i][j]`.
    pub fn aej(&self, i: usize, j: usize) -> f64 {
        self.ae[i * self.stages + j]
    }

    /// `aI[i][j]`.
    pub fn aij(&self, i: usize, j: usize) -> f64 {
        self.ai[i * self.stages + j]
    }

    /// True if the last stage is the new solution (`b = last row` for both parts).
    pub fn stiffly_accurate(&self) -> bool {
        let s = self.stages;
        (0..s).all(|j| self.be[j] == self.aej(s - 1, j) && self.bi[j] == self.aij(s - 1, j))
    }

    /// Check shapes, triangularity and row sums; returns the tableau if consistent.
    pub fn checked(self) -> Result<Self> {
        let s = self.stages;
        let fail = |reason: String| Error::InvalidScheme {
            name: self.name.to_string(),
            reason,
        };
        if self.c.len() != s
            || self.ae.len() != s * s
            || self.ai.len() != s * s
            || self.be.len() != s
            || self.bi.len() != s
        {
            return Err(fail(
                "coefficient arrays do not match the stage count".into(),
            ));
        }
        for i in 0..s {
            for j in i..s {
                if self.aej(i, j) != 0.0 {
                    return Err(fail(format!(
                        "explicit part not strictly lower triangular at ({i},{j})"
                    )));
                }
                if j > i && self.aij(i, j) != 0.0 {
                    return Err(fail(format!(
                        "implicit part not lower triangular at ({i},{j})"
                    )));
                }
            }
            let se: f64 = (0..s).map(|j| self.aej(i, j)).sum();
            let si: f64 = (0..s).map(|j| self.aij(i, j)).sum();
            if (se - self.c[i]).abs() > 1e-12 || (si - self.c[i]).abs() > 1e-12 {
                return Err(fail(format!("row {i} does not sum to c_{i}")));
            }
        }
        match (&self.be_hat, &self.bi_hat, self.embedded_order) {
            (None, None, None) => {}
            (Some(e), Some(i), Some(_)) if e.len() == s && i.len() == s => {
                let (se, si): (f64, f64) = (e.iter().sum(), i.iter().sum());
                if (se - 1.0).abs() > 1e-12 || (si - 1.0).abs() > 1e-12 {
                    return Err(fail("embedded weights do not sum to one".into()));
                }
            }
            _ => {
                return Err(fail(
                    "embedded weights need both parts, the stage count and an order".into(),
                ))
            }
        }
        let sb: f64 = self.be.iter().sum();
        let sbi: f64 = self.bi.iter().sum();
        if (sb - 1.0).abs() > 1e-12 || (sbi - 1.0).abs() > 1e-12 {
            return Err(fail("weights do not sum to one".into()));
        }
        Ok(self)
    }
}

/// IMEX Euler, ARS(1,1,1): forward Euler for `F_E`, backward Euler for `F_I`.
/// Ascher, Ruuth & Spiteri, Appl. Numer. Math. 25 (1997), §2.1.
pub fn ars111() -> ImexTableau {
    ImexTableau {
        name: "ars111",
        order: 1,
        source: "Ascher, Ruuth, Spiteri (1997) §2.1, forward-backward Euler",
        stages: 2,
        c: vec![0.0, 1.0],
        ae: vec![0.0, 0.0, 1.0, 0.0],
        ai: vec![0.0, 0.0, 0.0, 1.0],
        be: vec![1.0, 0.0],
        bi: vec![0.0, 1.0],
        be_hat: None,
        bi_hat: None,
        embedded_order: None,
    }
}

/// ARS(2,2,2): L-stable, stiffly accurate, second order.
/// Ascher, Ruuth & Spiteri (1997) §2.6, `γ = 1 - 1/√2`, `δ = 1 - 1/(2γ)`.
pub fn ars222() -> ImexTableau {
    let g = 1.0 - 1.0 / 2f64.sqrt();
    let d = 1.0 - 1.0 / (2.0 * g);
    ImexTableau {
        name: "ars222",
        order: 2,
        source: "Ascher, Ruuth, Spiteri (1997) §2.6",
        stages: 3,
        c: vec![0.0, g, 1.0],
        ae: vec![0.0, 0.0, 0.0, g, 0.0, 0.0, d, 1.0 - d, 0.0],
        ai: vec![0.0, 0.0, 0.0, 0.0, g, 0.0, 0.0, 1.0 - g, g],
        be: vec![d, 1.0 - d, 0.0],
        bi: vec![0.0, 1.0 - g, g],
        be_hat: None,
        bi_hat: None,
        embedded_order: None,
    }
}

/// ARS(4,4,3): L-stable, stiffly accurate, third order, constant implicit
/// diagonal 1/2 (one factorisation). Ascher, Ruuth & Spiteri (1997) §2.8.
pub fn ars443() -> ImexTableau {
    ImexTableau {
        name: "ars443",
        order: 3,
        source: "Ascher, Ruuth, Spiteri (1997) §2.8",
        stages: 5,
        c: vec![0.0, 0.5, 2.0 / 3.0, 0.5, 1.0],
        #[rustfmt::skip]
        ae: vec![
            0.0, 0.0, 0.0, 0.0, 0.0,
            0.5, 0.0, 0.0, 0.0, 0.0,
            11.0 / 18.0, 1.0 / 18.0, 0.0, 0.0, 0.0,
            5.0 / 6.0, -5.0 / 6.0, 0.5, 0.0, 0.0,
            0.25, 1.75, 0.75, -1.75, 0.0,
        ],
        #[rustfmt::skip]
        ai: vec![
            0.0, 0.0, 0.0, 0.0, 0.0,
            0.0, 0.5, 0.0, 0.0, 0.0,
            0.0, 1.0 / 6.0, 0.5, 0.0, 0.0,
            0.0, -0.5, 0.5, 0.5, 0.0,
            0.0, 1.5, -1.5, 0.5, 0.5,
        ],
        be: vec![0.25, 1.75, 0.75, -1.75, 0.0],
        bi: vec![0.0, 1.5, -1.5, 0.5, 0.5],
        be_hat: None,
        bi_hat: None,
        embedded_order: None,
    }
}

/// ARK4(3)6L[2]SA: Kennedy & Carpenter, "Additive Runge–Kutta schemes for
/// convection–diffusion–reaction equations", Appl. Numer. Math. 44 (2003)
/// 139–181, Table 4 (ERK) and Table 5 (ESDIRK), with the embedded third-order
/// weights `b̂` of §4.1 (shared by both parts). Six stages, explicit first
/// stage (`c_1 = 0`, `aI_11 = 0`), constant implicit diagonal `1/4`
/// (one factorisation per step size), L-stable and stiffly accurate in its
/// implicit part (last implicit row = `b`); the explicit part is not (its
/// last stage is evaluated). The same rationals as SUNDIALS ARKode's
/// `ARKODE_ARK436L2SA_{ERK,DIRK}_6_3_4`.
pub fn ark436l2sa() -> ImexTableau {
    let b = vec![
        82889.0 / 524892.0,
        0.0,
        15625.0 / 83664.0,
        69875.0 / 102672.0,
        -2260.0 / 8211.0,
        0.25,
    ];
    let b_hat = vec![
        4586570599.0 / 29645900160.0,
        0.0,
        178811875.0 / 945068544.0,
        814220225.0 / 1159782912.0,
        -3700637.0 / 11593932.0,
        61727.0 / 225920.0,
    ];
    ImexTableau {
        name: "ark436l2sa",
        order: 4,
        source: "Kennedy & Carpenter (2003) ARK4(3)6L[2]SA, Tables 4-5",
        stages: 6,
        c: vec![0.0, 0.5, 83.0 / 250.0, 31.0 / 50.0, 17.0 / 20.0, 1.0],
        #[rustfmt::skip]
        ae: vec![
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
            0.5, 0.0, 0.0, 0.0, 0.0, 0.0,
            13861.0 / 62500.0, 6889.0 / 62500.0, 0.0, 0.0, 0.0, 0.0,
            -116923316275.0 / 2393684061468.0, -2731218467317.0 / 15368042101831.0,
            9408046702089.0 / 11113171139209.0, 0.0, 0.0, 0.0,
            -451086348788.0 / 2902428689909.0, -2682348792572.0 / 7519795681897.0,
            12662868775082.0 / 11960479115383.0, 3355817975965.0 / 11060851509271.0, 0.0, 0.0,
            647845179188.0 / 3216320057751.0, 73281519250.0 / 8382639484533.0,
            552539513391.0 / 3454668386233.0, 3354512671639.0 / 8306763924573.0,
            4040.0 / 17871.0, 0.0,
        ],
        #[rustfmt::skip]
        ai: vec![
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
            0.25, 0.25, 0.0, 0.0, 0.0, 0.0,
            8611.0 / 62500.0, -1743.0 / 31250.0, 0.25, 0.0, 0.0, 0.0,
            5012029.0 / 34652500.0, -654441.0 / 2922500.0, 174375.0 / 388108.0, 0.25, 0.0, 0.0,
            15267082809.0 / 155376265600.0, -71443401.0 / 120774400.0,
            730878875.0 / 902184768.0, 2285395.0 / 8070912.0, 0.25, 0.0,
            82889.0 / 524892.0, 0.0, 15625.0 / 83664.0, 69875.0 / 102672.0,
            -2260.0 / 8211.0, 0.25,
        ],
        be: b.clone(),
        bi: b,
        be_hat: Some(b_hat.clone()),
        bi_hat: Some(b_hat),
        embedded_order: Some(3),
    }
}
