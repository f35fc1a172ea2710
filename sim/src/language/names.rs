//! What people call object types and colours.

/// Ways people name a type, most common first. Types not listed are named by splitting their
/// CamelCase name (`SoapBottle` → "soap bottle").
const SYNONYMS: &[(&str, &[&str])] = &[
    ("AlarmClock", &["alarm clock", "clock"]),
    ("ArmChair", &["armchair", "arm chair", "chair"]),
    ("BaseballBat", &["baseball bat", "bat"]),
    ("BasketBall", &["basketball", "ball"]),
    ("BathtubBasin", &["bathtub", "tub"]),
    ("ButterKnife", &["butter knife", "knife"]),
    ("CD", &["CD", "disc", "compact disc"]),
    ("CellPhone", &["cell phone", "phone", "mobile phone"]),
    ("CoffeeMachine", &["coffee machine", "coffee maker"]),
    ("CoffeeTable", &["coffee table", "low table"]),
    ("CounterTop", &["counter", "countertop", "kitchen counter"]),
    ("CreditCard", &["credit card", "card"]),
    ("Cup", &["cup", "glass"]),
    ("DeskLamp", &["desk lamp", "lamp", "table lamp"]),
    ("DiningTable", &["dining table", "table", "kitchen table"]),
    ("DishSponge", &["sponge", "dish sponge"]),
    ("Dresser", &["dresser", "chest of drawers"]),
    ("FloorLamp", &["floor lamp", "lamp", "standing lamp"]),
    ("Fridge", &["fridge", "refrigerator"]),
    (
        "GarbageCan",
        &["trash can", "garbage can", "bin", "trash bin"],
    ),
    ("HandTowel", &["hand towel", "towel"]),
    ("HousePlant", &["plant", "house plant"]),
    ("KeyChain", &["keys", "key chain", "set of keys"]),
    ("Laptop", &["laptop", "computer"]),
    (
        "LaundryHamper",
        &["laundry basket", "hamper", "laundry hamper"],
    ),
    ("Microwave", &["microwave", "microwave oven"]),
    ("Mug", &["mug", "coffee mug", "cup"]),
    ("Newspaper", &["newspaper", "paper"]),
    ("Ottoman", &["ottoman", "footrest"]),
    ("PepperShaker", &["pepper shaker", "pepper"]),
    ("RemoteControl", &["remote", "remote control", "TV remote"]),
    ("SaltShaker", &["salt shaker", "salt"]),
    ("SideTable", &["side table", "end table", "nightstand"]),
    ("SinkBasin", &["sink", "basin", "sink basin"]),
    ("SoapBar", &["bar of soap", "soap"]),
    ("SoapBottle", &["soap bottle", "bottle of soap"]),
    ("Sofa", &["couch", "sofa"]),
    ("SprayBottle", &["spray bottle", "sprayer"]),
    ("StoveBurner", &["stove", "burner", "stove top"]),
    ("TVStand", &["TV stand", "television stand", "TV table"]),
    ("TissueBox", &["tissue box", "box of tissues"]),
    ("Toilet", &["toilet", "toilet seat"]),
    ("ToiletPaper", &["toilet paper", "roll of toilet paper"]),
    (
        "ToiletPaperHanger",
        &["toilet paper holder", "toilet paper hanger"],
    ),
    ("TowelHolder", &["towel rack", "towel holder"]),
    ("Watch", &["watch", "wristwatch"]),
    ("WateringCan", &["watering can"]),
    ("WineBottle", &["wine bottle", "bottle of wine", "bottle"]),
];

/// The names of `type_name`, most common first. Sliced types are "slice of X" and "X slice".
pub fn nouns(type_name: &str) -> Vec<String> {
    if let Some(base) = type_name.strip_suffix("Sliced") {
        return nouns(base)
            .into_iter()
            .flat_map(|n| [format!("{n} slice"), format!("slice of {n}")])
            .collect();
    }
    if let Some((_, list)) = SYNONYMS.iter().find(|(t, _)| *t == type_name) {
        return list.iter().map(|s| s.to_string()).collect();
    }
    vec![split_camel(type_name)]
}

/// One name of `type_name`: the `k`-th synonym, wrapping.
pub fn noun(type_name: &str, k: usize) -> String {
    let all = nouns(type_name);
    all[k % all.len()].clone()
}

/// The plural of a noun phrase ("slice of apple" → "slices of apple").
pub fn plural(noun: &str) -> String {
    let (head, tail) = match noun.find(" of ") {
        Some(i) => (&noun[..i], &noun[i..]),
        None => (noun, ""),
    };
    // Already plural ("keys"), or plural in -oes ("potatoes", "tomatoes").
    const PLURAL: [&str; 1] = ["keys"];
    if PLURAL.contains(&head) {
        return noun.to_string();
    }
    let head = if head.ends_with("ato") {
        format!("{head}es")
    } else if head.ends_with('s')
        || head.ends_with("sh")
        || head.ends_with("ch")
        || head.ends_with('x')
    {
        format!("{head}es")
    } else if head.ends_with('y') && !head.ends_with("ey") && !head.ends_with("ay") {
        format!("{}ies", &head[..head.len() - 1])
    } else if head.ends_with("knife") {
        format!("{}ves", &head[..head.len() - 2])
    } else {
        format!("{head}s")
    };
    format!("{head}{tail}")
}

fn split_camel(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            out.push(' ');
        }
        out.extend(c.to_lowercase());
    }
    out
}

/// The colour word nearest to an sRGB colour (red, white, dark, ...).
pub fn colour_name(rgb: (u8, u8, u8)) -> &'static str {
    const PALETTE: [(&str, (f32, f32, f32)); 12] = [
        ("black", (20.0, 20.0, 20.0)),
        ("white", (235.0, 235.0, 235.0)),
        ("grey", (128.0, 128.0, 128.0)),
        ("red", (200.0, 30.0, 30.0)),
        ("green", (40.0, 160.0, 50.0)),
        ("blue", (40.0, 70.0, 200.0)),
        ("yellow", (230.0, 210.0, 40.0)),
        ("orange", (240.0, 140.0, 30.0)),
        ("brown", (120.0, 75.0, 40.0)),
        ("pink", (240.0, 150.0, 180.0)),
        ("purple", (120.0, 50.0, 150.0)),
        ("beige", (215.0, 195.0, 150.0)),
    ];
    let (r, g, b) = (rgb.0 as f32, rgb.1 as f32, rgb.2 as f32);
    PALETTE
        .iter()
        .map(|(n, (pr, pg, pb))| (n, (r - pr).powi(2) + (g - pg).powi(2) + (b - pb).powi(2)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(n, _)| *n)
        .unwrap_or("grey")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_split_camel_case_and_know_synonyms_and_slices() {
        assert_eq!(noun("SoapBottle", 0), "soap bottle");
        assert_eq!(noun("Fridge", 1), "refrigerator");
        assert_eq!(noun("AppleSliced", 1), "slice of apple");
        assert_eq!(plural("slice of apple"), "slices of apple");
        assert_eq!(plural("knife"), "knives");
        assert_eq!(plural("glass"), "glasses");
        assert_eq!(plural("key chain"), "key chains");
        assert_eq!(plural("keys"), "keys", "regression: keyses");
        assert_eq!(plural("potato"), "potatoes", "regression: potatos");
        assert_eq!(plural("tomato"), "tomatoes");
        assert_eq!(colour_name((210, 25, 30)), "red");
    }
}
