//! Figures with plotters: the core's panels ([`aeroplate::studies::chart`])
//! stacked vertically, each with labelled axes (quantity and unit), a
//! legend per series and marked points (the flutter point). `.svg` and `.png` by the file's extension.
//!
//! Text is drawn with DejaVu Sans compiled into the binary (plotters'
//! `ab_glyph` feature), so PNG output needs no system fonts.

use crate::load::CliError;
use aeroplate::Error;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

pub use aeroplate::studies::chart::{Curve, Panel};

/// How a curve is drawn: the CLI's own choice beside the core's [`Curve`]
/// (which has no line style), given per curve to [`render_styled`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Stroke {
    /// A solid line (and the curve's dots when it asks for them).
    #[default]
    Solid,
    /// A dashed line (e.g. an unstable branch).
    Dashed,
    /// Dots only, no line (e.g. requested points on a traced curve).
    Dots,
}

/// The legend text of a curve of `label` and stability `stable`: named
/// (`label (stable)`, `label (unstable)`) for the first curve of each
/// stability, empty (left out of the legend) for the others; `seen`
/// records which were named.
pub fn legend(label: &str, stable: bool, seen: &mut [bool; 2]) -> String {
    let first = !std::mem::replace(&mut seen[usize::from(!stable)], true);
    if first {
        format!("{label} ({})", if stable { "stable" } else { "unstable" })
    } else {
        String::new()
    }
}

/// Whether the path a -> b -> c turns by more than 120 degrees, on axes
/// scaled by `scale` (the x and y extents).
pub fn turns_back(scale: (f64, f64), a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> bool {
    let (sx, sy) = (scale.0.max(1e-300), scale.1.max(1e-300));
    let (u, v) = (((b.0 - a.0) / sx, (b.1 - a.1) / sy), ((c.0 - b.0) / sx, (c.1 - b.1) / sy));
    let (nu, nv) = (u.0.hypot(u.1), v.0.hypot(v.1));
    nu > 0.0 && nv > 0.0 && (u.0 * v.0 + u.1 * v.1) < -0.5 * nu * nv
}

/// A traced branch drawn from `start` through `branch` ((x, y) and
/// stability of each point) in runs of one stability, solid where stable
/// and dashed where not, each run starting at the last point of the one
/// before (the curve is unbroken). A run is also cut where the branch turns
/// back on itself ([`turns_back`] on axes of extents `scale`: a fold, or a
/// branch through zero), where a wide line would draw a miter spike.
/// Legend texts by [`legend`] of `label`.
pub fn stability_runs(
    start: (f64, f64),
    branch: &[((f64, f64), bool)],
    scale: (f64, f64),
    label: &str,
    color: usize,
    seen: &mut [bool; 2],
) -> Vec<(Curve, Stroke)> {
    let stroke = |stable: bool| if stable { Stroke::Solid } else { Stroke::Dashed };
    let mut out = Vec::new();
    let mut prev = start;
    let mut k = 0;
    while k < branch.len() {
        let stable = branch[k].1;
        let mut pts = vec![prev];
        while k < branch.len() && branch[k].1 == stable {
            let next = branch[k].0;
            if let [.., a, b] = pts[..] {
                if turns_back(scale, a, b, next) {
                    let curve = Curve { label: legend(label, stable, seen), points: pts, color, dots: false };
                    out.push((curve, stroke(stable)));
                    pts = vec![b];
                }
            }
            pts.push(next);
            k += 1;
        }
        prev = *pts.last().unwrap_or(&prev);
        out.push((Curve { label: legend(label, stable, seen), points: pts, color, dots: false }, stroke(stable)));
    }
    out
}

/// Pixel size of a figure of `panels` panels.
pub fn size(panels: usize) -> (u32, u32) {
    (1000, 450 * panels.max(1) as u32)
}

/// Check that `path` names a figure format we write (before computing).
pub fn check_path(path: &Path) -> Result<(), CliError> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("svg") | Some("png") => crate::output::check_target(path, "--plot"),
        _ => Err(CliError::from(Error::invalid("--plot", path.display(), "the file must end in .svg or .png"))),
    }
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(90, 90, 90),
    RGBColor(160, 30, 30),
];

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        // DejaVu Sans is a valid TrueType font; a failure here would only
        // mean text falls back to plotters' error, reported by `render`.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

/// Draw `panels` into `path` (.svg or .png), atomically (a temporary file
/// beside it, renamed when complete).
pub fn render(path: &Path, panels: &[Panel]) -> Result<(), CliError> {
    render_styled(path, panels, &[])
}

/// [`render`] with a [`Stroke`] per curve: `strokes[i][j]` for curve `j` of
/// panel `i` (solid where none is given).
pub fn render_styled(path: &Path, panels: &[Panel], strokes: &[Vec<Stroke>]) -> Result<(), CliError> {
    check_path(path)?;
    register_font();
    let fail = |e: String| CliError::from(Error::invalid("--plot", path.display(), format!("cannot draw: {e}")));
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("svg").to_ascii_lowercase();
    let tmp = crate::output::temp_for(path, "--plot", &format!(".{ext}"))?;
    let tmp_path = tmp.path().to_path_buf();
    let dims = size(panels.len());
    if ext == "png" {
        let root = BitMapBackend::new(&tmp_path, dims).into_drawing_area();
        draw(&root, panels, strokes).map_err(fail)?;
        root.present().map_err(|e| fail(e.to_string()))?;
    } else {
        let root = SVGBackend::new(&tmp_path, dims).into_drawing_area();
        draw(&root, panels, strokes).map_err(fail)?;
        root.present().map_err(|e| fail(e.to_string()))?;
    }
    crate::output::publish(tmp, path, "--plot")
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 * lo.abs().max(1.0) };
    (lo - pad, hi + pad)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[Panel],
    strokes: &[Vec<Stroke>],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (i, (area, panel)) in areas.iter().zip(panels).enumerate() {
        let xs =
            panel.curves.iter().flat_map(|c| c.points.iter().map(|p| p.0)).chain(panel.marks.iter().map(|m| m.at.0));
        let ys =
            panel.curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)).chain(panel.marks.iter().map(|m| m.at.1));
        let (x0, x1) = range(xs);
        let (y0, y1) = range(ys.chain(panel.zero_line.then_some(0.0)));
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(&panel.x_label)
            .y_desc(&panel.y_label)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(|e| e.to_string())?;
        if panel.zero_line {
            chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK.mix(0.5))).map_err(|e| e.to_string())?;
        }
        for (j, c) in panel.curves.iter().enumerate() {
            let color = PALETTE[c.color % PALETTE.len()];
            let pts: Vec<(f64, f64)> =
                c.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
            let stroke = strokes.get(i).and_then(|s| s.get(j)).copied().unwrap_or_default();
            // A curve with an empty label is left out of the legend.
            let named = !c.label.is_empty();
            match stroke {
                Stroke::Solid => {
                    let drawn = chart
                        .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                        .map_err(|e| e.to_string())?;
                    if named {
                        drawn
                            .label(c.label.clone())
                            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
                    }
                }
                Stroke::Dashed => {
                    let drawn = chart
                        .draw_series(DashedLineSeries::new(pts.clone(), 8, 5, color.stroke_width(2)))
                        .map_err(|e| e.to_string())?;
                    if named {
                        drawn.label(c.label.clone()).legend(move |(x, y)| {
                            DashedPathElement::new(vec![(x, y), (x + 20, y)], 6, 3, color.stroke_width(2))
                        });
                    }
                }
                Stroke::Dots => {}
            }
            if c.dots || stroke == Stroke::Dots {
                let radius = if stroke == Stroke::Dots { 4 } else { 3 };
                let drawn = chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, radius, color.filled())))
                    .map_err(|e| e.to_string())?;
                if named && stroke == Stroke::Dots {
                    drawn.label(c.label.clone()).legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
                }
            }
        }
        for m in &panel.marks {
            let red = RGBColor(200, 0, 0);
            chart
                .draw_series(std::iter::once(Cross::new(m.at, 8, red.stroke_width(3))))
                .map_err(|e| e.to_string())?
                .label(m.label.clone())
                .legend(move |(x, y)| Cross::new((x + 10, y), 6, red.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .label_font(("sans-serif", 14))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}
