//! A trained language module, loaded for inference: texts in, classes out.

use std::path::Path;

use burn::module::Module;
use burn::tensor::{Device, Int, Tensor, TensorData};

use super::batches::buckets;
use super::config::{MAX_TOKENS, TrainConfig};
use super::model_dir::{classifier_config, files, read_json};
use crate::backend::Backend;
use crate::classifier::Classifier;
use crate::error::AgentError;
use crate::examples::Module as LangModule;
use crate::tokenizer::Tokenizer;

/// A trained module with its vocabulary and classes.
pub struct LanguageModel {
    pub config: TrainConfig,
    pub tokenizer: Tokenizer,
    pub classes: Vec<String>,
    pub(crate) model: Classifier,
    device: Device,
}

impl LanguageModel {
    /// Loads a model folder written by [`train`]. A missing or corrupt file is refused, naming it.
    pub fn load(dir: &Path) -> Result<LanguageModel, AgentError> {
        let (config_path, vocab_path, classes_path, model_path, _) = files(dir);
        let config: TrainConfig = read_json(&config_path, dir)?;
        let words: Vec<String> = read_json(&vocab_path, dir)?;
        let classes: Vec<String> = read_json(&classes_path, dir)?;
        let device = Backend::from_env()?.device()?;
        let tokenizer = Tokenizer::from_words(words);
        // Weights saved as f32 or f16 (see [`compact`]) both load, cast to the module's f32.
        let model_error = |e: burn::store::RecordError| AgentError::Model {
            path: dir.display().to_string(),
            message: format!("{}: {e:?}", model_path.display()),
        };
        let record = burn::store::ModuleRecord::load(&model_path).map_err(model_error)?;
        let model = classifier_config(&config, tokenizer.len(), classes.len())
            .init(&device)
            .try_load_record(record.cast_to_module_dtype())
            .map_err(model_error)?;
        Ok(LanguageModel {
            config,
            tokenizer,
            classes,
            model,
            device,
        })
    }

    /// The model shipped with Hearth in `assets/models/<pcc|oem>/`, trained on ALFRED's train split.
    pub fn bundled(module: LangModule) -> Result<LanguageModel, AgentError> {
        let name = match module {
            LangModule::Pcc => "pcc",
            LangModule::Oem => "oem",
        };
        LanguageModel::load(
            &Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../assets/models")
                .join(name),
        )
    }

    /// The predicted class of each text (subgoal types for the PCC, object classes for the OEM).
    pub fn predict(&self, texts: &[String]) -> Vec<String> {
        let ids: Vec<Vec<usize>> = texts.iter().map(|t| encode(&self.tokenizer, t)).collect();
        predict_ids(&self.model, &ids, &self.device)
            .into_iter()
            .map(|k| self.classes[k].clone())
            .collect()
    }
}

pub(crate) fn encode(tokenizer: &Tokenizer, text: &str) -> Vec<usize> {
    let mut ids = tokenizer.encode(text);
    ids.truncate(MAX_TOKENS);
    ids
}

/// A tensor of equal-length token sequences.
pub(crate) fn batch_tensor(seqs: &[&Vec<usize>], device: &Device) -> Tensor<2, Int> {
    let (b, t) = (seqs.len(), seqs[0].len());
    let flat: Vec<i64> = seqs
        .iter()
        .flat_map(|s| s.iter().map(|&i| i as i64))
        .collect();
    Tensor::<2, Int>::from_data(TensorData::new(flat, [b, t]), device)
}

pub(crate) fn predict_ids(model: &Classifier, ids: &[Vec<usize>], device: &Device) -> Vec<usize> {
    let mut out = vec![0; ids.len()];
    for batch in buckets(ids, 256, 0) {
        let seqs: Vec<&Vec<usize>> = batch.iter().map(|&i| &ids[i]).collect();
        let logits = model.forward(batch_tensor(&seqs, device));
        let best: Vec<i64> = logits
            .argmax(1)
            .into_data()
            .convert::<i64>()
            .try_to_vec::<i64>()
            .expect("argmax gives integers");
        for (&i, &k) in batch.iter().zip(&best) {
            out[i] = k as usize;
        }
    }
    out
}

#[cfg(test)]
mod bundled_tests {
    use super::*;

    #[test]
    fn the_shipped_pcc_reads_human_instructions() {
        let pcc = LanguageModel::bundled(LangModule::Pcc).unwrap();
        let out = pcc.predict(&[
            "Turn around and walk to the garbage bin by the TV.".into(),
            "Pick up the blue credit card on the TV stand.".into(),
            "Put the apple in the microwave and heat it up, then take it out.".into(),
        ]);
        assert_eq!(out, ["GotoLocation", "PickupObject", "HeatObject"]);
        let oem = LanguageModel::bundled(LangModule::Oem).unwrap();
        assert_eq!(
            oem.predict(&["Walk to the fridge. Open the fridge and take out the tomato.".into()]),
            ["Fridge"]
        );
    }
}
