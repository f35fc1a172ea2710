//! MCR-Agent end to end as a user runs it: demonstrations generated, their views' features
//! cached, the eight policies trained, then the agent evaluated closed-loop in the simulator
//! from colour views alone; the ablation rows and the Seq2Seq and MOCA baselines train (the rows
//! sharing policies), run closed-loop and are reported;
//! a tiny agent trained on a toy room beats the random agent there;
//! DAgger rolls it out, labels the states it visits and retrains on them; a missing policy
//! folder is refused, naming the command that makes it.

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
fn each_ablation_row_and_baseline_trains_reusing_shared_policies_runs_closed_loop_and_is_reported() {
    let dir = common::temp_dir("mcr-ablations");
    let data = dir.join("data");
    let d = data.to_str().unwrap();
    let runs = dir.join("runs");
    let row = |name: &str| runs.join(name).join("seed0");
    common::hearth_ok(&["gen", "--split", "train", "--episodes", "18", "--out", d]);
    common::hearth_ok(&["perception", "features", "--data", d, "--split", "train"]);
    let train = ["train", "mcr", "--data", d, "--epochs", "1", "--valid-split", "", "--eval-every", "0"];
    let full = row("full");
    common::hearth_ok(&[&train[..], &["--out", full.to_str().unwrap()]].concat());
    let bytes = |p: std::path::PathBuf| std::fs::read(p).unwrap();
    // Each row copies what an earlier row trained alike (from the first --reuse that has it),
    // and trains the rest.
    let rows = [
        ("wo-oem", vec!["full"], vec![("put", "full")], "nav"),
        ("wo-mip", vec!["full"], vec![("nav", "full")], "interact"),
        ("wo-nih", vec!["full"], vec![("slice", "full")], "flat"),
        ("oem-only", vec!["wo-nih"], vec![("flat", "wo-nih")], ""),
        ("nih-only", vec!["wo-oem", "wo-mip"], vec![("nav", "wo-oem"), ("interact", "wo-mip")], ""),
    ];
    for (name, reuse, copied, trained) in rows {
        let out = row(name);
        let mut args = vec!["--ablation".to_string(), name.into(), "--out".into(), out.to_str().unwrap().into()];
        for r in reuse {
            args.extend(["--reuse".into(), row(r).to_str().unwrap().to_string()]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (_, log) = common::hearth_ok(&[&train[..], &args[..]].concat());
        for (module, from) in copied {
            assert!(log.contains(&format!("{module}: copied from")), "{name}:\n{log}");
            let file = |r: &str| row(r).join(module).join("model.bpk");
            assert_eq!(bytes(file(name)), bytes(file(from)), "{name}: {module}");
        }
        if !trained.is_empty() {
            assert!(out.join(trained).join("model.bpk").exists(), "{name}:\n{log}");
        }
    }
    assert!(!row("wo-mip").join("pickup").exists(), "w/o MIP has one interaction policy");
    assert!(!row("oem-only").join("pickup").exists(), "OEM only is the flat policy alone");
    let nav: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(row("wo-oem").join("nav/config.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(nav["sizes"]["object_dim"], 0);
    // The baselines train as their own commands and evaluate as their own agents.
    for name in ["seq2seq", "moca"] {
        let out = row(name);
        let args = ["train", name, "--data", d, "--epochs", "1", "--valid-split", "", "--eval-every", "0"];
        common::hearth_ok(&[&args[..], &["--out", out.to_str().unwrap()]].concat());
        let config: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("flat/config.json")).unwrap()).unwrap();
        assert_eq!(config["sizes"]["flat_views"], 1, "{name} sees the egocentric view");
        assert_eq!(config["sizes"]["flat_factorized"], name == "moca");
    }
    let wrong = common::hearth()
        .args(["eval", "--agent", "moca", "--mcr", row("seq2seq").to_str().unwrap(), "--data", d])
        .args(["--split", "train", "--limit", "1"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&wrong.stderr);
    assert!(!wrong.status.success() && err.contains("holds the seq2seq agent, not moca"), "{err}");
    let agents = [
        ("seq2seq", "seq2seq"),
        ("moca", "moca"),
        ("full", "mcr"),
        ("wo-oem", "mcr-wo-oem"),
        ("wo-nih", "mcr-wo-nih"),
        ("wo-mip", "mcr-wo-mip"),
        ("oem-only", "mcr-oem-only"),
        ("nih-only", "mcr-wo-oem-wo-mip"),
    ];
    for (name, agent) in agents {
        let (policies, results) = (row(name), row(name).join("valid_seen.json"));
        let kind = if agent == name { name } else { "mcr" };
        let eval = [
            "eval", "--agent", kind, "--mcr", policies.to_str().unwrap(), "--data", d, "--split",
            "train", "--limit", "2", "--max-steps", "40", "--no-subgoals", "--out",
            results.to_str().unwrap(),
        ];
        common::hearth_ok(&eval);
        // The report reads results by the split they name.
        let mut json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
        assert_eq!(json["agent"], agent);
        assert_eq!(json["episodes"], 6);
        json["split"] = "valid_seen".into();
        std::fs::write(&results, json.to_string()).unwrap();
    }
    // The tables may go inside the runs' folder: a second report reads past them.
    let tables = runs.join("tables");
    let report = ["report", "ablations", "--runs", runs.to_str().unwrap(), "--out", tables.to_str().unwrap()];
    common::hearth_ok(&report);
    let (table, _) = common::hearth_ok(&report);
    let labels = [
        "| a) | MCR-Agent |", "| b) | w/o OEM |", "| c) | w/o NIH |", "| d) | w/o MIP |", "| e) | OEM only |",
        "| f) | NIH only |", "|  | Seq2Seq |", "|  | MOCA |",
    ];
    for label in labels {
        assert!(table.contains(label), "{label} missing:\n{table}");
    }
    assert!(tables.join("ablations.md").exists() && tables.join("ablations.json").exists());
    // The learning-efficiency figure reads each run's per-epoch closed-loop scores.
    for name in ["full", "wo-nih"] {
        let scores = row(name).join("closed_loop");
        std::fs::create_dir_all(&scores).unwrap();
        std::fs::copy(row(name).join("valid_seen.json"), scores.join("epoch_1.json")).unwrap();
    }
    let figure = tables.join("learning_efficiency.png");
    let hierarchical = format!("hierarchical={}", row("full").display());
    let flat = format!("flat={}", row("wo-nih").display());
    let (printed, _) = common::hearth_ok(&[
        "report", "curves", "--run", &hierarchical, "--run", &flat, "--out", figure.to_str().unwrap(),
    ]);
    assert!(printed.contains("| hierarchical | 1 |") && printed.contains("| flat | 1 |"), "{printed}");
    assert!(std::fs::metadata(&figure).unwrap().len() > 10_000);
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

/// A 3.5 m square living room: a sofa, a coffee table with a remote on it, a floor lamp (off).
/// Its tasks: the remote onto the sofa (pick_and_place_simple), or looked at under the lamp.
const TOY_ROOM: &str = r#"Scene(
    version: 1,
    name: "toy_living_room",
    room_type: LivingRoom,
    rooms: [(name: "toy", outline: [(0.0, 0.0), (3.5, 0.0), (3.5, 3.5), (0.0, 3.5)])],
    furniture: [
        (type: "Sofa", position: (0.45, 0.0, 1.75), rotation_deg: 90.0),
        (type: "CoffeeTable", position: (1.6, 0.0, 1.75), rotation_deg: 90.0),
        (type: "FloorLamp", position: (3.2, 0.0, 3.2)),
    ],
    objects: [(type: "RemoteControl", position: (1.6, 0.45, 1.75))],
    agent: (position: (2.75, 1.0), rotation_deg: 270.0, horizon_deg: 30.0),
)"#;

/// A fresh folder `name` whose `scenes/` holds the toy room alone.
fn toy_room_folder(name: &str) -> std::path::PathBuf {
    let dir = common::temp_dir(name);
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    std::fs::write(scenes.join("toy_living_room.ron"), TOY_ROOM).unwrap();
    dir
}

/// The SR (percent) in the `results.json` at `path`.
fn success_rate(path: &std::path::Path) -> f64 {
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    json["sr"].as_f64().expect("sr")
}

#[test]
fn a_tiny_mcr_agent_trained_on_a_toy_room_beats_the_random_agent_closed_loop() {
    let dir = toy_room_folder("mcr-toy");
    let path = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let (s, train, held_out, policies) = (path("scenes"), path("train"), path("held_out"), path("mcr"));
    let common_args = ["--scenes", s.as_str(), "--split", "all"];
    // 140 indices give 40 episodes (two of the seven task types fit the room); other starts,
    // from another seed, for the evaluation.
    for (data, seed, indices) in [(&train, "0", "140"), (&held_out, "1", "70")] {
        let make = ["gen", "--episodes", indices, "--seed", seed, "--allow-fewer", "--out", data];
        common::hearth_ok(&[&make[..], &common_args[..]].concat());
        let features = ["perception", "features", "--data", data];
        common::hearth_ok(&[&features[..], &common_args[..]].concat());
    }
    let train_args = [
        "train", "mcr", "--data", &train, "--out", &policies, "--epochs", "8", "--valid-split", "",
        "--eval-every", "0",
    ];
    common::hearth_ok(&[&train_args[..], &common_args[..]].concat());
    let mut rates = Vec::new();
    for agent in ["mcr", "random"] {
        let results = dir.join(format!("{agent}.json"));
        let mut eval = vec![
            "eval", "--agent", agent, "--data", &held_out, "--no-subgoals", "--out",
            results.to_str().unwrap(),
        ];
        if agent == "mcr" {
            eval.extend(["--mcr", policies.as_str()]);
        }
        common::hearth_ok(&[&eval[..], &common_args[..]].concat());
        rates.push(success_rate(&results));
    }
    let (mcr, random) = (rates[0], rates[1]);
    // Measured: 90.00 against 0.00 (learned perception, 60 runs).
    assert!(mcr >= 50.0 && mcr >= random + 40.0, "SR: mcr {mcr}, random {random}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every rollout's `steps.json` under a DAgger round's `rollouts` folder.
/// Every rollout saved in `dir` but the stray one the DAgger test adds.
fn rollouts(dir: &std::path::Path) -> Vec<serde_json::Value> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.ends_with(STRAY_ROLLOUT) {
            continue;
        }
        let steps = path.join("steps.json");
        out.push(serde_json::from_str(&std::fs::read_to_string(steps).unwrap()).unwrap());
    }
    out
}

/// A rollout of no run of the round (a round stopped and restarted with fewer runs leaves such).
const STRAY_ROLLOUT: &str = "trial_stray_ann0";

/// The regressions of a round aggregated from a folder with a rollout in which the learner
/// stopped before its first step (it failed on its empty features) and a rollout of no run of
/// the round (it was counted): empties the first of `dir`'s rollouts and copies the second
/// under [`STRAY_ROLLOUT`].
fn add_empty_and_stray_rollouts(dir: &std::path::Path) {
    let mut paths: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    paths.sort();
    let steps = paths[0].join("steps.json");
    let mut empty: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&steps).unwrap()).unwrap();
    empty["steps"] = serde_json::json!([]);
    std::fs::write(&steps, empty.to_string()).unwrap();
    std::fs::write(paths[0].join(agent::mcr::FEATURES_FILE), hearth_api::npy::write_npy_f16(&[0, 5, 0, 0, 1], &[])).unwrap();
    let stray = dir.join(STRAY_ROLLOUT);
    std::fs::create_dir_all(&stray).unwrap();
    for f in ["steps.json", agent::mcr::FEATURES_FILE] {
        std::fs::copy(paths[1].join(f), stray.join(f)).unwrap();
    }
}

#[test]
fn dagger_rolls_the_agent_out_in_shards_labels_its_states_and_retrains_on_the_grown_set() {
    let dir = toy_room_folder("mcr-dagger");
    let path = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let (s, data, policies) = (path("scenes"), path("data"), path("mcr"));
    let common_args = ["--scenes", s.as_str(), "--split", "all"];
    let make = ["gen", "--episodes", "70", "--allow-fewer", "--out", &data];
    common::hearth_ok(&[&make[..], &common_args[..]].concat());
    common::hearth_ok(&[&["perception", "features", "--data", &data][..], &common_args[..]].concat());
    // Two epochs: an agent that still wanders, so that its rollouts leave the expert's paths.
    let train = [
        "train", "mcr", "--data", &data, "--out", &policies, "--epochs", "2", "--valid-split", "",
        "--eval-every", "0",
    ];
    common::hearth_ok(&[&train[..], &common_args[..]].concat());
    let dagger = ["--dagger", "1", "--dagger-runs", "12", "--dagger-epochs", "1"];
    // One shard of two rolls out its half of the round and stops; the run without --shard rolls
    // out the other half and retrains.
    let shard = [&train[..], &dagger[..], &["--shard", "1/2"], &common_args[..]].concat();
    common::hearth_ok(&shard);
    let round = dir.join("mcr/dagger/round_1");
    assert_eq!(rollouts(&round.join("rollouts")).len(), 6);
    assert!(!round.join("nav").exists(), "a shard only rolls out");
    add_empty_and_stray_rollouts(&round.join("rollouts"));
    let (out, err) = common::hearth_ok(&[&train[..], &dagger[..], &common_args[..]].concat());
    let runs = rollouts(&round.join("rollouts"));
    assert_eq!(runs.len(), 12, "{out}\n{err}");
    let (mut navigating, mut labelled) = (0, 0);
    for r in &runs {
        for step in r["steps"].as_array().unwrap() {
            if step["mode"].get("navigating").is_some() {
                navigating += 1;
                labelled += usize::from(!step["label"].is_null());
            }
        }
    }
    assert!(navigating > 0 && labelled * 10 >= navigating * 8, "{labelled} of {navigating} labelled");
    // The retrained master policy saw the demonstrations' steps and every labelled state of the
    // round's runs (the stray rollout's are not).
    let progress = |p: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p.join("nav/progress.json")).unwrap()).unwrap()
    };
    let (before, after) = (progress(&dir.join("mcr")), progress(&round));
    let steps = |v: &serde_json::Value| v["steps"].as_u64().unwrap() as usize;
    assert_eq!(steps(&after), steps(&before) + labelled, "{err}");
    // The round's folder is a whole agent: it evaluates closed-loop.
    let results = dir.join("dagger.json");
    let eval = [
        "eval", "--agent", "mcr", "--mcr", round.to_str().unwrap(), "--data", &data, "--limit", "4",
        "--no-subgoals", "--out", results.to_str().unwrap(),
    ];
    common::hearth_ok(&[&eval[..], &common_args[..]].concat());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
    assert_eq!(json["agent"], "mcr");
    assert!(json["episodes"].as_u64().unwrap() >= 4, "{json}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_flat_policys_sequence_is_the_whole_episode_ending_with_stop_and_each_segments_object() {
    use agent::mcr::{PolicyAction, class_of_object, flat_sequences};
    let dir = common::temp_dir("mcr-flat-sequences");
    common::hearth_ok(&["gen", "--split", "train", "--episodes", "6", "--out", dir.to_str().unwrap()]);
    let paths = hearth_api::dataset::DatasetDir::new(&dir).episodes("train").unwrap();
    for path in &paths {
        let traj = hearth_api::dataset::TrajData::load(path).unwrap();
        let demo = traj.demonstration().unwrap();
        let anns = &traj.turk_annotations.anns;
        let seqs = flat_sequences(&demo, anns, 0);
        assert_eq!(seqs.len(), anns.len());
        let s = &seqs[0];
        assert_eq!(s.text, anns[0].high_descs.join(" "));
        assert_eq!(s.len(), demo.actions.len() + 1, "every action is one the policies take");
        assert_eq!(*s.actions.last().unwrap(), PolicyAction::Stop);
        assert_eq!(*s.frames.last().unwrap(), demo.actions.len());
        // At each interaction, the segment's object is the first acted on since its GotoLocation,
        // so the step that first touches an object after a GotoLocation is told that object.
        let mut since_goto = true;
        for (t, a) in demo.actions.iter().enumerate() {
            if demo.subgoals[a.high_idx].kind == hearth_api::SubgoalKind::GotoLocation {
                since_goto = true;
            } else if let Some(id) = &a.object_id {
                if since_goto {
                    assert_eq!(Some(s.objects[t]), class_of_object(id), "{}: step {t}", path.display());
                }
                since_goto = false;
            }
        }
        let monotone = |v: &[f32]| v.windows(2).all(|w| w[0] <= w[1]) && (v[v.len() - 1] - 1.0).abs() < 1e-6;
        assert!(monotone(&s.subgoal) && monotone(&s.progress));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The ablation runs' results kept in the repository (`results/ablations/`, one folder per row
/// and seed, as `tools/ablations.sh` writes them) stay readable by `hearth report`: a change to
/// the results format that old runs cannot be read in fails here, not in a later session's
/// table.
#[test]
fn the_kept_ablation_results_collect_into_the_tables_and_the_curves() {
    let runs = common::repo().join("results/ablations");
    let dir = common::temp_dir("kept-ablations");
    let tables = dir.join("tables");
    let (table, _) = common::hearth_ok(&[
        "report", "ablations", "--runs", runs.to_str().unwrap(), "--out", tables.to_str().unwrap(),
    ]);
    assert!(table.contains("| a) | MCR-Agent |"), "{table}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tables.join("ablations.json")).unwrap()).unwrap();
    let full = json.as_array().unwrap().iter().find(|r| r["row"] == "full").unwrap();
    for split in ["valid_seen", "valid_unseen"] {
        assert!(full["splits"][split]["sr"]["mean"].as_f64().is_some(), "{full}");
    }
    let figure = dir.join("curves.png");
    let run = format!("MCR-Agent={}", runs.join("full/seed1").display());
    common::hearth_ok(&["report", "curves", "--run", &run, "--out", figure.to_str().unwrap()]);
    assert!(std::fs::metadata(&figure).unwrap().len() > 10_000);
    let _ = std::fs::remove_dir_all(&dir);
}
