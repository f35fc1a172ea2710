//! Crash safety and replay: killed runs resume to the same output, and episodes replay to the
//! same bits in other processes and with other thread counts.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use common::hearth_ok;

/// Starts `hearth args`, waits until `ready` holds, then kills it with SIGKILL.
fn kill_when(args: &[&str], ready: impl Fn() -> bool) {
    let mut child = common::hearth()
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !ready() {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "hearth {args:?} made no progress"
        );
        if child.try_wait().unwrap().is_some() {
            panic!("hearth {args:?} finished before it could be killed; give it more work");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
}

fn count(dir: &Path) -> usize {
    std::fs::read_dir(dir)
        .map(|d| {
            d.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| !e.file_name().to_string_lossy().starts_with('.'))
            })
            .count()
        })
        .unwrap_or(0)
}

#[test]
fn gen_killed_midway_resumes_to_the_dataset_an_uninterrupted_run_makes() {
    let (whole, killed) = (
        common::temp_dir("rel-gen-whole"),
        common::temp_dir("rel-gen-killed"),
    );
    let args = |dir: &Path| {
        [
            "gen",
            "--split",
            "valid_unseen",
            "--episodes",
            "70",
            "--jobs",
            "1",
            "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([dir.display().to_string()])
        .collect::<Vec<_>>()
    };
    let a = args(&whole);
    hearth_ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let k = args(&killed);
    let index = killed.join("valid_unseen/index");
    kill_when(&k.iter().map(String::as_str).collect::<Vec<_>>(), || {
        count(&index) >= 15
    });
    let finished = count(&index);
    assert!(
        (15..70).contains(&finished),
        "killed after {finished} episodes"
    );
    // What is there parses: every marker, and every episode a marker names.
    for e in std::fs::read_dir(&index).unwrap() {
        let p = e.unwrap().path();
        if !p.file_name().unwrap().to_string_lossy().starts_with('.') {
            let m: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
            sim::dataset::TrajData::load(
                &killed
                    .join(m["path"].as_str().unwrap())
                    .join("traj_data.json"),
            )
            .unwrap();
        }
    }
    hearth_ok(&k.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(
        common::files(&killed),
        common::files(&whole),
        "the resumed dataset differs from the uninterrupted one"
    );
    for d in [whole, killed] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn eval_killed_midway_resumes_without_redoing_or_losing_episodes() {
    let data = common::temp_dir("rel-eval-data");
    hearth_ok(&[
        "gen",
        "--split",
        "valid_unseen",
        "--episodes",
        "42",
        "--out",
        data.to_str().unwrap(),
    ]);
    let run = |out: &Path| -> Vec<String> {
        [
            "eval",
            "--agent",
            "expert",
            "--split",
            "valid_unseen",
            "--jobs",
            "1",
            "--data",
            data.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let (whole, killed) = (data.join("whole.json"), data.join("killed.json"));
    hearth_ok(&run(&whole).iter().map(String::as_str).collect::<Vec<_>>());
    let parts = data.join("killed.parts");
    kill_when(
        &run(&killed).iter().map(String::as_str).collect::<Vec<_>>(),
        || count(&parts) >= 8,
    );
    assert!(!killed.exists(), "no results before the run finishes");
    let resumed = common::hearth().args(run(&killed)).output().unwrap();
    let stderr = String::from_utf8_lossy(&resumed.stderr);
    assert!(
        resumed.status.success() && stderr.contains("resuming:"),
        "{stderr}"
    );
    let a: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&whole).unwrap()).unwrap();
    let b: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&killed).unwrap()).unwrap();
    assert_eq!(
        a, b,
        "resumed results differ from an uninterrupted evaluation"
    );
    assert_eq!(b["episodes"], 42);
    assert!(
        !parts.exists(),
        "the parts folder is removed once the results are written"
    );
    std::fs::remove_dir_all(data).unwrap();
}

#[test]
fn replay_reproduces_the_recorded_final_state_across_processes_and_thread_counts() {
    let data = common::temp_dir("rel-replay");
    hearth_ok(&[
        "gen",
        "--split",
        "valid_unseen",
        "--episodes",
        "7",
        "--out",
        data.to_str().unwrap(),
    ]);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data.join("manifest.json")).unwrap())
            .unwrap();
    for p in manifest["splits"]["valid_unseen"]
        .as_array()
        .unwrap()
        .iter()
        .take(3)
    {
        let traj = data.join(p.as_str().unwrap()).join("traj_data.json");
        let t = traj.to_str().unwrap();
        let (one, _) = hearth_ok(&["replay", t, "--json", "--frames", "--threads", "1"]);
        let (two, _) = hearth_ok(&["replay", t, "--json", "--frames", "--threads", "2"]);
        assert_eq!(one, two, "thread counts change the replay");
        let r: serde_json::Value = serde_json::from_str(&one).unwrap();
        assert_eq!(
            r["state_digest"], r["recorded_digest"],
            "the replay ends where the expert did: {r}"
        );
        assert!(
            r["first_failure"].is_null() && r["goal"]["success"] == true,
            "{r}"
        );
        let (human, _) = hearth_ok(&["replay", t]);
        assert!(human.contains("= recorded"), "{human}");
    }
    std::fs::remove_dir_all(data).unwrap();
}

#[test]
fn replay_fails_loudly_on_a_tampered_episode() {
    let data = common::temp_dir("rel-tamper");
    hearth_ok(&[
        "gen",
        "--split",
        "valid_unseen",
        "--episodes",
        "1",
        "--out",
        data.to_str().unwrap(),
    ]);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data.join("manifest.json")).unwrap())
            .unwrap();
    let traj = data
        .join(manifest["splits"]["valid_unseen"][0].as_str().unwrap())
        .join("traj_data.json");
    let mut t: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&traj).unwrap()).unwrap();
    t["hearth"]["final_state_digest"] = serde_json::Value::String("0000000000000000".into());
    std::fs::write(&traj, serde_json::to_string(&t).unwrap()).unwrap();
    let out = common::hearth()
        .args(["replay", traj.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("differs from the recorded"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    std::fs::write(&traj, b"{\"task_id\": ").unwrap();
    let out = common::hearth()
        .args(["replay", traj.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("traj_data.json") && err.contains("line 1"),
        "{err}"
    );
    std::fs::remove_dir_all(data).unwrap();
}
