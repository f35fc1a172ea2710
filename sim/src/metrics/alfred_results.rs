//! The results file ALFRED's `models/eval/eval_task.py` writes, from Hearth's outcomes: every
//! episode's entry under `successes` or `failures`, and `results` overall and per task type with
//! fractions under ALFRED's nested keys, so ALFRED's own tooling reads Hearth's evaluations.

use std::collections::BTreeMap;

use serde_json::{Value, json};

use super::{EpisodeOutcome, SplitMetrics, path_weight};

/// One episode as ALFRED logs it; `goal` is the goal instruction it was given.
fn entry(o: &EpisodeOutcome, goal: &str) -> Value {
    let l = o.expert_actions as f64;
    let w = path_weight(o.expert_actions, o.steps);
    let pc = o.gc_ratio();
    let s_spl = f64::from(u8::from(o.success)) * w;
    let repeat_idx = o
        .task_id
        .rsplit_once("_ann")
        .and_then(|(_, k)| k.parse::<usize>().ok())
        .unwrap_or(0);
    json!({
        "trial": o.task_id,
        "type": o.task_type.name(),
        "repeat_idx": repeat_idx,
        "goal_instr": goal,
        "completed_postconditions": o.gc_met,
        "total_postconditions": o.gc_total,
        "postcondition_success": pc,
        "success_spl": s_spl,
        "path_weighted_success_spl": s_spl * l,
        "postcondition_spl": pc * w,
        "path_weighted_postcondition_spl": pc * w * l,
        "path_len_weight": o.expert_actions,
    })
}

/// ALFRED's `get_metrics` over `outcomes`.
fn metrics<'a>(outcomes: impl IntoIterator<Item = &'a EpisodeOutcome>) -> Value {
    let (mut n, mut s, mut met, mut total, mut lsum, mut plwsr, mut plwpc) =
        (0usize, 0usize, 0u64, 0u64, 0f64, 0f64, 0f64);
    for o in outcomes {
        let (l, w) = (
            o.expert_actions as f64,
            path_weight(o.expert_actions, o.steps),
        );
        n += 1;
        s += usize::from(o.success);
        met += u64::from(o.gc_met);
        total += u64::from(o.gc_total);
        lsum += l;
        plwsr += f64::from(u8::from(o.success)) * w * l;
        plwpc += o.gc_ratio() * w * l;
    }
    let frac = |a: f64, b: f64| if b > 0.0 { a / b } else { 0.0 };
    json!({
        "success": {"num_successes": s, "num_evals": n, "success_rate": frac(s as f64, n as f64)},
        "postcondition_success": {
            "completed_postconditions": met,
            "total_postconditions": total,
            "postcondition_success_rate": frac(met as f64, total as f64),
        },
        "path_length_weighted_success_rate": frac(plwsr, lsum),
        "path_length_weighted_postcondition_success_rate": frac(plwpc, lsum),
    })
}

/// ALFRED's results file for `m`; `goals` maps task ids to the goal instruction each episode
/// was given (missing ones are written empty).
pub fn alfred_results(m: &SplitMetrics, goals: &BTreeMap<String, String>) -> Value {
    let goal = |o: &EpisodeOutcome| goals.get(&o.task_id).map(String::as_str).unwrap_or("");
    let (succ, fail): (Vec<&EpisodeOutcome>, Vec<&EpisodeOutcome>) =
        m.outcomes.iter().partition(|o| o.success);
    let mut results = serde_json::Map::new();
    results.insert("all".into(), metrics(&m.outcomes));
    for t in crate::task::TaskType::ALL {
        let of_type: Vec<&EpisodeOutcome> =
            m.outcomes.iter().filter(|o| o.task_type == t).collect();
        let value = if of_type.is_empty() {
            json!({})
        } else {
            metrics(of_type)
        };
        results.insert(t.name().into(), value);
    }
    json!({
        "successes": succ.iter().map(|o| entry(o, goal(o))).collect::<Vec<_>>(),
        "failures": fail.iter().map(|o| entry(o, goal(o))).collect::<Vec<_>>(),
        "results": results,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::StopReason;
    use crate::task::TaskType;

    fn outcome(id: &str, success: bool, met: u32, steps: usize) -> EpisodeOutcome {
        EpisodeOutcome {
            task_id: id.into(),
            task_type: TaskType::PickAndPlaceSimple,
            scene: "kitchen_1".into(),
            success,
            gc_met: met,
            gc_total: 2,
            expert_actions: 10,
            steps,
            failures: 0,
            failed_actions: BTreeMap::new(),
            stop: StopReason::Stop,
            all_closed: true,
        }
    }

    #[test]
    fn alfreds_fractions_are_hearths_percentages() {
        let outcomes = vec![outcome("a_ann1", true, 2, 20), outcome("b", false, 1, 5)];
        let m = SplitMetrics::new("valid_seen", "x", outcomes, &[]);
        let r = alfred_results(
            &m,
            &BTreeMap::from([("b".to_string(), "do it".to_string())]),
        );
        let all = &r["results"]["all"];
        assert_eq!(all["success"]["success_rate"], json!(0.5));
        let close = |v: &Value, pct: f64| (v.as_f64().unwrap() * 100.0 - pct).abs() < 1e-9;
        assert!(close(
            &all["postcondition_success"]["postcondition_success_rate"],
            m.gc
        ));
        assert!(close(&all["path_length_weighted_success_rate"], m.plwsr));
        assert!(close(
            &all["path_length_weighted_postcondition_success_rate"],
            m.plwgc
        ));
        assert_eq!(r["successes"][0]["repeat_idx"], json!(1));
        assert_eq!(r["failures"][0]["goal_instr"], json!("do it"));
        assert_eq!(r["results"]["look_at_obj_in_light"], json!({}));
    }
}
