//! The command line as a user meets it: help everywhere, exit codes, readable errors.

mod common;

use common::hearth;

#[test]
fn every_command_has_help() {
    // Walk the command tree from the top: each command's help lists its subcommands.
    let mut todo = vec![Vec::<String>::new()];
    let mut seen = Vec::new();
    while let Some(path) = todo.pop() {
        let out = hearth().args(&path).arg("--help").output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(
            out.status.success() && text.contains("Usage:"),
            "{path:?}: {text}"
        );
        let subcommands = text
            .lines()
            .skip_while(|l| !l.starts_with("Commands:"))
            .skip(1)
            .take_while(|l| !l.trim().is_empty())
            .filter_map(|l| l.split_whitespace().next())
            .filter(|c| *c != "help");
        for c in subcommands {
            let mut next = path.clone();
            next.push(c.to_string());
            todo.push(next);
        }
        seen.push(path.join(" "));
    }
    seen.sort();
    for command in [
        "run",
        "gen",
        "eval",
        "replay",
        "lang train",
        "lang eval",
        "lang compact",
        "scene check",
        "scene generate",
        "scene render",
        "play",
        "bench",
    ] {
        assert!(
            seen.iter().any(|s| s == command),
            "{command} not found in {seen:?}"
        );
    }
}

#[test]
fn scene_check_exits_zero_only_when_all_pass() {
    let ok = hearth()
        .args(["scene", "check"])
        .arg(common::repo().join("scenes"))
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stdout)
    );

    let dir = std::env::temp_dir().join(format!("hearth-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("kitchen_2.ron");
    std::fs::write(
        &bad,
        common::room("", r#"(type: "Mugg", position: (1.0, 0.0, 1.0))"#),
    )
    .unwrap();
    let out = hearth()
        .args(["scene", "check"])
        .arg(&bad)
        .arg(common::repo().join("scenes/kitchen_1.ron"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains(r#"kitchen_2.ron: objects[0] "Mugg": unknown type (did you mean "Mug"?)"#),
        "{stdout}"
    );
    assert!(stdout.contains("1 of 2 scene files passed"), "{stdout}");
}

#[test]
fn scene_check_tasks_fails_a_bathroom_without_a_pair_for_the_two_object_task() {
    let check = |tasks: bool, file: &std::path::Path| {
        let mut command = hearth();
        command.args(["scene", "check"]);
        if tasks {
            command.arg("--tasks");
        }
        let out = command.arg(file).output().unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
        )
    };
    let original = common::repo().join("scenes/bathroom_5.ron");
    let (code, stdout) = check(true, &original);
    assert_eq!(code, Some(0), "{stdout}");

    // Without its second candle and second soap bar every pickupable type appears once.
    let text = std::fs::read_to_string(&original).unwrap();
    let second_candle = r#"        (type: "Candle", position: (1.9, 0.85, 0.12)),
"#;
    let second_soap = r#"        (type: "SoapBar", position: (0.45, 0.55, 1.4)),
"#;
    assert!(text.contains(second_candle) && text.contains(second_soap));
    let single = text.replace(second_candle, "").replace(second_soap, "");
    let dir = common::temp_dir("check-tasks");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bathroom_single.ron");
    std::fs::write(&file, single).unwrap();
    let (code, stdout) = check(false, &file);
    assert_eq!(code, Some(0), "{stdout}");
    let (code, stdout) = check(true, &file);
    assert_eq!(code, Some(1), "{stdout}");
    // The file, and why: what the scene lacks for the task type.
    assert!(
        stdout.contains("FAIL") && stdout.contains("bathroom_single.ron"),
        "{stdout}"
    );
    assert!(
        stdout.contains("no solvable pick_two_obj_and_place task: the scene lacks what it needs: two objects of one pickupable type"),
        "{stdout}"
    );
    assert!(!stdout.contains("pick_clean_then_place"), "{stdout}");
}

#[test]
fn play_prints_each_step_and_json_lines() {
    let scene = common::repo().join("scenes/kitchen_1.ron");
    let out = hearth()
        .arg("play")
        .arg(&scene)
        .args(["--actions", "MoveAhead,RotateLeft"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(
        text.contains("MoveAhead") && text.contains("2 actions, 0 failed"),
        "{text}"
    );

    let out = hearth()
        .arg("play")
        .arg(&scene)
        .args(["--actions", "MoveAhead,RotateLeft", "--json"])
        .output()
        .unwrap();
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[1]["action"]["action"], "MoveAhead");
    assert_eq!(lines[2]["success"], true);
    assert!(
        lines[2]["metadata"]["objects"]
            .as_array()
            .unwrap()
            .iter()
            .any(|o| o["id"] == "Mug_1")
    );
}

#[test]
fn bad_actions_and_missing_files_are_clear_errors() {
    let scene = common::repo().join("scenes/kitchen_1.ron");
    let out = hearth()
        .arg("play")
        .arg(&scene)
        .args(["--actions", "MoveAhaed"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("did you mean MoveAhead"));
    let out = hearth()
        .args(["play", "no/such/scene.ron"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/scene.ron"));
}

#[test]
fn play_reads_an_env_config_and_refuses_unknown_fields() {
    let dir = std::env::temp_dir().join(format!("hearth-config-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = common::repo().join("scenes/kitchen_1.ron");
    let good = dir.join("half_metre.ron");
    std::fs::write(
        &good,
        "(agent: (step_m: 0.5), render: (width: 64, height: 64))",
    )
    .unwrap();
    let out = hearth()
        .arg("play")
        .arg(&scene)
        .args(["--actions", "MoveAhead", "--config"])
        .arg(&good)
        .output()
        .unwrap();
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("pos (3.50, 1.50)"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let bad = dir.join("typo.ron");
    std::fs::write(&bad, "(agent: (stepm: 0.5))").unwrap();
    let out = hearth()
        .arg("play")
        .arg(&scene)
        .args(["--config"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("typo.ron:1:10: Unexpected field named `stepm`")
    );
}

#[test]
fn regression_a_copied_binary_looked_for_assets_only_in_its_build_tree() {
    // An installed layout: PREFIX/bin/hearth with PREFIX/share/hearth/assets beside it, whose
    // copy lacks the drawer model, so that using it (and not the build tree) shows.
    let prefix = common::temp_dir("installed");
    let bin = prefix.join("bin");
    let assets = prefix.join("share/hearth/assets");
    std::fs::create_dir_all(&bin).unwrap();
    std::fs::create_dir_all(assets.join("urdf")).unwrap();
    let exe = bin.join("hearth");
    std::fs::copy(env!("CARGO_BIN_EXE_hearth"), &exe).unwrap();
    for e in std::fs::read_dir(common::repo().join("assets/urdf")).unwrap() {
        let p = e.unwrap().path();
        if !p.ends_with("drawer.urdf") {
            std::fs::copy(&p, assets.join("urdf").join(p.file_name().unwrap())).unwrap();
        }
    }
    let kitchen = common::repo().join("scenes/kitchen_3.ron");
    let run = |assets_env: Option<&std::path::Path>| {
        let mut c = std::process::Command::new(&exe);
        c.args(["scene", "check"])
            .arg(&kitchen)
            .env_remove("HEARTH_ASSETS");
        if let Some(a) = assets_env {
            c.env("HEARTH_ASSETS", a);
        }
        let out = c.output().unwrap();
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).into_owned()
                + &String::from_utf8_lossy(&out.stderr),
        )
    };
    let (ok, text) = run(None);
    assert!(!ok, "the installed copy lacks drawer.urdf:\n{text}");
    assert!(
        text.contains("share/hearth/assets") && text.contains("HEARTH_ASSETS"),
        "the message names the folder used and the variable:\n{text}"
    );
    let (ok, text) = run(Some(&common::repo().join("assets")));
    assert!(ok, "HEARTH_ASSETS overrides the search:\n{text}");
    std::fs::remove_dir_all(&prefix).ok();
}

#[test]
fn benchmarking_a_folder_of_ones_own_scenes_with_splits_of_ones_own() {
    let dir = common::temp_dir("own-scenes");
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    for (f, mine) in [
        ("kitchen_1.ron", "galley.ron"),
        ("bathroom_1.ron", "washroom.ron"),
    ] {
        std::fs::copy(common::repo().join("scenes").join(f), scenes.join(mine)).unwrap();
    }
    // A manifest file of one split with a name of the user's, checked as a file.
    let manifest = dir.join("mine.ron");
    std::fs::write(
        &manifest,
        r#"Splits(version: 1, splits: {"galley": [File("scenes/galley.ron")]})"#,
    )
    .unwrap();
    let (stdout, _) = common::hearth_ok(&["scene", "check", manifest.to_str().unwrap()]);
    assert!(
        stdout.contains("(1 scenes in 1 split: galley 1)"),
        "{stdout}"
    );

    // A folder of scene files is one split, `all`. Neither room has a lamp, so the look-at
    // index has no task: gen says which and fails, unless fewer are allowed.
    let data = dir.join("data");
    let generate = |extra: &[&str]| {
        let mut c = hearth();
        c.args(["gen", "--split", "all", "--episodes", "7", "--scenes"])
            .arg(&scenes)
            .arg("--out")
            .arg(&data)
            .args(extra);
        let out = c.output().unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, stderr) = generate(&[]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("no solvable task for indices 2"),
        "{stderr}"
    );
    let (code, stderr) = generate(&["--allow-fewer"]);
    assert_eq!(code, Some(0), "{stderr}");

    // The dataset records its scenes: forgetting --scenes says which to pass.
    let forgot = hearth()
        .args(["eval", "--agent", "expert", "--split", "all", "--data"])
        .arg(&data)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&forgot.stderr);
    assert_eq!(forgot.status.code(), Some(2), "{stderr}");
    let wanted = format!(
        "pass --scenes {}",
        std::path::absolute(&scenes).unwrap().display()
    );
    assert!(stderr.contains(&wanted), "{stderr}");
    let some_traj = data.join(
        common::files(&data)
            .into_keys()
            .find(|p| p.ends_with("traj_data.json"))
            .unwrap(),
    );
    let replay = hearth().arg("replay").arg(&some_traj).output().unwrap();
    let stderr = String::from_utf8_lossy(&replay.stderr);
    assert!(stderr.contains(&wanted), "{stderr}");

    let results = dir.join("results.json");
    common::hearth_ok(&[
        "eval",
        "--agent",
        "expert",
        "--data",
        data.to_str().unwrap(),
        "--split",
        "all",
        "--scenes",
        scenes.to_str().unwrap(),
        "--no-subgoals",
        "--out",
        results.to_str().unwrap(),
    ]);
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
    let by_scene = r["by_scene"].as_object().unwrap();
    assert_eq!(
        by_scene.keys().map(String::as_str).collect::<Vec<_>>(),
        ["bathroom_1", "kitchen_1"]
    );
    assert_eq!(r["sr"], 100.0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn regression_output_piped_into_head_panicked_with_broken_pipe() {
    let mut child = hearth()
        .args(["scene", "check", "--json"])
        .arg(common::repo().join("scenes"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The reader is gone before the first line (loading a scene takes milliseconds), as when
    // `head` has read what it wanted: every line goes nowhere.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(
        out.status.code(),
        None,
        "ended by SIGPIPE, as Unix tools are"
    );
}

#[test]
fn regression_an_object_on_a_fridge_floor_no_pose_can_reach_passed_scene_check_silently() {
    // The camera stands 1.5 m up and reaches 1.5 m: a potato on the fridge's floor is out of
    // reach from every reachable pose. The scene is valid; the check warns, naming the object.
    let dir = common::temp_dir("fridge-floor");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(common::repo().join("scenes/kitchen_1.ron")).unwrap();
    let text = text.replacen(
        "    ],\n    agent:",
        "        (type: \"Potato\", position: (4.6, 0.04, 3.5)),\n    ],\n    agent:",
        1,
    );
    let file = dir.join("low_fridge.ron");
    std::fs::write(&file, text).unwrap();
    let (stdout, _) = common::hearth_ok(&["scene", "check", file.to_str().unwrap()]);
    assert!(
        stdout.contains("warning: objects[")
            && stdout.contains("\"Potato_2\": the agent can never pick it up"),
        "{stdout}"
    );
    let (bundled, _) = common::hearth_ok(&[
        "scene",
        "check",
        common::repo().join("scenes").to_str().unwrap(),
    ]);
    assert!(
        !bundled.contains("warning"),
        "bundled scenes are all reachable: {bundled}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn regression_scene_render_map_refused_the_invalid_scene_whose_problem_it_would_show() {
    let dir = common::temp_dir("invalid-map");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(common::repo().join("scenes/kitchen_1.ron")).unwrap();
    let sunk = text.replacen(
        "(type: \"Potato\", position: (2.0, 0.9, 3.5))",
        "(type: \"Potato\", position: (2.0, 0.88, 3.5))",
        1,
    );
    assert_ne!(sunk, text);
    let file = dir.join("sunk.ron");
    std::fs::write(&file, sunk).unwrap();
    let out = hearth()
        .args(["scene", "render", "--map", "--out"])
        .arg(dir.join("pictures"))
        .arg(&file)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("\"Potato_1\": sinks 2.0 cm into CounterTop_1"),
        "{stdout}"
    );
    let map = sim::output::read_png(&dir.join("pictures/map.png")).unwrap();
    let red = map.pixels.chunks(3).filter(|p| p == &[235, 40, 40]).count();
    assert!(
        red > 20,
        "the sunk potato is outlined in red ({red} pixels)"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn eval_format_alfred_writes_alfreds_results_file_beside_hearths() {
    let data = common::temp_dir("eval_format_alfred");
    let d = data.display().to_string();
    common::hearth_ok(&[
        "gen",
        "--split",
        "valid_seen",
        "--episodes",
        "7",
        "--out",
        &d,
    ]);
    let out = data.join("results.json");
    let o = out.display().to_string();
    common::hearth_ok(&[
        "eval",
        "--agent",
        "expert",
        "--data",
        &d,
        "--split",
        "valid_seen",
        "--no-subgoals",
        "--out",
        &o,
        "--format",
        "alfred",
    ]);
    let hearth: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    let alfred: serde_json::Value =
        serde_json::from_slice(&std::fs::read(data.join("results_alfred.json")).unwrap()).unwrap();
    let all = &alfred["results"]["all"];
    assert_eq!(all["success"]["num_evals"], 7);
    assert_eq!(all["success"]["success_rate"], 1.0);
    assert_eq!(alfred["successes"].as_array().unwrap().len(), 7);
    assert_eq!(alfred["failures"].as_array().unwrap().len(), 0);
    let pc = all["postcondition_success"]["postcondition_success_rate"]
        .as_f64()
        .unwrap();
    assert!((pc * 100.0 - hearth["gc"].as_f64().unwrap()).abs() < 1e-9);
    assert!(alfred["successes"][0]["goal_instr"].as_str().unwrap().len() > 3);
}

/// `perception features`, `probe`, `eval` and `show` defaulted to `assets/models/...` relative to
/// the working folder, so they failed anywhere but the source tree; they now find the shipped
/// models as every other command does (`sim::install_dirs`).
#[test]
fn regression_perception_commands_looked_for_the_shipped_models_in_the_working_folder() {
    let dir = common::temp_dir("features-cwd");
    std::fs::create_dir_all(&dir).unwrap();
    common::hearth_ok(&[
        "gen",
        "--split",
        "train",
        "--episodes",
        "1",
        "--out",
        dir.join("data").to_str().unwrap(),
    ]);
    let out = common::hearth()
        .current_dir(&dir)
        .args([
            "perception",
            "features",
            "--data",
            "data",
            "--split",
            "train",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `hearth eval --shard I/N` over one folder, as a job array runs it: no shard but the last
/// writes the results, and the last one writes exactly what one unsharded run does.
#[test]
fn evaluation_shards_over_one_folder_merge_into_the_unsharded_results() {
    let dir = common::temp_dir("eval-shards");
    let path = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let data = path("data");
    common::hearth_ok(&[
        "gen",
        "--split",
        "valid_seen",
        "--episodes",
        "9",
        "--out",
        &data,
    ]);
    let eval = |out: &str, shard: Option<&str>| {
        let mut args = vec![
            "eval",
            "--agent",
            "random",
            "--data",
            &data,
            "--split",
            "valid_seen",
        ];
        args.extend(["--no-subgoals", "--max-steps", "40", "--out", out]);
        if let Some(s) = shard {
            args.extend(["--shard", s]);
        }
        common::hearth_ok(&args)
    };
    let (sharded, whole) = (path("sharded.json"), path("whole.json"));
    for (k, shard) in ["0/3", "2/3", "1/3"].into_iter().enumerate() {
        let (stdout, _) = eval(&sharded, Some(shard));
        let written = std::path::Path::new(&sharded).exists();
        assert_eq!(written, k == 2, "after shard {shard}:\n{stdout}");
    }
    // Shards finishing together may both merge, so the parts stay; one unsharded run removes
    // its own.
    assert!(dir.join("sharded.parts").is_dir());
    eval(&whole, None);
    assert!(!dir.join("whole.parts").exists());
    let read = |p: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let (a, b) = (read(&sharded), read(&whole));
    assert_eq!(a["episodes"], 9);
    assert_eq!(a["outcomes"], b["outcomes"]);
    assert_eq!(a["sr"], b["sr"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `tools/ablations.sh` once passed `--eval-every` twice to two of its rows, which clap refuses:
/// every training command of the scripts the README gives must parse. Each is run through the
/// binary's own parser with `--help` last, which stops before training but after any error in
/// the arguments before it.
#[test]
fn regression_the_ablation_script_passed_a_flag_twice() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for script in ["tools/ablations.sh", "tools/dagger_full.sh"] {
        let text = std::fs::read_to_string(root.join(script)).unwrap();
        let mut vars: Vec<(String, String)> = vec![
            ("$DATA".into(), "data".into()),
            ("$RUNS".into(), "runs".into()),
            ("$SEED".into(), "0".into()),
            ("$M".into(), String::new()),
            ("$epochs".into(), "8".into()),
        ];
        let expand = |line: &str, vars: &[(String, String)]| {
            let mut s = line.to_string();
            while let Some(at) = s.find("$(row ") {
                let end = at + s[at..].find(')').unwrap();
                let name = s[at + 6..end].to_string();
                s.replace_range(at..=end, &format!("runs/{name}/seed0"));
            }
            // Longest names first, so that `$RUNS` is not read as `$R` followed by `UNS`.
            let mut sorted = vars.to_vec();
            sorted.sort_by_key(|(k, _)| std::cmp::Reverse(k.len()));
            for (k, v) in &sorted {
                s = s.replace(&format!("\"{k}\""), v).replace(k.as_str(), v);
            }
            s.replace('"', "")
        };
        let joined = text.replace("\\\n", " ");
        let mut checked = 0;
        for line in joined.lines().map(str::trim) {
            if let Some((name, value)) = line.split_once("=\"").filter(|(n, _)| {
                !n.is_empty() && n.chars().all(|c| c.is_ascii_uppercase() || c == '_')
            }) {
                let value = expand(value.trim_end_matches('"'), &vars);
                vars.push((format!("${name}"), value));
                continue;
            }
            let Some(rest) = line.strip_prefix("$H train ") else {
                continue;
            };
            let rest = expand(rest, &vars);
            let args: Vec<&str> = rest.split_whitespace().collect();
            let out = hearth()
                .arg("train")
                .args(&args)
                .arg("--help")
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{script}: `hearth train {}` is refused: {}",
                args.join(" "),
                String::from_utf8_lossy(&out.stderr)
            );
            checked += 1;
        }
        assert!(checked >= 2, "{script}: found {checked} training commands");
    }
}
