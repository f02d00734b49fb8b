//! Reading `curves/curves.parquet` back into [`CurveRow`]s: the inverse of
//! [`super::points::curve_frame`].
//!
//! The `class` column is the symmetry class of the deciding multiplier
//! (`symmetric` or `antisymmetric`), which may differ from the orbit's;
//! `fold_maximum` the fold's orientation (null for the other kinds). The
//! seeds of tracking are not stored.

use super::points::{CurveKind, CurveRow};
use crate::figs::common::FigError;
use polars::prelude::DataFrame;
use solver::orbit::Branch;
use solver::stability::Symmetry;
use std::path::Path;

/// Every kind of curve, in legend order.
pub const KINDS: [CurveKind; 4] = [
    CurveKind::Hopf,
    CurveKind::Torus,
    CurveKind::PeriodDoubling,
    CurveKind::Fold,
];

/// The kind named `s` (the `kind` column).
pub fn kind_of(s: &str) -> Option<CurveKind> {
    KINDS.into_iter().find(|k| k.name() == s)
}

/// The branch named `s` (the `orbit` column).
pub fn branch_of(s: &str) -> Option<Branch> {
    [Branch::Symmetric, Branch::Antisymmetric]
        .into_iter()
        .find(|b| b.name() == s)
}

/// The class named `s` (`symmetric` or `antisymmetric`).
pub fn class_of(s: &str) -> Option<Symmetry> {
    branch_of(s).map(Branch::class)
}

/// The rows of a `curves.parquet` frame; an error naming a missing column,
/// a null, or an unknown `kind`, `orbit` or `class`. A NaN stays NaN
/// (`multiplier_*` of `hopf` rows).
pub fn frame_curves(df: &DataFrame) -> Result<Vec<CurveRow>, FigError> {
    let bad = |what: String| FigError::Other(format!("curves.parquet: {what}"));
    let f = |name: &str| -> Result<Vec<Option<f64>>, FigError> {
        let ca = df.column(name)?.f64()?;
        Ok((0..ca.len()).map(|i| ca.get(i)).collect())
    };
    let s = |name: &str| -> Result<Vec<Option<String>>, FigError> {
        let ca = df.column(name)?.str()?;
        Ok((0..ca.len())
            .map(|i| ca.get(i).map(str::to_string))
            .collect())
    };
    let (kind, orbit) = (s("kind")?, s("orbit")?);
    let class = s("class")?;
    let maximum: Vec<Option<bool>> = {
        let ca = df.column("fold_maximum")?.bool()?;
        (0..ca.len()).map(|i| ca.get(i)).collect()
    };
    let (gamma, pe, period) = (f("gamma_kg_s")?, f("pe")?, f("period_s")?);
    let (modulus, argument) = (f("multiplier_modulus")?, f("multiplier_argument_rad")?);
    let (pe_error, dt) = (f("pe_error")?, f("dt_s")?);
    let n: Vec<Option<u32>> = {
        let ca = df.column("n")?.u32()?;
        (0..ca.len()).map(|i| ca.get(i)).collect()
    };
    let num = |v: &[Option<f64>], name: &str, i: usize| {
        v[i].ok_or_else(|| bad(format!("null {name} in row {i}")))
    };
    (0..df.height())
        .map(|i| {
            let k = kind[i].as_deref();
            let kind = k
                .and_then(kind_of)
                .ok_or_else(|| bad(format!("kind {k:?} in row {i}")))?;
            let o = orbit[i].as_deref();
            let branch = o
                .and_then(branch_of)
                .ok_or_else(|| bad(format!("orbit {o:?} in row {i}")))?;
            let c = class[i].as_deref();
            let class = c
                .and_then(class_of)
                .ok_or_else(|| bad(format!("class {c:?} in row {i}")))?;
            Ok(CurveRow {
                kind: kind.name(),
                orbit: branch.name(),
                gamma_kg_s: num(&gamma, "gamma_kg_s", i)?,
                pe: num(&pe, "pe", i)?,
                period_s: num(&period, "period_s", i)?,
                multiplier_modulus: num(&modulus, "multiplier_modulus", i)?,
                multiplier_argument_rad: num(&argument, "multiplier_argument_rad", i)?,
                pe_error: num(&pe_error, "pe_error", i)?,
                n: n[i].ok_or_else(|| bad(format!("null n in row {i}")))?,
                dt_s: num(&dt, "dt_s", i)?,
                class,
                maximum: maximum[i],
                seed: None,
            })
        })
        .collect()
}

/// The rows of the file `path` (`curves/curves.parquet`).
pub fn read_curves(path: &Path) -> Result<Vec<CurveRow>, FigError> {
    let (df, _) = crate::io::read_parquet(path)?;
    frame_curves(&df)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figs::curves::points::curve_frame;

    fn row(kind: CurveKind, orbit: Branch, gamma: f64, pe: f64) -> CurveRow {
        let hopf = kind == CurveKind::Hopf;
        CurveRow {
            maximum: None,
            seed: None,
            kind: kind.name(),
            orbit: orbit.name(),
            gamma_kg_s: gamma,
            pe,
            period_s: 26.5,
            multiplier_modulus: if hopf { f64::NAN } else { 1.0 },
            multiplier_argument_rad: if hopf { f64::NAN } else { 0.7 },
            pe_error: 2e-6,
            n: 48,
            dt_s: 0.05,
            class: orbit.class(),
        }
    }

    /// Same values, NaN equal to NaN.
    fn same(a: &CurveRow, b: &CurveRow) -> bool {
        let eq = |x: f64, y: f64| x == y || (x.is_nan() && y.is_nan());
        a.kind == b.kind
            && a.orbit == b.orbit
            && a.class == b.class
            && a.n == b.n
            && [
                (a.gamma_kg_s, b.gamma_kg_s),
                (a.pe, b.pe),
                (a.period_s, b.period_s),
                (a.multiplier_modulus, b.multiplier_modulus),
                (a.multiplier_argument_rad, b.multiplier_argument_rad),
                (a.pe_error, b.pe_error),
                (a.dt_s, b.dt_s),
            ]
            .iter()
            .all(|&(x, y)| eq(x, y))
    }

    #[test]
    fn rows_survive_the_parquet_round_trip() {
        let rows = vec![
            row(CurveKind::Hopf, Branch::Symmetric, 1e-5, 4.62),
            row(CurveKind::Hopf, Branch::Antisymmetric, 1e-5, 5.01),
            row(CurveKind::Torus, Branch::Symmetric, 1e-5, 7.25),
            row(
                CurveKind::PeriodDoubling,
                Branch::Antisymmetric,
                3.1622776601684e-5,
                9.5,
            ),
            row(CurveKind::Fold, Branch::Symmetric, 1e-4, 11.0),
        ];
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("curves.parquet");
        crate::io::write_parquet_atomic(&path, &mut curve_frame(&rows).unwrap(), &[]).unwrap();
        let back = read_curves(&path).unwrap();
        assert_eq!(back.len(), rows.len());
        for (a, b) in rows.iter().zip(&back) {
            assert!(same(a, b), "{a:?} != {b:?}");
        }
    }

    #[test]
    fn an_unknown_kind_is_an_error_naming_it() {
        let mut df = curve_frame(&[row(CurveKind::Torus, Branch::Symmetric, 1e-5, 7.0)]).unwrap();
        df.with_column(polars::prelude::Column::new("kind".into(), vec!["saddle"]))
            .unwrap();
        let e = frame_curves(&df).unwrap_err().to_string();
        assert!(e.contains("saddle"), "{e}");
    }

    #[test]
    fn the_class_of_the_multiplier_is_kept_apart_from_the_orbit() {
        let mut r = row(CurveKind::Torus, Branch::Symmetric, 1e-5, 7.0);
        r.class = Symmetry::Antisymmetric;
        let df = curve_frame(&[r]).unwrap();
        let back = frame_curves(&df).unwrap();
        assert_eq!(back[0].class, Symmetry::Antisymmetric);
        assert_eq!(back[0].orbit, "symmetric");
    }

    #[test]
    fn a_missing_column_is_an_error() {
        let df = curve_frame(&[row(CurveKind::Hopf, Branch::Symmetric, 1e-5, 4.6)])
            .unwrap()
            .drop("pe")
            .unwrap();
        assert!(frame_curves(&df).is_err());
    }
}
