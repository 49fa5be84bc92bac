//! Charts for `psmodel flight --plot` and `psmodel envelope` (SVG through plotters; no
//! system libraries). Only drawing here: every number comes from the library.

use plotters::coord::Shift;
use plotters::prelude::*;
use psmodel::trajectory::{Phase, PointOutput, StatusKind, Summary};
use std::path::Path;

/// Most points drawn per line; longer records are thinned evenly (the SVG stays small).
const MAX_DRAWN_POINTS: usize = 4000;

/// One row of the profile chart.
#[derive(Debug, Clone, Copy)]
struct ProfilePoint {
    time_min: f64,
    flight_level: f64,
    mach: f64,
    fuel_flow_kg_h: f64,
    efficiency: f64,
    mass_t: f64,
    phase: Phase,
}

/// The series the profile chart needs, collected while the results stream past.
#[derive(Default)]
pub struct ProfileSeries {
    points: Vec<ProfilePoint>,
    t0: Option<f64>,
}

impl ProfileSeries {
    pub fn push(&mut self, o: &PointOutput) {
        if matches!(o.status.kind, StatusKind::Bridged(_)) || !o.time_s.is_finite() {
            return;
        }
        let t0 = *self.t0.get_or_insert(o.time_s);
        self.points.push(ProfilePoint {
            time_min: (o.time_s - t0) / 60.0,
            flight_level: o.flight_level,
            mach: o.mach,
            fuel_flow_kg_h: o.fuel_flow_kg_s * 3600.0,
            efficiency: o.overall_efficiency_in_service,
            mass_t: o.mass_kg / 1000.0,
            phase: o.phase,
        });
    }
}

fn phase_colour(p: Phase) -> RGBColor {
    match p {
        Phase::Ground => RGBColor(160, 160, 160),
        Phase::TakeOff => RGBColor(230, 120, 40),
        Phase::Climb => RGBColor(240, 200, 60),
        Phase::Cruise => RGBColor(90, 170, 230),
        Phase::Descent => RGBColor(120, 200, 120),
        Phase::Approach => RGBColor(200, 100, 180),
        Phase::Unknown => RGBColor(255, 255, 255),
    }
}

fn err<E: std::fmt::Display>(e: E) -> String {
    format!("drawing the chart: {e}")
}

/// Contiguous runs of one phase: (start, end, phase) in minutes.
fn phase_spans(points: &[ProfilePoint]) -> Vec<(f64, f64, Phase)> {
    let mut spans: Vec<(f64, f64, Phase)> = Vec::new();
    for p in points {
        match spans.last_mut() {
            Some(s) if s.2 == p.phase => s.1 = p.time_min,
            Some(s) => {
                s.1 = p.time_min;
                spans.push((p.time_min, p.time_min, p.phase));
            }
            None => spans.push((p.time_min, p.time_min, p.phase)),
        }
    }
    spans
}

fn range_of(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.06).max(1e-3 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

fn draw_legend(area: &DrawingArea<SVGBackend, Shift>, phases: &[Phase]) -> Result<(), String> {
    let mut x = 80;
    for p in phases {
        area.draw(&Rectangle::new(
            [(x, 58), (x + 18, 72)],
            phase_colour(*p).mix(0.45).filled(),
        ))
        .map_err(err)?;
        area.draw(&Text::new(
            p.name().replace('_', "-"),
            (x + 24, 58),
            ("sans-serif", 16).into_font(),
        ))
        .map_err(err)?;
        x += 30 + 11 * p.name().len() as i32 + 20;
    }
    Ok(())
}

/// Altitude, Mach, fuel flow, efficiency and mass against time, phases shaded.
pub fn draw_profile(path: &Path, series: &ProfileSeries, summary: &Summary) -> Result<(), String> {
    if series.points.is_empty() {
        return Err("nothing to plot: no point could be used".into());
    }
    let stride = series.points.len().div_ceil(MAX_DRAWN_POINTS).max(1);
    let pts: Vec<ProfilePoint> = series
        .points
        .iter()
        .enumerate()
        .filter(|(k, _)| k % stride == 0 || *k + 1 == series.points.len())
        .map(|(_, p)| *p)
        .collect();
    let spans = phase_spans(&series.points);
    let t_end = series.points.last().map_or(1.0, |p| p.time_min).max(1e-3);
    let root = SVGBackend::new(path, (1100, 1250)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (head, body) = root.split_vertically(85);
    let title = format!(
        "{} flight profile: trip fuel {:.0} kg, {:.0} min, cruise L/D {:.1}, cruise efficiency {:.3}",
        summary.aircraft,
        summary.trip_fuel_kg,
        summary.duration_s / 60.0,
        summary.cruise_mean_lift_to_drag,
        summary.cruise_mean_overall_efficiency_in_service
    );
    head.draw(&Text::new(title, (80, 18), ("sans-serif", 22).into_font()))
        .map_err(err)?;
    let mut seen: Vec<Phase> = Vec::new();
    for s in &spans {
        if !seen.contains(&s.2) {
            seen.push(s.2);
        }
    }
    seen.sort();
    draw_legend(&head, &seen)?;

    type Getter = fn(&ProfilePoint) -> f64;
    // (axis label, value, colour, decimals of the tick labels)
    let panels: [(&str, Getter, RGBColor, usize); 5] = [
        ("flight level", |p| p.flight_level, RGBColor(20, 60, 140), 0),
        ("Mach", |p| p.mach, RGBColor(150, 40, 40), 2),
        (
            "fuel flow, kg/h",
            |p| p.fuel_flow_kg_h,
            RGBColor(200, 90, 0),
            0,
        ),
        (
            "overall efficiency (in service)",
            |p| p.efficiency,
            RGBColor(30, 120, 60),
            2,
        ),
        ("mass, t", |p| p.mass_t, RGBColor(80, 40, 130), 1),
    ];
    let areas = body.split_evenly((panels.len(), 1));
    for (k, ((label, get, colour, decimals), area)) in panels.iter().zip(areas.iter()).enumerate() {
        let last = k + 1 == panels.len();
        let (lo, hi) = range_of(pts.iter().map(get));
        let mut chart = ChartBuilder::on(area)
            .margin_left(10)
            .margin_right(25)
            .margin_top(6)
            .margin_bottom(if last { 6 } else { 0 })
            .x_label_area_size(if last { 45 } else { 22 })
            .y_label_area_size(90)
            .build_cartesian_2d(0.0..t_end, lo..hi)
            .map_err(err)?;
        chart
            .configure_mesh()
            .y_desc(*label)
            .x_desc(if last {
                "time since the first point, min"
            } else {
                ""
            })
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .light_line_style(WHITE.mix(0.0))
            .y_labels(5)
            .x_labels(12)
            .y_label_formatter(&|v| format!("{v:.*}", *decimals))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(spans.iter().map(|(a, b, p)| {
                Rectangle::new([(*a, lo), (*b, hi)], phase_colour(*p).mix(0.22).filled())
            }))
            .map_err(err)?;
        // Break the line where the quantity does not apply (e.g. η_o on the ground).
        let mut run: Vec<(f64, f64)> = Vec::new();
        let style = ShapeStyle::from(colour).stroke_width(2);
        for p in &pts {
            let y = get(p);
            if y.is_finite() {
                run.push((p.time_min, y));
            } else if !run.is_empty() {
                chart
                    .draw_series(LineSeries::new(run.drain(..), style))
                    .map_err(err)?;
            }
        }
        if !run.is_empty() {
            chart
                .draw_series(LineSeries::new(run, style))
                .map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

/// How a curve is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Line {
    Thick,
    Thin,
    /// Where a relation is used outside its stated range.
    Dashed,
}

/// One curve: label, (Mach, flight level) polylines, colour index, line.
pub struct Curve {
    pub label: String,
    pub segments: Vec<Vec<(f64, f64)>>,
    pub colour: usize,
    pub line: Line,
}

/// Every curve of the envelope chart, flight level against Mach.
pub struct EnvelopeCurves {
    pub title: String,
    pub curves: Vec<Curve>,
    /// (label, Mach, flight level)
    pub markers: Vec<(String, f64, f64)>,
    pub mach_range: (f64, f64),
    pub flight_level_range: (f64, f64),
}

const CURVE_COLOURS: [RGBColor; 6] = [
    RGBColor(200, 30, 30),
    RGBColor(20, 90, 200),
    RGBColor(120, 60, 160),
    RGBColor(10, 140, 90),
    RGBColor(220, 130, 0),
    RGBColor(90, 90, 90),
];

/// Flight level against Mach with the envelope's boundaries (like the paper's Figs 5–7).
pub fn draw_envelope(path: &Path, e: &EnvelopeCurves) -> Result<(), String> {
    let root = SVGBackend::new(path, (1000, 760)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(&e.title, ("sans-serif", 22))
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(75)
        .build_cartesian_2d(
            e.mach_range.0..e.mach_range.1,
            e.flight_level_range.0..e.flight_level_range.1,
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("Mach number")
        .y_desc("flight level")
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(RGBColor(240, 240, 240))
        .x_label_formatter(&|v| format!("{v:.2}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()
        .map_err(err)?;
    for curve in &e.curves {
        let c = CURVE_COLOURS[curve.colour % CURVE_COLOURS.len()];
        let style =
            ShapeStyle::from(&c).stroke_width(if curve.line == Line::Thick { 3 } else { 2 });
        for (k, points) in curve.segments.iter().enumerate() {
            let drawn = if curve.line == Line::Dashed {
                chart.draw_series(DashedLineSeries::new(points.clone(), 9, 6, style))
            } else {
                chart.draw_series(LineSeries::new(points.clone(), style))
            }
            .map_err(err)?;
            if k == 0 {
                let dashed = curve.line == Line::Dashed;
                // A dashed legend sample: two dashes; a solid one: the second covers the gap.
                let second = if dashed { 15 } else { 9 };
                drawn.label(curve.label.clone()).legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (9, 0)], style)
                        + PathElement::new(vec![(second, 0), (24, 0)], style)
                });
            }
        }
    }
    for (label, m, fl) in &e.markers {
        let c = RGBColor(0, 0, 0);
        chart
            .draw_series(std::iter::once(Circle::new((*m, *fl), 7, c.filled())))
            .map_err(err)?
            .label(label.clone())
            .legend(move |(x, y)| Circle::new((x + 12, y), 6, c.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}
