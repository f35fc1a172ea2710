//! Trained perception networks loaded from their model folders for inference: the mask model
//! (a frame → instances) and the frozen visual encoder (views → feature maps).

use std::path::Path;

use burn::module::Module;
use burn::tensor::{Device, Tensor};
use hearth_api::RgbView;

use super::image::{normalise, resize_rgb};
use super::segments::class_present;
use super::training::{PerceptionFiles, PerceptionKind, PerceptionReport, PerceptionTrainConfig};
use super::{
    EncoderTrainer, Instance, MaskClass, MaskModel, VisualEncoder, instances_from_probabilities,
    weak_instances,
};
use crate::backend::Backend;
use crate::error::AgentError;
use crate::training::checkpoint::load_weights;

/// Regions smaller than this many output cells are not instances, on grids of up to 72 × 72
/// cells (the 144-pixel model's).
pub const MIN_INSTANCE_CELLS: usize = 2;

/// The same on finer grids (the 288-pixel model's 144 × 144), chosen on valid_seen: of the
/// expert's interactions 1, 2, 4 and 8 cells gave 82.29, 81.72, 83.85 and 83.85%, SR 63.33, 70.00,
/// 73.33 and 73.33 (30 episodes); on valid_unseen 4 cells gave 84.19% against 82.61% for 2, SR
/// 62.50 for both (40 episodes).
pub const MIN_INSTANCE_CELLS_FINE: usize = 4;

/// The smallest instance, in cells of a `side` × `side` output grid.
pub fn min_instance_cells(side: usize) -> usize {
    if side > 72 {
        MIN_INSTANCE_CELLS_FINE
    } else {
        MIN_INSTANCE_CELLS
    }
}

/// The probability at which a class with no region of its own is still reported where it
/// reaches it, as a weak instance ([`super::weak_instances`]). Chosen on valid_seen frames
/// (see the README's perception section).
pub const WEAK_THRESHOLD: f32 = 0.1;

/// A model folder's configuration and progress, checked to be of `kind`.
fn read_folder(
    dir: &Path,
    kind: PerceptionKind,
) -> Result<(PerceptionTrainConfig, PerceptionReport), AgentError> {
    let files = PerceptionFiles::of(dir);
    let bad = |path: &Path, message: String| AgentError::Model {
        path: dir.display().to_string(),
        message: format!("{}: {message}", path.display()),
    };
    let read = |path: &Path| std::fs::read_to_string(path).map_err(|e| bad(path, e.to_string()));
    let config: PerceptionTrainConfig = serde_json::from_str(&read(&files.config)?)
        .map_err(|e| bad(&files.config, format!("line {}: {e}", e.line())))?;
    let report: PerceptionReport = serde_json::from_str(&read(&files.progress)?)
        .map_err(|e| bad(&files.progress, format!("line {}: {e}", e.line())))?;
    if config.kind != kind {
        return Err(bad(
            &files.config,
            format!(
                "holds a {} model, not a {} one",
                config.kind.name(),
                kind.name()
            ),
        ));
    }
    Ok((config, report))
}

/// Refuses a view of another size than the model was trained on.
fn check_view(view: &RgbView<'_>, frame_size: (usize, usize)) -> Result<(), AgentError> {
    let (w, h) = (view.width as usize, view.height as usize);
    if (w, h) != frame_size {
        return Err(AgentError::Invalid(format!(
            "a {w}x{h} frame; the model was trained on {}x{} frames",
            frame_size.0, frame_size.1
        )));
    }
    if view.data.len() != w * h * 3 {
        return Err(AgentError::Invalid(format!(
            "a {w}x{h} frame needs {} bytes of colour, has {}",
            w * h * 3,
            view.data.len()
        )));
    }
    Ok(())
}

/// The views as one normalised input batch.
///
/// # Shapes
///
/// - output: `[views.len(), 3, side, side]`
fn views_batch(views: &[RgbView<'_>], side: usize, device: &Device) -> Tensor<4> {
    let mut bytes = Vec::with_capacity(views.len() * 3 * side * side);
    for v in views {
        bytes.extend(resize_rgb(
            v.data,
            v.width as usize,
            v.height as usize,
            side,
        ));
    }
    Tensor::from_data(
        burn::tensor::TensorData::new(normalise(&bytes), [views.len(), 3, side, side]),
        device,
    )
}

/// Softmax across `classes` planes of `cells` values each (`[classes, cells]`, in place): each
/// cell's values become probabilities. A plane at a time, so every pass runs along memory
/// (burn's softmax over the channel dimension copies the map through strided views twice, the
/// largest cost of a high-resolution frame).
fn softmax_planes(values: &mut [f32], classes: usize, cells: usize) {
    let mut max = vec![f32::NEG_INFINITY; cells];
    for plane in values.chunks_exact(cells).take(classes) {
        for (m, &v) in max.iter_mut().zip(plane) {
            *m = m.max(v);
        }
    }
    let mut sum = vec![0.0f32; cells];
    for plane in values.chunks_exact_mut(cells).take(classes) {
        for ((v, &m), s) in plane.iter_mut().zip(&max).zip(sum.iter_mut()) {
            *v = (*v - m).exp();
            *s += *v;
        }
    }
    for plane in values.chunks_exact_mut(cells).take(classes) {
        for (v, &s) in plane.iter_mut().zip(&sum) {
            *v /= s;
        }
    }
}

/// The mask model, ready to find instances.
#[derive(Debug)]
pub struct MaskPredictor {
    model: MaskModel,
    device: Device,
    frame_size: (usize, usize),
    /// Weak instances' probability threshold; `None` reports only the likeliest class's
    /// regions.
    weak_threshold: Option<f32>,
}

impl MaskPredictor {
    /// Loads a `hearth perception train masks` folder.
    pub fn load(dir: &Path) -> Result<MaskPredictor, AgentError> {
        let (config, report) = read_folder(dir, PerceptionKind::Masks)?;
        let device = Backend::from_env()?.device()?;
        let model = load_weights(config.masks.init(&device), dir)?;
        Ok(MaskPredictor::new(model, report.frame_size))
    }

    /// A predictor over a model in memory, for frames of `frame_size`.
    pub fn new(model: MaskModel, frame_size: (usize, usize)) -> MaskPredictor {
        let device = model
            .devices()
            .first()
            .cloned()
            .unwrap_or_else(Device::flex);
        MaskPredictor {
            model: model.valid(),
            device,
            frame_size,
            weak_threshold: Some(WEAK_THRESHOLD),
        }
    }

    /// Weak instances' probability threshold; `None` when none are reported.
    pub fn weak_threshold(&self) -> Option<f32> {
        self.weak_threshold
    }

    /// The same predictor reporting weak instances at `threshold` (`None`: none).
    pub fn with_weak_threshold(mut self, threshold: Option<f32>) -> MaskPredictor {
        self.weak_threshold = threshold;
        self
    }

    /// The network's class logits over its grid for one frame, before the softmax.
    pub fn grid(&self, view: &RgbView<'_>) -> Result<ClassGrid, AgentError> {
        check_view(view, self.frame_size)?;
        let x = views_batch(
            std::slice::from_ref(view),
            self.model.input_px(),
            &self.device,
        );
        let logits = self.model.forward(x);
        let [_, classes, side, _] = logits.dims();
        let logits = logits
            .into_data()
            .convert::<f32>()
            .try_into_vec::<f32>()
            .expect("f32 logits");
        Ok(ClassGrid {
            logits,
            classes,
            side,
            frame: (view.width as usize, view.height as usize),
        })
    }

    /// Each output cell's class probabilities: `[119, side, side]` and `side`.
    pub fn probabilities(&self, view: &RgbView<'_>) -> Result<(Vec<f32>, usize), AgentError> {
        let grid = self.grid(view)?;
        let side = grid.side;
        Ok((grid.into_probabilities(), side))
    }

    /// The instances in a frame: the likeliest class's regions, largest first, then the weak
    /// instances of the classes that have none.
    pub fn instances(&self, view: &RgbView<'_>) -> Result<Vec<Instance>, AgentError> {
        Ok(self.instances_in(self.grid(view)?))
    }

    /// [`MaskPredictor::instances`] of a frame whose grid is computed (its logits become the
    /// probabilities in place).
    pub fn instances_in(&self, grid: ClassGrid) -> Vec<Instance> {
        let (side, frame) = (grid.side, grid.frame);
        let p = grid.into_probabilities();
        let (w, h) = frame;
        let min_cells = min_instance_cells(side);
        let mut found = instances_from_probabilities(&p, side, w, h, min_cells);
        if let Some(t) = self.weak_threshold {
            let weak = weak_instances(&p, side, frame, &found, t, min_cells);
            found.extend(weak);
        }
        found
    }

    /// Whether [`MaskPredictor::instances_in`] would find an instance of `class`: the same
    /// answer at a fraction of the cost (MCR-Agent's hand-over check asks it of most frames
    /// it navigates past, and needs the instances only when the answer is yes).
    pub fn sees(&self, grid: &ClassGrid, class: MaskClass) -> bool {
        let min_cells = min_instance_cells(grid.side);
        class_present(
            &grid.logits,
            grid.side,
            class,
            min_cells,
            self.weak_threshold,
        )
    }
}

/// The mask model's class logits over its grid for one frame (`[classes, side, side]`), before
/// the softmax: what [`MaskPredictor::instances_in`] and [`MaskPredictor::sees`] read.
#[derive(Clone, Debug)]
pub struct ClassGrid {
    logits: Vec<f32>,
    classes: usize,
    side: usize,
    /// The frame's (width, height) in pixels.
    frame: (usize, usize),
}

impl ClassGrid {
    /// Side of the grid in cells.
    pub fn side(&self) -> usize {
        self.side
    }

    /// The softmax of every cell: `[classes, side, side]`.
    pub fn into_probabilities(self) -> Vec<f32> {
        let mut values = self.logits;
        softmax_planes(&mut values, self.classes, self.side * self.side);
        values
    }
}

/// The frozen visual encoder.
#[derive(Debug)]
pub struct FeatureEncoder {
    encoder: VisualEncoder,
    device: Device,
    frame_size: (usize, usize),
    channels: usize,
    cells: usize,
    /// The most threads one call spreads its views over (0: one per core).
    threads: usize,
}

impl FeatureEncoder {
    /// Loads a `hearth perception train encoder` folder (the encoder without its heads).
    pub fn load(dir: &Path) -> Result<FeatureEncoder, AgentError> {
        let (config, report) = read_folder(dir, PerceptionKind::Encoder)?;
        let device = Backend::from_env()?.device()?;
        let trainer = load_weights(EncoderTrainer::init(&config.encoder, &device), dir)?;
        Ok(FeatureEncoder {
            encoder: trainer.encoder.valid(),
            device,
            frame_size: report.frame_size,
            channels: config.encoder.feature_channels(),
            cells: config.encoder.cells(),
            threads: 0,
        })
    }

    /// The encoder spreading each call's views over at most `threads` threads (0, the
    /// default: one per core); an evaluation with a worker per core passes 1. The features
    /// keep their bits.
    pub fn with_threads(mut self, threads: usize) -> FeatureEncoder {
        self.threads = threads;
        self
    }

    /// The network itself.
    pub fn network(&self) -> &VisualEncoder {
        &self.encoder
    }

    /// The configuration it was trained with.
    pub fn config(dir: &Path) -> Result<PerceptionTrainConfig, AgentError> {
        Ok(read_folder(dir, PerceptionKind::Encoder)?.0)
    }

    /// Channels and cells per side of the feature maps.
    pub fn shape(&self) -> (usize, usize) {
        (self.channels, self.cells)
    }

    /// The feature maps of `views`, one after the other: `[views, channels, cells, cells]`.
    pub fn encode(&self, views: &[RgbView<'_>]) -> Result<Vec<f32>, AgentError> {
        for v in views {
            check_view(v, self.frame_size)?;
        }
        let x = views_batch(views, self.encoder.input_px(), &self.device);
        let features = crate::conv::with_threads(self.threads, || self.encoder.forward(x));
        Ok(features
            .into_data()
            .convert::<f32>()
            .try_into_vec::<f32>()
            .expect("f32 features"))
    }
}

/// Copies the perception model folder `dir` to `out` with its weights in half precision (f16),
/// as shipped; [`MaskPredictor::load`] and [`FeatureEncoder::load`] read either. Returns the
/// weight file's bytes before and after.
pub fn compact_perception(dir: &Path, out: &Path) -> Result<(u64, u64), AgentError> {
    use crate::training::compact::save_half;
    let files = PerceptionFiles::of(dir);
    let text =
        std::fs::read_to_string(&files.config).map_err(|e| AgentError::io(&files.config, e))?;
    let config: PerceptionTrainConfig =
        serde_json::from_str(&text).map_err(|e| AgentError::Model {
            path: dir.display().to_string(),
            message: format!("{}: line {}: {e}", files.config.display(), e.line()),
        })?;
    let (_, _) = read_folder(dir, config.kind)?;
    let device = Device::flex();
    let names = ["config.json", "progress.json", "learning_curve.png"];
    match config.kind {
        PerceptionKind::Masks => save_half(
            load_weights(config.masks.init(&device), dir)?,
            dir,
            out,
            &names,
        ),
        PerceptionKind::Encoder => save_half(
            load_weights(EncoderTrainer::init(&config.encoder, &device), dir)?,
            dir,
            out,
            &names,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::activation::softmax;

    /// A grid of pseudo-random logits over `classes` with exact and near ties planted, and a
    /// few confident blobs, so that strong, weak and tied cells all occur.
    fn tricky_grid(classes: usize, side: usize, seed: u64) -> ClassGrid {
        let cells = side * side;
        let mut state = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 40) as f32 / (1u64 << 24) as f32) - 0.5
        };
        let mut logits: Vec<f32> = (0..classes * cells).map(|_| 3.0 * next()).collect();
        for c in 0..cells {
            let r = next();
            let (a, b) = (c % classes, (c * 7 + 3) % classes);
            if r < -0.3 {
                logits[b * cells + c] = logits[a * cells + c]; // an exact tie
            } else if r < -0.1 {
                logits[b * cells + c] = f32::from_bits(logits[a * cells + c].to_bits() + 1); // a near one
            } else if r > 0.3 {
                logits[((c / side / 3) % classes) * cells + c] += 6.0; // a blob of one class
            }
        }
        ClassGrid {
            logits,
            classes,
            side,
            frame: (3 * side, 2 * side),
        }
    }

    /// `sees` is the hand-over check's shortcut: it must agree with the instances for every
    /// class, threshold and grid, ties included.
    #[test]
    fn seeing_a_class_agrees_with_the_instances_found() {
        let device = Device::flex();
        let model = super::super::MaskModelConfig::new()
            .with_input_px(16)
            .init(&device);
        let mut agreed = (0, 0);
        for threshold in [Some(WEAK_THRESHOLD), Some(0.3), None] {
            let predictor =
                MaskPredictor::new(model.clone(), (48, 32)).with_weak_threshold(threshold);
            for seed in 0..40 {
                let grid = tricky_grid(9, 16, seed);
                let instances = predictor.instances_in(grid.clone());
                for k in 0..9 {
                    let class = MaskClass::from_index(k).unwrap();
                    let found = instances.iter().any(|i| i.class == class);
                    assert_eq!(
                        predictor.sees(&grid, class),
                        found,
                        "seed {seed}, class {k}, {threshold:?}"
                    );
                    agreed.0 += usize::from(found);
                    agreed.1 += 1;
                }
            }
        }
        assert!(
            agreed.0 > agreed.1 / 4 && agreed.0 < agreed.1,
            "both answers occur: {agreed:?}"
        );
    }

    #[test]
    fn plane_softmax_matches_burns_softmax_over_channels() {
        let (classes, side) = (7, 5);
        let logits: Vec<f32> = (0..classes * side * side)
            .map(|i| ((i * 37 % 23) as f32 - 11.0) * 0.7)
            .collect();
        let device = Device::flex();
        let t = Tensor::<4>::from_data(
            burn::tensor::TensorData::new(logits.clone(), [1, classes, side, side]),
            &device,
        );
        let expected: Vec<f32> = softmax(t, 1).into_data().try_to_vec().unwrap();
        let mut mine = logits;
        softmax_planes(&mut mine, classes, side * side);
        for (a, b) in mine.iter().zip(&expected) {
            assert!((a - b).abs() < 1e-6, "{a} against {b}");
        }
    }
}
