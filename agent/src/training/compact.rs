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
    std::fs::create_dir_all(out).map_err(|e| AgentError::io(out, e))?;
    let (_, _, _, model_in, _) = files(dir);
    let (_, _, _, model_out, _) = files(out);
    for name in [
        "config.json",
        "vocab.json",
        "classes.json",
        "progress.json",
        "learning_curve.png",
    ] {
        let from = dir.join(name);
        if from.is_file() && dir != out {
            let bytes = std::fs::read(&from).map_err(|e| AgentError::io(&from, e))?;
            write_atomic(&out.join(name), &bytes)?;
        }
    }
    let tmp = model_out.with_extension("bpk.tmp");
    model
        .model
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

#[cfg(test)]
mod compact_tests {
    use super::*;
    use crate::examples::{Example, Module as LangModule};
    use crate::training::{TrainConfig, train};

    #[test]
    fn a_half_precision_copy_is_half_the_size_and_predicts_the_same() {
        let dir = std::env::temp_dir().join(format!("hearth-compact-{}", std::process::id()));
        let out = dir.join("f16");
        let _ = std::fs::remove_dir_all(&dir);
        let toy: Vec<Example> = (0..64)
            .map(|i| Example {
                text: [
                    "walk to the fridge",
                    "pick up the apple",
                    "heat the mug",
                    "put it down",
                ][i % 4]
                    .to_string(),
                label: ["GotoLocation", "PickupObject", "HeatObject", "PutObject"][i % 4]
                    .to_string(),
                group: i,
            })
            .collect();
        let config = TrainConfig {
            epochs: 4,
            min_count: 1,
            hidden: 16,
            embed_dim: 8,
            ..TrainConfig::new(LangModule::Pcc)
        };
        train(&toy, &[], &config, &dir, &mut |_, _| {}).unwrap();
        let (before, after) = compact(&dir, &out).unwrap();
        assert!(after * 10 < before * 6, "{before} -> {after} bytes");
        let texts: Vec<String> = toy.iter().take(4).map(|e| e.text.clone()).collect();
        let full = LanguageModel::load(&dir).unwrap().predict(&texts);
        let half = LanguageModel::load(&out).unwrap().predict(&texts);
        assert_eq!(full, half);
        std::fs::remove_dir_all(dir).unwrap();
    }
}
