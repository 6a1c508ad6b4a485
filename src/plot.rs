//! Pictures of the summaries (plotters; PNG and SVG). The font is embedded (DejaVu Sans,
//! `assets/fonts/`), so rendering needs nothing a fresh machine lacks.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

/// Picture formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Png,
    Svg,
}

impl Format {
    pub fn ext(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }
}

const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
const SIZE: (u32, u32) = (1100, 750);

fn register() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The embedded font is valid; a failure would only lose the labels of PNG pictures.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

type PlotResult = Result<(), String>;

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// One line of the scissor plot: SH/S and the four CG limits (MAC fractions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScissorRow {
    pub sh_over_s: f64,
    pub forward_grid: Option<f64>,
    pub aft_grid: Option<f64>,
    pub forward_closed: f64,
    pub aft_closed: f64,
}

/// Draws with `$draw(root, args…)` on a PNG or SVG drawing area of the picture size.
macro_rules! on_backend {
    ($path:expr, $format:expr, $draw:ident($($arg:expr),*)) => {{
        register();
        match $format {
            Format::Png => $draw(BitMapBackend::new($path, SIZE).into_drawing_area(), $($arg),*),
            Format::Svg => $draw(SVGBackend::new($path, SIZE).into_drawing_area(), $($arg),*),
        }
    }};
}

/// The scissor plot (lecture Fig. 3.7): CG position against SH/S, the controllability
/// (forward) and stability (aft) limits from the closed forms as lines and from the grid as
/// markers, the admissible region shaded, the aircraft's design point marked.
pub fn scissor(
    path: &Path,
    format: Format,
    title: &str,
    rows: &[ScissorRow],
    design: (f64, f64),
) -> PlotResult {
    on_backend!(path, format, scissor_on(title, rows, design))
}

fn scissor_on<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    rows: &[ScissorRow],
    design: (f64, f64),
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let xs: Vec<f64> = rows.iter().map(|r| r.sh_over_s).collect();
    let (x0, x1) = (
        xs.iter().copied().fold(f64::INFINITY, f64::min),
        xs.iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
            .max(design.0),
    );
    let ys: Vec<f64> = rows
        .iter()
        .flat_map(|r| [r.forward_closed, r.aft_closed])
        .chain([design.1])
        .filter(|y| y.is_finite())
        .collect();
    let (y0, y1) = (
        ys.iter().copied().fold(f64::INFINITY, f64::min).max(-0.5) - 0.02,
        ys.iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
            .min(1.5)
            + 0.02,
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1 * 1.02, y0..y1)
        .map_err(err)?;
    draw_axes(
        &mut chart,
        "horizontal-tail area ratio SH/S [-]",
        "CG position xcg/lµ [-]",
    )?;
    // Admissible region between the closed-form lines.
    let band: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.aft_closed > r.forward_closed)
        .map(|r| (r.sh_over_s, r.aft_closed))
        .chain(
            rows.iter()
                .rev()
                .filter(|r| r.aft_closed > r.forward_closed)
                .map(|r| (r.sh_over_s, r.forward_closed)),
        )
        .collect();
    if band.len() > 2 {
        chart
            .draw_series(std::iter::once(Polygon::new(band, GREEN.mix(0.15))))
            .map_err(err)?
            .label("admissible CG range")
            .legend(|(x, y)| {
                Rectangle::new([(x, y - 6), (x + 20, y + 6)], GREEN.mix(0.3).filled())
            });
    }
    chart
        .draw_series(LineSeries::new(
            rows.iter().map(|r| (r.sh_over_s, r.forward_closed)),
            BLUE.stroke_width(3),
        ))
        .map_err(err)?
        .label("controllability limit (3.25), closed form")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLUE.stroke_width(3)));
    chart
        .draw_series(LineSeries::new(
            rows.iter().map(|r| (r.sh_over_s, r.aft_closed)),
            RED.stroke_width(3),
        ))
        .map_err(err)?
        .label("stability limit with σmin (3.24), closed form")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED.stroke_width(3)));
    chart
        .draw_series(rows.iter().filter_map(|r| {
            r.forward_grid
                .map(|y| Circle::new((r.sh_over_s, y), 4, BLUE.filled()))
        }))
        .map_err(err)?
        .label("forward limit from the grid")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, BLUE.filled()));
    chart
        .draw_series(rows.iter().filter_map(|r| {
            r.aft_grid
                .map(|y| Circle::new((r.sh_over_s, y), 4, RED.filled()))
        }))
        .map_err(err)?
        .label("aft limit from the grid")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, RED.filled()));
    chart
        .draw_series(std::iter::once(Cross::new(
            design,
            10,
            BLACK.stroke_width(3),
        )))
        .map_err(err)?
        .label("design point (the aircraft file)")
        .legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(2)));
    // The legend where it hides the fewest lines and points.
    let lines: Vec<Vec<(f64, f64)>> = vec![
        rows.iter()
            .map(|r| (r.sh_over_s, r.forward_closed))
            .collect(),
        rows.iter().map(|r| (r.sh_over_s, r.aft_closed)).collect(),
    ];
    let marks = rows
        .iter()
        .flat_map(|r| {
            [r.forward_grid, r.aft_grid]
                .into_iter()
                .flatten()
                .map(move |y| (r.sh_over_s, y))
        })
        .chain([design]);
    // The shaded band counts too: better no legend on it where there is room elsewhere.
    let band_samples = rows
        .iter()
        .filter(|r| r.aft_closed > r.forward_closed)
        .flat_map(|r| {
            (0..=20).map(move |k| {
                let t = k as f64 / 20.0;
                (
                    r.sh_over_s,
                    r.forward_closed + (r.aft_closed - r.forward_closed) * t,
                )
            })
        });
    let marks = marks.chain(band_samples);
    let pa = chart.plotting_area().strip_coord_spec();
    let frac = legend_frac(
        &pa,
        &[
            "admissible CG range",
            "controllability limit (3.25), closed form",
            "stability limit with σmin (3.24), closed form",
            "forward limit from the grid",
            "aft limit from the grid",
            "design point (the aircraft file)",
        ],
        15,
    );
    let (corner, _) = emptiest_corner(
        samples(&lines).into_iter().chain(marks),
        (x0, x1 * 1.02, y0, y1),
        frac,
    );
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(corner)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}

/// A class of map points: legend label, colour and membership test.
type PointGroup = (&'static str, RGBColor, fn(&MapPoint) -> bool);

/// One case of the stability map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapPoint {
    pub minus_croll_beta: f64,
    pub cn_beta: f64,
    pub spiral_stable: bool,
    pub dutch_roll_stable: bool,
}

/// The spiral and Dutch-roll boundary points of the stability map (−Clβ, Cnβ).
pub type Boundaries<'a> = (&'a [(f64, f64)], &'a [(f64, f64)]);

/// A labelled point: a shipped aircraft on the stability map.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedPoint {
    pub label: String,
    pub point: (f64, f64),
}

/// The stability map (lecture Fig. 4.13): every case at (−Clβ, Cnβ), coloured by spiral and
/// Dutch-roll stability, with the boundaries found by root finding (`boundaries`: spiral,
/// Dutch roll), the study's design point and the shipped aircraft at their own flight
/// conditions as labelled points.
pub fn stability_map(
    path: &Path,
    format: Format,
    title: &str,
    points: &[MapPoint],
    boundaries: Boundaries,
    design: (f64, f64),
    shipped: &[NamedPoint],
) -> PlotResult {
    let (spiral, dutch) = boundaries;
    on_backend!(
        path,
        format,
        map_on(title, points, spiral, dutch, design, shipped)
    )
}

fn map_on<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    points: &[MapPoint],
    spiral: &[(f64, f64)],
    dutch: &[(f64, f64)],
    design: (f64, f64),
    shipped: &[NamedPoint],
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let all = || {
        points
            .iter()
            .map(|p| (p.minus_croll_beta, p.cn_beta))
            .chain(spiral.iter().copied())
            .chain(dutch.iter().copied())
            .chain([design])
            .chain(shipped.iter().map(|s| s.point))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    };
    let (x0, x1) = all().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (x, _)| {
        (a.min(x), b.max(x))
    });
    let (y0, y1) = all().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, y)| {
        (a.min(y), b.max(y))
    });
    let (dx, dy) = ((x1 - x0).max(1e-3) * 0.05, (y1 - y0).max(1e-3) * 0.05);
    let view = (x0 - dx, x1 + dx, y0 - dy, y1 + dy);
    let groups: [PointGroup; 4] = [
        ("spiral and Dutch roll stable", GREEN, |p| {
            p.spiral_stable && p.dutch_roll_stable
        }),
        ("spiral unstable", RGBColor(230, 140, 0), |p| {
            !p.spiral_stable && p.dutch_roll_stable
        }),
        ("Dutch roll unstable", RGBColor(160, 0, 160), |p| {
            p.spiral_stable && !p.dutch_roll_stable
        }),
        ("both unstable", RED, |p| {
            !p.spiral_stable && !p.dutch_roll_stable
        }),
    ];
    // Legend entries; boundary entries only when the summary found boundaries (they need a
    // bisection axis).
    let mut entries: Vec<(Mark, String)> = groups
        .iter()
        .filter(|g| points.iter().any(g.2))
        .map(|g| (Mark::Dot(g.1), g.0.to_string()))
        .collect();
    if !spiral.is_empty() {
        entries.push((
            Mark::Cross(BLACK),
            "spiral boundary (4.58), root-found".into(),
        ));
    }
    if !dutch.is_empty() {
        entries.push((
            Mark::Triangle(BLUE),
            "Dutch-roll boundary, root-found".into(),
        ));
    }
    entries.push((Mark::Cross(RED), "the aircraft file".into()));
    if !shipped.is_empty() {
        entries.push((
            Mark::Diamond(BLACK),
            "shipped aircraft at their own flight condition".into(),
        ));
    }
    // The legend goes inside where it hides no point, else below the plot.
    let plot_px = (SIZE.0 as f64 - 135.0, SIZE.1 as f64 - 145.0);
    let legend_px = legend_size(&root, &entries, 1, 15)?;
    let frac = (
        (legend_px.0 as f64 + 12.0) / plot_px.0,
        (legend_px.1 as f64 + 12.0) / plot_px.1,
    );
    let (corner, hidden) = emptiest_corner(all(), view, frac);
    let (top, strip) = if hidden == 0 {
        (root.clone(), None)
    } else {
        let h = legend_height(&entries, 2, 15);
        let (a, b) = root.split_vertically(SIZE.1 - h - 4);
        (a, Some(b))
    };
    let mut chart = ChartBuilder::on(&top)
        .caption(title, ("sans-serif", 24))
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(75)
        .build_cartesian_2d(view.0..view.1, view.2..view.3)
        .map_err(err)?;
    draw_axes(
        &mut chart,
        "dihedral effect −Clβ [1/rad] (half-span reference)",
        "directional stability Cnβ [1/rad] (half-span reference)",
    )?;
    for (_, color, f) in groups {
        chart
            .draw_series(
                points.iter().filter(|p| f(p)).map(|p| {
                    Circle::new((p.minus_croll_beta, p.cn_beta), 3, color.mix(0.6).filled())
                }),
            )
            .map_err(err)?;
    }
    // A study over more axes than the two of a line gives a cloud of boundary points rather
    // than two curves (design_space: 1.58 million); drawn at full size they would hide every
    // case, so many points are drawn small.
    let (cross, cross_width, triangle) = if spiral.len() + dutch.len() > 2_000 {
        (2, 1, 2)
    } else {
        (5, 2, 6)
    };
    chart
        .draw_series(
            spiral
                .iter()
                .map(|&(x, y)| Cross::new((x, y), cross, BLACK.stroke_width(cross_width))),
        )
        .map_err(err)?;
    chart
        .draw_series(
            dutch
                .iter()
                .map(|&(x, y)| TriangleMarker::new((x, y), triangle, BLUE.filled())),
        )
        .map_err(err)?;
    chart
        .draw_series(std::iter::once(Cross::new(design, 12, RED.stroke_width(4))))
        .map_err(err)?;
    let style = BLACK.filled();
    chart
        .draw_series(
            shipped
                .iter()
                .map(|s| EmptyElement::at(s.point) + diamond(7, style)),
        )
        .map_err(err)?;
    let pa = chart.plotting_area().strip_coord_spec();
    let inside_box = legend_box(&pa, &corner, frac);
    let mut placed = Vec::new();
    if strip.is_none() {
        placed.push(inside_box);
    }
    for s in shipped {
        let at = chart.backend_coord(&s.point);
        place_label(&pa, &mut placed, at, &s.label, 15, BLACK)?;
    }
    match strip {
        Some(strip) => legend(&strip.margin(0, 0, 70, 0), &entries, 2, 15)?,
        None => {
            let b = pa.get_base_pixel();
            let [l, t, ..] = inside_box;
            let (l, t) = (l - b.0 + 6, t - b.1 + 6);
            let (w, h) = (legend_px.0 as i32, legend_px.1 as i32);
            pa.draw(&Rectangle::new(
                [(l, t), (l + w, t + h)],
                WHITE.mix(0.9).filled(),
            ))
            .map_err(err)?;
            pa.draw(&Rectangle::new([(l, t), (l + w, t + h)], BLACK))
                .map_err(err)?;
            legend(&pa.shrink((l, t), (w as u32, h as u32)), &entries, 1, 15)?;
        }
    }
    root.present().map_err(err)
}

/// Path of a picture of summary `name` in `out/summaries/`.
pub fn picture_path(out: &Path, name: &str, format: Format) -> PathBuf {
    out.join("summaries")
        .join(format!("{name}.{}", format.ext()))
}

// ---------------------------------------------------------------------------------------------
// Shared drawing helpers.

type Area<DB> = DrawingArea<DB, plotters::coord::Shift>;

/// A number for a label: four significant digits at most, no trailing zeros, a true minus.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    let decimals = (3 - mag).clamp(0, 6) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s.replace('-', "−")
    }
}

/// A filled or hollow diamond of half-size `r` pixels around its anchor.
fn diamond(r: i32, style: ShapeStyle) -> Polygon<(i32, i32)> {
    Polygon::new(vec![(0, -r), (r, 0), (0, r), (-r, 0)], style)
}

/// Marker shapes of the hollow (approximation) markers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Circle,
    Triangle,
    Square,
}

/// Draws a hollow marker of `shape` at `c` on any drawing area.
fn hollow<DB: DrawingBackend, CT: CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    c: CT::From,
    shape: Shape,
    r: i32,
    color: RGBColor,
) -> PlotResult
where
    DB::ErrorType: 'static,
    CT::From: Clone + 'static,
{
    let style = color.stroke_width(2);
    match shape {
        Shape::Circle => area
            .draw(&(EmptyElement::at(c) + Circle::new((0, 0), r, style)))
            .map_err(err),
        Shape::Square => area
            .draw(&(EmptyElement::at(c) + Rectangle::new([(-r, -r), (r, r)], style)))
            .map_err(err),
        Shape::Triangle => area
            .draw(
                &(EmptyElement::at(c)
                    + PathElement::new(
                        vec![(0, -r - 1), (r + 1, r), (-r - 1, r), (0, -r - 1)],
                        style,
                    )),
            )
            .map_err(err),
    }
}

/// A legend entry's symbol.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mark {
    Swatch(RGBColor),
    Line(RGBColor),
    Dot(RGBColor),
    Hollow(RGBColor, Shape),
    Cross(RGBColor),
    Diamond(RGBColor),
    Triangle(RGBColor),
    None,
}

/// Draws legend entries on `area` (pixel coordinates) in `columns` columns; a label with
/// line breaks takes several rows.
fn legend<DB: DrawingBackend>(
    area: &Area<DB>,
    entries: &[(Mark, String)],
    columns: usize,
    font: u32,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    let col_w = (w as i32 - 10) / columns.max(1) as i32;
    let row_h = font as i32 + 9;
    let style =
        TextStyle::from(("sans-serif", font).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let per_col = entries.len().div_ceil(columns.max(1));
    for (c, chunk) in entries.chunks(per_col.max(1)).enumerate() {
        let x = 10 + c as i32 * col_w;
        let mut y = 4 + row_h / 2;
        for (mark, label) in chunk {
            let m = (x + 12, y);
            match *mark {
                Mark::Swatch(col) => area
                    .draw(&Rectangle::new([(x, y - 7), (x + 24, y + 7)], col.filled()))
                    .and_then(|_| {
                        area.draw(&Rectangle::new(
                            [(x, y - 7), (x + 24, y + 7)],
                            BLACK.mix(0.5),
                        ))
                    })
                    .map_err(err)?,
                Mark::Line(col) => area
                    .draw(&PathElement::new(
                        vec![(x, y), (x + 24, y)],
                        col.stroke_width(3),
                    ))
                    .map_err(err)?,
                Mark::Dot(col) => area.draw(&Circle::new(m, 5, col.filled())).map_err(err)?,
                Mark::Hollow(col, shape) => hollow(area, m, shape, 5, col)?,
                Mark::Cross(col) => area
                    .draw(&Cross::new(m, 6, col.stroke_width(3)))
                    .map_err(err)?,
                Mark::Diamond(col) => area
                    .draw(&(EmptyElement::at(m) + diamond(6, col.filled())))
                    .map_err(err)?,
                Mark::Triangle(col) => area
                    .draw(&TriangleMarker::new(m, 6, col.filled()))
                    .map_err(err)?,
                Mark::None => {}
            }
            for (i, line) in label.lines().enumerate() {
                if i > 0 {
                    y += row_h - 4;
                }
                area.draw(&Text::new(line.to_string(), (x + 32, y), style.clone()))
                    .map_err(err)?;
            }
            y += row_h;
        }
    }
    Ok(())
}

/// Writes the lines of `text` from `at` down; returns the y below the last line.
fn text_lines<DB: DrawingBackend>(
    area: &Area<DB>,
    text: &str,
    at: (i32, i32),
    font: u32,
) -> Result<i32, String>
where
    DB::ErrorType: 'static,
{
    let mut y = at.1;
    for line in text.lines() {
        area.draw(&Text::new(
            line.to_string(),
            (at.0, y),
            ("sans-serif", font).into_font(),
        ))
        .map_err(err)?;
        y += font as i32 + 5;
    }
    Ok(y)
}

/// Width and height in pixels of a legend of `entries` in `columns` columns.
fn legend_size<DB: DrawingBackend>(
    area: &Area<DB>,
    entries: &[(Mark, String)],
    columns: usize,
    font: u32,
) -> Result<(u32, u32), String>
where
    DB::ErrorType: 'static,
{
    let style = TextStyle::from(("sans-serif", font).into_font());
    let mut w = 0;
    for (_, l) in entries {
        for line in l.lines() {
            w = w.max(area.estimate_text_size(line, &style).map_err(err)?.0);
        }
    }
    Ok((
        (w + 52) * columns as u32,
        legend_height(entries, columns, font),
    ))
}

/// Height in pixels a legend of `entries` in `columns` columns needs.
fn legend_height(entries: &[(Mark, String)], columns: usize, font: u32) -> u32 {
    let row_h = font + 9;
    let per_col = entries.len().div_ceil(columns.max(1)).max(1);
    entries
        .chunks(per_col)
        .map(|ch| {
            ch.iter()
                .map(|(_, l)| row_h + (l.lines().count().max(1) as u32 - 1) * (row_h - 4))
                .sum::<u32>()
        })
        .max()
        .unwrap_or(0)
        + 10
}

/// Writes `text` near the backend pixel `at` on the plotting area `pa` (coordinates stripped),
/// at the first of several positions around it that stays inside the area and clear of the
/// labels already `placed` (absolute pixel boxes); skips the label when none is free.
/// Returns whether it was written.
fn place_label<DB: DrawingBackend>(
    pa: &Area<DB>,
    placed: &mut Vec<[i32; 4]>,
    at: (i32, i32),
    text: &str,
    font: u32,
    color: RGBColor,
) -> Result<bool, String>
where
    DB::ErrorType: 'static,
{
    let style = TextStyle::from(("sans-serif", font).into_font()).color(&color);
    let (w, h) = pa.estimate_text_size(text, &style).map_err(err)?;
    let (w, h) = (w as i32 + 4, h as i32 + 2);
    let base = pa.get_base_pixel();
    let (aw, ah) = pa.dim_in_pixel();
    let (ax, ay) = at;
    let offsets = [
        (9, -h - 3),
        (9, 3),
        (-w - 9, -h - 3),
        (-w - 9, 3),
        (-w / 2, -h - 9),
        (-w / 2, 9),
        (12, -h / 2),
        (-w - 12, -h / 2),
    ];
    for (dx, dy) in offsets {
        let b = [ax + dx, ay + dy, ax + dx + w, ay + dy + h];
        let inside = b[0] >= base.0 + 2
            && b[1] >= base.1 + 2
            && b[2] <= base.0 + aw as i32 - 2
            && b[3] <= base.1 + ah as i32 - 2;
        let free = placed
            .iter()
            .all(|p| b[2] + 2 < p[0] || p[2] + 2 < b[0] || b[3] + 1 < p[1] || p[3] + 1 < b[1]);
        if inside && free {
            let (x, y) = (b[0] - base.0, b[1] - base.1);
            pa.draw(&Rectangle::new(
                [(x, y), (x + w, y + h)],
                WHITE.mix(0.75).filled(),
            ))
            .map_err(err)?;
            pa.draw(&Text::new(text.to_string(), (x + 2, y + 1), style))
                .map_err(err)?;
            placed.push(b);
            return Ok(true);
        }
    }
    Ok(false)
}

/// Points along polylines (ten per segment), for [`emptiest_corner`].
fn samples(lines: &[Vec<(f64, f64)>]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for l in lines {
        for w in l.windows(2) {
            for k in 0..40 {
                let t = k as f64 / 40.0;
                out.push((
                    w[0].0 + (w[1].0 - w[0].0) * t,
                    w[0].1 + (w[1].1 - w[0].1) * t,
                ));
            }
        }
        out.extend(l.last().copied());
    }
    out
}

/// Size of a plotters series legend with `labels` as a fraction of the plotting area `pa`
/// (with a little room around it).
fn legend_frac<DB: DrawingBackend>(pa: &Area<DB>, labels: &[&str], font: u32) -> (f64, f64)
where
    DB::ErrorType: 'static,
{
    let style = TextStyle::from(("sans-serif", font).into_font());
    let w = labels
        .iter()
        .filter_map(|l| pa.estimate_text_size(l, &style).ok())
        .map(|s| s.0)
        .max()
        .unwrap_or(100) as f64
        + 60.0;
    let h = labels.len() as f64 * (font as f64 + 5.0) + 30.0;
    let (aw, ah) = pa.dim_in_pixel();
    ((w / aw as f64).min(1.0), (h / ah as f64).min(1.0))
}

/// Where in the plot a legend of relative size `frac` covers the fewest of `points` (corners
/// first, then the middles of the sides); `view` is (x0, x1, y0, y1).
fn emptiest_corner(
    points: impl Iterator<Item = (f64, f64)>,
    view: (f64, f64, f64, f64),
    frac: (f64, f64),
) -> (SeriesLabelPosition, usize) {
    use SeriesLabelPosition as P;
    let (x0, x1, y0, y1) = view;
    let (fw, fh) = frac;
    let (l, r, c) = ((0.0, fw), (1.0 - fw, 1.0), (0.5 - fw / 2.0, 0.5 + fw / 2.0));
    let (t, b, m) = ((1.0 - fh, 1.0), (0.0, fh), (0.5 - fh / 2.0, 0.5 + fh / 2.0));
    let boxes = [
        (P::UpperLeft, l, t),
        (P::UpperRight, r, t),
        (P::LowerLeft, l, b),
        (P::LowerRight, r, b),
        (P::MiddleLeft, l, m),
        (P::MiddleRight, r, m),
        (P::UpperMiddle, c, t),
        (P::LowerMiddle, c, b),
    ];
    let mut counts = [0usize; 8];
    for (x, y) in points {
        let (u, v) = ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
        for (i, (_, bu, bv)) in boxes.iter().enumerate() {
            if u >= bu.0 && u <= bu.1 && v >= bv.0 && v <= bv.1 {
                counts[i] += 1;
            }
        }
    }
    let best = (0..8).min_by_key(|&i| counts[i]).unwrap_or(0);
    (boxes[best].0.clone(), counts[best])
}

/// The pixel box of a legend of `size` at `pos` in the plotting area `pa`.
fn legend_box<DB: DrawingBackend>(
    pa: &Area<DB>,
    pos: &SeriesLabelPosition,
    size: (f64, f64),
) -> [i32; 4] {
    use SeriesLabelPosition as P;
    let base = pa.get_base_pixel();
    let (aw, ah) = pa.dim_in_pixel();
    let (w, h) = ((size.0 * aw as f64) as i32, (size.1 * ah as f64) as i32);
    let (aw, ah) = (aw as i32, ah as i32);
    let x = match pos {
        P::UpperLeft | P::MiddleLeft | P::LowerLeft => 0,
        P::UpperRight | P::MiddleRight | P::LowerRight => aw - w,
        _ => (aw - w) / 2,
    };
    let y = match pos {
        P::UpperLeft | P::UpperMiddle | P::UpperRight => 0,
        P::LowerLeft | P::LowerMiddle | P::LowerRight => ah - h,
        _ => (ah - h) / 2,
    };
    [base.0 + x, base.1 + y, base.0 + x + w, base.1 + y + h]
}

/// Distinct colours of curve families and pole tracks.
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(230, 110, 0),
    RGBColor(44, 160, 44),
    RGBColor(200, 30, 40),
    RGBColor(130, 80, 190),
    RGBColor(140, 86, 75),
];

/// Sorted distinct values (relative tolerance 1e-9).
fn distinct(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = v.filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0));
    v
}

/// Cell edges of sorted distinct values: midpoints between them, half a step beyond the ends.
fn edges(v: &[f64]) -> Vec<f64> {
    match v.len() {
        0 => vec![],
        1 => {
            let h = (v[0].abs() * 0.05).max(0.5);
            vec![v[0] - h, v[0] + h]
        }
        n => {
            let mut e = vec![v[0] - (v[1] - v[0]) / 2.0];
            e.extend(v.windows(2).map(|w| (w[0] + w[1]) / 2.0));
            e.push(v[n - 1] + (v[n - 1] - v[n - 2]) / 2.0);
            e
        }
    }
}

/// Index of the value nearest to `x` in sorted `v`.
fn nearest(v: &[f64], x: f64) -> usize {
    let i = v.partition_point(|&a| a < x);
    if i == 0 {
        0
    } else if i >= v.len() || (x - v[i - 1]).abs() <= (v[i] - x).abs() {
        i.min(v.len()) - 1
    } else {
        i
    }
}

// ---------------------------------------------------------------------------------------------
// Handling-quality envelope.

/// Modes of the envelope's per-mode levels, in the order of [`EnvelopeCell::modes`].
pub const ENVELOPE_MODES: [&str; 5] = ["short period", "phugoid", "Dutch roll", "roll", "spiral"];

/// One cell of the handling-quality envelope: its axis values and the worst levels there
/// (`None`: no case of the cell was rated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvelopeCell {
    pub x: f64,
    pub y: f64,
    pub overall: Option<u8>,
    pub modes: [Option<u8>; 5],
}

/// Fill colour of a level: 1 green, 2 yellow, 3 orange, worse red, not rated grey.
pub fn level_rgb(level: Option<u8>) -> (u8, u8, u8) {
    match level {
        Some(1) => (90, 180, 90),
        Some(2) => (240, 215, 60),
        Some(3) => (245, 140, 35),
        Some(_) => (210, 45, 40),
        None => (190, 190, 190),
    }
}

fn level_color(level: Option<u8>) -> RGBColor {
    let (r, g, b) = level_rgb(level);
    RGBColor(r, g, b)
}

/// Legend entries of the levels (MIL-F-8785C).
fn level_entries() -> Vec<(Mark, String)> {
    vec![
        (
            Mark::Swatch(level_color(Some(1))),
            "Level 1: clearly adequate".into(),
        ),
        (
            Mark::Swatch(level_color(Some(2))),
            "Level 2: adequate,\nworkload increased".into(),
        ),
        (
            Mark::Swatch(level_color(Some(3))),
            "Level 3: controllable".into(),
        ),
        (
            Mark::Swatch(level_color(Some(4))),
            "worse than Level 3".into(),
        ),
        (
            Mark::Swatch(level_color(None)),
            "not rated (ambiguous mode)".into(),
        ),
    ]
}

/// What the envelope pictures show.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope<'a> {
    /// Axis descriptions with quantity and unit.
    pub x_desc: &'a str,
    pub y_desc: &'a str,
    pub cells: &'a [EnvelopeCell],
    /// The aircraft file's condition in axis values, with its legend text.
    pub design: Option<((f64, f64), String)>,
    /// A line below the title (category, class, worst over which axes).
    pub note: &'a str,
}

/// The handling-quality envelope: the overall level of every cell (the worst of all modes) as
/// a coloured grid, level boundaries as lines, the aircraft's condition marked.
pub fn hq_envelope(path: &Path, format: Format, title: &str, e: &Envelope) -> PlotResult {
    on_backend!(path, format, envelope_on(title, e))
}

/// The levels of every mode as small maps beside each other.
pub fn hq_envelope_modes(path: &Path, format: Format, title: &str, e: &Envelope) -> PlotResult {
    on_backend!(path, format, envelope_modes_on(title, e))
}

fn envelope_on<DB: DrawingBackend>(root: Area<DB>, title: &str, e: &Envelope) -> PlotResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .margin(8, 0, 0, 0)
        .titled(title, ("sans-serif", 22))
        .map_err(err)?;
    let (body, side) = root.split_horizontally(SIZE.0 - 290);
    let top = text_lines(&side, e.note, (10, 8), 14)?;
    let mut entries = vec![(
        Mark::None,
        "overall level (worst mode),\nMIL-F-8785C".to_string(),
    )];
    entries.extend(level_entries());
    entries.push((Mark::Line(BLACK), "level boundary".into()));
    if let Some((_, label)) = &e.design {
        entries.push((Mark::Cross(BLACK), label.clone()));
    }
    legend(&side.margin(top + 16, 0, 0, 0), &entries, 1, 15)?;
    level_map(&body, "", e, |c| c.overall, (18, 15), (60, 80))
}

fn envelope_modes_on<DB: DrawingBackend>(root: Area<DB>, title: &str, e: &Envelope) -> PlotResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .margin(8, 0, 0, 0)
        .titled(title, ("sans-serif", 20))
        .map_err(err)?;
    let panels = root.split_evenly((2, 3));
    for (m, name) in ENVELOPE_MODES.iter().enumerate() {
        level_map(&panels[m], name, e, |c| c.modes[m], (13, 12), (42, 62))?;
    }
    let side = &panels[5];
    let top = text_lines(side, e.note, (10, 12), 13)?;
    let mut entries = level_entries();
    entries.push((Mark::Line(BLACK), "level boundary".into()));
    if let Some((_, label)) = &e.design {
        entries.push((Mark::Cross(BLACK), label.clone()));
    }
    legend(&side.margin(top + 10, 0, 0, 0), &entries, 1, 14)
}

/// One coloured level map on `area`; `fonts` are (axis description, tick labels), `labels`
/// the x and y label area sizes.
fn level_map<DB: DrawingBackend>(
    area: &Area<DB>,
    caption: &str,
    e: &Envelope,
    level: impl Fn(&EnvelopeCell) -> Option<u8>,
    fonts: (u32, u32),
    labels: (u32, u32),
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (xv, yv) = (
        distinct(e.cells.iter().map(|c| c.x)),
        distinct(e.cells.iter().map(|c| c.y)),
    );
    let (xe, ye) = (edges(&xv), edges(&yv));
    if xe.is_empty() || ye.is_empty() {
        return Ok(());
    }
    let mut b = ChartBuilder::on(area);
    if !caption.is_empty() {
        b.caption(caption, ("sans-serif", fonts.0 + 3));
    }
    let mut chart = b
        .margin(12)
        .x_label_area_size(labels.0)
        .y_label_area_size(labels.1)
        .build_cartesian_2d(xe[0]..xe[xe.len() - 1], ye[0]..ye[ye.len() - 1])
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(e.x_desc)
        .y_desc(e.y_desc)
        .axis_desc_style(("sans-serif", fonts.0))
        .label_style(("sans-serif", fonts.1))
        .x_labels(if fonts.1 < 15 { 5 } else { 10 })
        .x_label_formatter(&|v| num(*v))
        .y_label_formatter(&|v| num(*v))
        .draw()
        .map_err(err)?;
    // The grid of levels (missing cells stay white).
    let mut grid: Vec<Vec<Option<Option<u8>>>> = vec![vec![None; yv.len()]; xv.len()];
    for c in e.cells {
        if c.x.is_finite() && c.y.is_finite() {
            grid[nearest(&xv, c.x)][nearest(&yv, c.y)] = Some(level(c));
        }
    }
    let cell = |i: usize, j: usize| [(xe[i], ye[j]), (xe[i + 1], ye[j + 1])];
    chart
        .draw_series(grid.iter().enumerate().flat_map(|(i, col)| {
            col.iter().enumerate().filter_map(move |(j, l)| {
                l.map(|l| Rectangle::new(cell(i, j), level_color(l).filled()))
            })
        }))
        .map_err(err)?;
    // Level numbers in the cells when they are large enough to hold them.
    let (p0, p1) = (
        chart.backend_coord(&(xe[0], ye[0])),
        chart.backend_coord(&(xe[1], ye[1])),
    );
    if (p1.0 - p0.0).abs() >= 24 && (p1.1 - p0.1).abs() >= 18 {
        let style = TextStyle::from(("sans-serif", fonts.1).into_font())
            .pos(Pos::new(HPos::Center, VPos::Center));
        for (i, col) in grid.iter().enumerate() {
            for (j, l) in col.iter().enumerate() {
                if let Some(l) = l {
                    let t = l.map_or("–".to_string(), |l| l.to_string());
                    chart
                        .draw_series(std::iter::once(Text::new(t, (xv[i], yv[j]), style.clone())))
                        .map_err(err)?;
                }
            }
        }
    }
    // Level boundaries: cell edges between different levels.
    let mut segs = Vec::new();
    for i in 0..xv.len() {
        for j in 0..yv.len() {
            let Some(l) = grid[i][j] else { continue };
            if i + 1 < xv.len() && grid[i + 1][j].is_some_and(|m| m != l) {
                segs.push([(xe[i + 1], ye[j]), (xe[i + 1], ye[j + 1])]);
            }
            if j + 1 < yv.len() && grid[i][j + 1].is_some_and(|m| m != l) {
                segs.push([(xe[i], ye[j + 1]), (xe[i + 1], ye[j + 1])]);
            }
        }
    }
    chart
        .draw_series(
            segs.into_iter()
                .map(|s| PathElement::new(s.to_vec(), BLACK.stroke_width(2))),
        )
        .map_err(err)?;
    if let Some((d, _)) = &e.design {
        chart
            .draw_series([
                Cross::new(*d, 11, WHITE.stroke_width(7)),
                Cross::new(*d, 10, BLACK.stroke_width(3)),
            ])
            .map_err(err)?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Pole migration.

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

// ---------------------------------------------------------------------------------------------
// Families of curves (trim and force curves).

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

/// The axes of a full-size picture: quantity and unit on both, readable fonts, numbers by
/// [`num`].
fn draw_axes<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    x_desc: &str,
    y_desc: &str,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 15))
        .x_label_formatter(&|v| num(*v))
        .y_label_formatter(&|v| num(*v))
        .draw()
        .map_err(err)
}
