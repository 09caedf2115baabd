//! PNG figures of one reaching run.
//!
//! * [`plot_top_view`]: the table seen from above, from behind the robot (like Fig. 11 of Lukic et
//!   al. 2014): measured palm path, the planner's predicted palm paths, obstacles with their safety
//!   margins, via points, the target and the start of the motion. Coordinates are the robot's root
//!   frame in metres (x backward toward the body, y to the robot's right, z up); the picture shows y
//!   horizontally (robot's left on the left) and x vertically with the far side of the table at the
//!   top, at equal scale on both axes.
//! * [`plot_states`]: the states of the coupled dynamical systems over time (like Figs. 10 and 14):
//!   one panel per system stacked on a shared time axis, with dashed vertical lines at events.
//!
//! Text is drawn with DejaVu Sans when it is installed; without it the figures carry no text.
//! Non-finite points are skipped; a figure fails only when nothing at all is drawable.

use std::fmt::Display;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Errors of the reaching figures.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// plotters failed to draw or to write the file.
    #[error("plotting {} failed: {message}", path.display())]
    Draw {
        /// Output file.
        path: PathBuf,
        /// plotters' message.
        message: String,
    },
    /// The input holds no point at all.
    #[error("nothing to plot in {}: {what} empty", path.display())]
    Empty {
        /// Output file.
        path: PathBuf,
        /// What is empty.
        what: String,
    },
    /// The input holds points but none of them is finite.
    #[error("nothing to plot in {}: {what} no finite value", path.display())]
    NonFinite {
        /// Output file.
        path: PathBuf,
        /// What has no finite value.
        what: String,
    },
    /// A series has a different number of times and values.
    #[error("series '{series}' of panel '{panel}': {times} times but {values} values")]
    LengthMismatch {
        /// Label of the panel holding the series.
        panel: String,
        /// Name of the series.
        series: String,
        /// Length of `t`.
        times: usize,
        /// Length of `values`.
        values: usize,
    },
}

/// An obstacle seen from above.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleDisc {
    /// Name written next to the obstacle.
    pub label: String,
    /// Centre in the root frame (m); z is ignored.
    pub centre: [f64; 3],
    /// Radius of the obstacle in metres, drawn as a filled disc.
    pub radius: f64,
    /// Safety margin (m); the expanded radius `radius + margin` is drawn as a dashed circle.
    pub margin: f64,
    /// Tagged obstacles (e.g. the one the planner is avoiding) are drawn in a warning colour.
    pub tagged: bool,
}

/// The reaching target seen from above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetDisc {
    /// Centre in the root frame (m); z is ignored.
    pub centre: [f64; 3],
    /// Radius (m); zero or non-finite draws only the centre mark.
    pub radius: f64,
}

/// Content of the top view. Points are `[x, y, z]` in the root frame (m); z is ignored.
#[derive(Debug, Clone, Copy)]
pub struct TopView<'a> {
    /// Title above the figure.
    pub title: &'a str,
    /// Measured palm positions, in time order (solid line; its first point is marked as start).
    pub palm_path: &'a [[f64; 3]],
    /// Palm paths predicted by the planner, oldest first (dashed, older ones lighter).
    pub predicted_paths: &'a [Vec<[f64; 3]>],
    /// Obstacles.
    pub obstacles: &'a [ObstacleDisc],
    /// Via points of the plan (crosses labelled "via").
    pub via_points: &'a [[f64; 3]],
    /// Approach points after a via point (crosses labelled "approach").
    pub approach_points: &'a [[f64; 3]],
    /// Target, if any.
    pub target: Option<TargetDisc>,
}

/// One named time series of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry; empty for none.
    pub name: String,
    /// Times (s).
    pub t: Vec<f64>,
    /// Values, one per time.
    pub values: Vec<f64>,
}

/// One panel of the states figure, e.g. `"arm |ξa| [m]"`.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Vertical axis label.
    pub label: String,
    /// Lines of the panel.
    pub series: Vec<Series>,
}

/// Content of the states figure.
#[derive(Debug, Clone, Copy)]
pub struct StatesView<'a> {
    /// Title above the figure.
    pub title: &'a str,
    /// Panels from top to bottom, sharing the time axis.
    pub panels: &'a [Panel],
    /// Events `(time [s], label)`, drawn as labelled dashed vertical lines across all panels.
    pub events: &'a [(f64, String)],
}

/// Width and height of the top view (px).
pub const TOP_VIEW_SIZE: (u32, u32) = (900, 700);
/// Width of the states figure (px).
pub const STATES_WIDTH: u32 = 900;
/// Height of one panel of the states figure (px).
pub const STATES_PANEL_HEIGHT: u32 = 250;

use super::{font_available, FONT_FAMILY};
/// Which font family text uses and whether any text is drawn at all.
#[derive(Debug, Clone, Copy)]
struct Fonts {
    family: &'static str,
    on: bool,
}

impl Fonts {
    fn detect() -> Self {
        Fonts { family: FONT_FAMILY, on: font_available() }
    }

    fn style(&self, size: u32) -> TextStyle<'static> {
        TextStyle::from((self.family, size as f64).into_font()).color(&BLACK)
    }
}

type Root<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
type Pt = (f64, f64);

fn draw_err(path: &Path, e: impl Display) -> PlotError {
    PlotError::Draw { path: path.into(), message: e.to_string() }
}

const PALM: RGBColor = RGBColor(25, 70, 180);
const PREDICTED: RGBColor = RGBColor(235, 125, 20);
const OBSTACLE: RGBColor = RGBColor(150, 150, 150);
const OBSTACLE_EDGE: RGBColor = RGBColor(95, 95, 95);
const TAGGED: RGBColor = RGBColor(215, 48, 39);
const TAGGED_EDGE: RGBColor = RGBColor(170, 30, 25);
const VIA: RGBColor = RGBColor(130, 40, 160);
const APPROACH: RGBColor = RGBColor(20, 130, 150);
const TARGET: RGBColor = RGBColor(30, 150, 60);
const EVENT: RGBColor = RGBColor(70, 70, 70);
const GRID: RGBColor = RGBColor(242, 242, 242);
const GRID_BOLD: RGBColor = RGBColor(205, 205, 205);
const SERIES_COLOURS: [RGBColor; 8] = [
    RGBColor(25, 70, 180),
    RGBColor(225, 110, 20),
    RGBColor(40, 150, 60),
    RGBColor(200, 35, 45),
    RGBColor(130, 80, 180),
    RGBColor(120, 80, 60),
    RGBColor(210, 100, 180),
    RGBColor(110, 110, 110),
];

/// Picture coordinates of a root-frame point: (y, −x), so that +x points down the picture.
fn to_view(p: &[f64; 3]) -> Option<Pt> {
    (p[0].is_finite() && p[1].is_finite()).then_some((p[1], -p[0]))
}

/// Maximal runs of consecutive drawable points (non-finite points split the line).
fn finite_runs<T>(pts: impl IntoIterator<Item = T>, map: impl Fn(T) -> Option<Pt>) -> Vec<Vec<Pt>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for p in pts {
        match map(p) {
            Some(q) => cur.push(q),
            None if !cur.is_empty() => runs.push(std::mem::take(&mut cur)),
            None => {}
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// Closed polyline of a circle in picture coordinates.
fn circle(c: Pt, r: f64) -> Vec<Pt> {
    (0..=96)
        .map(|i| {
            let a = i as f64 / 96.0 * std::f64::consts::TAU;
            (c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

/// Bounding box accumulator.
#[derive(Debug, Clone, Copy)]
struct Bounds {
    lo: Pt,
    hi: Pt,
}

impl Bounds {
    fn new() -> Self {
        Bounds { lo: (f64::INFINITY, f64::INFINITY), hi: (f64::NEG_INFINITY, f64::NEG_INFINITY) }
    }

    fn add(&mut self, p: Pt) {
        self.lo = (self.lo.0.min(p.0), self.lo.1.min(p.1));
        self.hi = (self.hi.0.max(p.0), self.hi.1.max(p.1));
    }

    fn add_disc(&mut self, c: Pt, r: f64) {
        self.add((c.0 - r, c.1 - r));
        self.add((c.0 + r, c.1 + r));
    }

    fn is_empty(&self) -> bool {
        !(self.lo.0 <= self.hi.0 && self.lo.1 <= self.hi.1)
    }
}

/// Number of decimals for tick labels of an axis spanning `span`.
fn tick_decimals(span: f64) -> usize {
    let step = span / 8.0;
    if !step.is_finite() || step <= 0.0 {
        return 2;
    }
    (-step.log10()).ceil().clamp(0.0, 8.0) as usize
}

/// Tick label without "-0.00".
fn fmt_tick(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// Corner of the plot with the fewest points nearby, for the legend.
fn emptiest_corner(pts: impl Iterator<Item = Pt>, x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    // Order of preference on ties: upper right, upper left, lower right, lower left.
    let mut count = [0usize; 4];
    let (wx, wy) = (x.1 - x.0, y.1 - y.0);
    for (px, py) in pts {
        let fx = (px - x.0) / wx;
        let fy = (py - y.0) / wy;
        let right = fx > 0.55;
        let left = fx < 0.45;
        let up = fy > 0.5;
        let down = fy < 0.5;
        count[0] += usize::from(right && up);
        count[1] += usize::from(left && up);
        count[2] += usize::from(right && down);
        count[3] += usize::from(left && down);
    }
    match (0..4).min_by_key(|&i| (count[i], i)) {
        Some(1) => SeriesLabelPosition::UpperLeft,
        Some(2) => SeriesLabelPosition::LowerRight,
        Some(3) => SeriesLabelPosition::LowerLeft,
        _ => SeriesLabelPosition::UpperRight,
    }
}

/// Draws the top view of the table as a PNG of 900×700 pixels (the extension of `out` picks the
/// image format, so use `.png`).
///
/// Non-finite points are skipped (they split a path); obstacles, via points and the target with
/// a non-finite centre are left out, as are obstacles with a negative or non-finite radius; an
/// obstacle whose margin is not positive and finite is drawn without its expanded circle. Fails with [`PlotError::Empty`] when the view holds nothing at
/// all, with [`PlotError::NonFinite`] when nothing of it is finite, and with [`PlotError::Draw`]
/// when plotters cannot draw or write the file.
pub fn plot_top_view(view: &TopView<'_>, out: &Path) -> Result<(), PlotError> {
    let fonts = Fonts::detect();
    let scene = TopScene::new(view, out)?;
    let root = BitMapBackend::new(out, TOP_VIEW_SIZE).into_drawing_area();
    scene.draw(&root, view.title, fonts, out)?;
    root.present().map_err(|e| draw_err(out, e))
}

/// A drawable obstacle in picture coordinates.
struct Disc {
    label: String,
    centre: Pt,
    radius: f64,
    /// Radius + margin when the margin is positive.
    expanded: Option<f64>,
    tagged: bool,
}

impl Disc {
    fn outer(&self) -> f64 {
        self.expanded.unwrap_or(self.radius)
    }
}

/// Drawable content of a top view, in picture coordinates (y, −x).
struct TopScene {
    palm: Vec<Vec<Pt>>,
    predicted: Vec<Vec<Vec<Pt>>>,
    obstacles: Vec<Disc>,
    via: Vec<Pt>,
    approach: Vec<Pt>,
    /// (centre, radius if positive)
    target: Option<(Pt, Option<f64>)>,
    bounds: Bounds,
}

impl TopScene {
    fn new(view: &TopView<'_>, out: &Path) -> Result<Self, PlotError> {
        let palm = finite_runs(view.palm_path, to_view);
        let predicted: Vec<Vec<Vec<Pt>>> =
            view.predicted_paths.iter().map(|p| finite_runs(p, to_view)).filter(|r| !r.is_empty()).collect();
        let obstacles: Vec<_> = view
            .obstacles
            .iter()
            .filter_map(|o| {
                let c = to_view(&o.centre)?;
                if !(o.radius.is_finite() && o.radius >= 0.0) {
                    return None;
                }
                let expanded = (o.margin.is_finite() && o.margin > 0.0).then_some(o.radius + o.margin);
                Some(Disc { label: o.label.clone(), centre: c, radius: o.radius, expanded, tagged: o.tagged })
            })
            .collect();
        let via: Vec<Pt> = view.via_points.iter().filter_map(to_view).collect();
        let approach: Vec<Pt> = view.approach_points.iter().filter_map(to_view).collect();
        let target = view.target.as_ref().and_then(|t| {
            let c = to_view(&t.centre)?;
            Some((c, (t.radius.is_finite() && t.radius > 0.0).then_some(t.radius)))
        });

        let mut bounds = Bounds::new();
        for p in palm.iter().chain(predicted.iter().flatten()).flatten().chain(&via).chain(&approach) {
            bounds.add(*p);
        }
        for o in &obstacles {
            bounds.add_disc(o.centre, o.outer());
        }
        if let Some((c, r)) = target {
            bounds.add_disc(c, r.unwrap_or(0.0));
        }
        if bounds.is_empty() {
            let what = "top view: palm path, predicted paths, obstacles, via points and target".to_string();
            let nothing = view.palm_path.is_empty()
                && view.predicted_paths.iter().all(|p| p.is_empty())
                && view.obstacles.is_empty()
                && view.via_points.is_empty()
                && view.approach_points.is_empty()
                && view.target.is_none();
            return Err(if nothing {
                PlotError::Empty { path: out.into(), what: format!("{what} are all") }
            } else {
                PlotError::NonFinite { path: out.into(), what: format!("{what} have") }
            });
        }
        if !(4.0 * (bounds.hi.0 - bounds.lo.0)).is_finite() || !(4.0 * (bounds.hi.1 - bounds.lo.1)).is_finite() {
            return Err(PlotError::NonFinite {
                path: out.into(),
                what: "top view: the extent of the scene has".into(),
            });
        }
        Ok(TopScene { palm, predicted, obstacles, via, approach, target, bounds })
    }

    /// Points used to choose the legend corner.
    fn sample_points(&self) -> Vec<Pt> {
        let mut pts: Vec<Pt> = self.palm.iter().chain(self.predicted.iter().flatten()).flatten().copied().collect();
        for o in &self.obstacles {
            pts.extend(circle(o.centre, o.outer()).into_iter().step_by(8));
            pts.push(o.centre);
        }
        pts.extend(&self.via);
        pts.extend(&self.approach);
        if let Some((c, r)) = self.target {
            pts.extend(circle(c, r.unwrap_or(0.0)).into_iter().step_by(8));
        }
        pts
    }

    fn draw(&self, root: &Root<'_>, title: &str, fonts: Fonts, out: &Path) -> Result<(), PlotError> {
        let e = |err| draw_err(out, err);
        root.fill(&WHITE).map_err(e)?;
        let area = if fonts.on { root.titled(title, fonts.style(22)).map_err(e)? } else { root.clone() };
        let (x_lab, y_lab) = if fonts.on { (45, 60) } else { (0, 0) };
        let builder = || {
            let mut b = ChartBuilder::on(&area);
            b.margin(15).margin_right(25).x_label_area_size(x_lab).y_label_area_size(y_lab);
            b
        };

        // Probe the plotting area's size, then choose ranges with equal metres per pixel.
        let (pw, ph) = builder().build_cartesian_2d(0.0..1.0, 0.0..1.0).map_err(e)?.plotting_area().dim_in_pixel();
        let (pw, ph) = (pw.saturating_sub(1).max(1) as f64, ph.saturating_sub(1).max(1) as f64);
        let b = self.bounds;
        let span = (b.hi.0 - b.lo.0).max(b.hi.1 - b.lo.1).max(0.05);
        let pad = 0.08 * span;
        let per_px = ((b.hi.0 - b.lo.0 + 2.0 * pad) / pw).max((b.hi.1 - b.lo.1 + 2.0 * pad) / ph);
        let (cu, cw) = (0.5 * (b.lo.0 + b.hi.0), 0.5 * (b.lo.1 + b.hi.1));
        let xr = (cu - 0.5 * per_px * pw, cu + 0.5 * per_px * pw);
        let yr = (cw - 0.5 * per_px * ph, cw + 0.5 * per_px * ph);
        if !(xr.0.is_finite() && xr.1.is_finite() && yr.0.is_finite() && yr.1.is_finite()) {
            return Err(PlotError::NonFinite {
                path: out.into(),
                what: "top view: the extent of the scene has".into(),
            });
        }

        let mut chart = builder().build_cartesian_2d(xr.0..xr.1, yr.0..yr.1).map_err(e)?;
        let dec = tick_decimals(per_px * pw.max(ph));
        let fmt_y = |v: &f64| fmt_tick(*v, dec);
        let fmt_x = |v: &f64| fmt_tick(-*v, dec);
        let mut mesh = chart.configure_mesh();
        mesh.x_labels((pw / 70.0) as usize)
            .y_labels((ph / 70.0) as usize)
            .x_label_formatter(&fmt_y)
            .y_label_formatter(&fmt_x)
            .label_style(fonts.style(13))
            .axis_desc_style(fonts.style(15))
            .max_light_lines(1)
            .light_line_style(GRID)
            .bold_line_style(GRID_BOLD);
        if fonts.on {
            mesh.x_desc("y [m]  (robot's left ←   → robot's right)").y_desc("x [m]  (far side ↑   ↓ robot)");
        }
        mesh.draw().map_err(e)?;

        // Obstacles: filled discs, then the dashed expanded circles on top.
        let mut seen = [false; 3];
        for o in &self.obstacles {
            let fill = if o.tagged { TAGGED } else { OBSTACLE };
            let disc = Polygon::new(circle(o.centre, o.radius), fill.filled());
            let anno = chart.draw_series(std::iter::once(disc)).map_err(e)?;
            let k = usize::from(o.tagged);
            if !seen[k] {
                seen[k] = true;
                anno.label(if o.tagged { "tagged obstacle" } else { "obstacle" })
                    .legend(move |(x, y)| Circle::new((x + 8, y), 6, fill.filled()));
            }
        }
        for o in &self.obstacles {
            let Some(re) = o.expanded else { continue };
            let edge = if o.tagged { TAGGED_EDGE } else { OBSTACLE_EDGE };
            let ring = DashedLineSeries::new(circle(o.centre, re), 7, 5, edge.stroke_width(2));
            let anno = chart.draw_series(ring).map_err(e)?;
            if !seen[2] {
                seen[2] = true;
                anno.label("radius + margin").legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x, y), (x + 20, y)], 5, 3, OBSTACLE_EDGE.stroke_width(2))
                });
            }
        }

        if let Some((c, r)) = self.target {
            if let Some(r) = r {
                chart.draw_series(std::iter::once(Polygon::new(circle(c, r), TARGET.mix(0.18).filled()))).map_err(e)?;
                chart.draw_series(LineSeries::new(circle(c, r), TARGET.stroke_width(2))).map_err(e)?;
            }
            chart
                .draw_series(std::iter::once(Circle::new(c, 4, TARGET.filled())))
                .map_err(e)?
                .label("target")
                .legend(|(x, y)| Circle::new((x + 8, y), 6, TARGET.stroke_width(2)));
        }

        let n_pred = self.predicted.len();
        for (k, runs) in self.predicted.iter().enumerate() {
            let shade = PREDICTED.mix(0.35 + 0.65 * (k + 1) as f64 / n_pred as f64);
            for (j, run) in runs.iter().enumerate() {
                let anno =
                    chart.draw_series(DashedLineSeries::new(run.clone(), 9, 5, shade.stroke_width(2))).map_err(e)?;
                if k + 1 == n_pred && j == 0 {
                    let name =
                        if n_pred == 1 { "predicted path".to_string() } else { format!("predicted paths ({n_pred})") };
                    anno.label(name).legend(|(x, y)| {
                        DashedPathElement::new(vec![(x, y), (x + 20, y)], 6, 3, PREDICTED.stroke_width(2))
                    });
                }
            }
        }

        for (j, run) in self.palm.iter().enumerate() {
            let anno = chart.draw_series(LineSeries::new(run.clone(), PALM.stroke_width(3))).map_err(e)?;
            if j == 0 {
                anno.label("measured palm path")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], PALM.stroke_width(3)));
            }
        }

        let text = fonts.on;
        let small = fonts.style(13);
        for (points, colour, name, short) in
            [(&self.via, VIA, "via point", "via"), (&self.approach, APPROACH, "approach point", "approach")]
        {
            for (j, p) in points.iter().enumerate() {
                let anno = chart.draw_series(std::iter::once(Cross::new(*p, 7, colour.stroke_width(3)))).map_err(e)?;
                if j == 0 {
                    anno.label(name).legend(move |(x, y)| Cross::new((x + 8, y), 6, colour.stroke_width(3)));
                }
                // one label per kind, at the last (the goal as it ended); the others moved with the estimates
                if text && j + 1 == points.len() {
                    let t = EmptyElement::at(*p) + Text::new(short, (9, -18), small.clone().color(&colour));
                    chart.plotting_area().draw(&t).map_err(e)?;
                }
            }
        }

        if let Some(p) = self.palm.first().and_then(|r| r.first()) {
            chart
                .draw_series(std::iter::once(TriangleMarker::new(*p, 9, BLACK.filled())))
                .map_err(e)?
                .label("start")
                .legend(|(x, y)| TriangleMarker::new((x + 8, y), 7, BLACK.filled()));
            if text {
                let t = EmptyElement::at(*p) + Text::new("start", (10, 2), small.clone());
                chart.plotting_area().draw(&t).map_err(e)?;
            }
        }

        if text {
            let above = small.clone().pos(Pos::new(HPos::Center, VPos::Bottom));
            for o in &self.obstacles {
                let colour = if o.tagged { TAGGED_EDGE } else { BLACK };
                let top = (o.centre.0, o.centre.1 + o.outer());
                let t = EmptyElement::at(top) + Text::new(o.label.clone(), (0, -3), above.clone().color(&colour));
                chart.plotting_area().draw(&t).map_err(e)?;
            }
            let pts = self.sample_points();
            chart
                .configure_series_labels()
                .position(emptiest_corner(pts.into_iter(), xr, yr))
                .label_font(fonts.style(13))
                .background_style(WHITE.mix(0.85))
                .border_style(GRID_BOLD)
                .draw()
                .map_err(e)?;
        }
        Ok(())
    }
}

/// Draws the states figure as a PNG of 900 × (250 × number of panels) pixels (the extension of
/// `out` picks the image format, so use `.png`): the panels stacked from top to bottom on a
/// shared time axis, each with its series and a legend, and the events as dashed vertical lines
/// across all panels, labelled above the top panel.
///
/// Non-finite points are skipped (they split a line); a series without a finite point is left
/// out, a panel without any drawable series is drawn empty. Fails with
/// [`PlotError::LengthMismatch`] when a series has different numbers of times and values, with
/// [`PlotError::Empty`] / [`PlotError::NonFinite`] when no series has a drawable point, and with
/// [`PlotError::Draw`] when plotters cannot draw or write the file.
pub fn plot_states(view: &StatesView<'_>, out: &Path) -> Result<(), PlotError> {
    let fonts = Fonts::detect();
    let scene = StatesScene::new(view, out)?;
    let root = BitMapBackend::new(out, scene.size()).into_drawing_area();
    scene.draw(&root, view, fonts, out)?;
    root.present().map_err(|e| draw_err(out, e))
}

/// A drawable series: legend name, colour and runs of finite points.
struct Line {
    name: String,
    colour: RGBColor,
    runs: Vec<Vec<Pt>>,
}

/// Drawable content of the states figure.
struct StatesScene {
    /// Per panel: its drawable series.
    panels: Vec<Vec<Line>>,
    /// Per panel: value range.
    ranges: Vec<(f64, f64)>,
    time: (f64, f64),
    events: Vec<(f64, String)>,
}

impl StatesScene {
    fn new(view: &StatesView<'_>, out: &Path) -> Result<Self, PlotError> {
        for p in view.panels {
            for s in &p.series {
                if s.t.len() != s.values.len() {
                    return Err(PlotError::LengthMismatch {
                        panel: p.label.clone(),
                        series: s.name.clone(),
                        times: s.t.len(),
                        values: s.values.len(),
                    });
                }
            }
        }
        if view.panels.is_empty() {
            return Err(PlotError::Empty { path: out.into(), what: "states figure: the list of panels is".into() });
        }
        let mut t_range = Bounds::new();
        let mut panels = Vec::with_capacity(view.panels.len());
        let mut ranges = Vec::with_capacity(view.panels.len());
        for p in view.panels {
            let mut v_range = Bounds::new();
            let mut lines = Vec::new();
            for (i, s) in p.series.iter().enumerate() {
                let runs = finite_runs(s.t.iter().zip(&s.values), |(&t, &v)| {
                    (t.is_finite() && v.is_finite()).then_some((t, v))
                });
                if runs.is_empty() {
                    continue;
                }
                for &q in runs.iter().flatten() {
                    t_range.add((q.0, q.1));
                    v_range.add((q.1, q.1));
                }
                lines.push(Line { name: s.name.clone(), colour: SERIES_COLOURS[i % SERIES_COLOURS.len()], runs });
            }
            ranges.push(value_range(&v_range));
            panels.push(lines);
        }
        if t_range.is_empty() {
            let any_point = view.panels.iter().flat_map(|p| &p.series).any(|s| !s.t.is_empty());
            return Err(if any_point {
                PlotError::NonFinite { path: out.into(), what: "states figure: every series has".into() }
            } else {
                PlotError::Empty { path: out.into(), what: "states figure: every panel's series are".into() }
            });
        }
        let events: Vec<(f64, String)> = view.events.iter().filter(|(t, _)| t.is_finite()).cloned().collect();
        for (t, _) in &events {
            t_range.add((*t, 0.0));
        }
        let (t0, t1) = (t_range.lo.0, t_range.hi.0);
        let time = if t1 - t0 > 1e-9 {
            let pad = 0.01 * (t1 - t0);
            (t0 - pad, t1 + pad)
        } else {
            (t0 - 0.5, t0 + 0.5)
        };
        if !(time.0.is_finite() && time.1.is_finite() && ranges.iter().all(|r| r.0.is_finite() && r.1.is_finite())) {
            return Err(PlotError::NonFinite {
                path: out.into(),
                what: "states figure: the range of the data has".into(),
            });
        }
        Ok(StatesScene { panels, ranges, time, events })
    }

    fn size(&self) -> (u32, u32) {
        let n = u32::try_from(self.panels.len()).unwrap_or(u32::MAX);
        (STATES_WIDTH, STATES_PANEL_HEIGHT.saturating_mul(n))
    }

    fn draw(&self, root: &Root<'_>, view: &StatesView<'_>, fonts: Fonts, out: &Path) -> Result<(), PlotError> {
        let e = |err| draw_err(out, err);
        root.fill(&WHITE).map_err(e)?;
        let area = if fonts.on { root.titled(view.title, fonts.style(20)).map_err(e)? } else { root.clone() };
        let n = self.panels.len();
        let x_lab: u32 = if fonts.on { 45 } else { 0 };
        let y_lab: u32 = if fonts.on { 75 } else { 0 };
        let band: u32 = if fonts.on && !self.events.is_empty() { 34 } else { 0 };
        let (_, h) = area.dim_in_pixel();
        let per = (h.saturating_sub(x_lab + band) / n.max(1) as u32).max(1);
        let breaks: Vec<u32> = (1..n).map(|k| band + per * k as u32).collect();
        let areas = area.split_by_breakpoints::<u32, u32, &[u32], &[u32]>(&[], &breaks);

        let dec_t = tick_decimals(self.time.1 - self.time.0);
        let fmt_t = |v: &f64| fmt_tick(*v, dec_t);
        let label_style = fonts.style(13);
        let mut top_px: Option<Vec<(i32, i32)>> = None;
        for (k, ((sub, lines), &(v0, v1))) in areas.iter().zip(&self.panels).zip(&self.ranges).enumerate() {
            let last = k + 1 == n;
            let mut b = ChartBuilder::on(sub);
            b.margin_left(10)
                .margin_right(20)
                .margin_top(6 + if k == 0 { band } else { 0 })
                .margin_bottom(6)
                .y_label_area_size(y_lab)
                .x_label_area_size(if last { x_lab } else { 0 });
            let mut chart = b.build_cartesian_2d(self.time.0..self.time.1, v0..v1).map_err(e)?;
            let dec_v = tick_decimals(v1 - v0);
            let fmt_v = |v: &f64| fmt_tick(*v, dec_v);
            let mut mesh = chart.configure_mesh();
            mesh.x_labels(12)
                .y_labels(5)
                .x_label_formatter(&fmt_t)
                .y_label_formatter(&fmt_v)
                .label_style(label_style.clone())
                .axis_desc_style(fonts.style(15))
                .max_light_lines(1)
                .light_line_style(GRID)
                .bold_line_style(GRID_BOLD);
            if fonts.on {
                mesh.y_desc(view.panels[k].label.as_str());
                if last {
                    mesh.x_desc("time [s]");
                }
            }
            mesh.draw().map_err(e)?;

            for (t, _) in &self.events {
                chart
                    .draw_series(DashedLineSeries::new(vec![(*t, v0), (*t, v1)], 6, 4, EVENT.stroke_width(1)))
                    .map_err(e)?;
            }
            for line in lines {
                let c = line.colour;
                for (j, run) in line.runs.iter().enumerate() {
                    let anno = chart.draw_series(LineSeries::new(run.clone(), c.stroke_width(2))).map_err(e)?;
                    if j == 0 && !line.name.is_empty() {
                        anno.label(line.name.as_str())
                            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
                    }
                }
            }
            if fonts.on && lines.iter().any(|l| !l.name.is_empty()) {
                let pts = lines.iter().flat_map(|l| l.runs.iter().flatten().copied());
                chart
                    .configure_series_labels()
                    .position(emptiest_corner(pts, self.time, (v0, v1)))
                    .label_font(fonts.style(13))
                    .background_style(WHITE.mix(0.85))
                    .border_style(GRID_BOLD)
                    .draw()
                    .map_err(e)?;
            }
            if k == 0 {
                top_px = Some(self.events.iter().map(|(t, _)| chart.backend_coord(&(*t, v1))).collect());
            }
        }

        // Event labels in the band above the top panel, staggered on two rows when they crowd.
        if let (true, Some(px)) = (band > 0, top_px) {
            let (width, _) = root.dim_in_pixel();
            let mut order: Vec<usize> = (0..self.events.len()).collect();
            order.sort_by(|&a, &b| px[a].0.cmp(&px[b].0));
            let mut row_end = [i32::MIN; 2];
            for i in order {
                let (x, y_top) = px[i];
                let label = &self.events[i].1;
                let (w, _) = root.estimate_text_size(label, &label_style).map_err(e)?;
                let w = w as i32;
                let right_room = x + 4 + w < width as i32 - 2;
                let (x0, x1) = if right_room { (x + 4, x + 4 + w) } else { (x - 4 - w, x - 4) };
                let row = (0..2).find(|&r| row_end[r] < x0 - 6).unwrap_or(if row_end[0] <= row_end[1] { 0 } else { 1 });
                row_end[row] = row_end[row].max(x1);
                let y = y_top - band as i32 + 2 + 16 * row as i32;
                let style = label_style.clone().color(&EVENT);
                root.draw(&Text::new(label.clone(), (x0, y), style)).map_err(e)?;
                root.draw(&PathElement::new(vec![(x, y + 2), (x, y_top)], EVENT.stroke_width(1))).map_err(e)?;
            }
        }
        Ok(())
    }
}

/// Vertical range of a panel: its finite values padded by 5 %, starting at 0 when nothing is
/// negative (norms and speeds), 0..1 when the panel has nothing to draw.
fn value_range(b: &Bounds) -> (f64, f64) {
    if b.is_empty() {
        return (0.0, 1.0);
    }
    let (mut lo, hi) = (b.lo.0, b.hi.0);
    if lo >= 0.0 {
        lo = 0.0;
    }
    if hi - lo <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        let h = if hi.abs() > 0.0 { 0.1 * hi.abs() } else { 1.0 };
        return (lo - h, hi + h);
    }
    let pad = 0.05 * (hi - lo);
    (if lo == 0.0 { 0.0 } else { lo - pad }, hi + pad)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn out_dir() -> PathBuf {
        let dir = std::env::temp_dir().join(format!("reach_plot_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Checks the PNG signature and IHDR size, and that the file is not a uniform image.
    fn check_png(path: &Path, w: u32, h: u32) {
        let bytes = std::fs::read(path).unwrap();
        assert!(bytes.len() > 33, "{} too short", path.display());
        assert_eq!(&bytes[..8], &[0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a]);
        assert_eq!(&bytes[12..16], b"IHDR");
        let width = u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]);
        let height = u32::from_be_bytes([bytes[20], bytes[21], bytes[22], bytes[23]]);
        assert_eq!((width, height), (w, h));
        let mut seen = [false; 256];
        for &b in &bytes {
            seen[b as usize] = true;
        }
        assert!(seen.iter().filter(|&&s| s).count() > 200, "too few distinct bytes: uniform image?");
        assert!(bytes.len() > 5000, "{} bytes: uniform image?", bytes.len());
    }

    /// Renders into memory and returns the RGB pixels.
    fn render_top(view: &TopView<'_>, fonts: Fonts) -> Vec<u8> {
        let (w, h) = TOP_VIEW_SIZE;
        let mut buf = vec![0u8; (w * h * 3) as usize];
        let scene = TopScene::new(view, Path::new("mem")).unwrap();
        {
            let root = BitMapBackend::with_buffer(&mut buf, TOP_VIEW_SIZE).into_drawing_area();
            scene.draw(&root, view.title, fonts, Path::new("mem")).unwrap();
            root.present().unwrap();
        }
        buf
    }

    fn render_states(view: &StatesView<'_>, fonts: Fonts) -> (Vec<u8>, (u32, u32)) {
        let scene = StatesScene::new(view, Path::new("mem")).unwrap();
        let size = scene.size();
        let mut buf = vec![0u8; (size.0 * size.1 * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
            scene.draw(&root, view, fonts, Path::new("mem")).unwrap();
            root.present().unwrap();
        }
        (buf, size)
    }

    /// Pixels of exactly one colour: (count, min x, max x, min y, max y).
    fn colour_box(buf: &[u8], width: u32, c: RGBColor) -> (usize, u32, u32, u32, u32) {
        let mut r = (0, u32::MAX, 0, u32::MAX, 0);
        for (i, px) in buf.chunks(3).enumerate() {
            if px == [c.0, c.1, c.2] {
                let (x, y) = (i as u32 % width, i as u32 / width);
                r = (r.0 + 1, r.1.min(x), r.2.max(x), r.3.min(y), r.4.max(y));
            }
        }
        r
    }

    fn distinct_colours(buf: &[u8]) -> usize {
        let mut v: Vec<[u8; 3]> = buf.chunks(3).map(|p| [p[0], p[1], p[2]]).collect();
        v.sort_unstable();
        v.dedup();
        v.len()
    }

    /// Palm path, predictions, obstacles, via points and target of a test scene.
    type Scene = (Vec<[f64; 3]>, Vec<Vec<[f64; 3]>>, Vec<ObstacleDisc>, Vec<[f64; 3]>, TargetDisc);

    /// A reach from the right of the table, curving around a tagged obstacle to a target on the
    /// far left, with two predictions and a via point.
    fn scene() -> Scene {
        let palm: Vec<[f64; 3]> = (0..=100)
            .map(|i| {
                let s = i as f64 / 100.0;
                let x = -0.18 - 0.22 * s;
                let y = 0.22 - 0.30 * s + 0.12 * (std::f64::consts::PI * s).sin();
                if i == 37 {
                    [f64::NAN, y, 0.05]
                } else {
                    [x, y, 0.05]
                }
            })
            .collect();
        let predicted = vec![
            (0..=50).map(|i| i as f64 / 50.0).map(|s| [-0.18 - 0.22 * s, 0.22 - 0.30 * s, 0.05]).collect(),
            (0..=50)
                .map(|i| i as f64 / 50.0)
                .map(|s| [-0.18 - 0.22 * s, 0.22 - 0.30 * s + 0.14 * (std::f64::consts::PI * s).sin(), 0.05])
                .collect(),
        ];
        let obstacles = vec![
            ObstacleDisc {
                label: "cup".into(),
                centre: [-0.30, 0.06, 0.05],
                radius: 0.035,
                margin: 0.03,
                tagged: true,
            },
            ObstacleDisc {
                label: "box".into(),
                centre: [-0.36, 0.22, 0.05],
                radius: 0.03,
                margin: 0.03,
                tagged: false,
            },
            ObstacleDisc {
                label: "bad".into(),
                centre: [f64::NAN, 0.0, 0.0],
                radius: 0.03,
                margin: 0.0,
                tagged: false,
            },
        ];
        let via = vec![[-0.27, 0.21, 0.05]];
        let target = TargetDisc { centre: [-0.40, -0.08, 0.05], radius: 0.025 };
        (palm, predicted, obstacles, via, target)
    }

    #[test]
    fn top_view_png() {
        let (palm, predicted, obstacles, via, target) = scene();
        let view = TopView {
            title: "reach around a cup (top view)",
            palm_path: &palm,
            predicted_paths: &predicted,
            obstacles: &obstacles,
            via_points: &via,
            approach_points: &[[-0.27, 0.05, 0.05]],
            target: Some(target),
        };
        let p = out_dir().join("top_view.png");
        let _ = std::fs::remove_file(&p);
        plot_top_view(&view, &p).unwrap();
        check_png(&p, 900, 700);
    }

    #[test]
    fn top_view_orientation_and_equal_scale() {
        // Tagged obstacle far (x = -0.5) on the robot's left (y = -0.2); untagged one near
        // (x = -0.1) on the right (y = +0.2); both radius 5 cm.
        let obstacles = vec![
            ObstacleDisc {
                label: "far-left".into(),
                centre: [-0.5, -0.2, 0.0],
                radius: 0.05,
                margin: 0.0,
                tagged: true,
            },
            ObstacleDisc {
                label: "near-right".into(),
                centre: [-0.1, 0.2, 0.0],
                radius: 0.05,
                margin: 0.0,
                tagged: false,
            },
        ];
        let view = TopView {
            title: "",
            palm_path: &[],
            predicted_paths: &[],
            obstacles: &obstacles,
            via_points: &[],
            approach_points: &[],
            target: None,
        };
        // A family no font is registered under: any attempt to draw text would fail.
        let buf = render_top(&view, Fonts { family: "reach-plot-missing-font", on: false });
        let w = TOP_VIEW_SIZE.0;
        let (nt, tx0, tx1, ty0, ty1) = colour_box(&buf, w, TAGGED);
        let (ng, gx0, gx1, gy0, gy1) = colour_box(&buf, w, OBSTACLE);
        assert!(nt > 500 && ng > 500, "{nt} {ng}");
        // Far-left disc is up and to the left of the near-right one.
        assert!(tx1 < gx0, "tagged {tx0}..{tx1}, grey {gx0}..{gx1}");
        assert!(ty1 < gy0, "tagged {ty0}..{ty1}, grey {gy0}..{gy1}");
        // Equal scale: the discs are round, and the 0.4 m offsets are the same length both ways.
        let (dw, dh) = (tx1 - tx0, ty1 - ty0);
        assert!(dw.abs_diff(dh) <= 2, "disc {dw}×{dh}");
        let (ox, oy) = (gx0 - tx0, gy0 - ty0);
        assert!(ox.abs_diff(oy) <= 2, "offsets {ox}, {oy}");
    }

    #[test]
    fn top_view_without_font_draws_geometry() {
        let (palm, predicted, obstacles, via, target) = scene();
        let view = TopView {
            title: "no text",
            palm_path: &palm,
            predicted_paths: &predicted,
            obstacles: &obstacles,
            via_points: &via,
            approach_points: &[],
            target: Some(target),
        };
        let buf = render_top(&view, Fonts { family: "reach-plot-missing-font", on: false });
        assert!(distinct_colours(&buf) > 10);
        assert!(colour_box(&buf, TOP_VIEW_SIZE.0, PALM).0 > 300);
        assert!(colour_box(&buf, TOP_VIEW_SIZE.0, VIA).0 > 10);
        // The same through a file.
        let p = out_dir().join("top_view_no_font.png");
        let _ = std::fs::remove_file(&p);
        let root = BitMapBackend::new(&p, TOP_VIEW_SIZE).into_drawing_area();
        let scene = TopScene::new(&view, &p).unwrap();
        scene.draw(&root, view.title, Fonts { family: "reach-plot-missing-font", on: false }, &p).unwrap();
        root.present().unwrap();
        check_png(&p, 900, 700);
    }

    fn states_panels() -> Vec<Panel> {
        let t: Vec<f64> = (0..=400).map(|i| i as f64 * 0.02).collect();
        let decay = |a: f64, k: f64| -> Vec<f64> { t.iter().map(|&s| a * (-k * s).exp()).collect() };
        let mut eye = decay(180.0, 1.5);
        eye[10] = f64::NAN;
        let speed: Vec<f64> = t.iter().map(|&s| 0.25 * s * (-0.8 * s).exp() + 0.02 * (6.0 * s).sin().abs()).collect();
        vec![
            Panel {
                label: "eye |ξe| [px]".into(),
                series: vec![Series { name: "|ξe|".into(), t: t.clone(), values: eye }],
            },
            Panel {
                label: "arm |ξa| [m]".into(),
                series: vec![
                    Series { name: "|ξa|".into(), t: t.clone(), values: decay(0.35, 0.7) },
                    Series { name: "|ξa*| (desired)".into(), t: t.clone(), values: decay(0.33, 0.8) },
                    Series { name: "all NaN".into(), t: vec![0.0, 1.0], values: vec![f64::NAN, f64::NAN] },
                ],
            },
            Panel {
                label: "hand |ξh| [rad]".into(),
                series: vec![Series { name: "|ξh|".into(), t: t.clone(), values: decay(1.2, 0.5) }],
            },
            Panel { label: "palm speed [m/s]".into(), series: vec![Series { name: "speed".into(), t, values: speed }] },
        ]
    }

    fn states_events() -> Vec<(f64, String)> {
        vec![
            (2.5, "segment 2".into()),
            (2.8, "perturbation".into()),
            (6.4, "grasp".into()),
            (7.95, "end of run".into()),
            (f64::NAN, "ignored".into()),
        ]
    }

    #[test]
    fn states_png() {
        let panels = states_panels();
        let events = states_events();
        let view = StatesView { title: "reach: states of the coupled DS", panels: &panels, events: &events };
        let p = out_dir().join("states.png");
        let _ = std::fs::remove_file(&p);
        plot_states(&view, &p).unwrap();
        check_png(&p, 900, 1000);
        let one = [panels[2].clone()];
        let q = out_dir().join("states_one.png");
        plot_states(&StatesView { title: "one panel", panels: &one, events: &[] }, &q).unwrap();
        check_png(&q, 900, 250);
    }

    #[test]
    fn states_without_font_draws_geometry() {
        let panels = states_panels();
        let events = states_events();
        let view = StatesView { title: "no text", panels: &panels, events: &events };
        let (buf, size) = render_states(&view, Fonts { family: "reach-plot-missing-font", on: false });
        assert_eq!(size, (900, 1000));
        assert!(distinct_colours(&buf) > 5);
        assert!(colour_box(&buf, size.0, SERIES_COLOURS[0]).0 > 300);
        assert!(colour_box(&buf, size.0, SERIES_COLOURS[1]).0 > 100);
        assert!(colour_box(&buf, size.0, EVENT).0 > 100);
        let p = out_dir().join("states_no_font.png");
        let _ = std::fs::remove_file(&p);
        let scene = StatesScene::new(&view, &p).unwrap();
        let root = BitMapBackend::new(&p, scene.size()).into_drawing_area();
        scene.draw(&root, &view, Fonts { family: "reach-plot-missing-font", on: false }, &p).unwrap();
        root.present().unwrap();
        check_png(&p, 900, 1000);
    }

    #[test]
    fn bad_input_is_an_error() {
        let dir = out_dir();
        // Length mismatch names the series and writes no file.
        let p = dir.join("mismatch.png");
        let _ = std::fs::remove_file(&p);
        let panels = vec![Panel {
            label: "arm |ξa| [m]".into(),
            series: vec![Series { name: "short".into(), t: vec![0.0, 1.0, 2.0], values: vec![1.0, 2.0] }],
        }];
        let err = plot_states(&StatesView { title: "", panels: &panels, events: &[] }, &p).unwrap_err();
        assert!(matches!(&err, PlotError::LengthMismatch { series, times: 3, values: 2, .. } if series == "short"));
        assert!(err.to_string().contains("short"), "{err}");
        assert!(!p.exists());

        // Nothing drawable.
        let nan_panels = vec![Panel {
            label: "eye".into(),
            series: vec![Series { name: "nan".into(), t: vec![0.0, f64::INFINITY], values: vec![f64::NAN, 1.0] }],
        }];
        let events = [(1.0, "grasp".to_string())];
        let err = plot_states(&StatesView { title: "", panels: &nan_panels, events: &events }, &p).unwrap_err();
        assert!(matches!(err, PlotError::NonFinite { .. }), "{err}");
        let err = plot_states(&StatesView { title: "", panels: &[], events: &[] }, &p).unwrap_err();
        assert!(matches!(err, PlotError::Empty { .. }), "{err}");
        let empty_series = vec![Panel { label: "eye".into(), series: vec![] }];
        let err = plot_states(&StatesView { title: "", panels: &empty_series, events: &[] }, &p).unwrap_err();
        assert!(matches!(err, PlotError::Empty { .. }), "{err}");
        assert!(err.to_string().contains("mismatch.png"), "{err}");

        let empty = TopView {
            title: "",
            palm_path: &[],
            predicted_paths: &[],
            obstacles: &[],
            via_points: &[],
            approach_points: &[],
            target: None,
        };
        let err = plot_top_view(&empty, &p).unwrap_err();
        assert!(matches!(err, PlotError::Empty { .. }), "{err}");
        let nan_palm = [[f64::NAN, 0.0, 0.0], [0.0, f64::INFINITY, 0.0]];
        let nan_target = TargetDisc { centre: [f64::NAN, 0.0, 0.0], radius: 0.02 };
        let nan_view = TopView { palm_path: &nan_palm, target: Some(nan_target), ..empty };
        let err = plot_top_view(&nan_view, &p).unwrap_err();
        assert!(matches!(err, PlotError::NonFinite { .. }), "{err}");
        assert!(!p.exists());

        // Unwritable destination: a drawing error naming the file.
        let bad = dir.join("no_such_dir").join("top.png");
        let palm = [[-0.2, 0.0, 0.0], [-0.3, 0.1, 0.0]];
        let err = plot_top_view(&TopView { palm_path: &palm, ..empty }, &bad).unwrap_err();
        assert!(matches!(err, PlotError::Draw { .. }), "{err}");
        assert!(err.to_string().contains("no_such_dir"), "{err}");
    }
}
