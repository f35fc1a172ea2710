//! Metrics over a split, overall, per task type and per subgoal type.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::{EpisodeOutcome, path_weight};

/// SR, GC, PLWSR and PLWGC in percent over some episodes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MetricSet {
    pub episodes: usize,
    /// Success rate: share of episodes with every goal condition met.
    pub sr: f64,
    /// Goal conditions met over goal conditions counted, summed over episodes (not a mean of
    /// per-episode ratios).
    pub gc: f64,
    /// Σ s·w·L* / Σ L*, w the path weight.
    pub plwsr: f64,
    /// Σ gc·w·L* / Σ L*.
    pub plwgc: f64,
}

impl MetricSet {
    /// The metrics of `outcomes`.
    pub fn of<'a>(outcomes: impl IntoIterator<Item = &'a EpisodeOutcome>) -> MetricSet {
        let (mut n, mut s, mut met, mut total, mut lsum, mut plwsr, mut plwgc) =
            (0usize, 0usize, 0u64, 0u64, 0f64, 0f64, 0f64);
        for o in outcomes {
            n += 1;
            s += usize::from(o.success);
            met += o.gc_met as u64;
            total += o.gc_total as u64;
            let l = o.expert_actions as f64;
            let w = path_weight(o.expert_actions, o.steps);
            lsum += l;
            plwsr += f64::from(u8::from(o.success)) * w * l;
            plwgc += o.gc_ratio() * w * l;
        }
        let pct = hearth_api::percent;
        MetricSet {
            episodes: n,
            sr: pct(s as f64, n as f64),
            gc: pct(met as f64, total as f64),
            plwsr: pct(plwsr, lsum),
            plwgc: pct(plwgc, lsum),
        }
    }
}

/// One subgoal run: the agent takes over from the expert right before subgoal `kind`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SubgoalOutcome {
    /// The subgoal type's name (`PickupObject`).
    pub kind: String,
    /// Whether the agent completed it.
    pub success: bool,
    /// The expert's actions for it, L*.
    pub expert_actions: usize,
    /// The agent's path length t, counted as for episodes.
    pub steps: usize,
}

/// Success of one subgoal type when the agent takes over from the expert right before it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SubgoalRate {
    /// Subgoals of this type evaluated.
    pub subgoals: usize,
    /// Share completed, percent.
    pub sr: f64,
    /// Path-length-weighted SR, percent: Σ s·w·L* / Σ L* over the subgoals, w = L*/max(L*, t)
    /// (ALFRED's per-subgoal evaluation reports it).
    #[serde(default)]
    pub plwsr: f64,
}

/// What `hearth eval` writes to `results.json`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SplitMetrics {
    pub split: String,
    pub agent: String,
    pub episodes: usize,
    pub sr: f64,
    pub gc: f64,
    pub plwsr: f64,
    pub plwgc: f64,
    pub by_task_type: BTreeMap<String, MetricSet>,
    /// Per scene (the dataset's floor plan names).
    #[serde(default)]
    pub by_scene: BTreeMap<String, MetricSet>,
    pub by_subgoal: BTreeMap<String, SubgoalRate>,
    /// Episodes ending with every openable receptacle closed, percent (ALFRED's unchecked rule).
    pub all_closed: f64,
    /// The failed actions of every episode by AI2-THOR's action name.
    #[serde(default)]
    pub failed_actions: BTreeMap<String, usize>,
    /// Every episode's outcome.
    pub outcomes: Vec<EpisodeOutcome>,
}

impl SplitMetrics {
    /// Aggregates episode outcomes and subgoal results (type name, completed).
    pub fn new(
        split: &str,
        agent: &str,
        outcomes: Vec<EpisodeOutcome>,
        subgoals: &[SubgoalOutcome],
    ) -> SplitMetrics {
        let all = MetricSet::of(&outcomes);
        let mut by_task_type = BTreeMap::new();
        for t in crate::task::TaskType::ALL {
            let of_type: Vec<&EpisodeOutcome> =
                outcomes.iter().filter(|o| o.task_type == t).collect();
            if !of_type.is_empty() {
                by_task_type.insert(t.name().to_string(), MetricSet::of(of_type));
            }
        }
        let mut by_scene = BTreeMap::new();
        let scenes: std::collections::BTreeSet<&str> =
            outcomes.iter().map(|o| o.scene.as_str()).collect();
        for scene in scenes {
            let of_scene: Vec<&EpisodeOutcome> =
                outcomes.iter().filter(|o| o.scene == scene).collect();
            by_scene.insert(scene.to_string(), MetricSet::of(of_scene));
        }
        let mut by_subgoal: BTreeMap<String, SubgoalRate> = BTreeMap::new();
        let mut weights: BTreeMap<String, (f64, f64)> = BTreeMap::new();
        for g in subgoals {
            let r = by_subgoal.entry(g.kind.clone()).or_default();
            r.subgoals += 1;
            r.sr += f64::from(u8::from(g.success));
            let (num, den) = weights.entry(g.kind.clone()).or_default();
            let l = g.expert_actions as f64;
            *num += f64::from(u8::from(g.success)) * path_weight(g.expert_actions, g.steps) * l;
            *den += l;
        }
        for (kind, r) in by_subgoal.iter_mut() {
            r.sr = 100.0 * r.sr / r.subgoals as f64;
            let (num, den) = weights[kind];
            r.plwsr = hearth_api::percent(num, den);
        }
        let closed = outcomes.iter().filter(|o| o.all_closed).count();
        let mut failed_actions = BTreeMap::new();
        for (name, n) in outcomes.iter().flat_map(|o| &o.failed_actions) {
            *failed_actions.entry(name.clone()).or_insert(0) += n;
        }
        SplitMetrics {
            split: split.into(),
            agent: agent.into(),
            episodes: all.episodes,
            sr: all.sr,
            gc: all.gc,
            plwsr: all.plwsr,
            plwgc: all.plwgc,
            by_task_type,
            by_scene,
            by_subgoal,
            all_closed: if outcomes.is_empty() {
                0.0
            } else {
                100.0 * closed as f64 / outcomes.len() as f64
            },
            failed_actions,
            outcomes,
        }
    }

    /// The results as a table for people.
    pub fn table(&self) -> String {
        let mut s = format!(
            "{} split, {} agent, {} episodes\n",
            self.split, self.agent, self.episodes
        );
        s += &format!(
            "{:<36} {:>8} {:>7} {:>7} {:>7} {:>7}\n",
            "task type", "episodes", "SR", "GC", "PLWSR", "PLWGC"
        );
        let row = |name: &str, m: &MetricSet| {
            format!(
                "{:<36} {:>8} {:>7.2} {:>7.2} {:>7.2} {:>7.2}\n",
                name, m.episodes, m.sr, m.gc, m.plwsr, m.plwgc
            )
        };
        for (name, m) in &self.by_task_type {
            s += &row(name, m);
        }
        let all = MetricSet {
            episodes: self.episodes,
            sr: self.sr,
            gc: self.gc,
            plwsr: self.plwsr,
            plwgc: self.plwgc,
        };
        s += &row("all", &all);
        if !self.by_scene.is_empty() {
            s += &format!(
                "\n{:<36} {:>8} {:>7} {:>7} {:>7} {:>7}\n",
                "scene", "episodes", "SR", "GC", "PLWSR", "PLWGC"
            );
            for (name, m) in &self.by_scene {
                s += &row(name, m);
            }
        }
        if !self.by_subgoal.is_empty() {
            s += &format!(
                "\n{:<36} {:>8} {:>7} {:>7}\n",
                "subgoal (expert leads up to it)", "subgoals", "SR", "PLWSR"
            );
            for (name, r) in &self.by_subgoal {
                s += &format!(
                    "{:<36} {:>8} {:>7.2} {:>7.2}\n",
                    name, r.subgoals, r.sr, r.plwsr
                );
            }
        }
        s += &format!(
            "\nepisodes ending with every receptacle closed: {:.2}%\n",
            self.all_closed
        );
        if !self.failed_actions.is_empty() {
            s += &format!("failed actions: {}\n", self.failed_actions_line());
        }
        s
    }

    /// The failed actions, most first: `MoveAhead 120, PickupObject 31`.
    pub fn failed_actions_line(&self) -> String {
        let mut by_count: Vec<(&String, &usize)> = self.failed_actions.iter().collect();
        by_count.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
        let parts: Vec<String> = by_count.iter().map(|(k, n)| format!("{k} {n}")).collect();
        parts.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::StopReason;
    use crate::task::TaskType;

    fn outcome(success: bool, met: u32, total: u32, expert: usize, steps: usize) -> EpisodeOutcome {
        EpisodeOutcome {
            task_id: "t".into(),
            task_type: TaskType::PickAndPlaceSimple,
            scene: if success { "a".into() } else { "b".into() },
            success,
            gc_met: met,
            gc_total: total,
            expert_actions: expert,
            steps,
            failures: 0,
            failed_actions: BTreeMap::new(),
            stop: StopReason::Stop,
            all_closed: true,
        }
    }

    #[test]
    fn results_are_reported_per_scene() {
        let o = vec![outcome(true, 3, 3, 10, 20), outcome(false, 1, 2, 30, 1000)];
        let m = SplitMetrics::new("train", "expert", o, &[]);
        assert_eq!(m.by_scene["a"].sr, 100.0);
        assert_eq!(m.by_scene["b"].sr, 0.0);
        assert_eq!(m.by_scene["b"].episodes, 1);
        assert!(m.table().contains("scene "), "{}", m.table());
    }

    #[test]
    fn failed_actions_are_summed_over_the_split_most_first() {
        let mut a = outcome(false, 0, 1, 10, 40);
        a.failed_actions = BTreeMap::from([("MoveAhead".into(), 7), ("PickupObject".into(), 3)]);
        let mut b = outcome(false, 0, 1, 10, 40);
        b.failed_actions = BTreeMap::from([("PickupObject".into(), 6)]);
        let m = SplitMetrics::new("valid_unseen", "mcr", vec![a, b], &[]);
        assert_eq!(m.failed_actions["PickupObject"], 9);
        assert_eq!(m.failed_actions_line(), "PickupObject 9, MoveAhead 7");
        assert!(
            m.table()
                .contains("failed actions: PickupObject 9, MoveAhead 7")
        );
    }

    #[test]
    fn gc_sums_conditions_and_plw_weights_by_expert_length() {
        let o = vec![outcome(true, 3, 3, 10, 20), outcome(false, 1, 2, 30, 1000)];
        let m = MetricSet::of(&o);
        assert_eq!(m.sr, 50.0);
        assert!(
            (m.gc - 80.0).abs() < 1e-9,
            "4 of 5 conditions, not the mean of 100% and 50%"
        );
        // PLWSR = (1 × 0.5 × 10) / 40 = 12.5%; PLWGC adds 0.5 × 0.03 × 30 = 0.45.
        assert!((m.plwsr - 12.5).abs() < 1e-9);
        assert!((m.plwgc - 100.0 * (5.0 + 0.45) / 40.0).abs() < 1e-9);
    }

    #[test]
    fn an_agent_as_short_as_the_expert_scores_full_plw_and_no_episodes_score_zero() {
        let m = MetricSet::of(&[outcome(true, 2, 2, 15, 15), outcome(true, 1, 1, 5, 3)]);
        assert_eq!((m.sr, m.gc, m.plwsr, m.plwgc), (100.0, 100.0, 100.0, 100.0));
        assert_eq!(MetricSet::of(&[]), MetricSet::default());
    }
}
