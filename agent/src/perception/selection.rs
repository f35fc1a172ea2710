//! MOCA's instance selection: which of a frame's instances of the requested class to act on.

use super::{Instance, MaskClass};

/// Picks the instance an interaction acts on, as MOCA's and MCR-Agent's evaluation does: the
/// first time a class is asked for, its highest-scoring instance; asked for again within the
/// same subgoal, the instance whose centroid is nearest the one chosen before (the same object
/// as the agent moves, not whichever scores highest now).
#[derive(Clone, Debug, Default)]
pub struct InstanceSelector {
    /// The class chosen last in this subgoal and the centroid of its instance.
    previous: Option<(MaskClass, (f32, f32))>,
}

impl InstanceSelector {
    /// A selector with no history.
    pub fn new() -> InstanceSelector {
        InstanceSelector::default()
    }

    /// A new subgoal begins: the next request of any class takes the highest score again.
    pub fn new_subgoal(&mut self) {
        self.previous = None;
    }

    /// The instance of `class` to act on among `instances`, or `None` when none shows it.
    /// Equal scores go to the larger instance, then the earlier. A piece of a sliced object
    /// (`TomatoSliced`) that no instance shows is looked for as the whole object's class
    /// ([`MaskClass::whole`]): the mask model often names the pieces by what they were cut
    /// from, and once cut the whole object is gone.
    pub fn select<'a>(
        &mut self,
        instances: &'a [Instance],
        class: MaskClass,
    ) -> Option<&'a Instance> {
        let shown = |c: MaskClass| {
            instances
                .iter()
                .any(|i| i.class == c && i.centroid().is_some())
        };
        let class = match class.whole() {
            Some(whole) if !shown(class) && shown(whole) => whole,
            _ => class,
        };
        let of_class = instances
            .iter()
            .filter(|i| i.class == class && i.centroid().is_some());
        let chosen = match self.previous {
            Some((c, (px, py))) if c == class => of_class.min_by(|a, b| {
                let d = |i: &Instance| {
                    let (x, y) = i.centroid().expect("filtered");
                    (x - px).powi(2) + (y - py).powi(2)
                };
                d(a).total_cmp(&d(b))
            }),
            // Equal scores (the oracle's are all 1): the larger instance, as a detector is
            // surest of what it sees best.
            _ => of_class.fold(None, |best: Option<&Instance>, i| match best {
                Some(b) if (b.score, b.pixels()) >= (i.score, i.pixels()) => Some(b),
                _ => Some(i),
            }),
        }?;
        self.previous = Some((class, chosen.centroid().expect("filtered")));
        Some(chosen)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hearth_api::Mask;

    /// An instance covering the 2 × 2 box at (x, y) of a 20 × 20 frame.
    fn boxed(class: &str, score: f32, x: usize, y: usize) -> Instance {
        sized(class, score, x, y, 2)
    }

    /// An instance covering the `side × side` box at (x, y) of a 20 × 20 frame.
    fn sized(class: &str, score: f32, x: usize, y: usize, side: usize) -> Instance {
        let mut bits = vec![0u8; 400];
        for yy in y..y + side {
            for xx in x..x + side {
                bits[yy * 20 + xx] = 1;
            }
        }
        Instance {
            class: MaskClass::from_name(class).unwrap(),
            score,
            mask: Mask::from_bitmap(&bits, 20, 20),
        }
    }

    #[test]
    fn first_the_highest_score_then_the_nearest_to_the_last_choice() {
        let mug = MaskClass::from_name("Mug").unwrap();
        let mut s = InstanceSelector::new();
        let frame1 = [
            boxed("Mug", 0.6, 2, 2),
            boxed("Mug", 0.9, 15, 15),
            boxed("Cup", 1.0, 8, 8),
        ];
        assert_eq!(s.select(&frame1, mug).unwrap().score, 0.9);
        // The agent moved: the chosen mug is now at (13, 14) and scores lower than the other.
        let frame2 = [boxed("Mug", 0.95, 3, 2), boxed("Mug", 0.5, 13, 14)];
        assert_eq!(s.select(&frame2, mug).unwrap().score, 0.5);
        // A new subgoal forgets it.
        s.new_subgoal();
        assert_eq!(s.select(&frame2, mug).unwrap().score, 0.95);
        // Another class in between also starts from the score.
        let cup = MaskClass::from_name("Cup").unwrap();
        assert!(s.select(&frame2, cup).is_none());
        assert_eq!(s.select(&frame1, cup).unwrap().score, 1.0);
        assert_eq!(s.select(&frame2, mug).unwrap().score, 0.95);
    }

    #[test]
    fn a_slice_no_instance_shows_is_looked_for_as_the_whole_object() {
        let slice = MaskClass::from_name("TomatoSliced").unwrap();
        let named_whole = [boxed("Tomato", 0.7, 4, 4), boxed("Bread", 0.9, 10, 10)];
        let chosen = InstanceSelector::new().select(&named_whole, slice).unwrap();
        assert_eq!(chosen.class.name(), "Tomato");
        // Where the slice's own class is shown, it is what is chosen.
        let both = [
            boxed("Tomato", 0.9, 4, 4),
            boxed("TomatoSliced", 0.3, 10, 10),
        ];
        let chosen = InstanceSelector::new().select(&both, slice).unwrap();
        assert_eq!(chosen.class.name(), "TomatoSliced");
        // And the whole object is never looked for as its slices.
        let tomato = MaskClass::from_name("Tomato").unwrap();
        let slices = [boxed("TomatoSliced", 0.9, 4, 4)];
        assert!(InstanceSelector::new().select(&slices, tomato).is_none());
    }

    #[test]
    fn equal_scores_go_to_the_larger_instance() {
        let apple = MaskClass::from_name("Apple").unwrap();
        let frame = [sized("Apple", 1.0, 1, 1, 2), sized("Apple", 1.0, 10, 10, 4)];
        let chosen = InstanceSelector::new().select(&frame, apple).unwrap();
        assert_eq!(chosen.pixels(), 16);
    }
}
