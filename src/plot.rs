//! SVG figures (plotters) in the layouts the examples and the CLI share: line plots with
//! shaded frequency regions and markers, and grouped bar charts, arranged in panels.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

/// A figure could not be drawn or written.
#[derive(Debug, thiserror::Error)]
#[error("cannot draw figure {path}: {message}")]
pub struct PlotError {
    /// The output file.
    pub path: String,
    /// What plotters reported.
    pub message: String,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// Connected line.
    Line,
    /// Unconnected points.
    Points,
}

/// One data series of a [`LinePlot`].
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label (empty: no legend entry).
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Line or points.
    pub style: SeriesStyle,
}

impl Series {
    /// A line series.
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            style: SeriesStyle::Line,
        }
    }

    /// A point series.
    pub fn points(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            style: SeriesStyle::Points,
        }
    }
}

/// A shaded band `[start, end]` on the abscissa (a fault region).
#[derive(Debug, Clone)]
pub struct Band {
    /// Label drawn at the top of the band.
    pub label: String,
    /// Left edge.
    pub start: f64,
    /// Right edge.
    pub end: f64,
}

/// A vertical marker line on the abscissa.
#[derive(Debug, Clone)]
pub struct Marker {
    /// Label drawn beside the line.
    pub label: String,
    /// Position.
    pub x: f64,
}

/// A panel with line or point series.
#[derive(Debug, Clone, Default)]
pub struct LinePlot {
    /// Panel title.
    pub title: String,
    /// Abscissa label (with unit).
    pub x_label: String,
    /// Ordinate label (with unit).
    pub y_label: String,
    /// The data.
    pub series: Vec<Series>,
    /// Shaded bands.
    pub bands: Vec<Band>,
    /// Vertical markers.
    pub markers: Vec<Marker>,
    /// Abscissa range (default: the data's).
    pub x_range: Option<(f64, f64)>,
    /// Ordinate range (default: the data's, with a margin).
    pub y_range: Option<(f64, f64)>,
}

impl LinePlot {
    /// An empty panel with a title and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Default::default()
        }
    }

    /// Adds a series.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Adds a shaded band.
    pub fn with_band(mut self, label: impl Into<String>, start: f64, end: f64) -> Self {
        self.bands.push(Band {
            label: label.into(),
            start,
            end,
        });
        self
    }

    /// Adds a vertical marker.
    pub fn with_marker(mut self, label: impl Into<String>, x: f64) -> Self {
        self.markers.push(Marker {
            label: label.into(),
            x,
        });
        self
    }

    /// Fixes the abscissa range.
    pub fn with_x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// Fixes the ordinate range.
    pub fn with_y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.series {
            for &x in &s.x {
                if x.is_finite() {
                    x0 = x0.min(x);
                    x1 = x1.max(x);
                }
            }
        }
        let (x0, x1) = self.x_range.unwrap_or((x0, x1));
        let (x0, x1) = fix_range(x0, x1);
        let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.series {
            for (&x, &y) in s.x.iter().zip(&s.y) {
                if y.is_finite() && x >= x0 && x <= x1 {
                    y0 = y0.min(y);
                    y1 = y1.max(y);
                }
            }
        }
        let y = self.y_range.unwrap_or_else(|| {
            let (a, b) = fix_range(y0, y1);
            let margin = 0.05 * (b - a);
            (a - margin, b + margin)
        });
        ((x0, x1), y)
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let ((x0, x1), (y0, y1)) = self.ranges();
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(38)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 13))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, band) in self.bands.iter().enumerate() {
            let color = band_color(k);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(band.start.max(x0), y0), (band.end.min(x1), y1)],
                    color.mix(0.18).filled(),
                )))
                .map_err(|e| e.to_string())?;
            chart
                .draw_series(std::iter::once(Text::new(
                    band.label.clone(),
                    (band.start.max(x0), y1 - 0.04 * (y1 - y0)),
                    ("sans-serif", 12).into_font().color(&color),
                )))
                .map_err(|e| e.to_string())?;
        }
        for m in &self.markers {
            chart
                .draw_series(LineSeries::new(vec![(m.x, y0), (m.x, y1)], BLACK.mix(0.5)))
                .map_err(|e| e.to_string())?;
            chart
                .draw_series(std::iter::once(Text::new(
                    m.label.clone(),
                    (m.x, y1 - 0.1 * (y1 - y0)),
                    ("sans-serif", 11),
                )))
                .map_err(|e| e.to_string())?;
        }
        let mut legend = false;
        for (k, s) in self.series.iter().enumerate() {
            let color = series_color(k);
            let points =
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .map(|(&x, &y)| (x, y));
            let drawn = match s.style {
                SeriesStyle::Line => chart
                    .draw_series(LineSeries::new(points, color.stroke_width(1)))
                    .map_err(|e| e.to_string())?,
                SeriesStyle::Points => chart
                    .draw_series(points.map(|p| Circle::new(p, 2, color.filled())))
                    .map_err(|e| e.to_string())?,
            };
            if !s.label.is_empty() {
                legend = true;
                drawn.label(s.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
                });
            }
        }
        if legend {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.3))
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

/// A grouped bar chart: one cluster per category, one bar per group.
#[derive(Debug, Clone, Default)]
pub struct BarPlot {
    /// Panel title.
    pub title: String,
    /// Ordinate label.
    pub y_label: String,
    /// Category names (clusters along the abscissa).
    pub categories: Vec<String>,
    /// `(group label, one value per category)`.
    pub groups: Vec<(String, Vec<f64>)>,
}

impl BarPlot {
    /// Drawn as a [`MarginPlot`] of the values clipped at zero, without a threshold.
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        MarginPlot {
            title: self.title.clone(),
            y_label: self.y_label.clone(),
            categories: self.categories.clone(),
            groups: self
                .groups
                .iter()
                .map(|(l, v)| (l.clone(), v.iter().map(|x| x.max(0.0)).collect()))
                .collect(),
            threshold: None,
        }
        .draw(area)
    }
}

/// Grouped bars that may be negative, with a threshold line (e.g. detection margins).
#[derive(Debug, Clone, Default)]
pub struct MarginPlot {
    /// Panel title.
    pub title: String,
    /// Ordinate label.
    pub y_label: String,
    /// Category names.
    pub categories: Vec<String>,
    /// `(group label, one value per category)`.
    pub groups: Vec<(String, Vec<f64>)>,
    /// The threshold drawn across the panel (dashed), with its label.
    pub threshold: Option<(String, f64)>,
}

impl MarginPlot {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let n_cat = self.categories.len().max(1);
        let n_grp = self.groups.len().max(1);
        let values = self
            .groups
            .iter()
            .flat_map(|(_, v)| v.iter().copied())
            .chain(self.threshold.iter().map(|t| t.1))
            .filter(|v| v.is_finite());
        let (lo, hi) = values.fold((0.0_f64, 0.0_f64), |(a, b), v| (a.min(v), b.max(v)));
        let (lo, hi) = fix_range(lo * 1.15, hi * 1.15);
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(38)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..n_cat as f64, lo..hi)
            .map_err(|e| e.to_string())?;
        let categories = self.categories.clone();
        chart
            .configure_mesh()
            .y_desc(&self.y_label)
            .x_labels(n_cat * 2 + 1)
            .x_label_formatter(&|x| {
                let k = x.floor() as usize;
                if (x - k as f64 - 0.5).abs() < 0.26 && k < categories.len() {
                    categories[k].clone()
                } else {
                    String::new()
                }
            })
            .disable_x_mesh()
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(|e| e.to_string())?;
        let width = 0.8 / n_grp as f64;
        for (g, (label, values)) in self.groups.iter().enumerate() {
            let color = series_color(g);
            let bars = values
                .iter()
                .enumerate()
                .filter(|(_, v)| v.is_finite())
                .map(|(c, &v)| {
                    let left = c as f64 + 0.1 + g as f64 * width;
                    Rectangle::new([(left, 0.0), (left + width * 0.92, v)], color.filled())
                });
            chart
                .draw_series(bars)
                .map_err(|e| e.to_string())?
                .label(label.clone())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled())
                });
        }
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, 0.0), (n_cat as f64, 0.0)],
                BLACK.stroke_width(1),
            )))
            .map_err(|e| e.to_string())?;
        if let Some((label, t)) = &self.threshold {
            let t = *t;
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(0.0, t), (n_cat as f64, t)],
                    6,
                    4,
                    BLACK.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label(label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 12, y)], BLACK));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(|e| e.to_string())?;
        Ok(())
    }
}

/// A heat map of cells on a (x, y) plane, e.g. a kurtogram: frequency band against level.
#[derive(Debug, Clone, Default)]
pub struct HeatMap {
    /// Panel title.
    pub title: String,
    /// Abscissa label (with unit).
    pub x_label: String,
    /// Ordinate label.
    pub y_label: String,
    /// Cells `(x_low, x_high, y_low, y_high, value)`.
    pub cells: Vec<(f64, f64, f64, f64, f64)>,
    /// The ordinate grows downwards (a kurtogram's level 0 on top).
    pub y_down: bool,
}

impl HeatMap {
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let finite = || self.cells.iter().filter(|c| c.4.is_finite());
        let x0 = finite().map(|c| c.0).fold(f64::INFINITY, f64::min);
        let x1 = finite().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max);
        let y0 = finite().map(|c| c.2).fold(f64::INFINITY, f64::min);
        let y1 = finite().map(|c| c.3).fold(f64::NEG_INFINITY, f64::max);
        let v0 = finite().map(|c| c.4).fold(f64::INFINITY, f64::min);
        let v1 = finite().map(|c| c.4).fold(f64::NEG_INFINITY, f64::max);
        let (x0, x1) = fix_range(x0, x1);
        let (y0, y1) = fix_range(y0, y1);
        let (v0, v1) = fix_range(v0, v1);
        let y_range = if self.y_down { y1..y0 } else { y0..y1 };
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(38)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y_range)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .disable_mesh()
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(|e| e.to_string())?;
        // A blue → yellow ramp (light = large).
        let color = |v: f64| {
            let t = ((v - v0) / (v1 - v0)).clamp(0.0, 1.0);
            let lerp = |a: f64, b: f64| (a + t * (b - a)).round() as u8;
            RGBColor(lerp(40.0, 250.0), lerp(30.0, 230.0), lerp(120.0, 40.0))
        };
        chart
            .draw_series(
                finite().map(|c| Rectangle::new([(c.0, c.2), (c.1, c.3)], color(c.4).filled())),
            )
            .map_err(|e| e.to_string())?;
        Ok(())
    }
}

/// One panel of a figure.
#[derive(Debug, Clone)]
pub enum Panel {
    /// Line or point series.
    Lines(LinePlot),
    /// Grouped bars.
    Bars(BarPlot),
    /// Grouped bars with negative values and a threshold.
    Margins(MarginPlot),
    /// A heat map.
    Heat(HeatMap),
}

/// Writes `panels` as an SVG grid of `columns` columns, each panel `panel_size` pixels.
///
/// # Errors
///
/// [`PlotError`] when the file cannot be written or plotters fails.
pub fn write_svg(
    path: &Path,
    panels: &[Panel],
    columns: usize,
    panel_size: (u32, u32),
) -> Result<(), PlotError> {
    let err = |message: String| PlotError {
        path: path.display().to_string(),
        message,
    };
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns).max(1);
    let size = (panel_size.0 * columns as u32, panel_size.1 * rows as u32);
    {
        let root = SVGBackend::new(path, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        let areas = root.split_evenly((rows, columns));
        for (panel, area) in panels.iter().zip(areas.iter()) {
            match panel {
                Panel::Lines(p) => p.draw(area),
                Panel::Bars(p) => p.draw(area),
                Panel::Margins(p) => p.draw(area),
                Panel::Heat(p) => p.draw(area),
            }
            .map_err(err)?;
        }
        root.present().map_err(|e| err(e.to_string()))?;
    }
    Ok(())
}

fn fix_range(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        (0.0, 1.0)
    } else if hi > lo {
        (lo, hi)
    } else {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        (lo - d, hi + d)
    }
}

fn series_color(k: usize) -> RGBColor {
    const COLORS: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(23, 190, 207),
    ];
    COLORS[k % COLORS.len()]
}

fn band_color(k: usize) -> RGBColor {
    const COLORS: [RGBColor; 4] = [
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(31, 119, 180),
        RGBColor(148, 103, 189),
    ];
    COLORS[k % COLORS.len()]
}
