//! MCR-Agent end to end as a user runs it: demonstrations generated, their views' features
//! cached, the eight policies trained, then the agent evaluated closed-loop in the simulator
//! from colour views alone; a missing policy folder is refused, naming the command that makes
//! it.

mod common;

#[test]
fn mcr_agent_trained_on_a_few_demonstrations_runs_closed_loop_from_colour_views() {
    let dir = common::temp_dir("mcr-agent");
    let (data, policies) = (dir.join("data"), dir.join("mcr"));
    let (d, p) = (data.to_str().unwrap(), policies.to_str().unwrap());
    let encoder = common::repo().join("assets/models/encoder");
    // 18 episodes hold every interaction subgoal type (index 17 slices an apple).
    common::hearth_ok(&["gen", "--split", "train", "--episodes", "18", "--out", d]);
    common::hearth_ok(&[
        "perception", "features", "--model", encoder.to_str().unwrap(), "--data", d, "--split", "train",
    ]);
    let (trained, _) = common::hearth_ok(&[
        "train", "mcr", "--data", d, "--out", p, "--epochs", "1", "--valid-split", "", "--eval-every", "0",
    ]);
    for module in ["nav", "pickup", "put", "cool", "heat", "clean", "slice", "toggle"] {
        assert!(policies.join(module).join("model.bpk").exists(), "{module}:\n{trained}");
        assert!(policies.join(module).join("learning_curve.png").exists());
    }
    let results = dir.join("results.json");
    let root = common::repo();
    let asset = |m: &str| root.join("assets/models").join(m).to_str().unwrap().to_string();
    let (out, _) = common::hearth_ok(&[
        "eval", "--agent", "mcr", "--mcr", p, "--data", d, "--split", "train", "--limit", "2",
        "--max-steps", "60", "--no-subgoals", "--encoder", &asset("encoder"), "--masks", &asset("masks"),
        "--pcc", &asset("pcc-hearth"), "--oem", &asset("oem-hearth"), "--out", results.to_str().unwrap(),
    ]);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
    assert_eq!(json["agent"], "mcr", "{out}");
    // Every (episode, annotation) pair, as ALFRED evaluates language-driven agents.
    assert_eq!(json["episodes"], 6);
    for e in json["outcomes"].as_array().expect("outcomes") {
        assert!(e["task_id"].as_str().unwrap().contains("_ann"), "{e}");
        let steps = e["steps"].as_u64().expect("steps");
        assert!((1..=60).contains(&steps), "{e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn mcr_eval_without_trained_policies_names_the_folder_and_the_command() {
    let dir = common::temp_dir("mcr-missing");
    let data = dir.join("data");
    let d = data.to_str().unwrap();
    common::hearth_ok(&["gen", "--split", "train", "--episodes", "1", "--out", d]);
    let missing = dir.join("no-policies");
    let out = common::hearth()
        .args(["eval", "--agent", "mcr", "--data", d, "--split", "train"])
        .args(["--mcr", missing.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no-policies/nav") && err.contains("hearth train mcr"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
