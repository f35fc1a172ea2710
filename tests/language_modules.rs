//! `hearth lang`: training and scoring the language modules on ALFRED-format data, here a toy
//! release tree the test writes itself (no ../shared needed).

mod common;

use std::path::Path;

/// A release-tree trajectory: go to an object, pick it up, go to a receptacle, put it there.
fn trajectory(dir: &Path, split: &str, k: usize, object: &str, receptacle: &str) {
    let phr = |i: usize, opts: &[&str]| {
        opts[(k + i) % opts.len()]
            .replace("{o}", object)
            .replace("{r}", receptacle)
    };
    let anns: Vec<serde_json::Value> = (0..2)
        .map(|a| {
            serde_json::json!({"task_desc": format!("Put the {object} on the {receptacle}."), "high_descs": [
                phr(a, &["Walk to the {o}.", "Turn left and go to the {o}.", "Head over to the {o}."]),
                phr(a, &["Pick up the {o}.", "Grab the {o}.", "Take the {o}."]),
                phr(a, &["Go to the {r}.", "Turn around and walk to the {r}.", "Move to the {r}."]),
                phr(a, &["Put the {o} on the {r}.", "Place the {o} on the {r}.", "Set the {o} down on the {r}."]),
            ]})
        })
        .collect();
    let cap = |s: &str| format!("{}{}", s[..1].to_uppercase(), &s[1..]);
    let high: Vec<serde_json::Value> = [
        "GotoLocation",
        "PickupObject",
        "GotoLocation",
        "PutObject",
        "NoOp",
    ]
    .iter()
    .enumerate()
    .map(|(i, a)| serde_json::json!({"high_idx": i, "discrete_action": {"action": a, "args": []}}))
    .collect();
    let t = serde_json::json!({
        "task_id": format!("trial_{k}"),
        "plan": {
            "high_pddl": high,
            "low_actions": [
                {"high_idx": 0, "api_action": {"action": "MoveAhead"}},
                {"high_idx": 1, "api_action": {"action": "PickupObject", "objectId": format!("{}|+01.00|+00.90|+02.00", cap(object))}},
                {"high_idx": 2, "api_action": {"action": "RotateLeft"}},
                {"high_idx": 3, "api_action": {"action": "PutObject", "objectId": format!("{}|+01.00|+00.90|+02.00", cap(object)), "receptacleObjectId": "x"}},
            ]
        },
        "turk_annotations": {"anns": anns}
    });
    let trial = dir
        .join(split)
        .join(format!("pick_and_place_simple-{object}-{k}"))
        .join(format!("trial_{k}"));
    std::fs::create_dir_all(&trial).unwrap();
    std::fs::write(
        trial.join("traj_data.json"),
        serde_json::to_string(&t).unwrap(),
    )
    .unwrap();
}

#[test]
fn a_small_pcc_trains_on_a_release_tree_and_scores_it_from_the_command_line() {
    let data = common::temp_dir("lang-data");
    let objects = [
        ("apple", "counter"),
        ("mug", "table"),
        ("book", "desk"),
        ("pen", "shelf"),
        ("towel", "sink"),
        ("egg", "plate"),
    ];
    for (k, (o, r)) in objects.iter().enumerate() {
        for rep in 0..3 {
            trajectory(&data, "train", k * 3 + rep, o, r);
        }
        trajectory(&data, "valid_seen", 100 + k, o, r);
    }
    let model = common::temp_dir("lang-model");
    let args = [
        "lang",
        "train",
        "pcc",
        "--data",
        data.to_str().unwrap(),
        "--out",
        model.to_str().unwrap(),
        "--epochs",
        "10",
        "--hidden",
        "16",
        "--batch-size",
        "8",
        "--lr",
        "0.01",
    ];
    common::hearth_ok(&args);
    for f in [
        "model.bpk",
        "vocab.json",
        "classes.json",
        "config.json",
        "progress.json",
        "learning_curve.png",
    ] {
        assert!(model.join(f).exists(), "{f} missing");
    }
    let results = model.join("results.json");
    common::hearth_ok(&[
        "lang",
        "eval",
        "pcc",
        "--model",
        model.to_str().unwrap(),
        "--data",
        data.to_str().unwrap(),
        "--split",
        "valid_seen",
        "--out",
        results.to_str().unwrap(),
    ]);
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
    assert_eq!(
        (
            r["module"].as_str(),
            r["split"].as_str(),
            r["examples"].as_u64()
        ),
        (Some("pcc"), Some("valid_seen"), Some(48))
    );
    assert!(
        r["accuracy"].as_f64().unwrap() >= 90.0 && r["exact_match"].as_f64().is_some(),
        "{r}"
    );
    // The OEM's examples from the same tree: go-to text plus the pickup → the object's type.
    let trajs = agent::alfred_data::read_split(&data, "valid_seen").unwrap();
    let oem = agent::oem_examples(&trajs);
    assert_eq!(oem.len(), 6 * 2 * 2);
    assert_eq!(oem[0].label, "Apple");
    for d in [data, model] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn bad_alfred_files_are_refused_naming_the_file_and_line() {
    let data = common::temp_dir("lang-bad");
    std::fs::create_dir_all(&data).unwrap();
    std::fs::write(data.join("train.jsonl.gz"), b"this is not gzip").unwrap();
    let out = common::hearth()
        .args([
            "lang",
            "train",
            "pcc",
            "--data",
            data.to_str().unwrap(),
            "--out",
            data.join("m").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("train.jsonl.gz:1"),
        "{err}"
    );
    let missing = common::hearth()
        .args([
            "lang",
            "eval",
            "pcc",
            "--model",
            data.join("nope").to_str().unwrap(),
            "--data",
            data.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&missing.stderr);
    assert!(
        !missing.status.success() && err.contains("config.json"),
        "{err}"
    );
    std::fs::remove_dir_all(data).unwrap();
}
