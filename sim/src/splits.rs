//! The benchmark's scene splits: which scenes train, valid_seen, valid_unseen and test_unseen
//! use, as `scenes/splits.ron` lists them.
//!
//! A scene is a bundled file or a generated floor plan (room type and seed) with a layout
//! variant. Unseen splits use floor plans that never appear in train; valid_seen uses other
//! layouts of train's floor plans; no layout appears in two splits.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::SimError;
use hearth_api::RoomType;
pub use hearth_api::SceneRef;

use crate::load::{LoadOptions, load_scene, load_scene_str};
use crate::scene::Scene;

/// The manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Splits", deny_unknown_fields)]
pub struct Splits {
    /// Format version; must be 1.
    pub version: u32,
    /// Split name → its scenes.
    pub splits: BTreeMap<String, Vec<SceneRef>>,
    /// Folder of the manifest, for `File` references (set on load).
    #[serde(skip)]
    pub dir: PathBuf,
}

/// Whether `path` holds a scene rather than a split manifest: manifests such as `splits.ron`
/// live beside scenes, and a scene file's top-level item is `Scene(` or `(`. A file that cannot
/// be read counts as a scene, for loading to report it.
pub fn is_scene_file(path: &Path) -> bool {
    let Ok(text) = std::fs::read_to_string(path) else {
        return true;
    };
    let body = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("//") && !l.starts_with("#!"))
        .collect::<Vec<_>>()
        .join(" ");
    !(body.starts_with("Splits(") || body.starts_with("Manifest("))
}

/// The scene files of folder `dir` (not recursively), manifests left out, sorted by name.
pub fn scene_files_in(dir: &Path) -> Result<Vec<PathBuf>, SimError> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| SimError::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|f| f.extension().is_some_and(|x| x == "ron") && is_scene_file(f))
        .collect();
    found.sort();
    Ok(found)
}

/// How a dataset's `manifest.json` names the scenes a split was made from: `scenes` as an
/// absolute path, or `null` for the bundled scenes.
pub fn scenes_source(scenes: Option<&Path>) -> serde_json::Value {
    match scenes {
        Some(p) => std::path::absolute(p)
            .unwrap_or_else(|_| p.to_path_buf())
            .display()
            .to_string()
            .into(),
        None => serde_json::Value::Null,
    }
}

/// The split names Hearth knows, seen ones first.
pub const SPLIT_NAMES: [&str; 4] = ["train", "valid_seen", "valid_unseen", "test_unseen"];

/// Whether `name` can name a split (and a dataset folder): `[a-z][a-z0-9_]*`, at most 64
/// characters.
pub fn is_split_name(name: &str) -> bool {
    let mut chars = name.chars();
    name.len() <= 64
        && chars.next().is_some_and(|c| c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

/// The split a folder of scene files without a `splits.ron` makes: all of them.
pub const FOLDER_SPLIT: &str = "all";

impl Splits {
    /// The manifest `path` names, as `--scenes` reads it: a manifest file, a folder with a
    /// `splits.ron`, or a folder of scene files (one split, [`FOLDER_SPLIT`]); the bundled
    /// `splits.ron` when `path` is `None`.
    pub fn locate(path: Option<&Path>) -> Result<Splits, SimError> {
        let path = path
            .map(Path::to_path_buf)
            .unwrap_or_else(|| crate::load::bundled_scenes_dir().join("splits.ron"));
        if !path.is_dir() {
            return Splits::load(&path);
        }
        if path.join("splits.ron").is_file() {
            return Splits::load(&path.join("splits.ron"));
        }
        let files = scene_files_in(&path)?;
        if files.is_empty() {
            return Err(SimError::Io {
                path: path.display().to_string(),
                message: "no scene files (*.ron) and no splits.ron".into(),
            });
        }
        Ok(Splits::of_files(&path, &files))
    }

    /// ALFRED's floor plan numbers (`FloorPlan<n>`): per room type, the manifest's floor plans
    /// in order of first appearance, the splits taken train, valid_seen, valid_unseen,
    /// test_unseen, then any others by name, numbered from the room type's base (kitchens 1,
    /// living rooms 201, bedrooms 301, bathrooms 401). Files are their own floor plan; a
    /// generated layout shares its floor plan's number.
    pub fn floor_plan_numbers(&self) -> BTreeMap<SceneRef, u32> {
        let mut names: Vec<&String> = self.splits.keys().collect();
        let rank = |n: &str| {
            SPLIT_NAMES
                .iter()
                .position(|s| *s == n)
                .unwrap_or(SPLIT_NAMES.len())
        };
        names.sort_by_key(|n| (rank(n), n.as_str()));
        let mut next: BTreeMap<RoomType, u32> = BTreeMap::new();
        let mut out = BTreeMap::new();
        for name in names {
            for r in &self.splits[name] {
                let plan = r.floor_plan();
                if out.contains_key(&plan) {
                    continue;
                }
                let Some(room) = self.room_of(&plan) else {
                    continue;
                };
                let k = next.entry(room).or_insert(0);
                *k += 1;
                out.insert(plan, room.alfred_floor_plan_base() + *k);
            }
        }
        out
    }

    /// A floor plan's room type: a generated one's own, a file's from its scene's `room_type`.
    fn room_of(&self, r: &SceneRef) -> Option<RoomType> {
        match r {
            SceneRef::Generated { room, .. } => Some(*room),
            SceneRef::File(f) => {
                let text = std::fs::read_to_string(self.dir.join(f)).ok()?;
                Some(crate::load::parse_scene_file_str(&text, f).ok()?.room_type)
            }
        }
    }

    /// A manifest of the scene files `files` of folder `dir`, all in the split [`FOLDER_SPLIT`].
    pub fn of_files(dir: &Path, files: &[PathBuf]) -> Splits {
        let refs = files
            .iter()
            .map(|f| {
                SceneRef::File(
                    f.strip_prefix(dir)
                        .unwrap_or(f)
                        .to_string_lossy()
                        .into_owned(),
                )
            })
            .collect();
        Splits {
            version: 1,
            splits: BTreeMap::from([(FOLDER_SPLIT.to_string(), refs)]),
            dir: dir.to_path_buf(),
        }
    }

    /// The names of the splits that hold scenes, in order.
    pub fn names(&self) -> Vec<&str> {
        self.splits
            .iter()
            .filter(|(_, v)| !v.is_empty())
            .map(|(k, _)| k.as_str())
            .collect()
    }

    /// Reads and checks a manifest.
    pub fn load(path: &Path) -> Result<Splits, SimError> {
        let text = std::fs::read_to_string(path).map_err(|e| SimError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let bad = |message: String| SimError::Config(format!("{}: {message}", path.display()));
        let mut splits: Splits = ron::Options::default()
            .from_str(&text)
            .map_err(|e| bad(format!("{}: {}", e.span.start, e.code)))?;
        if splits.version != 1 {
            return Err(bad(format!(
                "unsupported splits version {}",
                splits.version
            )));
        }
        splits.dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        splits.validate().map_err(|e| match e {
            SimError::Config(message) => bad(message),
            other => other,
        })?;
        Ok(splits)
    }

    /// The rules: known split names, no layout in two splits, unseen floor plans never in train,
    /// valid_seen only on train's floor plans.
    pub fn validate(&self) -> Result<(), SimError> {
        // Split names are the user's to choose; the benchmark's four keep their rules below.
        for name in self.splits.keys() {
            if !is_split_name(name) {
                return Err(SimError::Config(format!(
                    "split name {name:?} must be lower-case letters, digits and '_', starting \
                     with a letter (the benchmark's are {SPLIT_NAMES:?})"
                )));
            }
        }
        let mut owner: HashMap<&SceneRef, &str> = HashMap::new();
        for (split, scenes) in &self.splits {
            for s in scenes {
                if let Some(other) = owner.insert(s, split) {
                    return Err(SimError::Config(format!(
                        "{} is in both {other} and {split}",
                        s.name()
                    )));
                }
            }
        }
        let train: Vec<SceneRef> = self
            .scenes("train")
            .iter()
            .map(SceneRef::floor_plan)
            .collect();
        for split in ["valid_unseen", "test_unseen"] {
            for s in self.scenes(split) {
                if train.contains(&s.floor_plan()) {
                    return Err(SimError::Config(format!(
                        "{split} scene {} uses a floor plan that train uses",
                        s.name()
                    )));
                }
            }
        }
        for s in self.scenes("valid_seen") {
            if !train.contains(&s.floor_plan()) {
                return Err(SimError::Config(format!(
                    "valid_seen scene {} is not a layout of a train floor plan",
                    s.name()
                )));
            }
        }
        Ok(())
    }

    /// The scenes of `split` (empty when it is not listed).
    pub fn scenes(&self, split: &str) -> &[SceneRef] {
        self.splits
            .get(split)
            .map(Vec::as_slice)
            .unwrap_or_default()
    }

    /// Loads (or generates) a scene of the manifest.
    pub fn load_scene(&self, r: &SceneRef, options: &LoadOptions) -> Result<Scene, SimError> {
        match r {
            SceneRef::File(f) => load_scene(&self.dir.join(f), options),
            SceneRef::Generated {
                room,
                seed,
                variant,
            } => {
                let (text, _) = crate::generate::generate_layout(*room, *seed, *variant, options)?;
                load_scene_str(&text, Path::new(&format!("{}.ron", r.name())), options)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundled_floor_plans_are_numbered_as_alfreds() {
        let splits = Splits::load(&crate::load::bundled_scenes_dir().join("splits.ron")).unwrap();
        let nums = splits.floor_plan_numbers();
        assert_eq!(nums.len(), 120);
        let mut sorted: Vec<u32> = nums.values().copied().collect();
        sorted.sort_unstable();
        let want: Vec<u32> = [0, 200, 300, 400]
            .iter()
            .flat_map(|base| (1..=30).map(move |k| base + k))
            .collect();
        assert_eq!(sorted, want);
        assert_eq!(nums[&SceneRef::File("kitchen_1.ron".into())], 1);
        // valid_seen's layouts share their train floor plan's number.
        for r in splits.scenes("valid_seen") {
            assert!(nums.contains_key(&r.floor_plan()));
        }
    }

    fn manifest(body: &str) -> Result<(), String> {
        let splits: Splits = ron::from_str(&format!("Splits(version: 1, splits: {{{body}}})"))
            .map_err(|e| e.to_string())?;
        splits.validate().map_err(|e| e.to_string())
    }

    #[test]
    fn a_sound_manifest_passes() {
        manifest(
            r#""train": [File("kitchen_1.ron"), Generated(room: Kitchen, seed: 1)],
               "valid_seen": [Generated(room: Kitchen, seed: 1, variant: 1)],
               "valid_unseen": [Generated(room: Kitchen, seed: 2)],
               "test_unseen": [Generated(room: Kitchen, seed: 3)]"#,
        )
        .unwrap();
    }

    #[test]
    fn unseen_floor_plans_must_not_be_trained_on() {
        let e = manifest(r#""train": [Generated(room: Kitchen, seed: 1)], "test_unseen": [Generated(room: Kitchen, seed: 1, variant: 2)]"#).unwrap_err();
        assert!(e.contains("uses a floor plan that train uses"), "{e}");
    }

    #[test]
    fn a_layout_belongs_to_one_split_and_valid_seen_to_train_floor_plans() {
        let e = manifest(r#""train": [File("a.ron")], "valid_seen": [File("a.ron")]"#).unwrap_err();
        assert!(e.contains("in both"), "{e}");
        let e = manifest(r#""train": [File("a.ron")], "valid_seen": [Generated(room: Bedroom, seed: 4, variant: 1)]"#).unwrap_err();
        assert!(e.contains("not a layout of a train floor plan"), "{e}");
        let e = manifest(r#""Training Set": []"#).unwrap_err();
        assert!(e.contains("must be lower-case letters"), "{e}");
        // Names of the user's choosing pass, without the benchmark's rules.
        manifest(r#""galley": [File("a.ron")], "islands_2": [File("b.ron")]"#).unwrap();
    }

    #[test]
    fn the_bundled_manifest_holds_120_floor_plans_30_per_room_type() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/splits.ron");
        let s = Splits::load(&path).unwrap();
        let mut plans: Vec<SceneRef> = SPLIT_NAMES
            .iter()
            .flat_map(|n| s.scenes(n).iter().map(SceneRef::floor_plan))
            .collect();
        plans.sort();
        plans.dedup();
        assert_eq!(plans.len(), 120);
        assert_eq!(
            s.scenes("valid_unseen").len() + s.scenes("test_unseen").len(),
            12
        );
    }
}
