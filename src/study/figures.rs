//! The figures of `cds_reach study`, in the style of seed 002's (our robot beside the paper's
//! people):
//!
//! * `fig3.png`: per obstacle position, (a) the share of trials passed anteriorly, (b) the
//!   share in which the obstacle was fixated, (c) the least palm–obstacle distance (mean and
//!   range, d_safety ± 1 cm shaded), and (d) with `--without-avoidance`, the share of trials
//!   in which the hand hit the obstacle (footnote 4).
//! * `fig4.png`: the palm's speed over the movement per position, fixated trials in red,
//!   the others in blue (Fig. 4).
//! * `fig7.png`: gaze exit against arm exit time over the fixated trials, with the line of
//!   equal times and the people's mean lead (Fig. 7).
//!
//! Text is drawn only when a font is installed (as in [`crate::plot`]).

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::plan::passing::SAFETY_DISTANCE;
use crate::plot::reach::PlotError;
use crate::plot::{font_available, FONT_FAMILY};
use crate::study::people::{self, PeopleSide};
use crate::study::summary::{StudySummary, TrialResult};

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// The x axis of the per-position panels (labelled obs1 … obs8).
const POSITION_AXIS: &str = "obstacle position";

const OURS: RGBColor = RGBColor(40, 90, 180);
const PEOPLE: RGBColor = RGBColor(160, 160, 160);
const FIXATED: RGBColor = RGBColor(200, 40, 40);

fn err(path: &Path, e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw { path: path.to_path_buf(), message: e.to_string() }
}

fn style(size: u32) -> TextStyle<'static> {
    TextStyle::from((FONT_FAMILY, size as f64).into_font()).color(&BLACK)
}

/// A chart with axes over `x` × `y` on `area`, titled and labelled when there is a font.
fn chart<'a, 'b>(
    area: &'b Area<'a>,
    title: &str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    labels: (&str, &str),
    path: &Path,
) -> Result<
    ChartContext<
        'b,
        BitMapBackend<'a>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    PlotError,
> {
    let text = font_available();
    let mut b = ChartBuilder::on(area);
    b.margin(12).x_label_area_size(if text { 40 } else { 0 }).y_label_area_size(if text { 55 } else { 0 });
    if text {
        b.caption(title, style(17));
    }
    let mut c = b.build_cartesian_2d(x, y).map_err(|e| err(path, e))?;
    let positions = |v: &f64| if (v - v.round()).abs() < 1e-6 { format!("obs{}", v.round()) } else { String::new() };
    let mut mesh = c.configure_mesh();
    mesh.light_line_style(RGBColor(235, 235, 235));
    if labels.0 == POSITION_AXIS {
        mesh.x_labels(8).x_label_formatter(&positions);
    }
    if text {
        mesh.x_desc(labels.0).y_desc(labels.1).label_style(style(13)).axis_desc_style(style(14));
    } else {
        mesh.disable_x_axis().disable_y_axis();
    }
    mesh.draw().map_err(|e| err(path, e))?;
    Ok(c)
}

/// Two bars per position: ours (left) and people's (right), shares 0–1.
fn bars(
    area: &Area<'_>,
    title: &str,
    ours: &[(usize, f64)],
    people: &[(usize, f64)],
    path: &Path,
) -> Result<(), PlotError> {
    let mut c = chart(area, title, 0.5..8.5, 0.0..1.05, ("obstacle position", "share of trials"), path)?;
    let e = |x| err(path, x);
    c.draw_series(ours.iter().map(|&(p, v)| Rectangle::new([(p as f64 - 0.38, 0.0), (p as f64, v)], OURS.filled())))
        .map_err(e)?
        .label("robot")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], OURS.filled()));
    c.draw_series(
        people.iter().map(|&(p, v)| Rectangle::new([(p as f64, 0.0), (p as f64 + 0.38, v)], PEOPLE.filled())),
    )
    .map_err(e)?
    .label("people (seed 002)")
    .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], PEOPLE.filled()));
    if font_available() {
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(style(13))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

fn fig3(s: &StudySummary, path: &Path) -> Result<(), PlotError> {
    let panels = if s.without_avoidance.is_empty() { 3 } else { 4 };
    let root = BitMapBackend::new(path, (420 * panels as u32, 400)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let areas = root.split_evenly((1, panels));
    let share = |n: usize, of: usize| if of == 0 { 0.0 } else { n as f64 / of as f64 };
    let people_anterior = |p: usize| match people::SIDE[p - 1] {
        PeopleSide::Anterior => 1.0,
        PeopleSide::Ventral => 0.0,
        PeopleSide::Either => 5.0 / 8.0,
    };
    let pos = &s.positions;
    bars(
        &areas[0],
        "(a) passed anteriorly",
        &pos.iter().map(|p| (p.position, share(p.anterior, p.trials))).collect::<Vec<_>>(),
        &pos.iter().map(|p| (p.position, people_anterior(p.position))).collect::<Vec<_>>(),
        path,
    )?;
    bars(
        &areas[1],
        "(b) obstacle fixated",
        &pos.iter().map(|p| (p.position, share(p.fixated, p.trials))).collect::<Vec<_>>(),
        &pos.iter().map(|p| (p.position, p.people_fixated)).collect::<Vec<_>>(),
        path,
    )?;
    let top = pos.iter().filter_map(|p| p.least_palm_obstacle_m.map(|d| d.max)).fold(SAFETY_DISTANCE + 0.02, f64::max)
        * 100.0;
    let mut c = chart(
        &areas[2],
        "(c) least palm–obstacle distance",
        0.5..8.5,
        0.0..top * 1.1,
        ("obstacle position", "cm"),
        path,
    )?;
    let e = |x| err(path, x);
    let band = people::DISTANCE_BAND * 100.0;
    let d = SAFETY_DISTANCE * 100.0;
    c.draw_series(std::iter::once(Rectangle::new([(0.5, d - band), (8.5, d + band)], PEOPLE.mix(0.3).filled())))
        .map_err(e)?;
    let spreads: Vec<(f64, crate::study::summary::Spread)> =
        pos.iter().filter_map(|p| Some((p.position as f64, p.least_palm_obstacle_m?))).collect();
    c.draw_series(
        spreads
            .iter()
            .map(|(x, s)| PathElement::new(vec![(*x, s.min * 100.0), (*x, s.max * 100.0)], OURS.stroke_width(2))),
    )
    .map_err(e)?;
    c.draw_series(spreads.iter().map(|(x, s)| Circle::new((*x, s.mean * 100.0), 5, OURS.filled()))).map_err(e)?;
    if panels == 4 {
        bars(
            &areas[3],
            "(d) obstacle hit without avoidance",
            &s.without_avoidance.iter().map(|&(p, n, h)| (p, share(h, n))).collect::<Vec<_>>(),
            &s.without_avoidance.iter().map(|&(p, _, _)| (p, people::HIT_WITHOUT_AVOIDANCE[p - 1])).collect::<Vec<_>>(),
            path,
        )?;
    }
    root.present().map_err(|e| err(path, e))
}

fn fig4(trials: &[TrialResult], path: &Path) -> Result<(), PlotError> {
    let root = BitMapBackend::new(path, (1400, 620)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let areas = root.split_evenly((2, 4));
    let top = trials
        .iter()
        .filter(|t| t.avoidance)
        .filter_map(|t| t.measures.as_ref())
        .flat_map(|m| m.speed_profile.iter().map(|x| x.1))
        .fold(0.1, f64::max);
    for (k, area) in areas.iter().enumerate() {
        let position = k + 1;
        let mut c = chart(
            area,
            &format!("obs{position}"),
            0.0..1.0,
            0.0..top * 1.05,
            ("share of the movement", "palm speed [m/s]"),
            path,
        )?;
        for t in trials.iter().filter(|t| t.avoidance && t.position == position) {
            let Some(m) = &t.measures else { continue };
            let colour = if m.obstacle_fixated { FIXATED } else { OURS };
            c.draw_series(LineSeries::new(
                m.speed_profile.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()),
                colour.stroke_width(2),
            ))
            .map_err(|e| err(path, e))?;
        }
    }
    root.present().map_err(|e| err(path, e))
}

fn fig7(s: &StudySummary, trials: &[TrialResult], path: &Path) -> Result<(), PlotError> {
    let exits: Vec<(f64, f64)> = trials
        .iter()
        .filter(|t| t.avoidance)
        .filter_map(|t| t.measures.as_ref())
        .filter(|m| m.obstacle_fixated)
        .filter_map(|m| m.gaze_exit_s.zip(m.arm_exit_s))
        .collect();
    let root = BitMapBackend::new(path, (560, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let (lo, hi) = exits
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (g, a)| (lo.min(g.min(*a)), hi.max(g.max(*a))));
    let (lo, hi) = if lo.is_finite() { (lo - 0.2, hi + 0.2) } else { (0.0, 3.0) };
    let title = format!(
        "gaze vs arm exit: lead {} s, r {}",
        s.gaze_exit_lead_mean_s.map_or("-".into(), |l| format!("{l:+.2}")),
        s.exit_correlation.map_or("-".into(), |r| format!("{r:.2}"))
    );
    let mut c = chart(&root, &title, lo..hi, lo..hi, ("gaze exit [s]", "arm exit [s]"), path)?;
    let e = |x| err(path, x);
    c.draw_series(std::iter::once(PathElement::new(vec![(lo, lo), (hi, hi)], BLACK.stroke_width(1)))).map_err(e)?;
    let lead = people::GAZE_EXIT_LEAD.0;
    c.draw_series(std::iter::once(DashedPathElement::new(
        vec![(lo, lo + lead), (hi - lead, hi)],
        6,
        4,
        PEOPLE.stroke_width(2),
    )))
    .map_err(e)?;
    c.draw_series(exits.iter().map(|&(g, a)| Circle::new((g, a), 4, FIXATED.filled()))).map_err(e)?;
    root.present().map_err(|e| err(path, e))
}

/// Writes `fig3.png`, `fig4.png` and `fig7.png` into `dir`.
pub fn plot_study(summary: &StudySummary, trials: &[TrialResult], dir: &Path) -> Result<(), PlotError> {
    fig3(summary, &dir.join("fig3.png"))?;
    fig4(trials, &dir.join("fig4.png"))?;
    fig7(summary, trials, &dir.join("fig7.png"))
}
