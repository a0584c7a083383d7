//! The spline mesh's finest span, checked before any assembly: a span much
//! finer than the plate's side makes the stiffness matrix lose its positive
//! definiteness to rounding. The check names the input that makes the span
//! fine: a patch that is a sliver (or whose edge nearly meets another
//! edge), `discretization.levels` (or `.grading`, `.spans`) that grade the
//! mesh past what a double resolves.

use crate::discretization::spline::knots::{breakpoints, finest_span, SplineSpec};
use crate::error::{approx as num, Error, Result};
use crate::input::config::Config;
use crate::model::structure::Structure;

pub use crate::discretization::spline::knots::MAX_SIDE_TO_SPAN;

/// An error naming the input that makes the spline mesh of `spec` on
/// `structure` finer than [`MAX_SIDE_TO_SPAN`] allows, along either axis.
pub(crate) fn check(cfg: &Config, structure: &Structure, spec: &SplineSpec) -> Result<()> {
    let rects: Vec<_> = structure.patches.iter().map(|p| p.rect).collect();
    for (axis, length, edges) in [
        ("x", structure.length(), rects.iter().flat_map(|r| r.x).collect::<Vec<_>>()),
        ("y", structure.width(), rects.iter().flat_map(|r| r.y).collect::<Vec<_>>()),
    ] {
        let finest = finest_span(&breakpoints(length, &edges, spec));
        if length / finest <= MAX_SIDE_TO_SPAN {
            continue;
        }
        let side = if axis == "x" { "plate.length" } else { "plate.width" };
        let bound = length / MAX_SIDE_TO_SPAN;
        let factor = spec.grading.powi(spec.levels as i32);
        let why = format!(
            "the spline mesh's finest span along {axis} is {} m, finer than 1/{MAX_SIDE_TO_SPAN} of {side} = {} m \
             ({} m), where rounding spoils the stiffness matrix",
            num(finest),
            num(length),
            num(bound)
        );
        // The ungraded mesh already too fine: a narrow piece between edges.
        let ungraded = finest_span(&breakpoints(length, &edges, &SplineSpec { levels: 0, ..*spec }));
        let regular = length / spec.spans as f64 * factor;
        if length / ungraded > MAX_SIDE_TO_SPAN || regular >= bound {
            if let Some(e) = sliver(cfg, structure, axis, length, ungraded) {
                return Err(Error::invalid(&e.0, e.1, format!("{}: {why}; {}", e.2, e.3)));
            }
        }
        let d = &cfg.discretization;
        let (key, value) = if d.levels.is_some() || (d.grading.is_none() && spec.levels > 0 && regular < bound) {
            ("discretization.levels", spec.levels.to_string())
        } else if d.grading.is_some() && regular < bound {
            ("discretization.grading", crate::error::num(spec.grading))
        } else {
            ("discretization.spans", spec.spans.to_string())
        };
        return Err(Error::invalid(
            key,
            value,
            format!(
                "{why} (base span {} m graded {} times by {}): use fewer discretization.levels, a larger \
                 discretization.grading or fewer discretization.spans",
                num(length / spec.spans as f64),
                spec.levels,
                crate::error::num(spec.grading)
            ),
        ));
    }
    Ok(())
}

/// (key, value, what, fix) naming the patch whose edges along `axis` make
/// a piece narrower than `width` (within rounding) or about as narrow.
fn sliver(
    cfg: &Config,
    structure: &Structure,
    axis: &str,
    length: f64,
    width: f64,
) -> Option<(String, String, String, String)> {
    let ps = cfg.patch.as_ref()?;
    let tol = 1e-12 * length;
    let side = |r: &crate::model::geometry::Rect| if axis == "x" { r.x } else { r.y };
    // Every edge point along the axis: the plate's ends and the patches' edges.
    let mut points: Vec<(f64, Option<usize>)> = vec![(0.0, None), (length, None)];
    for (i, p) in structure.patches.iter().enumerate() {
        let s = side(&p.rect);
        points.push((s[0], Some(i)));
        points.push((s[1], Some(i)));
    }
    let shown = |i: usize| {
        let s = side(&structure.patches[i].rect);
        (format!("{}.{axis}", ps.key(i)), format!("[{}, {}]", crate::error::num(s[0]), crate::error::num(s[1])))
    };
    // A patch narrower than the narrowest piece allowed (its own width).
    let narrow = structure
        .patches
        .iter()
        .enumerate()
        .map(|(i, p)| (i, side(&p.rect)[1] - side(&p.rect)[0]))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .filter(|&(_, w)| w <= 4.0 * width);
    if let Some((i, w)) = narrow {
        let (key, value) = shown(i);
        return Some((
            key,
            value,
            format!("the patch is {} m wide along {axis}", num(w)),
            "widen the patch (or use fewer discretization.levels)".into(),
        ));
    }
    // Else two distinct edges (of different patches, or a patch and the plate's end) nearly meeting.
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in points.windows(2) {
        let gap = w[1].0 - w[0].0;
        if gap > tol && gap <= 4.0 * width {
            let Some(i) = w[1].1.or(w[0].1) else { continue };
            // Both edges of one patch: its width, checked above.
            if w[0].1 == w[1].1 {
                continue;
            }
            let other = [w[0].1, w[1].1].into_iter().flatten().find(|&j| j != i);
            let (key, value) = shown(i);
            let near = match other {
                Some(j) => format!("an edge of {}", ps.key(j)),
                None => "the plate's edge".to_string(),
            };
            return Some((
                key,
                value,
                format!("its edge along {axis} lies {} m from {near}", num(gap)),
                "put the edges on one line or farther apart".into(),
            ));
        }
    }
    None
}
