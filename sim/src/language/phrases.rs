//! The grammar's phrasings: several per subgoal and task type, picked at random per annotation.
//!
//! Placeholders: `{o}` the object, `{os}` its plural, `{r}` the receptacle, `{p}` "in" or "on",
//! `{m}` the movable receptacle, `{l}` the lamp, `{on}` what the object lies on.

pub const PICKUP: &[&str] = &[
    "Pick up the {o}",
    "Grab the {o}",
    "Take the {o}",
    "Pick the {o} up",
    "Lift the {o}",
    "Get the {o}",
];
pub const PICKUP_FROM: &[&str] = &[
    "Pick up the {o} from the {on}",
    "Take the {o} off the {on}",
    "Grab the {o} that is on the {on}",
    "Remove the {o} from the {on}",
];
pub const PUT: &[&str] = &[
    "Put the {o} {p} the {r}",
    "Place the {o} {p} the {r}",
    "Set the {o} down {p} the {r}",
    "Leave the {o} {p} the {r}",
    "Put it {p} the {r}",
    "Place it {p} the {r}",
    "Drop the {o} {p} the {r}",
];
pub const CLEAN: &[&str] = &[
    "Rinse the {o} in the sink, then take it out",
    "Wash the {o} in the sink",
    "Clean the {o} under the faucet and pick it back up",
    "Put the {o} in the sink, turn the water on and off, and take the {o} out",
    "Rinse off the {o} and take it back",
];
pub const HEAT: &[&str] = &[
    "Heat the {o} in the microwave, then take it out",
    "Microwave the {o} and remove it",
    "Put the {o} in the microwave, turn it on, then take the {o} back out",
    "Warm the {o} up in the microwave",
    "Cook the {o} in the microwave and take it out again",
];
pub const COOL: &[&str] = &[
    "Chill the {o} in the fridge, then take it out",
    "Put the {o} in the fridge to cool, then take it back",
    "Cool the {o} in the refrigerator and remove it",
    "Place the {o} in the fridge, close it, then take the {o} out",
];
pub const SLICE: &[&str] = &[
    "Slice the {o}",
    "Cut the {o} into slices",
    "Use the knife to slice the {o}",
    "Cut up the {o}",
    "Slice up the {o} with the knife",
];
pub const TOGGLE: &[&str] = &[
    "Turn on the {l}",
    "Switch on the {l}",
    "Turn the {l} on",
    "Flip the {l} on",
    "Switch the {l} on",
];

pub const TURN_LEFT: &[&str] = &["turn left", "turn to your left", "go left", "hang a left"];
pub const TURN_RIGHT: &[&str] = &[
    "turn right",
    "turn to your right",
    "go right",
    "hang a right",
];
pub const TURN_AROUND: &[&str] = &[
    "turn around",
    "turn to face the other way",
    "spin around",
    "turn back",
];
pub const AHEAD_SHORT: &[&str] = &[
    "take a step forward",
    "step ahead",
    "move forward a little",
    "take a step",
];
pub const AHEAD: &[&str] = &[
    "walk forward {d}",
    "go straight {d}",
    "walk ahead {d}",
    "head forward {d}",
    "move forward {d}",
];
pub const TO_DEST: &[&str] = &[
    "to the {dest}",
    "until you reach the {dest}",
    "up to the {dest}",
    "over to the {dest}",
];
pub const SHORT_GOTO: &[&str] = &[
    "Go to the {dest}",
    "Head to the {dest}",
    "Walk over to the {dest}",
    "Make your way to the {dest}",
    "Move to the {dest}",
];
pub const NEAR: &[&str] = &[
    "by the {x}",
    "next to the {x}",
    "near the {x}",
    "beside the {x}",
];
pub const LOOK_DOWN: &[&str] = &["look down", "look down at it", "face down"];
pub const LOOK_UP: &[&str] = &["look up", "raise your view"];

pub const GOAL_SIMPLE: &[&str] = &[
    "Put a {o} {p} the {r}.",
    "Place a {o} {p} the {r}.",
    "Move a {o} to the {r}.",
    "Take a {o} and leave it {p} the {r}.",
    "Put the {o} {p} the {r}.",
];
pub const GOAL_TWO: &[&str] = &[
    "Put two {os} {p} the {r}.",
    "Place a pair of {os} {p} the {r}.",
    "Move two {os} to the {r}.",
    "Put both {os} {p} the {r}.",
];
pub const GOAL_LOOK: &[&str] = &[
    "Examine a {o} under the light of the {l}.",
    "Look at the {o} by the light of the {l}.",
    "Pick up a {o} and turn on the {l}.",
    "Hold the {o} under the {l}.",
    "Inspect a {o} in the light of a {l}.",
];
pub const GOAL_CLEAN: &[&str] = &[
    "Put a clean {o} {p} the {r}.",
    "Rinse a {o} and put it {p} the {r}.",
    "Wash the {o}, then place it {p} the {r}.",
    "Place a washed {o} {p} the {r}.",
];
pub const GOAL_HEAT: &[&str] = &[
    "Put a heated {o} {p} the {r}.",
    "Microwave a {o} and put it {p} the {r}.",
    "Warm up a {o} and place it {p} the {r}.",
    "Place a hot {o} {p} the {r}.",
];
pub const GOAL_COOL: &[&str] = &[
    "Put a chilled {o} {p} the {r}.",
    "Cool a {o} in the fridge and place it {p} the {r}.",
    "Place a cold {o} {p} the {r}.",
    "Chill the {o}, then put it {p} the {r}.",
];
pub const GOAL_MRECEP: &[&str] = &[
    "Put a {m} with a {o} in it {p} the {r}.",
    "Move a {o} in a {m} to the {r}.",
    "Place the {m} holding the {o} {p} the {r}.",
    "Put the {o} in a {m} and set them {p} the {r}.",
];
pub const GOAL_SLICED_PREFIX: &[&str] = &[
    "Slice a {w} and ",
    "Cut up a {w}, then ",
    "After slicing a {w}, ",
];
