//! Heatmap panels (kymographs / space-time plots) with a colour bar.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{fmt_tick, split_title, Colormap, PlotError, Style, FONT};

/// Which screen axis carries time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TimeAxis {
    /// Time runs left → right, space bottom → top (default).
    #[default]
    Horizontal,
    /// Time runs bottom → top, space left → right.
    Vertical,
}

/// A scalar field z(t, x) on a tensor grid, drawn as coloured cells.
///
/// `z` is row-major over time: `z[i * x.len() + j]` is the value at
/// `(t[i], x[j])`. The grid may be non-uniform (e.g. Chebyshev in x): cell
/// edges are the midpoints between neighbouring coordinates.
#[derive(Clone, Debug, Default)]
pub struct HeatmapPanel {
    /// Optional title above the panel.
    pub title: Option<String>,
    /// Time coordinates (strictly increasing).
    pub t: Vec<f64>,
    /// Space coordinates (strictly increasing).
    pub x: Vec<f64>,
    /// Values, row-major over time, `t.len() * x.len()` entries.
    pub z: Vec<f64>,
    /// Time axis title with unit, e.g. `"time t (s)"`.
    pub t_label: String,
    /// Space axis title with unit, e.g. `"position x (µm)"`.
    pub x_label: String,
    /// Colour bar title: quantity and unit, e.g. `"concentration c (µM)"`.
    pub z_label: String,
    /// Colour map.
    pub colormap: Colormap,
    /// Fixed colour range; `None` → [`Colormap::auto_range`] of the data.
    pub z_range: Option<(f64, f64)>,
    /// Orientation.
    pub time_axis: TimeAxis,
    /// Maximum drawn cells along (t, x); the grid is block-averaged down to it.
    /// `None` → (600, 200).
    pub max_cells: Option<(usize, usize)>,
}

impl HeatmapPanel {
    /// Panel from grid data and axis/colour-bar titles.
    pub fn new(
        t: Vec<f64>,
        x: Vec<f64>,
        z: Vec<f64>,
        t_label: impl Into<String>,
        x_label: impl Into<String>,
        z_label: impl Into<String>,
    ) -> Self {
        HeatmapPanel {
            t,
            x,
            z,
            t_label: t_label.into(),
            x_label: x_label.into(),
            z_label: z_label.into(),
            ..Default::default()
        }
    }
    /// Sets the title.
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = Some(t.into());
        self
    }
    /// Sets the colour map.
    pub fn colormap(mut self, c: Colormap) -> Self {
        self.colormap = c;
        self
    }
    /// Fixes the colour range.
    pub fn z_range(mut self, lo: f64, hi: f64) -> Self {
        self.z_range = Some((lo, hi));
        self
    }

    fn check(&self) -> Result<(), PlotError> {
        let (nt, nx) = (self.t.len(), self.x.len());
        if nt == 0 || nx == 0 {
            return Err(PlotError::Data("heatmap: empty t or x grid".into()));
        }
        if self.z.len() != nt * nx {
            return Err(PlotError::Data(format!(
                "heatmap: z has {} values, expected t.len()*x.len() = {nt}*{nx}",
                self.z.len()
            )));
        }
        for (name, v) in [("t", &self.t), ("x", &self.x)] {
            if v.windows(2)
                .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            {
                return Err(PlotError::Data(format!(
                    "heatmap: {name} must be strictly increasing"
                )));
            }
        }
        Ok(())
    }

    /// Draws the panel (plot + colour bar on the right) onto `area`.
    pub fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        st: &Style,
    ) -> Result<(), PlotError> {
        self.check()?;
        let area = split_title(area, self.title.as_deref(), st)?;
        let (maxt, maxx) = self.max_cells.unwrap_or((600, 200));
        let (te, xe, zc) = downsample_grid(&self.t, &self.x, &self.z, maxt.max(1), maxx.max(1));
        let (zmin, zmax) = zc
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let (zlo, zhi) = match self.z_range {
            Some(r) => r,
            None => self.colormap.auto_range(zmin, zmax),
        };

        let (w, _) = area.dim_in_pixel();
        let cb_w = st.colorbar_width(w);
        let (main, bar) = area.split_horizontally(w - cb_w);

        let margin = st.margin();
        let xlab = st.px(70.0);
        let (h_edges, v_edges, h_label, v_label) = match self.time_axis {
            TimeAxis::Horizontal => (&te, &xe, &self.t_label, &self.x_label),
            TimeAxis::Vertical => (&xe, &te, &self.x_label, &self.t_label),
        };
        let hr = h_edges[0]..h_edges[h_edges.len() - 1];
        let vr = v_edges[0]..v_edges[v_edges.len() - 1];
        let mut chart = ChartBuilder::on(&main)
            .margin(margin)
            .margin_right(st.px(12.0))
            .x_label_area_size(xlab)
            .y_label_area_size(st.px(100.0))
            .build_cartesian_2d(hr, vr)?;

        let nx = xe.len() - 1;
        let cm = self.colormap;
        chart.draw_series(zc.iter().enumerate().map(|(k, &z)| {
            let (i, j) = (k / nx, k % nx);
            let (a, b) = match self.time_axis {
                TimeAxis::Horizontal => ((te[i], xe[j]), (te[i + 1], xe[j + 1])),
                TimeAxis::Vertical => ((xe[j], te[i]), (xe[j + 1], te[i + 1])),
            };
            Rectangle::new([a, b], cm.map(z, zlo, zhi).filled())
        }))?;

        let f = |v: &f64| fmt_tick(*v);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(h_label.as_str())
            .y_desc(v_label.as_str())
            .axis_desc_style((FONT, st.label()))
            .label_style((FONT, st.tick()))
            .x_label_formatter(&f)
            .y_label_formatter(&f)
            .x_labels(8)
            .y_labels(6)
            .axis_style(BLACK.stroke_width(st.px(1.5)))
            .draw()?;

        // Colour bar, vertically aligned with the plot area.
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(margin)
            .margin_bottom(margin + xlab)
            .margin_left(st.px(8.0))
            .margin_right(st.px(6.0))
            .right_y_label_area_size(cb_w.saturating_sub(st.px(50.0)))
            .build_cartesian_2d(0.0..1.0, zlo..zhi)?;
        let nbar = 128;
        cb.draw_series((0..nbar).map(|k| {
            let a = zlo + (zhi - zlo) * k as f64 / nbar as f64;
            let b = zlo + (zhi - zlo) * (k + 1) as f64 / nbar as f64;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                cm.map(0.5 * (a + b), zlo, zhi).filled(),
            )
        }))?;
        cb.draw_series(std::iter::once(Rectangle::new(
            [(0.0, zlo), (1.0, zhi)],
            BLACK.stroke_width(st.px(1.0)),
        )))?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.z_label.as_str())
            .axis_desc_style((FONT, st.label()))
            .label_style((FONT, st.tick()))
            .y_label_formatter(&f)
            .y_labels(6)
            .set_tick_mark_size(LabelAreaPosition::Right, st.px(7.0) as i32)
            .axis_style(BLACK.stroke_width(st.px(1.0)))
            .draw()?;
        Ok(())
    }
}

/// Cell edges for coordinates `c`: midpoints between neighbours, the outer
/// edges half a spacing beyond the ends (a single point gets width 1).
fn edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    if n == 1 {
        return vec![c[0] - 0.5, c[0] + 0.5];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}

/// Block-averages a row-major `(t, x)` grid down to at most `max_t × max_x`
/// cells. Returns `(t_edges, x_edges, z)` with `t_edges.len() = rows + 1`,
/// `x_edges.len() = cols + 1` and `z` row-major `rows × cols`. Non-finite
/// values are ignored in the averages (an all-NaN block stays NaN).
pub fn downsample_grid(
    t: &[f64],
    x: &[f64],
    z: &[f64],
    max_t: usize,
    max_x: usize,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (nt, nx) = (t.len(), x.len());
    let bt = nt.div_ceil(max_t.max(1)).max(1);
    let bx = nx.div_ceil(max_x.max(1)).max(1);
    let (rt, rx) = (nt.div_ceil(bt), nx.div_ceil(bx));
    let te_full = edges(t);
    let xe_full = edges(x);
    let pick = |full: &[f64], n: usize, b: usize, r: usize| -> Vec<f64> {
        (0..=r).map(|k| full[(k * b).min(n)]).collect()
    };
    let te = pick(&te_full, nt, bt, rt);
    let xe = pick(&xe_full, nx, bx, rx);
    let mut out = Vec::with_capacity(rt * rx);
    for i in 0..rt {
        for j in 0..rx {
            let (mut s, mut c) = (0.0, 0usize);
            for ii in i * bt..((i + 1) * bt).min(nt) {
                for jj in j * bx..((j + 1) * bx).min(nx) {
                    let v = z[ii * nx + jj];
                    if v.is_finite() {
                        s += v;
                        c += 1;
                    }
                }
            }
            out.push(if c > 0 { s / c as f64 } else { f64::NAN });
        }
    }
    (te, xe, out)
}
