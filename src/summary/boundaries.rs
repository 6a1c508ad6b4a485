//! Stability boundaries of the stability map (lecture Fig. 4.13), computed, not eyeballed:
//! along every grid line of a lateral design axis (dihedral, vertical-tail size), where the
//! spiral criterion of Eq. (4.58) or the real part of the Dutch-roll pole changes sign between
//! two grid points, the crossing is refined on the model itself (Brent) and reported as a point
//! (−Clβ, Cnβ) of the boundary, with the other axes' values.

use super::roots::brent_bracketed;
use crate::aircraft::Aircraft;
use crate::aircraft::setter::AxisValue;
use crate::analysis::{Condition, LateralPoint, Planform, lateral_on};
use crate::study::Study;

/// Which boundary a point lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// Clβ Cnr − Cnβ Clr = 0 (Eq. 4.58).
    Spiral,
    /// Real part of the Dutch-roll pole = 0.
    DutchRoll,
}

impl Boundary {
    pub fn as_str(self) -> &'static str {
        match self {
            Boundary::Spiral => "spiral",
            Boundary::DutchRoll => "dutch_roll",
        }
    }
    fn value(self, p: &LateralPoint) -> f64 {
        match self {
            Boundary::Spiral => p.spiral_criterion,
            // The real part −D·ω0 of the pair, as the results table gives it.
            Boundary::DutchRoll => {
                let Some(m) = p.dutch_roll() else {
                    return f64::NAN;
                };
                match (m.damping, m.omega0) {
                    (Some(d), Some(w)) => -d * w,
                    _ => f64::NAN,
                }
            }
        }
    }
}

/// One point of a boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryPoint {
    pub boundary: Boundary,
    /// The axis along which the crossing was found is `line`; its value there.
    pub at: f64,
    pub minus_croll_beta: f64,
    pub cn_beta: f64,
    /// The grid case at the lower end of the bracket: the other axes' values are its values.
    pub case: u64,
    /// Index of the line's axis.
    pub line: usize,
}

impl BoundaryPoint {
    /// Value of axis `axis` at the boundary point (the line's own axis at the root).
    pub fn axis_value<'s>(&self, study: &'s Study, axis: usize, idx: &mut [usize]) -> AxisRef<'s> {
        if axis == self.line {
            return AxisRef::Number(self.at);
        }
        study.indices(self.case, idx);
        match &study.axes[axis].values[idx[axis]] {
            AxisValue::Number(x) => AxisRef::Number(*x),
            AxisValue::Word(w) => AxisRef::Word(w),
        }
    }
}

/// An axis value without copying words.
pub enum AxisRef<'s> {
    Number(f64),
    Word(&'s str),
}

/// Axes along which boundaries are searched: the lateral design axes of the study.
pub fn line_axes(study: &Study) -> Vec<usize> {
    study
        .axes
        .iter()
        .enumerate()
        .filter(|(_, a)| a.path == "wing.dihedral_deg" || a.path.starts_with("vertical_tail."))
        .filter(|(_, a)| {
            matches!(a.values.first(), Some(AxisValue::Number(_))) && a.values.len() > 1
        })
        .map(|(i, _)| i)
        .collect()
}

/// Evaluates the lateral results of the aircraft at the axis values of `idx`, with axis `line`
/// set to `x`, on the working copy `work` (every axis is set, so a copy serves any number of
/// evaluations; `planform` is its geometry-only part, taken again only when `x` changes it).
/// [`crate::analysis::lateral_at`] computes them with the functions of the full analysis that
/// wrote the results table, so the grid ends of a bracket and the model agree exactly.
fn evaluate_at(
    study: &Study,
    work: &mut Aircraft,
    planform: &mut Planform,
    idx: &[usize],
    line: usize,
    x: f64,
) -> Option<LateralPoint> {
    study
        .apply_case(work, idx, Some((line, &AxisValue::Number(x))))
        .ok()?;
    planform.update(work);
    lateral_on(
        work,
        planform,
        Condition {
            speed: work.flight.speed,
            altitude: work.flight.altitude,
        },
    )
    .ok()
}

/// Model evaluations allowed per crossing (smooth crossings need 2–5).
const MAX_EVALS: usize = 8;

/// From this evaluation on, a crossing is taken for a jump when the last two evaluations did
/// not halve the smallest residual. On design_space this rejects the 375,000 jumps after 3–5
/// evaluations instead of 8 (30 % fewer evaluations in all) and drops 28 of 568,000
/// Dutch-roll points, each at a grid node where the criterion is near zero at the node itself.
const STALL_EVALS: usize = 3;

/// All boundary points of the study's grid. `values[b][case_id]` holds the criterion of
/// boundary `b` (spiral, Dutch roll) for every case, NaN where unknown (from the results table).
/// The crossings between two grid points are refined by Brent's method on the model, from the
/// grid values at the ends, to 10⁻⁴ of the grid step or a residual of 10⁻⁶ of the end values;
/// blocks of cases run in parallel and the points come out in case order. A sign change where
/// the criterion jumps (a mode changes its identity between the grid points) is no boundary and
/// gives no point: it is recognised by a residual that stops falling ([`STALL_EVALS`]) or
/// does not converge within [`MAX_EVALS`] evaluations.
pub fn boundary_points(
    study: &Study,
    base: &Aircraft,
    spiral: &[f64],
    dutch_roll: &[f64],
) -> Vec<BoundaryPoint> {
    use rayon::prelude::*;
    const BLOCK: u64 = 16_384;
    let n = study.case_count();
    let mut out = Vec::new();
    for line in line_axes(study) {
        let len = study.axes[line].values.len();
        // Stride of the line's dimension in case_id (last dimension fastest).
        let dim = study
            .dims
            .iter()
            .position(|d| d.contains(&line))
            .unwrap_or(0);
        if study.dims[dim].len() > 1 {
            continue; // a zipped axis does not span a line of its own
        }
        let stride: u64 = study.dims[dim + 1..]
            .iter()
            .map(|d| study.axes[d[0]].values.len() as u64)
            .product();
        let blocks: Vec<Vec<BoundaryPoint>> = (0..n.div_ceil(BLOCK))
            .into_par_iter()
            .map(|b| {
                let mut work = base.clone();
                let mut planform = Planform::of(&work);
                let mut idx = vec![0usize; study.axes.len()];
                let mut points = Vec::new();
                for case in b * BLOCK..((b + 1) * BLOCK).min(n) {
                    // The line's index of this case (mixed radix, last axis fastest); the
                    // other indices only where a bracket is found.
                    if (case / stride) as usize % len + 1 >= len {
                        continue;
                    }
                    let next = case + stride;
                    let mut indexed = false;
                    for (boundary, values) in [
                        (Boundary::Spiral, spiral),
                        (Boundary::DutchRoll, dutch_roll),
                    ] {
                        let (f0, f1) = (values[case as usize], values[next as usize]);
                        if !(f0.is_finite() && f1.is_finite()) || f0 * f1 > 0.0 || f0 == f1 {
                            continue;
                        }
                        if !indexed {
                            study.indices(case, &mut idx);
                            indexed = true;
                        }
                        let (AxisValue::Number(x0), AxisValue::Number(x1)) = (
                            &study.axes[line].values[idx[line]],
                            &study.axes[line].values[idx[line] + 1],
                        ) else {
                            continue;
                        };
                        // The evaluations are kept: Brent's answer is a point it evaluated
                        // (or a bracket end), so the map point costs nothing more.
                        let mut seen: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(16);
                        // Smallest |f| after each evaluation: near a root every step of
                        // Brent's method shrinks it many times over; across a jump it stalls
                        // from the first step on.
                        let mut best = [f64::INFINITY; MAX_EVALS + 1];
                        let f = |x: f64| match evaluate_at(
                            study,
                            &mut work,
                            &mut planform,
                            &idx,
                            line,
                            x,
                        ) {
                            Some(a) => {
                                let v = boundary.value(&a);
                                seen.push((x, v, -a.derivatives.croll_beta, a.derivatives.cn_beta));
                                let k = seen.len().min(MAX_EVALS);
                                best[k] = best[k - 1].min(v.abs());
                                if k >= STALL_EVALS && best[k] > 0.5 * best[k - 2] {
                                    return f64::NAN; // a jump: Brent gives up on a NaN
                                }
                                v
                            }
                            None => f64::NAN,
                        };
                        let tol = 1e-4 * (x1 - x0).abs().max(1e-12);
                        // A criterion that jumps (a mode changes identity between the grid
                        // points) has no root there: such brackets run out of evaluations.
                        let ftol = 1e-6 * f0.abs().max(f1.abs());
                        let Some(root) =
                            brent_bracketed(f, (*x0, f0), (*x1, f1), tol, ftol, MAX_EVALS)
                        else {
                            continue;
                        };
                        // Where the bracket closed but the residual stayed large, the
                        // criterion jumps: no boundary.
                        let at_root = match seen.iter().find(|p| p.0 == root) {
                            Some(&(_, v, _, _)) if v.abs() > 1e-3 * f0.abs().max(f1.abs()) => None,
                            Some(&(_, _, mcb, cnb)) => Some((mcb, cnb)),
                            None => evaluate_at(study, &mut work, &mut planform, &idx, line, root)
                                .map(|a| (-a.derivatives.croll_beta, a.derivatives.cn_beta)),
                        };
                        if let Some((minus_croll_beta, cn_beta)) = at_root {
                            points.push(BoundaryPoint {
                                boundary,
                                at: root,
                                minus_croll_beta,
                                cn_beta,
                                case,
                                line,
                            });
                        }
                    }
                }
                points
            })
            .collect();
        out.extend(blocks.into_iter().flatten());
    }
    out
}
