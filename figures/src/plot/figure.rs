//! Figures: panels stacked vertically with relative heights (a panel may be
//! a row of line panels side by side).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{split_title, Drawing, HeatmapPanel, LinePanel, PlotError, Style};

/// One panel of a [`Figure`].
#[derive(Clone, Debug)]
pub enum Panel {
    /// Line plot.
    Line(LinePanel),
    /// Heatmap / kymograph with colour bar.
    Heatmap(HeatmapPanel),
    /// Line panels side by side, equal widths (e.g. zooms of the panel above).
    Row(Vec<LinePanel>),
}

impl Panel {
    /// Draws the panel onto `area`.
    pub fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        style: &Style,
    ) -> Result<(), PlotError> {
        match self {
            Panel::Line(p) => p.draw_on(area, style),
            Panel::Heatmap(p) => p.draw_on(area, style),
            Panel::Row(ps) => {
                let n = ps.len().max(1);
                let parts = area.split_evenly((1, n));
                for (k, (p, a)) in ps.iter().zip(&parts).enumerate() {
                    // Only the last keeps the strip reserved on the right
                    // (so the row's right edge lines up with the panels above).
                    let st = Style {
                        reserve_right: if k + 1 == n { style.reserve_right } else { 0 },
                        ..*style
                    };
                    p.draw_on(a, &st)?;
                }
                Ok(())
            }
        }
    }
}

impl From<LinePanel> for Panel {
    fn from(p: LinePanel) -> Self {
        Panel::Line(p)
    }
}

impl From<HeatmapPanel> for Panel {
    fn from(p: HeatmapPanel) -> Self {
        Panel::Heatmap(p)
    }
}

/// Panels stacked top to bottom, each with a relative height weight.
///
/// ```no_run
/// use figures::plot::*;
/// let top = LinePanel::new("time t (s)", "position (µm)")
///     .with(Series::new("front", vec![0.0, 1.0], vec![0.0, 2.0]));
/// let bottom = HeatmapPanel::new(vec![0.0, 1.0], vec![0.0, 1.0], vec![0.0; 4],
///     "time t (s)", "x (µm)", "c (µM)");
/// let fig = Figure::new().title("Fig. 1").panel(top, 1.0).panel(bottom, 1.5);
/// save_png_svg(std::path::Path::new("out/fig1"), DEFAULT_SIZE, &fig).unwrap();
/// ```
#[derive(Clone, Debug, Default)]
pub struct Figure {
    /// Optional overall title.
    pub title: Option<String>,
    /// Panels with their height weights.
    pub panels: Vec<(Panel, f64)>,
}

impl Figure {
    /// Empty figure.
    pub fn new() -> Self {
        Self::default()
    }
    /// Sets the overall title.
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = Some(t.into());
        self
    }
    /// Appends a panel with relative height `weight` (> 0).
    pub fn panel(mut self, p: impl Into<Panel>, weight: f64) -> Self {
        self.panels.push((p.into(), weight));
        self
    }
}

/// Splits `area` top to bottom into pieces with the given relative heights.
pub fn split_weighted<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    weights: &[f64],
) -> Vec<DrawingArea<DB, Shift>> {
    let (_, h) = area.dim_in_pixel();
    let total: f64 = weights.iter().map(|w| w.max(0.0)).sum();
    if weights.is_empty() || total <= 0.0 {
        return vec![area.clone()];
    }
    let mut acc = 0.0;
    let breaks: Vec<i32> = weights[..weights.len() - 1]
        .iter()
        .map(|w| {
            acc += w.max(0.0);
            (acc / total * h as f64).round() as i32
        })
        .collect();
    area.split_by_breakpoints(Vec::<i32>::new(), breaks)
}

impl Drawing for Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let mut style = Style::for_area(root);
        if self
            .panels
            .iter()
            .any(|(p, _)| matches!(p, Panel::Heatmap(_)))
        {
            style.reserve_right = style.colorbar_width(root.dim_in_pixel().0);
        }
        let body = split_title(root, self.title.as_deref(), &style)?;
        let weights: Vec<f64> = self.panels.iter().map(|(_, w)| *w).collect();
        for ((panel, _), area) in self.panels.iter().zip(split_weighted(&body, &weights)) {
            panel.draw_on(&area, &style)?;
        }
        Ok(())
    }
}

impl Drawing for LinePanel {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        self.draw_on(root, &Style::for_area(root))
    }
}

impl Drawing for HeatmapPanel {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        self.draw_on(root, &Style::for_area(root))
    }
}

impl Drawing for Panel {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        self.draw_on(root, &Style::for_area(root))
    }
}
