//! The catalogue of object types, read from `assets/catalogue.ron`.

use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, OnceLock};

use serde::Deserialize;

use super::object_type::{ContentsRule, ObjectType};
use crate::error::SimError;

/// The catalogue bundled with Hearth, compiled into the library.
const BUNDLED: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../assets/catalogue.ron"
));

/// Index of a type in its catalogue; cheap to copy and compare.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TypeIndex(pub u16);

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Catalogue")]
struct CatalogueFile {
    version: u32,
    types: Vec<ObjectType>,
}

/// Every object type Hearth knows, with lookup by name.
#[derive(Debug)]
pub struct Catalogue {
    types: Vec<ObjectType>,
    by_name: HashMap<String, TypeIndex>,
}

impl Catalogue {
    /// The catalogue shipped in `assets/catalogue.ron`, parsed once per process.
    pub fn bundled() -> Arc<Catalogue> {
        static CELL: OnceLock<Arc<Catalogue>> = OnceLock::new();
        CELL.get_or_init(|| {
            Arc::new(
                Catalogue::from_ron(BUNDLED, "assets/catalogue.ron")
                    .expect("the bundled catalogue is checked by the test suite"),
            )
        })
        .clone()
    }

    /// Reads a catalogue file.
    pub fn load(path: &Path) -> Result<Catalogue, SimError> {
        let text = std::fs::read_to_string(path).map_err(|e| SimError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Catalogue::from_ron(&text, &path.display().to_string())
    }

    /// Parses catalogue text; `origin` names it in errors.
    pub fn from_ron(text: &str, origin: &str) -> Result<Catalogue, SimError> {
        let bad = |message: String| SimError::Catalogue {
            origin: origin.to_string(),
            message,
        };
        let file: CatalogueFile = ron::from_str(text).map_err(|e| bad(e.to_string()))?;
        if file.version != 1 {
            return Err(bad(format!(
                "unsupported catalogue version {} (expected 1)",
                file.version
            )));
        }
        if file.types.len() > u16::MAX as usize {
            return Err(bad("too many types".into()));
        }
        let mut by_name = HashMap::new();
        for (i, t) in file.types.iter().enumerate() {
            if by_name
                .insert(t.name.clone(), TypeIndex(i as u16))
                .is_some()
            {
                return Err(bad(format!("type {:?} listed twice", t.name)));
            }
            let (x, y, z) = t.size_m;
            if !(x > 0.0 && y > 0.0 && z > 0.0 && x.is_finite() && y.is_finite() && z.is_finite()) {
                return Err(bad(format!(
                    "type {:?}: size_m must be positive and finite",
                    t.name
                )));
            }
        }
        for t in &file.types {
            let basin = match &t.contents_rule {
                Some(ContentsRule::WashWhenOn { basin }) => Some(basin),
                _ => None,
            };
            for name in t
                .accepts
                .iter()
                .flatten()
                .chain(t.sliced_from.iter())
                .chain(t.drives.iter())
                .chain(basin)
            {
                if !by_name.contains_key(name) {
                    return Err(bad(format!(
                        "type {:?} refers to unknown type {:?}",
                        t.name, name
                    )));
                }
            }
        }
        Ok(Catalogue {
            types: file.types,
            by_name,
        })
    }

    /// Looks a type up by its exact name.
    pub fn index_of(&self, name: &str) -> Option<TypeIndex> {
        self.by_name.get(name).copied()
    }

    /// The type at `index`.
    pub fn get(&self, index: TypeIndex) -> &ObjectType {
        &self.types[index.0 as usize]
    }

    /// Looks a type up by name.
    pub fn by_name(&self, name: &str) -> Option<&ObjectType> {
        self.index_of(name).map(|i| self.get(i))
    }

    /// All types in catalogue order.
    pub fn types(&self) -> &[ObjectType] {
        &self.types
    }

    /// The sliced type that slicing `index` produces, if any (`Apple` → `AppleSliced`).
    pub fn sliced_type_of(&self, index: TypeIndex) -> Option<TypeIndex> {
        let name = &self.get(index).name;
        self.types
            .iter()
            .position(|t| t.sliced_from.as_deref() == Some(name.as_str()))
            .map(|i| TypeIndex(i as u16))
    }

    /// The known type name closest to `name`, for "did you mean" hints.
    pub fn suggest(&self, name: &str) -> Option<&str> {
        suggest(name, self.types.iter().map(|t| t.name.as_str()))
    }
}

pub use hearth_api::suggest;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_catalogue_has_alfreds_108_types_and_the_sliced_ones() {
        let c = Catalogue::bundled();
        let alfred = c
            .types()
            .iter()
            .filter(|t| t.source == super::super::TypeSource::Alfred)
            .count();
        assert_eq!(alfred, 108);
        for sliced in [
            "AppleSliced",
            "BreadSliced",
            "LettuceSliced",
            "PotatoSliced",
            "TomatoSliced",
            "EggCracked",
        ] {
            assert!(c.by_name(sliced).is_some(), "{sliced}");
        }
        let apple = c.index_of("Apple").unwrap();
        assert_eq!(c.get(c.sliced_type_of(apple).unwrap()).name, "AppleSliced");
    }

    #[test]
    fn affordances_come_from_the_data() {
        let c = Catalogue::bundled();
        let fridge = c.by_name("Fridge").unwrap();
        assert!(
            fridge.openable
                && fridge.accepts("Apple")
                && !fridge.accepts("Sofa")
                && !fridge.pickupable
        );
        let mug = c.by_name("Mug").unwrap();
        assert!(mug.pickupable && mug.movable_receptacle && mug.heatable && mug.dirtyable);
        assert!(c.by_name("Faucet").unwrap().toggleable);
        assert!(c.by_name("Knife").unwrap().is_interactable());
        assert!(!c.by_name("Window").unwrap().is_interactable());
    }

    #[test]
    fn suggestions_find_near_misses_only() {
        let c = Catalogue::bundled();
        assert_eq!(c.suggest("Mugg"), Some("Mug"));
        assert_eq!(c.suggest("countertop"), Some("CounterTop"));
        assert_eq!(c.suggest("Spaceship"), None);
    }

    #[test]
    fn state_rules_knives_and_pieces_come_from_the_data() {
        let c = Catalogue::bundled();
        let rule = |n: &str| c.by_name(n).unwrap().contents_rule.clone();
        assert_eq!(rule("Microwave"), Some(ContentsRule::HeatWhenOnAndClosed));
        assert_eq!(rule("Fridge"), Some(ContentsRule::CoolWhenClosed));
        assert_eq!(
            rule("Faucet"),
            Some(ContentsRule::WashWhenOn {
                basin: "SinkBasin".into()
            })
        );
        let knives: Vec<&str> = c
            .types()
            .iter()
            .filter(|t| t.cuts)
            .map(|t| t.name.as_str())
            .collect();
        assert_eq!(knives, ["ButterKnife", "Knife"]);
        assert_eq!(c.by_name("Egg").unwrap().slice_pieces, 1);
        assert_eq!(c.by_name("Apple").unwrap().slice_pieces, 3);
        assert_eq!(
            c.by_name("StoveKnob").unwrap().drives.as_deref(),
            Some("StoveBurner")
        );
    }

    #[test]
    fn a_catalogue_naming_an_unknown_type_is_refused() {
        let text = r#"Catalogue(version: 1, types: [ObjectType(name: "Bowl", source: Alfred, size_m: (0.1, 0.1, 0.1),
            shape: Bowl, colour: (1, 2, 3), placement: Surface, accepts: Some(["Banana"]))])"#;
        let err = Catalogue::from_ron(text, "test.ron")
            .unwrap_err()
            .to_string();
        assert!(err.contains("Banana"), "{err}");
    }
}
