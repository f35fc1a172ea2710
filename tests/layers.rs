//! The simulator's modules import only from layers below their own, as `sim/src/lib.rs` draws
//! them, and the agent crate never depends on the simulator.

use std::collections::BTreeSet;
use std::path::Path;

/// `sim`'s top-level modules, bottom layer first. A module may import (`crate::<module>`) only
/// modules listed before it.
const ORDER: [&str; 27] = [
    "types",
    "geometry",
    "rng",
    "diagnostic",
    "install_dirs",
    "error",
    "state",
    "action",
    "catalogue",
    "articulation",
    "scene",
    "physics",
    "navigation",
    "containment",
    "render",
    "load",
    "env",
    "task",
    "metrics",
    "expert",
    "language",
    "dataset",
    "agent",
    "evaluation",
    "generate",
    "splits",
    "output",
];

/// Every `crate::<module>` the files at `path` (a file, or a folder walked whole) of top-level
/// module `module` name: (module, imported module, file).
fn imports_of(path: &Path, out: &mut BTreeSet<(String, String, String)>, module: &str) {
    if path.is_dir() {
        for entry in std::fs::read_dir(path).unwrap() {
            imports_of(&entry.unwrap().path(), out, module);
        }
        return;
    }
    let text = std::fs::read_to_string(path).unwrap();
    for (at, _) in text.match_indices("crate::") {
        let name: String = text[at + 7..]
            .chars()
            .take_while(|c| c.is_ascii_lowercase() || *c == '_')
            .collect();
        if !name.is_empty() && name != module {
            out.insert((module.to_string(), name, path.display().to_string()));
        }
    }
}

#[test]
fn sim_modules_import_only_from_the_layers_below() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("sim/src");
    let mut imports = BTreeSet::new();
    let mut modules = BTreeSet::new();
    for entry in std::fs::read_dir(&src).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        if name == "lib" || path.extension().is_some_and(|e| e == "wgsl") {
            continue;
        }
        modules.insert(name.clone());
        imports_of(&path, &mut imports, &name);
    }
    let listed: BTreeSet<String> = ORDER.iter().map(|s| s.to_string()).collect();
    assert_eq!(
        modules, listed,
        "every module of sim/src has a place in ORDER"
    );
    let rank = |m: &str| ORDER.iter().position(|o| *o == m).unwrap();
    let upward: Vec<String> = imports
        .iter()
        .filter(|(from, to, _)| listed.contains(to) && rank(to) > rank(from))
        .map(|(from, to, file)| format!("{file}: {from} imports {to}, a layer above it"))
        .collect();
    assert!(upward.is_empty(), "{}", upward.join("\n"));
}

#[test]
fn the_agent_crate_depends_on_neither_the_simulator_nor_physics_nor_wgpu() {
    let manifest =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("agent/Cargo.toml"))
            .unwrap();
    let deps: Vec<&str> = manifest
        .lines()
        .skip_while(|l| !l.starts_with("[dependencies]"))
        .skip(1)
        .take_while(|l| !l.starts_with('['))
        .filter_map(|l| l.split(['.', ' ', '=']).next())
        .filter(|n| !n.is_empty())
        .collect();
    for forbidden in ["sim", "rapier3d", "wgpu", "parry3d"] {
        assert!(
            !deps.contains(&forbidden),
            "agent depends on {forbidden}: {deps:?}"
        );
    }
    assert!(deps.contains(&"hearth-api"), "{deps:?}");
}
