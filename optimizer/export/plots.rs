//! SVG figures through plotters: a figure is data (titled, labelled series), rendered here and
//! nowhere else, so every plot the tool writes looks the same and is tested the same way.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::prelude::*;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A solid line.
    Line,
    /// A dashed line (limits, requirements, the design value).
    Dashed,
    /// Circles at the points (roots).
    Circles,
    /// Crosses at the points (roots with the device).
    Crosses,
}

/// One named series.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// The points (x, y).
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub style: Style,
}

impl Series {
    /// A series from its parts.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Self {
            name: name.into(),
            points,
            style,
        }
    }
}

/// A figure: title, axis labels and series.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Caption.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// The series, drawn in order, one colour each.
    pub series: Vec<Series>,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// Upper limit of the y axis (points above are left out), instead of the data's maximum.
    pub y_max: Option<f64>,
    /// Where the legend goes.
    pub legend: Legend,
}

/// Legend corner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Legend {
    /// Upper right (the default; the y range leaves room for it).
    UpperRight,
    /// Upper left.
    UpperLeft,
}

impl Figure {
    /// A figure with linear axes and no series yet.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            log_x: false,
            log_y: false,
            y_max: None,
            legend: Legend::UpperRight,
        }
    }
}

const SIZE: (u32, u32) = (900, 560);
const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
    RGBColor(127, 127, 127),
];

/// The data range of one axis, padded; positive values only on a log axis.
fn extent(values: impl Iterator<Item = f64>, log: bool) -> Result<(f64, f64), String> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return Err("no finite data to plot".into());
    }
    if log {
        let pad = (hi / lo).powf(0.04).max(1.05);
        Ok((lo / pad, hi * pad * pad))
    } else {
        let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
        Ok((lo - 0.04 * span, hi + 0.12 * span))
    }
}

/// Renders a figure to an SVG document.
pub fn render_svg(figure: &Figure) -> Result<String, String> {
    let (x0, x1) = extent(
        figure
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0)),
        figure.log_x,
    )?;
    let cap = figure.y_max.unwrap_or(f64::INFINITY);
    let (y0, y1) = extent(
        figure
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .filter(|y| *y <= cap),
        figure.log_y,
    )?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        match (figure.log_x, figure.log_y) {
            (false, false) => draw(&root, figure, x0..x1, y0..y1),
            (true, false) => draw(&root, figure, (x0..x1).log_scale(), y0..y1),
            (false, true) => draw(&root, figure, x0..x1, (y0..y1).log_scale()),
            (true, true) => draw(&root, figure, (x0..x1).log_scale(), (y0..y1).log_scale()),
        }?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

fn draw<X, Y>(
    root: &DrawingArea<SVGBackend, Shift>,
    figure: &Figure,
    x: X,
    y: Y,
) -> Result<(), String>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let mut chart = ChartBuilder::on(root)
        .caption(&figure.title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(x, y)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(&figure.x_label)
        .y_desc(&figure.y_label)
        .label_style(("sans-serif", 14))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| err(&e))?;
    let cap = figure.y_max.unwrap_or(f64::INFINITY);
    let visible = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite() && p.1 <= cap;
    // A series wholly above the capped axis would sit in the legend without a line: it is
    // left out of the legend, and a note under the chart says where it lies.
    let mut notes = Vec::new();
    for (i, series) in figure.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let stroke = colour.stroke_width(2);
        if !series.points.is_empty() && !series.points.iter().any(visible) {
            let (lo, hi) = series
                .points
                .iter()
                .map(|p| p.1)
                .filter(|y| y.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                    (a.min(y), b.max(y))
                });
            notes.push(format!(
                "{} not shown: off the scale ({} from {} to {})",
                series.name,
                figure.y_label,
                super::sheet::sig(lo, 3),
                super::sheet::sig(hi, 3)
            ));
            continue;
        }
        let points = series.points.iter().copied().filter(visible);
        let legend = match series.style {
            Style::Line => chart.draw_series(LineSeries::new(points, stroke)),
            Style::Dashed => chart.draw_series(DashedLineSeries::new(points, 8, 6, stroke)),
            Style::Circles => chart.draw_series(points.map(|p| Circle::new(p, 4, colour.filled()))),
            Style::Crosses => {
                chart.draw_series(points.map(|p| Cross::new(p, 5, colour.stroke_width(2))))
            }
        }
        .map_err(|e| err(&e))?;
        let style = series.style;
        legend
            .label(&series.name)
            .legend(move |(x, y)| match style {
                Style::Circles => Circle::new((x + 10, y), 4, colour.filled()).into_dyn(),
                Style::Crosses => Cross::new((x + 10, y), 5, colour.stroke_width(2)).into_dyn(),
                _ => PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)).into_dyn(),
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(match figure.legend {
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
        })
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|e| err(&e))?;
    for (k, note) in notes.iter().enumerate() {
        root.draw_text(
            note,
            &("sans-serif", 13).into_text_style(root),
            (16, SIZE.1 as i32 - 18 - 16 * k as i32),
        )
        .map_err(|e| err(&e))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_renders_every_series_and_its_legend() {
        let mut fig = Figure::new("t", "x", "y");
        fig.log_y = true;
        fig.series.push(Series::new(
            "curve",
            (1..50).map(|i| (i as f64, (i as f64).exp())).collect(),
            Style::Line,
        ));
        fig.series.push(Series::new(
            "limit",
            vec![(1.0, 10.0), (49.0, 10.0)],
            Style::Dashed,
        ));
        fig.series.push(Series::new(
            "roots",
            vec![(2.0, 3.0), (4.0, 5.0)],
            Style::Circles,
        ));
        let svg = render_svg(&fig).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
        for name in ["curve", "limit", "roots"] {
            assert!(
                texts.iter().any(|t| t.trim() == name),
                "legend {name} missing"
            );
        }
        assert_eq!(
            doc.descendants()
                .filter(|n| n.has_tag_name("circle"))
                .count(),
            3
        );
    }

    #[test]
    fn a_series_off_the_capped_scale_leaves_the_legend_with_a_note() {
        let mut fig = Figure::new("t", "x", "y");
        fig.series.push(Series::new(
            "mode 1",
            vec![(0.0, 0.5), (1.0, 1.2)],
            Style::Line,
        ));
        fig.series.push(Series::new(
            "damper mode",
            vec![(0.0, 38.0), (1.0, 42.0)],
            Style::Line,
        ));
        fig.y_max = Some(2.4);
        let svg = render_svg(&fig).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
        assert!(texts.iter().any(|t| t.trim() == "mode 1"));
        assert!(
            !texts.iter().any(|t| t.trim() == "damper mode"),
            "{texts:?}"
        );
        assert!(
            texts
                .iter()
                .any(|t| t.contains("damper mode not shown") && t.contains("38")),
            "{texts:?}"
        );
    }

    #[test]
    fn empty_data_is_an_error_not_an_empty_picture() {
        let mut fig = Figure::new("t", "x", "y");
        fig.series
            .push(Series::new("nan", vec![(f64::NAN, 1.0)], Style::Line));
        assert!(render_svg(&fig).is_err());
    }
}
