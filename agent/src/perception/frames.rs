//! A dataset split's frames and labels (`hearth gen --frames --labels`), resized for one network:
//! inputs as channel-major bytes, and either the class of every cell of the mask model's grid or
//! the encoder's per-cell class presence and mean depth.

use std::path::{Path, PathBuf};

use hearth_api::MASK_CLASS_NAMES;
use hearth_api::dataset::DatasetDir;
use hearth_api::npy::{read_npy_u8, read_npy_u16};

use super::image::{CellLabels, cell_of, resize_rgb};
use crate::error::AgentError;

/// What each frame is labelled with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Targets {
    /// The class of each cell of a `side × side` grid (the mask model's output), by `rule`.
    ClassGrid { side: usize, rule: CellLabels },
    /// For each cell of a `cells × cells` grid, which classes cover at least
    /// [`PRESENCE_MIN_SHARE`] of it, and its mean depth (the encoder's training signal).
    Presence { cells: usize },
}

/// Share of a cell's pixels a class must cover to count as present in it.
pub const PRESENCE_MIN_SHARE: f32 = 0.01;

/// Which frames to read.
#[derive(Clone, Copy, Debug)]
pub struct FrameSelection {
    /// Every `every`-th frame of each episode, from its first. Default: 1.
    pub every: usize,
    /// At most this many frames in all (episodes in index order). Default: unlimited.
    pub max_frames: usize,
}

impl Default for FrameSelection {
    fn default() -> Self {
        FrameSelection {
            every: 1,
            max_frames: usize::MAX,
        }
    }
}

/// Frames and their labels, in episode order.
#[derive(Clone, Debug, Default)]
pub struct LabelledFrames {
    /// Side of the inputs in pixels.
    pub input_px: usize,
    /// `[frames, 3, input_px, input_px]` bytes.
    pub rgb: Vec<u8>,
    /// ClassGrid: `[frames, side²]` class ids. Presence: `[frames, 119, cells²]` 0/1.
    pub labels: Vec<u8>,
    /// Presence only: `[frames, cells²]` mean depth in metres (0 where nothing was drawn).
    pub depth_m: Vec<f32>,
    pub targets: Option<Targets>,
    /// Frame size of the dataset (width, height).
    pub frame_size: (usize, usize),
    pub len: usize,
}

impl LabelledFrames {
    /// Bytes of one frame's input.
    pub fn input_len(&self) -> usize {
        3 * self.input_px * self.input_px
    }

    /// Labels per frame.
    pub fn label_len(&self) -> usize {
        match self.targets {
            Some(Targets::ClassGrid { side, .. }) => side * side,
            Some(Targets::Presence { cells }) => MASK_CLASS_NAMES.len() * cells * cells,
            None => 0,
        }
    }
}

/// The episode folders of `split` that hold frames and labels.
pub fn labelled_episodes(data: &Path, split: &str) -> Result<Vec<PathBuf>, AgentError> {
    let dir = DatasetDir::new(data);
    let episodes: Vec<PathBuf> = dir
        .episodes(split)
        .map_err(|e| AgentError::Invalid(e.to_string()))?
        .into_iter()
        .filter_map(|t| t.parent().map(Path::to_path_buf))
        .filter(|e| DatasetDir::classes_npy(e).is_file() && DatasetDir::frames_npy(e).is_file())
        .collect();
    if episodes.is_empty() {
        return Err(AgentError::Invalid(format!(
            "{}: no episodes of split {split:?} with frames and labels (make them with `hearth gen --split {split} --frames --labels --out {}`)",
            data.display(),
            data.display()
        )));
    }
    Ok(episodes)
}

/// Reads the selected frames of `split` in `data`, resized to `input_px`, with `targets`.
/// `progress(done, total)` counts episodes.
pub fn load_frames(
    data: &Path,
    split: &str,
    input_px: usize,
    targets: Targets,
    selection: FrameSelection,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<LabelledFrames, AgentError> {
    let episodes = labelled_episodes(data, split)?;
    let mut out = LabelledFrames {
        input_px,
        targets: Some(targets),
        ..LabelledFrames::default()
    };
    for (k, episode) in episodes.iter().enumerate() {
        if out.len >= selection.max_frames {
            break;
        }
        read_episode(episode, targets, selection, &mut out)?;
        progress(k + 1, episodes.len());
    }
    Ok(out)
}

fn read_file(path: &Path) -> Result<Vec<u8>, AgentError> {
    std::fs::read(path).map_err(|e| AgentError::io(path, e))
}

fn npy_error(e: hearth_api::ApiError) -> AgentError {
    AgentError::Invalid(e.to_string())
}

/// Appends an episode's selected frames to `out`.
fn read_episode(
    episode: &Path,
    targets: Targets,
    selection: FrameSelection,
    out: &mut LabelledFrames,
) -> Result<(), AgentError> {
    let frames_path = DatasetDir::frames_npy(episode);
    let classes_path = DatasetDir::classes_npy(episode);
    let (shape, rgb) = read_npy_u8(
        &read_file(&frames_path)?,
        &frames_path.display().to_string(),
    )
    .map_err(npy_error)?;
    let (cshape, classes) = read_npy_u8(
        &read_file(&classes_path)?,
        &classes_path.display().to_string(),
    )
    .map_err(npy_error)?;
    let [n, h, w] = match shape[..] {
        [n, h, w, 3] if cshape == [n, h, w] => [n, h, w],
        _ => {
            return Err(AgentError::Data {
                path: classes_path.display().to_string(),
                line: None,
                message: format!("shape {cshape:?} does not match the frames' {shape:?}"),
            });
        }
    };
    let depth = match targets {
        Targets::Presence { .. } => {
            let path = DatasetDir::depth_npy(episode);
            let (dshape, depth) =
                read_npy_u16(&read_file(&path)?, &path.display().to_string()).map_err(npy_error)?;
            if dshape != [n, h, w] {
                return Err(AgentError::Data {
                    path: path.display().to_string(),
                    line: None,
                    message: format!("shape {dshape:?} does not match the frames' {shape:?}"),
                });
            }
            depth
        }
        Targets::ClassGrid { .. } => Vec::new(),
    };
    if out.len > 0 && out.frame_size != (w, h) {
        return Err(AgentError::Data {
            path: frames_path.display().to_string(),
            line: None,
            message: format!("{w}x{h} frames; earlier episodes have {:?}", out.frame_size),
        });
    }
    out.frame_size = (w, h);
    for t in (0..n).step_by(selection.every.max(1)) {
        if out.len >= selection.max_frames {
            break;
        }
        let px = w * h;
        out.rgb.extend(resize_rgb(
            &rgb[t * px * 3..(t + 1) * px * 3],
            w,
            h,
            out.input_px,
        ));
        let labels = &classes[t * px..(t + 1) * px];
        match targets {
            Targets::ClassGrid { side, rule } => out.labels.extend(rule.resize(labels, w, h, side)),
            Targets::Presence { cells } => {
                let (presence, depth_m) =
                    presence_and_depth(labels, &depth[t * px..(t + 1) * px], w, h, cells);
                out.labels.extend(presence);
                out.depth_m.extend(depth_m);
            }
        }
        out.len += 1;
    }
    Ok(())
}

/// Per cell of a `cells × cells` grid: which classes cover at least [`PRESENCE_MIN_SHARE`] of it
/// (`[119, cells²]` 0/1) and the mean depth of its drawn pixels in metres.
pub fn presence_and_depth(
    classes: &[u8],
    depth_mm: &[u16],
    w: usize,
    h: usize,
    cells: usize,
) -> (Vec<u8>, Vec<f32>) {
    let k = MASK_CLASS_NAMES.len();
    let grid = cells * cells;
    let mut counts = vec![0u32; k * grid];
    let mut area = vec![0u32; grid];
    let (mut depth_sum, mut drawn) = (vec![0.0f64; grid], vec![0u32; grid]);
    for y in 0..h {
        for x in 0..w {
            let (r, c) = cell_of(x, y, w, h, cells);
            let cell = r * cells + c;
            let p = y * w + x;
            area[cell] += 1;
            counts[(classes[p] as usize).min(k - 1) * grid + cell] += 1;
            if depth_mm[p] > 0 {
                depth_sum[cell] += depth_mm[p] as f64 / 1000.0;
                drawn[cell] += 1;
            }
        }
    }
    let presence = counts
        .iter()
        .enumerate()
        .map(|(i, &n)| u8::from(n as f32 >= PRESENCE_MIN_SHARE * area[i % grid] as f32 && n > 0))
        .collect();
    let depth = depth_sum
        .iter()
        .zip(&drawn)
        .map(|(&s, &n)| if n > 0 { (s / n as f64) as f32 } else { 0.0 })
        .collect();
    (presence, depth)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presence_needs_a_share_of_the_cell_and_depth_is_the_drawn_mean() {
        // A 20×20 frame, 2×2 cells of 10×10: class 5 fills the top-left cell but for one pixel of
        // class 7 (1% of it: present); depth 1 m there, nothing drawn elsewhere.
        let (w, h) = (20, 20);
        let mut classes = vec![0u8; w * h];
        let mut depth = vec![0u16; w * h];
        for y in 0..10 {
            for x in 0..10 {
                classes[y * w + x] = 5;
                depth[y * w + x] = 1000;
            }
        }
        classes[0] = 7;
        let (presence, depth_m) = presence_and_depth(&classes, &depth, w, h, 2);
        assert_eq!(presence[5 * 4], 1);
        assert_eq!(presence[7 * 4], 1);
        assert_eq!(presence[5 * 4 + 1], 0);
        assert_eq!(presence[0 * 4 + 1], 1, "background fills the other cells");
        assert_eq!(depth_m, vec![1.0, 0.0, 0.0, 0.0]);
    }
}
