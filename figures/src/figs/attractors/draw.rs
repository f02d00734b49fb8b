//! The figure: Fig. 3's grid (γ as equally spaced columns, Pe up), each cell
//! filled with its Fig. 3 class colour, the attractor verdict as a marker
//! (circle symmetric, triangle antisymmetric, both, cross neither, "?" not
//! found; none for HSS) and the cells switching inside the analysis window
//! framed in black. [`map_panel`] draws the same map with an overlay over
//! the cells and more legend below, from [`MapCell`]s (of the rows, or read
//! back from `attractors.parquet` by [`read_map_cells`]).

use super::table::Row;
use super::verdict::Verdict;
use crate::figs::common::FigError;
use crate::figs::fig3::draw::{class_color, column_of, Overlay};
use crate::figs::fig3::Class;
use crate::plot::{save_png_svg, Drawing, PlotError, Style, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Figure size (px).
pub const SIZE: (u32, u32) = (1500, 1000);

/// The figure's title.
const TITLE: &str = "Fig. 3 as attractors: stable periodic orbits over the mode of motion";

/// What the map shows of one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapCell {
    /// Substrate friction γ (kg/s).
    pub gamma_kg_s: f64,
    /// Péclet number.
    pub pe: f64,
    /// Fig. 3's class (the fill).
    pub class: Class,
    /// The attractor verdict (the marker).
    pub verdict: Verdict,
    /// Switching inside the analysis window (the frame).
    pub switching: bool,
}

impl From<&Row> for MapCell {
    fn from(r: &Row) -> Self {
        MapCell {
            gamma_kg_s: r.cell.gamma_kg_s,
            pe: r.cell.pe,
            class: r.cell.class,
            verdict: r.verdict,
            switching: r.window.as_ref().is_some_and(|w| w.switching),
        }
    }
}

/// The map's cells of `rows`.
pub fn map_cells(rows: &[Row]) -> Vec<MapCell> {
    rows.iter().map(MapCell::from).collect()
}

/// The map's cells of a frame of `attractors.parquet` (columns
/// `gamma_kg_s`, `pe`, `fig3_class`, `verdict`, `window_switching`; a null
/// `window_switching` is a cell not simulated, not switching); an error
/// naming a missing column, a null or an unknown label.
pub fn frame_map_cells(df: &polars::prelude::DataFrame) -> Result<Vec<MapCell>, FigError> {
    let bad = |what: String| FigError::Other(format!("{}.parquet: {what}", super::ID));
    let gamma = df.column("gamma_kg_s")?.f64()?;
    let pe = df.column("pe")?.f64()?;
    let class = df.column("fig3_class")?.str()?;
    let verdict = df.column("verdict")?.str()?;
    let switching = df.column("window_switching")?.bool()?;
    (0..df.height())
        .map(|i| {
            let g = gamma
                .get(i)
                .ok_or_else(|| bad(format!("null gamma_kg_s in row {i}")))?;
            let p = pe
                .get(i)
                .ok_or_else(|| bad(format!("null pe in row {i}")))?;
            let c = class.get(i);
            let v = verdict.get(i);
            Ok(MapCell {
                gamma_kg_s: g,
                pe: p,
                class: c
                    .and_then(Class::from_label)
                    .ok_or_else(|| bad(format!("fig3_class {c:?} in row {i}")))?,
                verdict: v
                    .and_then(|v| Verdict::ALL.into_iter().find(|x| x.label() == v))
                    .ok_or_else(|| bad(format!("verdict {v:?} in row {i}")))?,
                switching: switching.get(i).unwrap_or(false),
            })
        })
        .collect()
}

/// The map's cells of the file `path` (`attractors.parquet`).
pub fn read_map_cells(path: &Path) -> Result<Vec<MapCell>, FigError> {
    let (df, _) = crate::io::read_parquet(path)?;
    frame_map_cells(&df)
}

/// Draws below the map's legend, given the strip and the first free row
/// (px from the strip's top).
pub type LegendTail<'a, DB> = dyn Fn(&DrawingArea<DB, Shift>, i32) -> Result<(), PlotError> + 'a;

struct Grid<'a> {
    rows: &'a [MapCell],
    gammas: Vec<f64>,
    pes: Vec<f64>,
}

fn gamma_label(g: f64) -> String {
    if g == 0.0 {
        "0".into()
    } else {
        format!("{g:.1e}").replace(".0e", "e")
    }
}

type Chart<'a, 'b, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn marker<DB: DrawingBackend>(
    chart: &mut Chart<'_, '_, DB>,
    v: Verdict,
    (x, y): (f64, f64),
    r: i32,
    st: &Style,
) -> Result<(), PlotError> {
    let w = st.px(2.5);
    let tri = |dx: f64| {
        let c = (x + dx, y);
        EmptyElement::at(c)
            + Polygon::new(
                vec![(0, -r), (-r, r * 4 / 5), (r, r * 4 / 5)],
                BLACK.filled(),
            )
    };
    let circ = |dx: f64| {
        EmptyElement::at((x + dx, y))
            + Circle::new((0, 0), r, WHITE.filled())
            + Circle::new((0, 0), r, BLACK.stroke_width(w))
    };
    match v {
        Verdict::Hss => {}
        Verdict::Symmetric => {
            chart.draw_series(std::iter::once(circ(0.0)))?;
        }
        Verdict::Antisymmetric => {
            chart.draw_series(std::iter::once(tri(0.0)))?;
        }
        Verdict::Both => {
            chart.draw_series(std::iter::once(circ(-0.2)))?;
            chart.draw_series(std::iter::once(tri(0.2)))?;
        }
        Verdict::Neither => {
            chart.draw_series(std::iter::once(
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(-r, -r), (r, r)], BLACK.stroke_width(w))
                    + PathElement::new(vec![(-r, r), (r, -r)], BLACK.stroke_width(w)),
            ))?;
        }
        Verdict::NotFound => {
            chart.draw_series(std::iter::once(Text::new(
                "?",
                (x - 0.08, y + 0.18),
                (FONT, st.px(26.0)).into_font(),
            )))?;
        }
    }
    Ok(())
}

impl<'a> Grid<'a> {
    /// The columns and Pe levels of `rows`; an error without cells.
    fn new(rows: &'a [MapCell]) -> Result<Self, FigError> {
        let mut gammas: Vec<f64> = rows.iter().map(|r| r.gamma_kg_s).collect();
        gammas.sort_by(|a, b| a.total_cmp(b));
        gammas.dedup();
        let mut pes: Vec<f64> = rows.iter().map(|r| r.pe).collect();
        pes.sort_by(|a, b| a.total_cmp(b));
        pes.dedup();
        if gammas.is_empty() || pes.is_empty() {
            return Err(FigError::Plot(format!("{}: no cells to draw", super::ID)));
        }
        Ok(Grid { rows, gammas, pes })
    }
}

impl Grid<'_> {
    fn draw_with<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        title: &str,
        overlay: &Overlay<'_, DB>,
        tail: &LegendTail<'_, DB>,
    ) -> Result<(), PlotError> {
        let st = Style::for_area(root);
        let body = crate::plot::split_title(root, Some(title), &st)?;
        let (w, _) = body.dim_in_pixel();
        let (main, bar) = body.split_horizontally(w - st.px(300.0).min(w / 3));
        let ncol = self.gammas.len();
        let step = if self.pes.len() > 1 {
            self.pes[1] - self.pes[0]
        } else {
            1.0
        };
        let (plo, phi) = (
            self.pes[0] - 0.5 * step,
            self.pes[self.pes.len() - 1] + 0.5 * step,
        );
        let col = |g: f64| self.gammas.iter().position(|x| *x == g).unwrap_or(0) as f64;
        let mut chart = ChartBuilder::on(&main)
            .margin(st.margin())
            .x_label_area_size(st.px(70.0))
            .y_label_area_size(st.px(80.0))
            .build_cartesian_2d(-0.5..(ncol as f64 - 0.5), plo..phi)?;
        let labels: Vec<String> = self.gammas.iter().map(|g| gamma_label(*g)).collect();
        let fx = |v: &f64| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
                labels[i as usize].clone()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("substrate friction γ (kg/s)")
            .y_desc("Péclet number Pe")
            .axis_desc_style((FONT, st.label()))
            .label_style((FONT, st.px(17.0)))
            .x_label_formatter(&fx)
            .x_labels(ncol)
            .y_labels(10)
            .draw()?;
        let rect = |r: &MapCell| {
            let c = col(r.gamma_kg_s);
            [(c - 0.5, r.pe - 0.5 * step), (c + 0.5, r.pe + 0.5 * step)]
        };
        chart.draw_series(
            self.rows
                .iter()
                .map(|r| Rectangle::new(rect(r), class_color(r.class).filled())),
        )?;
        chart.draw_series(
            self.rows
                .iter()
                .map(|r| Rectangle::new(rect(r), WHITE.stroke_width(1))),
        )?;
        let rad = st.px(8.0) as i32;
        for r in self.rows {
            marker(&mut chart, r.verdict, (col(r.gamma_kg_s), r.pe), rad, &st)?;
        }
        chart.draw_series(self.rows.iter().filter(|r| r.switching).map(|r| {
            let [a, b] = rect(r);
            let e = 0.06;
            Rectangle::new(
                [(a.0 + e, a.1 + e * step), (b.0 - e, b.1 - e * step)],
                BLACK.stroke_width(st.px(4.0)),
            )
        }))?;
        overlay(&mut chart, &|g| column_of(&self.gammas, g))?;
        // Legend.
        let fs = (FONT, st.legend()).into_font().color(&BLACK);
        let x0 = st.px(16.0) as i32;
        let mut y = st.px(40.0) as i32;
        let sq = st.px(24.0) as i32;
        bar.draw_text("Fig. 3 class (fill)", &fs, (x0, y))?;
        y += st.px(32.0) as i32;
        for c in Class::ALL {
            if c == Class::BlewUp && !self.rows.iter().any(|r| r.class == c) {
                continue;
            }
            bar.draw(&Rectangle::new(
                [(x0, y), (x0 + sq, y + sq)],
                class_color(c).filled(),
            ))?;
            bar.draw_text(c.label(), &fs, (x0 + sq + 10, y + 2))?;
            y += sq + st.px(10.0) as i32;
        }
        y += st.px(20.0) as i32;
        bar.draw_text("stable orbit (marker)", &fs, (x0, y))?;
        y += st.px(34.0) as i32;
        let w2 = st.px(2.5);
        let items = [
            ("symmetric", 0),
            ("antisymmetric", 1),
            ("both (bistable)", 2),
            ("neither", 3),
            ("? not found", 4),
            ("switching in window", 5),
        ];
        for (label, k) in items {
            let c = (x0 + sq / 2, y + sq / 2);
            match k {
                0 => {
                    bar.draw(&Circle::new(c, rad, WHITE.filled()))?;
                    bar.draw(&Circle::new(c, rad, BLACK.stroke_width(w2)))?;
                }
                1 | 2 => {
                    bar.draw(&Polygon::new(
                        vec![
                            (c.0, c.1 - rad),
                            (c.0 - rad, c.1 + rad * 4 / 5),
                            (c.0 + rad, c.1 + rad * 4 / 5),
                        ],
                        BLACK.filled(),
                    ))?;
                    if k == 2 {
                        bar.draw(&Circle::new(
                            (c.0 - 2 * rad - 4, c.1),
                            rad,
                            BLACK.stroke_width(w2),
                        ))?;
                    }
                }
                3 => {
                    bar.draw(&PathElement::new(
                        vec![(c.0 - rad, c.1 - rad), (c.0 + rad, c.1 + rad)],
                        BLACK.stroke_width(w2),
                    ))?;
                    bar.draw(&PathElement::new(
                        vec![(c.0 - rad, c.1 + rad), (c.0 + rad, c.1 - rad)],
                        BLACK.stroke_width(w2),
                    ))?;
                }
                4 => {}
                _ => {
                    bar.draw(&Rectangle::new(
                        [(x0, y), (x0 + sq, y + sq)],
                        BLACK.stroke_width(st.px(4.0)),
                    ))?;
                }
            }
            bar.draw_text(label, &fs, (x0 + sq + 10, y + 2))?;
            y += sq + st.px(14.0) as i32;
        }
        tail(&bar, y)
    }
}

impl Drawing for Grid<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        self.draw_with(root, TITLE, &|_, _| Ok(()), &|_, _| Ok(()))
    }
}

/// The map of `cells` on `root` under `title`, as the attractors figure
/// draws it, with `overlay` drawn over the cells and markers and `tail`
/// below the legend.
pub fn map_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    cells: &[MapCell],
    title: &str,
    overlay: &Overlay<'_, DB>,
    tail: &LegendTail<'_, DB>,
) -> Result<(), PlotError> {
    let g = Grid::new(cells).map_err(|e| PlotError::Data(e.to_string()))?;
    g.draw_with(root, title, overlay, tail)
}

/// Draw `rows` to `<stem>.png` and `<stem>.svg`.
pub fn plot(rows: &[Row], stem: &Path) -> Result<(), FigError> {
    let cells = map_cells(rows);
    let g = Grid::new(&cells)?;
    save_png_svg(stem, SIZE, &g).map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::prelude::{Column, DataFrame};

    fn frame(verdict: &str) -> DataFrame {
        DataFrame::new_infer_height(vec![
            Column::new("gamma_kg_s".into(), vec![1e-5, 1e-5]),
            Column::new("pe".into(), vec![4.0, 6.0]),
            Column::new("fig3_class".into(), vec!["HSS", "regular"]),
            Column::new("verdict".into(), vec!["hss", verdict]),
            Column::new("window_switching".into(), vec![None, Some(true)]),
        ])
        .unwrap()
    }

    #[test]
    fn map_cells_are_read_from_the_frame() {
        let c = frame_map_cells(&frame("antisymmetric")).unwrap();
        assert_eq!(c.len(), 2);
        assert_eq!(
            (c[0].class, c[0].verdict, c[0].switching),
            (Class::Hss, Verdict::Hss, false)
        );
        assert_eq!(
            (c[1].class, c[1].verdict, c[1].switching),
            (Class::Regular, Verdict::Antisymmetric, true)
        );
    }

    #[test]
    fn an_unknown_verdict_is_an_error_naming_it() {
        let e = frame_map_cells(&frame("chaotic")).unwrap_err().to_string();
        assert!(e.contains("chaotic"), "{e}");
    }
}
