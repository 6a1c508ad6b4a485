//! Families of curves y(x): the trim curves η(V), the stick force FH(V) and the stabilizer
//! trim εH(V, η) (lecture Figs. 3.8, 3.10, 3.13).

use super::{
    Area, Format, PALETTE, PlotResult, draw_axes, emptiest_corner, err, legend_frac, place_label,
    samples,
};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// One curve of a family, with an optional labelled point on it (the trim speed V0).
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub mark: Option<((f64, f64), String)>,
}

/// What a curve-family picture shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Family<'a> {
    pub x_desc: &'a str,
    pub y_desc: &'a str,
    pub curves: &'a [Curve],
    /// Horizontal limit lines (value, legend text), drawn dashed.
    pub limits: &'a [(f64, String)],
    /// A note below the title (e.g. limits outside the plotted range).
    pub note: &'a str,
    /// Draw the line y = 0.
    pub zero_line: bool,
    /// Legend text of the curves' marks.
    pub mark_legend: &'a str,
    /// The aircraft file's point with its legend text.
    pub design: Option<((f64, f64), String)>,
}

/// A family of curves y(x) (lecture Figs. 3.8, 3.10, 3.13): one colour per curve with a
/// legend, limit lines dashed, labelled points on the curves, the aircraft's point marked.
pub fn curve_family(path: &Path, format: Format, title: &str, f: &Family) -> PlotResult {
    on_backend!(path, format, family_on(title, f))
}

fn family_on<DB: DrawingBackend>(root: Area<DB>, title: &str, f: &Family) -> PlotResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let mut root = root
        .margin(8, 0, 0, 0)
        .titled(title, ("sans-serif", 22))
        .map_err(err)?;
    if !f.note.is_empty() {
        root.draw(&Text::new(
            f.note.to_string(),
            (90, 0),
            ("sans-serif", 14).into_font(),
        ))
        .map_err(err)?;
        root = root.margin(14, 0, 0, 0);
    }
    let pts = || {
        f.curves
            .iter()
            .flat_map(|c| c.points.iter().copied())
            .chain(f.design.iter().map(|d| d.0))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
    };
    let (mut x0, mut x1, mut y0, mut y1) = pts().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), (x, y)| (a.min(x), b.max(x), c.min(y), d.max(y)),
    );
    if !x0.is_finite() {
        return Ok(());
    }
    for (l, _) in f.limits {
        y0 = y0.min(*l);
        y1 = y1.max(*l);
    }
    if f.zero_line {
        y0 = y0.min(0.0);
        y1 = y1.max(0.0);
    }
    let (dx, dy) = ((x1 - x0).max(1e-6) * 0.03, (y1 - y0).max(1e-6) * 0.06);
    x0 -= dx;
    x1 += dx;
    y0 -= dy;
    y1 += dy;
    let mut chart = ChartBuilder::on(&root)
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    draw_axes(&mut chart, f.x_desc, f.y_desc)?;
    if f.zero_line {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x0, 0.0), (x1, 0.0)],
                BLACK.stroke_width(1),
            )))
            .map_err(err)?;
    }
    // The legend goes to the corner with the least of the curves, limits and marks; the limit
    // labels to the other side.
    let mut lines: Vec<Vec<(f64, f64)>> = f.curves.iter().map(|c| c.points.clone()).collect();
    lines.extend(f.limits.iter().map(|(l, _)| vec![(x0, *l), (x1, *l)]));
    lines.extend(
        f.curves
            .iter()
            .filter_map(|c| c.mark.as_ref().map(|m| vec![m.0])),
    );
    lines.extend(f.design.iter().map(|d| vec![d.0]));
    let pa = chart.plotting_area().strip_coord_spec();
    let mut labels: Vec<&str> = f.curves.iter().map(|c| c.label.as_str()).collect();
    labels.extend(f.design.iter().map(|d| d.1.as_str()));
    labels.extend(["limit", f.mark_legend]);
    let frac = legend_frac(&pa, &labels, 15);
    let (corner, _) = emptiest_corner(samples(&lines).into_iter(), (x0, x1, y0, y1), frac);
    let legend_right = matches!(
        corner,
        SeriesLabelPosition::UpperRight
            | SeriesLabelPosition::MiddleRight
            | SeriesLabelPosition::LowerRight
    );
    for (l, label) in f.limits {
        chart
            .draw_series(DashedLineSeries::new(
                vec![(x0, *l), (x1, *l)],
                10,
                6,
                RGBColor(200, 0, 0).stroke_width(2),
            ))
            .map_err(err)?;
        let pa = chart.plotting_area().strip_coord_spec();
        let (at, h, dx) = if legend_right {
            (chart.backend_coord(&(x0, *l)), HPos::Left, 6)
        } else {
            (chart.backend_coord(&(x1, *l)), HPos::Right, -6)
        };
        let base = pa.get_base_pixel();
        let above = *l > (y0 + y1) / 2.0;
        let style = TextStyle::from(("sans-serif", 14).into_font())
            .color(&RGBColor(170, 0, 0))
            .pos(Pos::new(h, if above { VPos::Top } else { VPos::Bottom }));
        let dyl = if above { 4 } else { -4 };
        pa.draw(&Text::new(
            label.clone(),
            (at.0 - base.0 + dx, at.1 - base.1 + dyl),
            style,
        ))
        .map_err(err)?;
    }
    for (k, c) in f.curves.iter().enumerate() {
        let col = PALETTE[k % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                c.points.iter().copied(),
                col.stroke_width(3),
            ))
            .map_err(err)?
            .label(c.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], col.stroke_width(3)));
        if c.points.len() <= 30 {
            chart
                .draw_series(c.points.iter().map(|&p| Circle::new(p, 3, col.filled())))
                .map_err(err)?;
        }
    }
    let pa = chart.plotting_area().strip_coord_spec();
    let mut placed = Vec::new();
    let mut any_mark = false;
    for (k, c) in f.curves.iter().enumerate() {
        if let Some((p, label)) = &c.mark {
            if !(p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1) {
                continue;
            }
            let col = PALETTE[k % PALETTE.len()];
            chart
                .draw_series([
                    Circle::new(*p, 7, WHITE.filled()),
                    Circle::new(*p, 7, col.stroke_width(3)),
                ])
                .map_err(err)?;
            let dark = RGBColor(col.0 / 3 * 2, col.1 / 3 * 2, col.2 / 3 * 2);
            place_label(&pa, &mut placed, chart.backend_coord(p), label, 14, dark)?;
            any_mark = true;
        }
    }
    if any_mark && !f.mark_legend.is_empty() {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(err)?
            .label(f.mark_legend)
            .legend(|(x, y)| Circle::new((x + 11, y), 6, BLACK.stroke_width(2)));
    }
    if !f.limits.is_empty() {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(err)?
            .label("limit")
            .legend(|(x, y)| {
                DashedPathElement::new(
                    vec![(x, y), (x + 22, y)],
                    6,
                    4,
                    RGBColor(200, 0, 0).stroke_width(2),
                )
            });
    }
    if let Some((p, label)) = &f.design {
        chart
            .draw_series([
                Cross::new(*p, 11, WHITE.stroke_width(7)),
                Cross::new(*p, 10, BLACK.stroke_width(3)),
            ])
            .map_err(err)?
            .label(label.clone())
            .legend(|(x, y)| Cross::new((x + 11, y), 6, BLACK.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(corner)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}
