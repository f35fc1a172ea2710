//! The actions an agent can take, as data: serde for JSON, `FromStr` for the command line.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::ApiError;
use crate::verb::Verb;

/// One agent action. Serialised as `{"action": "MoveAhead"}` or
/// `{"action": "Teleport", "x": 1.0, "z": 2.0, "rotation_deg": 90.0, "horizon_deg": 30.0}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "action")]
pub enum Action {
    /// Step forward by the agent's step length.
    MoveAhead,
    /// Step backward.
    MoveBack,
    /// Step to the left without turning.
    MoveLeft,
    /// Step to the right without turning.
    MoveRight,
    /// Turn left (counter-clockwise seen from above) by the rotation step.
    RotateLeft,
    /// Turn right by the rotation step.
    RotateRight,
    /// Tilt the camera up by the horizon step.
    LookUp,
    /// Tilt the camera down by the horizon step.
    LookDown,
    /// Put the agent at a pose, for episode setup. Rotation and horizon keep their values when absent.
    Teleport {
        x: f32,
        z: f32,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rotation_deg: Option<f32>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        horizon_deg: Option<f32>,
    },
    /// Do nothing; returns fresh metadata (AI2-THOR's `Done`).
    Done,
    /// Take the target into the (empty) hand.
    PickupObject { target: Target },
    /// Put the held object on or in the target receptacle.
    PutObject { target: Target },
    /// Open the target's door, lid or drawer.
    OpenObject { target: Target },
    /// Close it.
    CloseObject { target: Target },
    /// Switch the target on.
    ToggleObjectOn { target: Target },
    /// Switch the target off.
    ToggleObjectOff { target: Target },
    /// Cut the target into pieces with the knife in hand.
    SliceObject { target: Target },
}

/// What an interaction acts on: an object id (the privileged interface of the expert and of
/// tests) or a binary mask over the last frame, resolved with ALFRED's IoU rule.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Target {
    ObjectId(String),
    Mask(Mask),
}

/// A binary mask at frame resolution, run-length encoded as ALFRED stores masks: `[start,
/// length]` runs of set pixels over the row-major image.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Mask {
    pub width: u32,
    pub height: u32,
    pub runs: Vec<[u32; 2]>,
}

impl Mask {
    /// Encodes a bitmap (one byte per pixel, nonzero = set).
    pub fn from_bitmap(bits: &[u8], width: u32, height: u32) -> Mask {
        let mut runs = Vec::new();
        let mut i = 0;
        while i < bits.len() {
            if bits[i] != 0 {
                let start = i;
                while i < bits.len() && bits[i] != 0 {
                    i += 1;
                }
                runs.push([start as u32, (i - start) as u32]);
            } else {
                i += 1;
            }
        }
        Mask {
            width,
            height,
            runs,
        }
    }

    /// Decodes to a bitmap of `width × height` bytes; runs outside the image are clipped.
    pub fn to_bitmap(&self) -> Vec<u8> {
        let n = (self.width as usize)
            .saturating_mul(self.height as usize)
            .min(1 << 26);
        let mut bits = vec![0u8; n];
        for &[start, len] in &self.runs {
            let (a, b) = (
                start as usize,
                (start as usize).saturating_add(len as usize).min(n),
            );
            if a < b {
                bits[a..b].fill(1);
            }
        }
        bits
    }
}

impl Action {
    /// The action's name as AI2-THOR spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Action::MoveAhead => "MoveAhead",
            Action::MoveBack => "MoveBack",
            Action::MoveLeft => "MoveLeft",
            Action::MoveRight => "MoveRight",
            Action::RotateLeft => "RotateLeft",
            Action::RotateRight => "RotateRight",
            Action::LookUp => "LookUp",
            Action::LookDown => "LookDown",
            Action::Teleport { .. } => "Teleport",
            Action::Done => "Done",
            Action::PickupObject { .. } => "PickupObject",
            Action::PutObject { .. } => "PutObject",
            Action::OpenObject { .. } => "OpenObject",
            Action::CloseObject { .. } => "CloseObject",
            Action::ToggleObjectOn { .. } => "ToggleObjectOn",
            Action::ToggleObjectOff { .. } => "ToggleObjectOff",
            Action::SliceObject { .. } => "SliceObject",
        }
    }

    /// The interaction's verb, if this is an interaction.
    pub fn verb(&self) -> Option<Verb> {
        Some(match self {
            Action::PickupObject { .. } => Verb::PickupObject,
            Action::PutObject { .. } => Verb::PutObject,
            Action::OpenObject { .. } => Verb::OpenObject,
            Action::CloseObject { .. } => Verb::CloseObject,
            Action::ToggleObjectOn { .. } => Verb::ToggleObjectOn,
            Action::ToggleObjectOff { .. } => Verb::ToggleObjectOff,
            Action::SliceObject { .. } => Verb::SliceObject,
            _ => return None,
        })
    }

    /// The target of an interaction, if this is one.
    pub fn target(&self) -> Option<&Target> {
        match self {
            Action::PickupObject { target }
            | Action::PutObject { target }
            | Action::OpenObject { target }
            | Action::CloseObject { target }
            | Action::ToggleObjectOn { target }
            | Action::ToggleObjectOff { target }
            | Action::SliceObject { target } => Some(target),
            _ => None,
        }
    }

    /// The interaction `verb` on `target`.
    pub fn interaction(verb: Verb, target: Target) -> Action {
        match verb {
            Verb::PickupObject => Action::PickupObject { target },
            Verb::PutObject => Action::PutObject { target },
            Verb::OpenObject => Action::OpenObject { target },
            Verb::CloseObject => Action::CloseObject { target },
            Verb::ToggleObjectOn => Action::ToggleObjectOn { target },
            Verb::ToggleObjectOff => Action::ToggleObjectOff { target },
            Verb::SliceObject => Action::SliceObject { target },
        }
    }

    /// The same interaction on another target (an object id replaced by a mask, say); `None`
    /// for actions that take no target.
    pub fn with_target(&self, target: Target) -> Option<Action> {
        self.verb().map(|v| Action::interaction(v, target))
    }

    /// The eight navigation actions and `Done`, by AI2-THOR's name.
    fn simple(name: &str) -> Option<Action> {
        Some(match name {
            "MoveAhead" => Action::MoveAhead,
            "MoveBack" => Action::MoveBack,
            "MoveLeft" => Action::MoveLeft,
            "MoveRight" => Action::MoveRight,
            "RotateLeft" => Action::RotateLeft,
            "RotateRight" => Action::RotateRight,
            "LookUp" => Action::LookUp,
            "LookDown" => Action::LookDown,
            "Done" => Action::Done,
            _ => return None,
        })
    }

    /// Every action name, as AI2-THOR spells it.
    pub const NAMES: [&'static str; 17] = [
        "MoveAhead",
        "MoveBack",
        "MoveLeft",
        "MoveRight",
        "RotateLeft",
        "RotateRight",
        "LookUp",
        "LookDown",
        "Teleport",
        "Done",
        "PickupObject",
        "PutObject",
        "OpenObject",
        "CloseObject",
        "ToggleObjectOn",
        "ToggleObjectOff",
        "SliceObject",
    ];

    /// Parses a comma-separated list such as `MoveAhead,RotateLeft,Teleport:1.5:2:90`.
    pub fn parse_list(text: &str) -> Result<Vec<Action>, ApiError> {
        text.split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(str::parse)
            .collect()
    }
}

impl fmt::Display for Action {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Action::Teleport {
                x,
                z,
                rotation_deg,
                horizon_deg,
            } => {
                write!(f, "Teleport:{x}:{z}")?;
                if let Some(r) = rotation_deg {
                    write!(f, ":{r}")?;
                    if let Some(h) = horizon_deg {
                        write!(f, ":{h}")?;
                    }
                }
                Ok(())
            }
            other => match other.target() {
                Some(Target::ObjectId(id)) => write!(f, "{}:{id}", other.name()),
                Some(Target::Mask(m)) => write!(
                    f,
                    "{}:<mask {} px>",
                    other.name(),
                    m.runs.iter().map(|r| r[1] as u64).sum::<u64>()
                ),
                None => f.write_str(other.name()),
            },
        }
    }
}

impl FromStr for Action {
    type Err = ApiError;

    /// Accepts AI2-THOR's names, ALFRED's suffixed ones (`MoveAhead_25`, `RotateLeft_90`,
    /// `LookDown_15`) and `Teleport:x:z[:rotation_deg[:horizon_deg]]`.
    fn from_str(text: &str) -> Result<Action, ApiError> {
        let bad = |message: &str| ApiError::ActionSyntax {
            text: text.to_string(),
            message: message.to_string(),
        };
        let mut parts = text.split(':');
        let head = parts.next().unwrap_or_default();
        let args: Vec<&str> = parts.collect();
        let base = match head {
            "MoveAhead_25" => "MoveAhead",
            "RotateLeft_90" => "RotateLeft",
            "RotateRight_90" => "RotateRight",
            "LookUp_15" => "LookUp",
            "LookDown_15" => "LookDown",
            other => other,
        };
        let simple = Action::simple(base);
        if let Some(a) = simple {
            return if args.is_empty() {
                Ok(a)
            } else {
                Err(bad("this action takes no arguments"))
            };
        }
        if let Some(verb) = Verb::from_name(base) {
            return match args.as_slice() {
                [id] if !id.is_empty() => {
                    Ok(Action::interaction(verb, Target::ObjectId(id.to_string())))
                }
                _ => Err(bad(
                    "interactions take one target: an object id (PickupObject:Mug_1) or a mask PNG",
                )),
            };
        }
        if base != "Teleport" {
            let hint = crate::suggest(base, Action::NAMES.into_iter())
                .map(|s| format!(" (did you mean {s}?)"))
                .unwrap_or_default();
            return Err(bad(&format!("unknown action{hint}")));
        }
        if !(2..=4).contains(&args.len()) {
            return Err(bad("Teleport takes x:z[:rotation_deg[:horizon_deg]]"));
        }
        let mut nums = Vec::new();
        for a in &args {
            let v: f32 = a
                .trim()
                .parse()
                .map_err(|_| bad(&format!("{a:?} is not a number")))?;
            nums.push(v);
        }
        Ok(Action::Teleport {
            x: nums[0],
            z: nums[1],
            rotation_deg: nums.get(2).copied(),
            horizon_deg: nums.get(3).copied(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_names_alfred_suffixes_and_teleport() {
        let list = Action::parse_list("MoveAhead, RotateLeft_90,LookDown_15,Teleport:1.5:-2:90:30")
            .unwrap();
        assert_eq!(list[0], Action::MoveAhead);
        assert_eq!(list[1], Action::RotateLeft);
        assert_eq!(list[2], Action::LookDown);
        assert_eq!(
            list[3],
            Action::Teleport {
                x: 1.5,
                z: -2.0,
                rotation_deg: Some(90.0),
                horizon_deg: Some(30.0)
            }
        );
        assert_eq!(list[3].to_string(), "Teleport:1.5:-2:90:30");
    }

    #[test]
    fn bad_actions_say_why() {
        let err = "MoveAhaed".parse::<Action>().unwrap_err().to_string();
        assert!(err.contains("did you mean MoveAhead"), "{err}");
        assert!("Teleport:1".parse::<Action>().is_err());
        assert!("Teleport:a:b".parse::<Action>().is_err());
        assert!("RotateLeft:3".parse::<Action>().is_err());
    }

    #[test]
    fn interactions_parse_with_their_target() {
        assert_eq!(
            "PickupObject:Mug_3".parse::<Action>().unwrap(),
            Action::PickupObject {
                target: Target::ObjectId("Mug_3".into())
            }
        );
        assert!("PickupObject".parse::<Action>().is_err());
        assert_eq!(
            Action::parse_list("OpenObject:Fridge_1").unwrap()[0].to_string(),
            "OpenObject:Fridge_1"
        );
    }

    #[test]
    fn masks_round_trip_through_runs() {
        let bits = [0, 1, 1, 0, 0, 1, 1, 1, 0];
        let m = Mask::from_bitmap(&bits, 3, 3);
        assert_eq!(m.runs, vec![[1, 2], [5, 3]]);
        assert_eq!(m.to_bitmap(), bits);
        let wild = Mask {
            width: 2,
            height: 2,
            runs: vec![[3, 1_000_000], [u32::MAX, u32::MAX]],
        };
        assert_eq!(wild.to_bitmap(), vec![0, 0, 0, 1]);
    }

    #[test]
    fn every_verb_names_its_action() {
        for v in Verb::ALL {
            let a = Action::interaction(v, Target::ObjectId("Mug_1".into()));
            assert_eq!(a.verb(), Some(v));
            assert_eq!(a.name(), v.name());
            assert!(Action::NAMES.contains(&a.name()));
        }
        assert_eq!(Action::MoveAhead.verb(), None);
    }

    #[test]
    fn json_round_trip() {
        for a in [
            Action::MoveAhead,
            Action::Teleport {
                x: 1.0,
                z: 2.0,
                rotation_deg: None,
                horizon_deg: Some(0.0),
            },
        ] {
            let j = serde_json::to_string(&a).unwrap();
            assert_eq!(serde_json::from_str::<Action>(&j).unwrap(), a);
        }
        assert_eq!(
            serde_json::to_string(&Action::RotateLeft).unwrap(),
            r#"{"action":"RotateLeft"}"#
        );
    }
}
