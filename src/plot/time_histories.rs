//! Time histories of a simulation: stacked panels over a shared time axis.

use super::{Area, Format, PALETTE, PlotResult, err};
use plotters::prelude::*;
use std::path::Path;

/// One curve of a time-history panel: label, points (time [s], value).
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// One panel of a time history: the quantity axis label (with unit) and its curves.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub y_label: String,
    pub traces: Vec<Trace>,
}

/// Time histories (a simulation's response): stacked panels sharing the time axis, one
/// colour per curve with a legend in each panel, the inputs' panel included.
pub fn time_histories(path: &Path, format: Format, title: &str, panels: &[Panel]) -> PlotResult {
    on_backend!(path, format, time_histories_on(title, panels))
}

fn time_histories_on<DB: DrawingBackend>(
    root: Area<DB>,
    title: &str,
    panels: &[Panel],
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 19)).map_err(err)?;
    let all = || {
        panels
            .iter()
            .flat_map(|p| p.traces.iter().flat_map(|t| &t.points))
    };
    let t_end = all().map(|p| p.0).fold(0.0_f64, f64::max).max(1e-6);
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (k, (area, panel)) in areas.iter().zip(panels).enumerate() {
        let ys: Vec<f64> = panel
            .traces
            .iter()
            .flat_map(|t| t.points.iter().map(|p| p.1))
            .filter(|y| y.is_finite())
            .collect();
        let (mut y0, mut y1) = (
            ys.iter().copied().fold(f64::INFINITY, f64::min),
            ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        if !y0.is_finite() {
            (y0, y1) = (-1.0, 1.0);
        }
        let pad = ((y1 - y0) * 0.08).max(1e-6 * y1.abs().max(1e-3));
        let last = k + 1 == panels.len();
        let mut chart = ChartBuilder::on(area)
            .margin_left(10)
            .margin_right(20)
            .margin_top(6)
            .x_label_area_size(if last { 45 } else { 12 })
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end, (y0 - pad)..(y1 + pad))
            .map_err(err)?;
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(panel.y_label.as_str())
            .axis_desc_style(("sans-serif", 14))
            .label_style(("sans-serif", 13))
            .y_labels(5)
            .x_labels(10);
        if last {
            mesh.x_desc("time t [s]");
        } else {
            mesh.x_label_formatter(&|_| String::new());
        }
        mesh.draw().map_err(err)?;
        for (i, t) in panel.traces.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            chart
                .draw_series(LineSeries::new(
                    t.points.iter().copied().filter(|p| p.1.is_finite()),
                    color.stroke_width(2),
                ))
                .map_err(err)?
                .label(t.label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(3))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)
}
