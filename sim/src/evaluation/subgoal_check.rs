//! Whether a subgoal has been achieved, judged from the world as the metadata shows it.

use crate::env::Metadata;
use crate::expert::{Subgoal, SubgoalKind};

/// Whether `s` is achieved in `m` (which must carry visibility). Checks go by type, as ALFRED's
/// subgoal evaluation does: any object of the subgoal's type counts.
///
/// - GotoLocation: the instance the expert went to is visible and within reach.
/// - PickupObject: an object of the type is in the hand.
/// - PutObject: the hand is empty and the object that was held rests in a receptacle of the type
///   (directly or on something in it).
/// - Clean/Heat/CoolObject: an object of the type is in the hand and was cleaned/heated/cooled.
/// - SliceObject: a slice of the type exists.
/// - ToggleObject: the lamp the expert switched on is on.
pub fn subgoal_done(s: &Subgoal, m: &Metadata) -> bool {
    let arg = |k: usize| s.args.get(k).map(String::as_str).unwrap_or("");
    let held = m
        .held_object
        .as_ref()
        .and_then(|h| m.objects.iter().find(|o| &o.id == h));
    match s.kind {
        SubgoalKind::GotoLocation => m
            .objects
            .iter()
            .any(|o| o.id == s.object_id && o.visible == Some(true)),
        SubgoalKind::PickupObject => held.is_some_and(|o| o.object_type == arg(0)),
        SubgoalKind::PutObject => {
            held.is_none()
                && m.objects.iter().any(|o| {
                    s.held_id.as_ref().is_none_or(|h| &o.id == h)
                        && o.object_type == arg(0)
                        && o.parent_receptacles.iter().any(|p| {
                            m.objects
                                .iter()
                                .any(|r| &r.id == p && r.object_type == arg(1))
                        })
                })
        }
        SubgoalKind::CleanObject => {
            held.is_some_and(|o| o.object_type == arg(0) && o.state.was_cleaned)
        }
        SubgoalKind::HeatObject => {
            held.is_some_and(|o| o.object_type == arg(0) && o.state.was_heated)
        }
        SubgoalKind::CoolObject => {
            held.is_some_and(|o| o.object_type == arg(0) && o.state.was_cooled)
        }
        SubgoalKind::SliceObject => {
            let sliced = format!("{}Sliced", arg(0));
            m.objects.iter().any(|o| o.object_type == sliced)
        }
        SubgoalKind::ToggleObject => m
            .objects
            .iter()
            .any(|o| o.id == s.object_id && o.state.is_on),
    }
}
