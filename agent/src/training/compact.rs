//! Half-precision copies of model folders.

use std::path::Path;

use burn::module::{Module, ModuleMapper, Param};
use burn::tensor::{DType, Tensor};

use super::model::LanguageModel;
use super::model_dir::{files, write_atomic};
use crate::error::AgentError;

/// Casts every float parameter of a module to one dtype.
pub(crate) struct CastFloats(pub(crate) DType);

impl ModuleMapper for CastFloats {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let dtype = self.0;
        param.map(|t| t.cast(dtype))
    }
}

/// Copies the model folder `dir` to `out` with its weights stored in half precision (f16), half
/// the size; [`LanguageModel::load`] reads either. Returns the weight file's bytes before and after.
pub fn compact(dir: &Path, out: &Path) -> Result<(u64, u64), AgentError> {
    let model = LanguageModel::load(dir)?;
    let names = ["config.json", "vocab.json", "classes.json", "progress.json", "learning_curve.png"];
    save_half(model.model, dir, out, &names)
}

/// Writes `model` in half precision as `out/model.bpk` (atomically) beside copies of `dir`'s
/// files `names` (those it has); returns `dir`'s and `out`'s weight file sizes.
pub(crate) fn save_half<M: Module>(
    model: M,
    dir: &Path,
    out: &Path,
    names: &[&str],
) -> Result<(u64, u64), AgentError> {
    std::fs::create_dir_all(out).map_err(|e| AgentError::io(out, e))?;
    let (_, _, _, model_in, _) = files(dir);
    let (_, _, _, model_out, _) = files(out);
    for name in names {
        let from = dir.join(name);
        if from.is_file() && dir != out {
            let bytes = std::fs::read(&from).map_err(|e| AgentError::io(&from, e))?;
            write_atomic(&out.join(name), &bytes)?;
        }
    }
    let tmp = model_out.with_extension("bpk.tmp");
    model
        .map(&mut CastFloats(DType::F16))
        .save_file(&tmp)
        .map_err(|e| AgentError::Model {
            path: out.display().to_string(),
            message: format!("saving: {e:?}"),
        })?;
    let size = |p: &Path| {
        std::fs::metadata(p)
            .map(|m| m.len())
            .map_err(|e| AgentError::io(p, e))
    };
    let before = size(&model_in)?;
    std::fs::rename(&tmp, &model_out).map_err(|e| AgentError::io(&model_out, e))?;
    Ok((before, size(&model_out)?))
}
