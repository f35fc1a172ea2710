//! The 119 classes of MOCA's and MCR-Agent's Mask R-CNN: a background class, ALFRED's 108
//! object types (in `gen/constants.py`'s order) and ten more (sliced types, parts and fixtures).

use serde::{Deserialize, Serialize};

use crate::error::ApiError;

/// The class names, index = class id: `"0"` (background), ALFRED's `OBJECTS`, then
/// `AppleSliced, ShowerCurtain, TomatoSliced, LettuceSliced, Lamp, ShowerHead, EggCracked,
/// BreadSliced, PotatoSliced, Faucet`, as MOCA's `classes` list.
pub const MASK_CLASS_NAMES: [&str; 119] = [
    "0",
    "AlarmClock",
    "Apple",
    "ArmChair",
    "BaseballBat",
    "BasketBall",
    "Bathtub",
    "BathtubBasin",
    "Bed",
    "Blinds",
    "Book",
    "Boots",
    "Bowl",
    "Box",
    "Bread",
    "ButterKnife",
    "Cabinet",
    "Candle",
    "Cart",
    "CD",
    "CellPhone",
    "Chair",
    "Cloth",
    "CoffeeMachine",
    "CounterTop",
    "CreditCard",
    "Cup",
    "Curtains",
    "Desk",
    "DeskLamp",
    "DishSponge",
    "Drawer",
    "Dresser",
    "Egg",
    "FloorLamp",
    "Footstool",
    "Fork",
    "Fridge",
    "GarbageCan",
    "Glassbottle",
    "HandTowel",
    "HandTowelHolder",
    "HousePlant",
    "Kettle",
    "KeyChain",
    "Knife",
    "Ladle",
    "Laptop",
    "LaundryHamper",
    "LaundryHamperLid",
    "Lettuce",
    "LightSwitch",
    "Microwave",
    "Mirror",
    "Mug",
    "Newspaper",
    "Ottoman",
    "Painting",
    "Pan",
    "PaperTowel",
    "PaperTowelRoll",
    "Pen",
    "Pencil",
    "PepperShaker",
    "Pillow",
    "Plate",
    "Plunger",
    "Poster",
    "Pot",
    "Potato",
    "RemoteControl",
    "Safe",
    "SaltShaker",
    "ScrubBrush",
    "Shelf",
    "ShowerDoor",
    "ShowerGlass",
    "Sink",
    "SinkBasin",
    "SoapBar",
    "SoapBottle",
    "Sofa",
    "Spatula",
    "Spoon",
    "SprayBottle",
    "Statue",
    "StoveBurner",
    "StoveKnob",
    "DiningTable",
    "CoffeeTable",
    "SideTable",
    "TeddyBear",
    "Television",
    "TennisRacket",
    "TissueBox",
    "Toaster",
    "Toilet",
    "ToiletPaper",
    "ToiletPaperHanger",
    "ToiletPaperRoll",
    "Tomato",
    "Towel",
    "TowelHolder",
    "TVStand",
    "Vase",
    "Watch",
    "WateringCan",
    "Window",
    "WineBottle",
    "AppleSliced",
    "ShowerCurtain",
    "TomatoSliced",
    "LettuceSliced",
    "Lamp",
    "ShowerHead",
    "EggCracked",
    "BreadSliced",
    "PotatoSliced",
    "Faucet",
];

/// One of the 119 mask classes (AI2-THOR type names).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct MaskClass(u8);

impl MaskClass {
    /// How many classes there are, background included.
    pub const COUNT: usize = MASK_CLASS_NAMES.len();
    /// Class 0: no object.
    pub const BACKGROUND: MaskClass = MaskClass(0);

    /// The class of an AI2-THOR type name (exact, case-sensitive), if it is one of the 119.
    pub fn from_name(name: &str) -> Option<MaskClass> {
        MASK_CLASS_NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| MaskClass(i as u8))
    }

    /// The class with id `index`.
    pub fn from_index(index: usize) -> Option<MaskClass> {
        (index < Self::COUNT).then_some(MaskClass(index as u8))
    }

    /// The class id (0 is background).
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The type name.
    pub fn name(self) -> &'static str {
        MASK_CLASS_NAMES[self.index()]
    }

    /// For a piece of a cut or cracked object (`AppleSliced`, `EggCracked`, ...), the class of
    /// the whole object it came from; `None` for every other class. Slicing removes the whole
    /// object, so where a frame shows its material the pieces are what is there.
    pub fn whole(self) -> Option<MaskClass> {
        let whole = match self.name() {
            "AppleSliced" => "Apple",
            "TomatoSliced" => "Tomato",
            "LettuceSliced" => "Lettuce",
            "BreadSliced" => "Bread",
            "PotatoSliced" => "Potato",
            "EggCracked" => "Egg",
            _ => return None,
        };
        MaskClass::from_name(whole)
    }

    /// Every class but the background, in id order.
    pub fn objects() -> impl Iterator<Item = MaskClass> {
        (1..Self::COUNT).map(|i| MaskClass(i as u8))
    }
}

impl std::fmt::Display for MaskClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl TryFrom<String> for MaskClass {
    type Error = ApiError;

    fn try_from(name: String) -> Result<MaskClass, ApiError> {
        MaskClass::from_name(&name).ok_or_else(|| {
            ApiError::UnknownClass(format!(
                "{name:?} is not one of the 119 mask classes{}",
                crate::suggest(&name, MASK_CLASS_NAMES.iter().copied())
                    .map(|s| format!(" (did you mean {s:?}?)"))
                    .unwrap_or_default()
            ))
        })
    }
}

impl From<MaskClass> for String {
    fn from(c: MaskClass) -> String {
        c.name().to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_list_is_mocas_119_with_alfreds_objects_first() {
        assert_eq!(MaskClass::COUNT, 119);
        assert_eq!(MaskClass::from_name("AlarmClock").unwrap().index(), 1);
        assert_eq!(MaskClass::from_name("WineBottle").unwrap().index(), 108);
        assert_eq!(MaskClass::from_name("AppleSliced").unwrap().index(), 109);
        assert_eq!(MaskClass::from_name("Faucet").unwrap().index(), 118);
        let mut names = MASK_CLASS_NAMES.to_vec();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), 119, "no name twice");
    }

    #[test]
    fn pieces_name_the_class_of_the_object_they_were_cut_from() {
        let whole = |n: &str| MaskClass::from_name(n).unwrap().whole().map(MaskClass::name);
        assert_eq!(whole("AppleSliced"), Some("Apple"));
        assert_eq!(whole("EggCracked"), Some("Egg"));
        assert_eq!(whole("PotatoSliced"), Some("Potato"));
        assert_eq!(whole("Apple"), None);
        assert_eq!(whole("SinkBasin"), None);
    }

    #[test]
    fn an_unknown_class_is_refused_with_a_suggestion() {
        let e = MaskClass::try_from("Mugg".to_string())
            .unwrap_err()
            .to_string();
        assert!(e.contains("\"Mug\""), "{e}");
        let c: MaskClass = serde_json::from_str("\"SinkBasin\"").unwrap();
        assert_eq!(serde_json::to_string(&c).unwrap(), "\"SinkBasin\"");
    }
}
