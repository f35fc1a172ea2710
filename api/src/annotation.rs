//! What annotators wrote about an episode.

use serde::{Deserialize, Serialize};

/// One person's description of an episode, as ALFRED's `turk_annotations.anns` holds it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Annotation {
    /// Which annotator wrote it (`hearth_<k>`).
    pub assignment_id: String,
    /// The goal, one sentence.
    pub task_desc: String,
    /// One instruction per subgoal.
    pub high_descs: Vec<String>,
}
