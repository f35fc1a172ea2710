//! Readers for ALFRED trajectories in both forms users have: the release tree
//! (`json_2.1.0/<split>/<task>/<trial>/traj_data.json`) and compacted `<split>.jsonl.gz` files.
//! Both become [`Trajectory`]: the subgoals, the interactions' object ids and the annotations.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

use serde_json::Value;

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
        let v: Value = serde_json::from_str(&line).map_err(|e| bad(format!("not JSON: {e}")))?;
        out.push(from_value(&v).map_err(bad)?);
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
            let v: Value = serde_json::from_str(&text).map_err(|e| AgentError::Data {
                path: f.display().to_string(),
                line: Some(e.line()),
                message: e.to_string(),
            })?;
            from_value(&v).map_err(|message| AgentError::Data {
                path: f.display().to_string(),
                line: None,
                message,
            })
        })
        .collect()
}

/// Either layout: compacted (`high_pddl`, `low_actions`, `anns` at the top) or the release's
/// (`plan.high_pddl[].discrete_action`, `turk_annotations.anns`).
fn from_value(v: &Value) -> Result<Trajectory, String> {
    let str_of = |v: &Value| v.as_str().map(str::to_string);
    let task_id = v.get("task_id").and_then(str_of).unwrap_or_default();
    let plan = v.get("plan").unwrap_or(v);
    let high_list = plan
        .get("high_pddl")
        .and_then(Value::as_array)
        .ok_or("no high_pddl list")?;
    let high = high_list
        .iter()
        .enumerate()
        .map(|(k, h)| {
            let action = h
                .get("action")
                .and_then(str_of)
                .or_else(|| h.pointer("/discrete_action/action").and_then(str_of));
            action
                .map(|action| HighStep { action })
                .ok_or(format!("high_pddl[{k}] has no action"))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let low_list = plan
        .get("low_actions")
        .and_then(Value::as_array)
        .ok_or("no low_actions list")?;
    let low = low_list
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let high_idx =
                a.get("high_idx")
                    .and_then(Value::as_u64)
                    .ok_or(format!("low_actions[{k}] has no high_idx"))? as usize;
            let object_id = a.pointer("/api_action/objectId").and_then(str_of);
            Ok(LowStep {
                high_idx,
                object_id,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let anns_list = v
        .get("anns")
        .or_else(|| v.pointer("/turk_annotations/anns"))
        .and_then(Value::as_array)
        .ok_or("no annotations (anns)")?;
    let anns = anns_list
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let task_desc = a.get("task_desc").and_then(str_of).unwrap_or_default();
            let high_descs = a
                .get("high_descs")
                .and_then(Value::as_array)
                .ok_or(format!("anns[{k}] has no high_descs"))?
                .iter()
                .map(|d| d.as_str().unwrap_or_default().to_string())
                .collect();
            Ok(Annotation {
                task_desc,
                high_descs,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(Trajectory {
        task_id,
        high,
        low,
        anns,
    })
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
