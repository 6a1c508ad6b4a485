//! The pole migration along a study axis (lecture Figs. 4.7 and 4.15).

use super::{
    Area, Format, Mark, PALETTE, PlotResult, Shape, diamond, err, hollow, legend, legend_height,
    num, place_label,
};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// One track of exact poles: (axis value, real part, imaginary part) per step.
#[derive(Debug, Clone, PartialEq)]
pub struct PoleTrack {
    pub label: String,
    pub steps: Vec<(f64, f64, f64)>,
}

/// Approximate poles of one mode along the line (both of a conjugate pair).
#[derive(Debug, Clone, PartialEq)]
pub struct ApproxPoles {
    pub label: String,
    pub poles: Vec<(f64, f64)>,
}

/// An event of a track at its pole, with its label (what and where).
#[derive(Debug, Clone, PartialEq)]
pub struct PoleEvent {
    pub label: String,
    pub pole: (f64, f64),
}

/// What a pole-migration picture shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Migration<'a> {
    /// The line below the title (the model and the other axes' values of the line).
    pub caption: &'a str,
    /// Symbol and unit of the axis for the start and end labels (`V = 90 m/s`).
    pub axis_symbol: &'a str,
    pub axis_unit: &'a str,
    pub tracks: &'a [PoleTrack],
    pub approx: &'a [ApproxPoles],
    pub events: &'a [PoleEvent],
    /// The aircraft file's poles at its own condition, with the legend text.
    pub design: (&'a [(f64, f64)], &'a str),
}

/// A view of the complex plane: (re0, re1, im0, im1).
type View = (f64, f64, f64, f64);

/// The pole migration (lecture Figs. 4.7 and 4.15): the exact poles of every track as
/// connected curves in the complex plane, the approximations as hollow markers, the unstable
/// half plane shaded, events marked and labelled, the start and end of every track labelled
/// with the axis value and the direction shown by an arrow. When slow poles (phugoid, spiral)
/// sit close to the origin beside fast ones, a second panel zooms on them.
pub fn pole_migration(path: &Path, format: Format, title: &str, m: &Migration) -> PlotResult {
    on_backend!(path, format, migration_on(title, m))
}

/// A view around `points`, the imaginary axis symmetric, the unstable half plane always
/// visible (at least 15 % of the width).
fn view_of(points: &[(f64, f64)]) -> View {
    let (mut x0, mut x1, mut ym) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for &(x, y) in points.iter().filter(|p| p.0.is_finite() && p.1.is_finite()) {
        x0 = x0.min(x);
        x1 = x1.max(x);
        ym = ym.max(y.abs());
    }
    if !x0.is_finite() {
        return (-1.0, 0.2, -1.0, 1.0);
    }
    x0 = x0.min(0.0);
    let w = (x1.max(0.0) - x0).max(1e-6);
    let lo = x0 - 0.06 * w;
    let hi = (x1 + 0.06 * w).max(0.0) + 0.0;
    let hi = hi.max((hi - lo) * 0.15 / 0.85);
    let ym = if ym > 0.0 { ym * 1.12 } else { 0.3 * w };
    (lo, hi, -ym, ym)
}

fn inside(v: View, (x, y): (f64, f64)) -> bool {
    x >= v.0 && x <= v.1 && y >= v.2 && y <= v.3
}

/// The parts of a polyline inside `v` (Liang–Barsky clipping of every segment).
fn clip(points: &[(f64, f64)], v: View) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in points.windows(2) {
        let ((ax, ay), (bx, by)) = (w[0], w[1]);
        let (dx, dy) = (bx - ax, by - ay);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut ok = true;
        for (p, q) in [
            (-dx, ax - v.0),
            (dx, v.1 - ax),
            (-dy, ay - v.2),
            (dy, v.3 - ay),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    ok = false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        if !ok || t0 > t1 {
            if cur.len() > 1 {
                runs.push(std::mem::take(&mut cur));
            }
            cur.clear();
            continue;
        }
        let a = (ax + t0 * dx, ay + t0 * dy);
        let b = (ax + t1 * dx, ay + t1 * dy);
        if cur.is_empty() || t0 > 0.0 {
            if cur.len() > 1 {
                runs.push(std::mem::take(&mut cur));
            }
            cur = vec![a];
        }
        cur.push(b);
        if t1 < 1.0 {
            runs.push(std::mem::take(&mut cur));
        }
    }
    if cur.len() > 1 {
        runs.push(cur);
    }
    runs
}

fn track_color(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

const APPROX_SHAPES: [Shape; 3] = [Shape::Circle, Shape::Triangle, Shape::Square];

fn migration_on<DB: DrawingBackend>(root: Area<DB>, title: &str, m: &Migration) -> PlotResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .margin(8, 0, 0, 0)
        .titled(title, ("sans-serif", 22))
        .map_err(err)?;
    let (w, _) = root.dim_in_pixel();
    root.draw(&Text::new(
        m.caption.to_string(),
        (w as i32 / 2, 2),
        TextStyle::from(("sans-serif", 17).into_font()).pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(err)?;
    let root = root.margin(26, 0, 0, 0);
    let poles = |t: &PoleTrack| t.steps.iter().map(|s| (s.1, s.2)).collect::<Vec<_>>();
    let all: Vec<(f64, f64)> = m
        .tracks
        .iter()
        .flat_map(poles)
        .chain(m.approx.iter().flat_map(|a| a.poles.iter().copied()))
        .chain(m.design.0.iter().copied())
        .collect();
    let full = view_of(&all);
    // Slow tracks: every pole within a quarter of the largest |s|.
    let size = |p: &(f64, f64)| p.0.hypot(p.1);
    let biggest = all
        .iter()
        .map(size)
        .filter(|s| s.is_finite())
        .fold(0.0, f64::max);
    let slow: Vec<(f64, f64)> = m
        .tracks
        .iter()
        .map(poles)
        .filter(|p| p.iter().all(|q| size(q) < 0.25 * biggest))
        .flatten()
        .collect();
    let zoom = (!slow.is_empty() && biggest > 0.0).then(|| {
        let mut pts = slow.clone();
        // Approximations and design poles near the slow poles.
        let near = view_of(&slow);
        let (cx, cy) = ((near.1 - near.0) * 1.5, (near.3 - near.2) * 1.5);
        pts.extend(
            m.approx
                .iter()
                .flat_map(|a| a.poles.iter().copied())
                .chain(m.design.0.iter().copied())
                .filter(|p| p.0 > near.0 - cx && p.0 < near.1 + cx && p.1.abs() < cy),
        );
        view_of(&pts)
    });
    let mut entries: Vec<(Mark, String)> = m
        .tracks
        .iter()
        .enumerate()
        .map(|(k, t)| (Mark::Line(track_color(k)), t.label.clone()))
        .collect();
    entries.extend(m.approx.iter().enumerate().map(|(i, a)| {
        (
            Mark::Hollow(RGBColor(60, 60, 60), APPROX_SHAPES[i % 3]),
            a.label.clone(),
        )
    }));
    entries.push((
        Mark::Dot(RGBColor(90, 90, 90)),
        "start of a track (label: axis value)".into(),
    ));
    if !m.events.is_empty() {
        entries.push((Mark::Diamond(BLACK), "event (label: what, where)".into()));
    }
    if !m.design.0.is_empty() {
        entries.push((Mark::Cross(BLACK), m.design.1.to_string()));
    }
    entries.push((
        Mark::Swatch(RGBColor(250, 215, 215)),
        "unstable half plane Re(s) > 0".into(),
    ));
    let lh = legend_height(&entries, 3, 14);
    let (panels, bottom) = root.split_vertically(root.dim_in_pixel().1 - lh);
    legend(&bottom, &entries, 3, 14)?;
    match zoom {
        Some(z) => {
            let (left, right) = panels.split_horizontally(panels.dim_in_pixel().0 * 11 / 20);
            // The slow tracks are labelled in the zoom only.
            let slow_tracks: Vec<usize> = (0..m.tracks.len())
                .filter(|&k| {
                    m.tracks[k]
                        .steps
                        .iter()
                        .all(|s| size(&(s.1, s.2)) < 0.25 * biggest)
                })
                .collect();
            migration_panel(&left, m, full, Some(z), "all poles", &slow_tracks)?;
            migration_panel(
                &right,
                m,
                z,
                None,
                "zoom on the slow poles near the origin",
                &[],
            )?;
        }
        None => migration_panel(&panels, m, full, None, "", &[])?,
    }
    Ok(())
}

fn migration_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    m: &Migration,
    v: View,
    zoom_box: Option<View>,
    caption: &str,
    unlabelled: &[usize],
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let mut b = ChartBuilder::on(area);
    if !caption.is_empty() {
        b.caption(caption, ("sans-serif", 16));
    }
    let mut chart = b
        .margin(12)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(v.0..v.1, v.2..v.3)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("real part Re(s) [1/s]")
        .y_desc("imaginary part Im(s) [rad/s]")
        .axis_desc_style(("sans-serif", 16))
        .label_style(("sans-serif", 13))
        .x_label_formatter(&|v| num(*v))
        .y_label_formatter(&|v| num(*v))
        .x_labels(7)
        .draw()
        .map_err(err)?;
    // Unstable half plane and the axes of the plane.
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(0.0f64.max(v.0), v.2), (v.1, v.3)],
            RGBColor(235, 60, 60).mix(0.12).filled(),
        )))
        .map_err(err)?;
    chart
        .draw_series([
            PathElement::new(vec![(0.0, v.2), (0.0, v.3)], BLACK.stroke_width(1)),
            PathElement::new(vec![(v.0, 0.0), (v.1, 0.0)], BLACK.mix(0.5).stroke_width(1)),
        ])
        .map_err(err)?;
    let pa = chart.plotting_area().strip_coord_spec();
    let base = pa.get_base_pixel();
    let mut placed: Vec<[i32; 4]> = Vec::new();
    {
        let top_right = chart.backend_coord(&(v.1, v.3));
        let style = TextStyle::from(("sans-serif", 13).into_font())
            .color(&RGBColor(170, 20, 20))
            .pos(Pos::new(HPos::Right, VPos::Top));
        let text = "unstable";
        pa.draw(&Text::new(
            text,
            (top_right.0 - base.0 - 4, top_right.1 - base.1 + 4),
            style,
        ))
        .map_err(err)?;
        placed.push([top_right.0 - 70, top_right.1, top_right.0, top_right.1 + 20]);
    }
    if let Some(z) = zoom_box {
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                vec![(z.0, z.2), (z.1, z.2), (z.1, z.3), (z.0, z.3), (z.0, z.2)],
                5,
                4,
                BLACK.mix(0.6).stroke_width(1),
            )))
            .map_err(err)?;
    }
    // Approximations first (under the exact tracks).
    for (i, a) in m.approx.iter().enumerate() {
        for &p in a.poles.iter().filter(|p| inside(v, **p)) {
            hollow(
                chart.plotting_area(),
                p,
                APPROX_SHAPES[i % 3],
                5,
                RGBColor(60, 60, 60),
            )?;
        }
    }
    for (k, t) in m.tracks.iter().enumerate() {
        let c = track_color(k);
        let pts: Vec<(f64, f64)> = t.steps.iter().map(|s| (s.1, s.2)).collect();
        for run in clip(&pts, v) {
            chart
                .draw_series(LineSeries::new(run, c.stroke_width(2)))
                .map_err(err)?;
        }
        chart
            .draw_series(
                pts.iter()
                    .filter(|p| inside(v, **p))
                    .map(|&p| Circle::new(p, 2, c.filled())),
            )
            .map_err(err)?;
        // Start dot and the arrow of the direction at the end.
        if let Some(&p) = pts.first().filter(|p| inside(v, **p)) {
            chart
                .draw_series([
                    Circle::new(p, 5, c.filled()),
                    Circle::new(p, 5, BLACK.stroke_width(1)),
                ])
                .map_err(err)?;
        }
        if let (Some(&b), true) = (pts.last(), pts.len() > 1) {
            // The last step that moved on screen gives the direction.
            let pb = chart.backend_coord(&b);
            let from = pts
                .iter()
                .rev()
                .map(|p| chart.backend_coord(p))
                .find(|q| (q.0 - pb.0).pow(2) + (q.1 - pb.1).pow(2) >= 9);
            if let (Some(pf), true) = (from, inside(v, b)) {
                let (dx, dy) = ((pb.0 - pf.0) as f64, (pb.1 - pf.1) as f64);
                let n = dx.hypot(dy);
                let (ux, uy) = (dx / n, dy / n);
                let tip = (pb.0 - base.0, pb.1 - base.1);
                let l = 13.0;
                let wdt = 6.0;
                let back = (tip.0 as f64 - ux * l, tip.1 as f64 - uy * l);
                let tri = vec![
                    tip,
                    ((back.0 - uy * wdt) as i32, (back.1 + ux * wdt) as i32),
                    ((back.0 + uy * wdt) as i32, (back.1 - ux * wdt) as i32),
                ];
                pa.draw(&Polygon::new(tri, c.filled())).map_err(err)?;
            }
        }
    }
    if !m.design.0.is_empty() {
        chart
            .draw_series(m.design.0.iter().filter(|p| inside(v, **p)).flat_map(|&p| {
                [
                    Cross::new(p, 9, WHITE.stroke_width(6)),
                    Cross::new(p, 8, BLACK.stroke_width(3)),
                ]
            }))
            .map_err(err)?;
    }
    // Events: marker and label (one label per distinct text).
    let mut labelled: Vec<&str> = Vec::new();
    for e in m.events.iter().filter(|e| inside(v, e.pole)) {
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(e.pole) + diamond(8, WHITE.filled()) + diamond(6, BLACK.filled()),
            ))
            .map_err(err)?;
        // Events inside the zoom are labelled there.
        let zoomed = zoom_box.is_some_and(|z| inside(z, e.pole));
        if !zoomed && !labelled.contains(&e.label.as_str()) {
            let at = chart.backend_coord(&e.pole);
            if place_label(&pa, &mut placed, at, &e.label, 14, BLACK)? {
                labelled.push(&e.label);
            }
        }
    }
    // Start and end values of the tracks in the upper half plane (the lower ones mirror them).
    for (k, t) in m.tracks.iter().enumerate() {
        let mean_im = t.steps.iter().map(|s| s.2).sum::<f64>() / t.steps.len().max(1) as f64;
        if mean_im < -1e-12 || unlabelled.contains(&k) {
            continue;
        }
        let c = track_color(k);
        let dark = RGBColor(c.0 / 3 * 2, c.1 / 3 * 2, c.2 / 3 * 2);
        for s in [t.steps.first(), t.steps.last()].into_iter().flatten() {
            if inside(v, (s.1, s.2)) {
                let at = chart.backend_coord(&(s.1, s.2));
                let text = format!("{} = {} {}", m.axis_symbol, num(s.0), m.axis_unit);
                place_label(&pa, &mut placed, at, text.trim_end(), 13, dark)?;
            }
        }
    }
    Ok(())
}
