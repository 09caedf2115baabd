//! The study's results per obstacle position and over all trials, each set against the
//! paper's ([`super::people`]) with the acceptance bands of issue 27.

use serde::Serialize;

use super::measures::{Side, TrialMeasures};
use super::people::{self, PeopleSide};
use crate::plan::passing::SAFETY_DISTANCE;

/// The positions whose obstacle is in the hand's way, tagged by the planner as by people
/// (obs7 and obs8 are ignored, seed 002 Fig. 3b).
pub const TAGGED: std::ops::RangeInclusive<usize> = 1..=6;

/// One trial as the study keeps it.
#[derive(Debug, Clone, Serialize)]
pub struct TrialResult {
    /// Obstacle position 1–8.
    pub position: usize,
    pub seed: u64,
    /// Avoidance on (the planner's default) or off (footnote 4).
    pub avoidance: bool,
    /// The run's own verdict: grasped, lifted, held and nothing touched.
    pub success: bool,
    pub obstacle_contact: bool,
    pub target_held: bool,
    pub time_to_grasp_s: Option<f64>,
    pub min_arm_obstacle_m: Option<f64>,
    pub measures: Option<TrialMeasures>,
    pub run_dir: String,
    /// Why the trial gave no run (the demo failed to start, no bag).
    pub error: Option<String>,
}

impl TrialResult {
    /// Held and untouched.
    pub fn grasped_untouched(&self) -> bool {
        self.target_held && !self.obstacle_contact && self.error.is_none()
    }

    /// The speed profile as people's (Fig. 4): a dip below 60 % of the peak so far within 3
    /// cm of the via point when the obstacle is fixated, else one peak in the movement's
    /// middle 80 %.
    pub fn speed_profile_as_people(&self) -> bool {
        let Some(m) = &self.measures else { return false };
        if m.obstacle_fixated {
            m.via_speed_ratio.is_some_and(|r| r < people::VIA_SPEED_DIP)
        } else {
            m.speed_peaks == 1
                && m.peak_share.is_some_and(|s| (people::PEAK_WINDOW.0..=people::PEAK_WINDOW.1).contains(&s))
        }
    }
}

/// min, mean, max.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    pub min: f64,
    pub mean: f64,
    pub max: f64,
}

impl Spread {
    pub fn of(v: &[f64]) -> Option<Spread> {
        (!v.is_empty()).then(|| Spread {
            min: v.iter().copied().fold(f64::INFINITY, f64::min),
            mean: v.iter().sum::<f64>() / v.len() as f64,
            max: v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        })
    }
}

/// One position's trials.
#[derive(Debug, Clone, Serialize)]
pub struct PositionSummary {
    pub position: usize,
    pub trials: usize,
    pub grasped_untouched: usize,
    pub contacts: usize,
    pub anterior: usize,
    pub ventral: usize,
    pub people_side: PeopleSide,
    pub fixated: usize,
    pub people_fixated: f64,
    pub fixated_band: (usize, usize),
    pub least_palm_obstacle_m: Option<Spread>,
    pub speed_profile_as_people: usize,
    pub gaze_exit_lead_s: Option<Spread>,
    pub time_to_grasp_s: Option<Spread>,
}

/// A check of the robot against people.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    pub what: String,
    pub ours: String,
    pub people: String,
    pub pass: bool,
}

/// The whole study.
#[derive(Debug, Clone, Serialize)]
pub struct StudySummary {
    pub positions: Vec<PositionSummary>,
    /// Over the fixated trials with both exits.
    pub gaze_exit_lead_mean_s: Option<f64>,
    pub positive_lead_share: Option<f64>,
    pub exit_correlation: Option<f64>,
    /// Footnote 4 (avoidance off): (position, trials, hits).
    pub without_avoidance: Vec<(usize, usize, usize)>,
    pub checks: Vec<Check>,
}

/// Pearson's r (None for fewer than 3 pairs or no spread).
pub fn correlation(pairs: &[(f64, f64)]) -> Option<f64> {
    let n = pairs.len() as f64;
    if pairs.len() < 3 {
        return None;
    }
    let (mx, my) = (pairs.iter().map(|p| p.0).sum::<f64>() / n, pairs.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = pairs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pairs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let syy: f64 = pairs.iter().map(|p| (p.1 - my).powi(2)).sum();
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

fn position_summary(position: usize, trials: &[&TrialResult]) -> PositionSummary {
    let measures: Vec<&TrialMeasures> = trials.iter().filter_map(|t| t.measures.as_ref()).collect();
    let collect = |f: &dyn Fn(&TrialResult) -> Option<f64>| trials.iter().filter_map(|t| f(t)).collect::<Vec<f64>>();
    PositionSummary {
        position,
        trials: trials.len(),
        grasped_untouched: trials.iter().filter(|t| t.grasped_untouched()).count(),
        contacts: trials.iter().filter(|t| t.obstacle_contact).count(),
        anterior: measures.iter().filter(|m| m.side == Some(Side::Anterior)).count(),
        ventral: measures.iter().filter(|m| m.side == Some(Side::Ventral)).count(),
        people_side: people::SIDE[position - 1],
        fixated: measures.iter().filter(|m| m.obstacle_fixated).count(),
        people_fixated: people::FIXATED[position - 1],
        fixated_band: people::fixated_band(position, trials.len()),
        least_palm_obstacle_m: Spread::of(&collect(&|t| t.measures.as_ref()?.least_palm_obstacle_m)),
        speed_profile_as_people: trials.iter().filter(|t| t.speed_profile_as_people()).count(),
        gaze_exit_lead_s: Spread::of(&collect(&|t| {
            let m = t.measures.as_ref()?;
            m.obstacle_fixated.then_some(m.gaze_exit_lead_s).flatten()
        })),
        time_to_grasp_s: Spread::of(&collect(&|t| t.time_to_grasp_s)),
    }
}

fn cm(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{:.1}", v * 100.0))
}

/// Summarises the trials (both conditions; the footnote-4 ones count only there).
pub fn summarise(trials: &[TrialResult]) -> StudySummary {
    let with: Vec<&TrialResult> = trials.iter().filter(|t| t.avoidance).collect();
    let mut positions: Vec<usize> = with.iter().map(|t| t.position).collect();
    positions.sort_unstable();
    positions.dedup();
    let per: Vec<PositionSummary> = positions
        .iter()
        .map(|&p| position_summary(p, &with.iter().copied().filter(|t| t.position == p).collect::<Vec<_>>()))
        .collect();
    let exits: Vec<(f64, f64)> = with
        .iter()
        .filter_map(|t| t.measures.as_ref())
        .filter(|m| m.obstacle_fixated)
        .filter_map(|m| m.gaze_exit_s.zip(m.arm_exit_s))
        .collect();
    let leads: Vec<f64> = exits.iter().map(|(g, a)| a - g).collect();
    let lead_mean = (!leads.is_empty()).then(|| leads.iter().sum::<f64>() / leads.len() as f64);
    let positive = (!leads.is_empty()).then(|| leads.iter().filter(|l| **l > 0.0).count() as f64 / leads.len() as f64);
    let r = correlation(&exits);
    let mut without: Vec<(usize, usize, usize)> = Vec::new();
    for t in trials.iter().filter(|t| !t.avoidance) {
        match without.iter_mut().find(|w| w.0 == t.position) {
            Some(w) => {
                w.1 += 1;
                w.2 += usize::from(t.obstacle_contact);
            }
            None => without.push((t.position, 1, usize::from(t.obstacle_contact))),
        }
    }
    without.sort_unstable();
    let mut checks = Vec::new();
    for p in &per {
        let (lo, hi) = p.fixated_band;
        checks.push(Check {
            what: format!("obs{}: obstacle fixated", p.position),
            ours: format!("{} of {}", p.fixated, p.trials),
            people: format!("{:.0} % ({lo}–{hi} of {})", p.people_fixated * 100.0, p.trials),
            pass: (lo..=hi).contains(&p.fixated),
        });
        let side_ok = match p.people_side {
            PeopleSide::Anterior => p.anterior == p.trials,
            PeopleSide::Ventral => p.ventral == p.trials,
            PeopleSide::Either => p.anterior + p.ventral == p.trials,
        };
        checks.push(Check {
            what: format!("obs{}: side", p.position),
            ours: format!("{} anterior, {} ventral", p.anterior, p.ventral),
            people: format!("{:?}", p.people_side).to_lowercase(),
            pass: side_ok,
        });
        let d = p.least_palm_obstacle_m;
        let (d_ok, d_people) = if TAGGED.contains(&p.position) {
            let ok = d.is_some_and(|d| {
                (d.min - SAFETY_DISTANCE).abs() <= people::DISTANCE_BAND
                    && (d.max - SAFETY_DISTANCE).abs() <= people::DISTANCE_BAND
            });
            (ok, format!("d_safety {:.1} ± {:.0} cm", SAFETY_DISTANCE * 100.0, people::DISTANCE_BAND * 100.0))
        } else {
            (
                d.is_some_and(|d| d.min > SAFETY_DISTANCE),
                format!("more than d_safety {:.1} cm", SAFETY_DISTANCE * 100.0),
            )
        };
        checks.push(Check {
            what: format!("obs{}: least palm–obstacle distance [cm]", p.position),
            ours: d.map_or("-".into(), |d| format!("{} ({}–{})", cm(Some(d.mean)), cm(Some(d.min)), cm(Some(d.max)))),
            people: d_people,
            pass: d_ok,
        });
        checks.push(Check {
            what: format!("obs{}: speed profile (dip at the via point when fixated, else one peak)", p.position),
            ours: format!("{} of {}", p.speed_profile_as_people, p.trials),
            people: "all".into(),
            pass: p.speed_profile_as_people == p.trials,
        });
        checks.push(Check {
            what: format!("obs{}: grasped, lifted, held, untouched", p.position),
            ours: format!("{} of {}", p.grasped_untouched, p.trials),
            people: "all".into(),
            pass: p.grasped_untouched == p.trials,
        });
    }
    checks.push(Check {
        what: "gaze exit lead over the fixated trials [s]".into(),
        ours: lead_mean.map_or("-".into(), |l| format!("{l:+.3}")),
        people: format!(
            "{:+.2} ± {:.2} (band {:.2}–{:.2})",
            people::GAZE_EXIT_LEAD.0,
            people::GAZE_EXIT_LEAD.1,
            people::LEAD_BAND.0,
            people::LEAD_BAND.1
        ),
        pass: lead_mean.is_some_and(|l| (people::LEAD_BAND.0..=people::LEAD_BAND.1).contains(&l)),
    });
    checks.push(Check {
        what: "share of fixated trials in which the gaze leaves first".into(),
        ours: positive.map_or("-".into(), |s| format!("{:.0} %", s * 100.0)),
        people: format!("≥ {:.0} %", people::POSITIVE_LEAD_SHARE * 100.0),
        pass: positive.is_some_and(|s| s >= people::POSITIVE_LEAD_SHARE),
    });
    checks.push(Check {
        what: "correlation of gaze exit and arm exit times".into(),
        ours: r.map_or("-".into(), |r| format!("r = {r:.2}")),
        people: format!("r = {:.2} (≥ {:.1})", people::EXIT_CORRELATION, people::MIN_CORRELATION),
        pass: r.is_some_and(|r| r >= people::MIN_CORRELATION),
    });
    for &(p, n, hits) in &without {
        let (lo, hi) = people::hit_band(p, n);
        checks.push(Check {
            what: format!("obs{p} without avoidance: obstacle hit"),
            ours: format!("{hits} of {n}"),
            people: format!("{:.0} % ({lo}–{hi} of {n})", people::HIT_WITHOUT_AVOIDANCE[p - 1] * 100.0),
            pass: (lo..=hi).contains(&hits),
        });
    }
    StudySummary {
        positions: per,
        gaze_exit_lead_mean_s: lead_mean,
        positive_lead_share: positive,
        exit_correlation: r,
        without_avoidance: without,
        checks,
    }
}

/// The summary as markdown: the table per position beside people's, then every check.
pub fn markdown(s: &StudySummary) -> String {
    let mut out = String::from(
        "| position | trials | grasped, untouched | side: ant. / ven. | people's side | obstacle fixated | people (band) | least palm–obstacle [cm] mean (min–max) | speed profile as people's | gaze exit lead [s] | time to grasp [s] |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for p in &s.positions {
        let spread = |d: Option<Spread>, k: f64, digits: usize| {
            d.map_or("-".to_string(), |d| {
                format!("{:.*} ({:.*}–{:.*})", digits, d.mean * k, digits, d.min * k, digits, d.max * k)
            })
        };
        out.push_str(&format!(
            "| obs{} | {} | {} | {} / {} | {} | {} | {:.0} % ({}–{}) | {} | {} | {} | {} |\n",
            p.position,
            p.trials,
            p.grasped_untouched,
            p.anterior,
            p.ventral,
            format!("{:?}", p.people_side).to_lowercase(),
            p.fixated,
            p.people_fixated * 100.0,
            p.fixated_band.0,
            p.fixated_band.1,
            spread(p.least_palm_obstacle_m, 100.0, 1),
            p.speed_profile_as_people,
            spread(p.gaze_exit_lead_s, 1.0, 2),
            spread(p.time_to_grasp_s, 1.0, 2),
        ));
    }
    if !s.without_avoidance.is_empty() {
        out.push_str(
            "\nWithout avoidance (footnote 4): obstacle hit in\n\n| position | ours | people |\n|---|---|---|\n",
        );
        for &(p, n, hits) in &s.without_avoidance {
            out.push_str(&format!(
                "| obs{p} | {hits} of {n} | {:.0} % |\n",
                people::HIT_WITHOUT_AVOIDANCE[p - 1] * 100.0
            ));
        }
    }
    out.push_str("\n| check | ours | people | met |\n|---|---|---|---|\n");
    for c in &s.checks {
        out.push_str(&format!("| {} | {} | {} | {} |\n", c.what, c.ours, c.people, if c.pass { "yes" } else { "no" }));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(position: usize, fixated: bool, exits: (f64, f64), side: Side) -> TrialResult {
        TrialResult {
            position,
            seed: 1,
            avoidance: true,
            success: true,
            obstacle_contact: false,
            target_held: true,
            time_to_grasp_s: Some(2.0),
            min_arm_obstacle_m: Some(0.03),
            measures: Some(TrialMeasures {
                side: Some(side),
                obstacle_fixated: fixated,
                obstacle_fixations: usize::from(fixated),
                least_palm_obstacle_m: Some(SAFETY_DISTANCE + 0.002),
                arm_exit_s: Some(exits.1),
                gaze_exit_s: Some(exits.0),
                gaze_exit_lead_s: Some(exits.1 - exits.0),
                movement_onset_s: Some(0.3),
                movement_end_s: Some(2.0),
                speed_peaks: 2,
                peak_share: Some(0.3),
                via_speed_ratio: Some(0.4),
                speed_profile: vec![],
                fixations: vec![],
            }),
            run_dir: String::new(),
            error: None,
        }
    }

    #[test]
    fn the_checks_follow_the_trials() {
        let trials: Vec<TrialResult> =
            (0..4).map(|k| trial(1, true, (1.0 + 0.1 * k as f64, 1.2 + 0.1 * k as f64), Side::Anterior)).collect();
        let s = summarise(&trials);
        let check = |what: &str| s.checks.iter().find(|c| c.what.starts_with(what)).unwrap().pass;
        assert!(check("obs1: obstacle fixated") && check("obs1: side") && check("obs1: least"));
        assert!((s.gaze_exit_lead_mean_s.unwrap() - 0.2).abs() < 1e-9);
        assert!(check("gaze exit lead") && check("share of fixated"));
        assert!(check("correlation"), "exits that move together by the same lead: r = 1");
        let mut late = trials.clone();
        late[0].measures.as_mut().unwrap().side = Some(Side::Ventral);
        late[1].measures.as_mut().unwrap().obstacle_fixated = false;
        let s = summarise(&late);
        assert!(!s.checks.iter().find(|c| c.what == "obs1: side").unwrap().pass);
        assert!(markdown(&s).contains("| obs1 | 4 | 4 | 3 / 1 |"), "{}", markdown(&s));
    }

    #[test]
    fn pearsons_r_of_a_line_is_one() {
        assert!((correlation(&[(0.0, 1.0), (1.0, 3.0), (2.0, 5.0)]).unwrap() - 1.0).abs() < 1e-12);
        assert!(correlation(&[(0.0, 1.0), (1.0, 1.0), (2.0, 1.0)]).is_none());
    }
}
