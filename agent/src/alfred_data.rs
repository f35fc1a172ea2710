//! Readers for ALFRED trajectories in both forms users have: the release tree
//! (`json_2.1.0/<split>/<task>/<trial>/traj_data.json`) and compacted `<split>.jsonl.gz` files.
//! Both become [`Trajectory`]: the subgoals, the interactions' object ids and the annotations.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::AgentError;

/// One high-level step.
#[derive(Clone, Debug, PartialEq)]
pub struct HighStep {
    /// GotoLocation, PickupObject, ..., NoOp.
    pub action: String,
}

/// One low-level step.
#[derive(Clone, Debug, PartialEq)]
pub struct LowStep {
    pub high_idx: usize,
    /// The interacted object's AI2-THOR id, for interactions.
    pub object_id: Option<String>,
}

/// One human annotation.
#[derive(Clone, Debug, PartialEq)]
pub struct Annotation {
    pub task_desc: String,
    pub high_descs: Vec<String>,
}

/// What the language modules need of an ALFRED trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    pub task_id: String,
    pub high: Vec<HighStep>,
    pub low: Vec<LowStep>,
    pub anns: Vec<Annotation>,
}

/// Reads the trajectories of `split` under `data`: a `.jsonl.gz` file, a folder holding
/// `<split>.jsonl.gz`, or a release tree holding `<split>/*/*/traj_data.json` (or `json_2.1.0/...`).
pub fn read_split(data: &Path, split: &str) -> Result<Vec<Trajectory>, AgentError> {
    if data.is_file() {
        return read_jsonl_gz(data);
    }
    let gz = data.join(format!("{split}.jsonl.gz"));
    if gz.is_file() {
        return read_jsonl_gz(&gz);
    }
    for tree in [data.join(split), data.join("json_2.1.0").join(split)] {
        if tree.is_dir() {
            return read_tree(&tree);
        }
    }
    Err(AgentError::Data {
        path: data.display().to_string(),
        line: None,
        message: format!("no {split}.jsonl.gz and no {split}/ release tree here"),
    })
}

/// Reads a compacted `*.jsonl.gz` file, one trajectory per line.
pub fn read_jsonl_gz(path: &Path) -> Result<Vec<Trajectory>, AgentError> {
    let file = std::fs::File::open(path).map_err(|e| AgentError::io(path, e))?;
    let reader = BufReader::new(flate2::read::GzDecoder::new(file));
    let mut out = Vec::new();
    for (n, line) in reader.lines().enumerate() {
        let bad = |message: String| AgentError::Data {
            path: path.display().to_string(),
            line: Some(n + 1),
            message,
        };
        let line = line.map_err(|e| bad(format!("cannot read (truncated or not gzip?): {e}")))?;
        if line.trim().is_empty() {
            continue;
        }
        let raw: RawTrajectory =
            serde_json::from_str(&line).map_err(|e| bad(format!("not JSON: {e}")))?;
        out.push(raw.into_trajectory().map_err(bad)?);
    }
    Ok(out)
}

/// Reads every `traj_data.json` two levels under `dir` (task folder / trial folder), in order.
pub fn read_tree(dir: &Path) -> Result<Vec<Trajectory>, AgentError> {
    let mut files: Vec<PathBuf> = Vec::new();
    for task in std::fs::read_dir(dir).map_err(|e| AgentError::io(dir, e))? {
        let task = task.map_err(|e| AgentError::io(dir, e))?.path();
        if let Ok(trials) = std::fs::read_dir(&task) {
            for trial in trials.flatten() {
                let f = trial.path().join("traj_data.json");
                if f.is_file() {
                    files.push(f);
                }
            }
        }
    }
    files.sort();
    files
        .iter()
        .map(|f| {
            let text = std::fs::read_to_string(f).map_err(|e| AgentError::io(f, e))?;
            let raw: RawTrajectory = serde_json::from_str(&text).map_err(|e| AgentError::Data {
                path: f.display().to_string(),
                line: Some(e.line()),
                message: e.to_string(),
            })?;
            raw.into_trajectory().map_err(|message| AgentError::Data {
                path: f.display().to_string(),
                line: None,
                message,
            })
        })
        .collect()
}

/// Either layout: compacted (`high_pddl`, `low_actions`, `anns` at the top) or the release's
/// (`plan.high_pddl[].discrete_action`, `turk_annotations.anns`).
/// A trajectory as either form writes it: the release tree nests the subgoals and actions under
/// `plan` and the annotations under `turk_annotations`, the compacted lines hold them at the top
/// level. Only what the language modules read is typed; the rest is ignored.
#[derive(Deserialize)]
struct RawTrajectory {
    #[serde(default)]
    task_id: String,
    plan: Option<RawPlan>,
    high_pddl: Option<Vec<RawHigh>>,
    low_actions: Option<Vec<RawLow>>,
    anns: Option<Vec<RawAnnotation>>,
    turk_annotations: Option<RawTurk>,
}

#[derive(Deserialize)]
struct RawPlan {
    high_pddl: Option<Vec<RawHigh>>,
    low_actions: Option<Vec<RawLow>>,
}

/// A subgoal: `action` in the compacted form, `discrete_action.action` in the release tree.
#[derive(Deserialize)]
struct RawHigh {
    action: Option<String>,
    discrete_action: Option<RawDiscrete>,
}

#[derive(Deserialize)]
struct RawDiscrete {
    action: Option<String>,
}

#[derive(Deserialize)]
struct RawLow {
    high_idx: Option<usize>,
    api_action: Option<RawApiAction>,
}

#[derive(Deserialize)]
struct RawApiAction {
    #[serde(rename = "objectId")]
    object_id: Option<String>,
}

#[derive(Deserialize)]
struct RawTurk {
    anns: Option<Vec<RawAnnotation>>,
}

#[derive(Deserialize)]
struct RawAnnotation {
    #[serde(default)]
    task_desc: String,
    high_descs: Option<Vec<String>>,
}

impl RawTrajectory {
    /// The parts the language modules use, or what is missing.
    fn into_trajectory(self) -> Result<Trajectory, String> {
        let (plan_high, plan_low) = match self.plan {
            Some(p) => (p.high_pddl, p.low_actions),
            None => (None, None),
        };
        let high = plan_high
            .or(self.high_pddl)
            .ok_or("no high_pddl list")?
            .into_iter()
            .enumerate()
            .map(|(k, h)| {
                h.action
                    .or_else(|| h.discrete_action.and_then(|d| d.action))
                    .map(|action| HighStep { action })
                    .ok_or(format!("high_pddl[{k}] has no action"))
            })
            .collect::<Result<Vec<_>, String>>()?;
        let low = plan_low
            .or(self.low_actions)
            .ok_or("no low_actions list")?
            .into_iter()
            .enumerate()
            .map(|(k, a)| {
                Ok(LowStep {
                    high_idx: a
                        .high_idx
                        .ok_or(format!("low_actions[{k}] has no high_idx"))?,
                    object_id: a.api_action.and_then(|x| x.object_id),
                })
            })
            .collect::<Result<Vec<_>, String>>()?;
        let anns = self
            .anns
            .or(self.turk_annotations.and_then(|t| t.anns))
            .ok_or("no annotations (anns)")?
            .into_iter()
            .enumerate()
            .map(|(k, a)| {
                Ok(Annotation {
                    task_desc: a.task_desc,
                    high_descs: a.high_descs.ok_or(format!("anns[{k}] has no high_descs"))?,
                })
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(Trajectory {
            task_id: self.task_id,
            high,
            low,
            anns,
        })
    }
}

/// The class of an AI2-THOR object id: its type, or its part for ids with a fifth field
/// (`Sink|+01|+02|+03|SinkBasin` → SinkBasin, `Apple|...|AppleSliced_3` → AppleSliced).
pub fn object_class(object_id: &str) -> String {
    let fields: Vec<&str> = object_id.split('|').collect();
    let name = if fields.len() >= 5 {
        fields[4]
    } else {
        fields[0]
    };
    name.split('_').next().unwrap_or(name).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn object_ids_become_types_and_parts() {
        assert_eq!(object_class("Mug|+01.20|+00.90|-00.30"), "Mug");
        assert_eq!(object_class("Sink|+01|+02|+03|SinkBasin"), "SinkBasin");
        assert_eq!(
            object_class("Apple|+01|+02|+03|AppleSliced_3"),
            "AppleSliced"
        );
    }

    fn from_value(v: &serde_json::Value) -> Result<Trajectory, String> {
        serde_json::from_value::<RawTrajectory>(v.clone())
            .map_err(|e| e.to_string())?
            .into_trajectory()
    }

    #[test]
    fn both_layouts_read_the_same() {
        let compact = serde_json::json!({"task_id": "t", "high_pddl": [{"action": "GotoLocation"}, {"action": "NoOp"}],
            "low_actions": [{"high_idx": 0, "api_action": {"action": "MoveAhead"}}], "anns": [{"task_desc": "go", "high_descs": ["walk"]}]});
        let release = serde_json::json!({"task_id": "t", "plan": {"high_pddl": [{"discrete_action": {"action": "GotoLocation"}}, {"discrete_action": {"action": "NoOp"}}],
            "low_actions": [{"high_idx": 0, "api_action": {"action": "MoveAhead"}}]}, "turk_annotations": {"anns": [{"task_desc": "go", "high_descs": ["walk"]}]}});
        assert_eq!(from_value(&compact).unwrap(), from_value(&release).unwrap());
        assert!(
            from_value(&serde_json::json!({"task_id": "t"}))
                .unwrap_err()
                .contains("high_pddl")
        );
    }
}
