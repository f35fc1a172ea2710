//! Trained policies loaded from a `hearth train mcr` folder for inference: the master policy
//! from `nav/`, the interaction policies from `pickup/` … `toggle/`.

use std::path::Path;

use burn::module::Module;
use burn::tensor::Device;
use hearth_api::SubgoalKind;

use super::config::{McrReport, McrTrainConfig};
use super::flat::{FlatPolicy, FlatPolicyConfig};
use super::interaction::{InteractionPolicy, InteractionPolicyConfig};
use super::master::{MasterPolicy, MasterPolicyConfig};
use super::module::PolicyModule;
use super::train::VOCAB_FILE;
use crate::backend::Backend;
use crate::error::AgentError;
use crate::tokenizer::Tokenizer;
use crate::training::checkpoint::{RunFiles, load_weights};
use crate::training::compact::save_half;
use crate::training::model_dir::read_json;

/// One trained policy with its vocabulary and run configuration.
#[derive(Debug)]
pub struct LoadedPolicy<M> {
    pub model: M,
    pub tokenizer: Tokenizer,
    pub config: McrTrainConfig,
    /// Features' channels and cells the policy reads.
    pub shape: (usize, usize),
}

impl<M> LoadedPolicy<M> {
    /// An instruction's token ids, cut as in training.
    pub fn tokens(&self, text: &str) -> Vec<usize> {
        let mut ids = self.tokenizer.encode(text);
        ids.truncate(self.config.max_tokens);
        ids
    }
}

/// The master policy and the seven interaction policies.
#[derive(Debug)]
pub struct McrPolicies {
    pub master: LoadedPolicy<MasterPolicy>,
    /// In [`SubgoalKind::interactions`] order; `None` where the folder has no such policy (its
    /// training data had no subgoal of that type): the agent then fails those subgoals.
    pub interactions: Vec<Option<LoadedPolicy<InteractionPolicy>>>,
    /// The single interaction policy of every interaction subgoal (`interact/`, the ablation
    /// without modular interaction policies); when present, `interactions` are all `None`.
    pub shared: Option<LoadedPolicy<InteractionPolicy>>,
    pub device: Device,
}

impl McrPolicies {
    /// Loads every policy of `dir`; a missing or corrupt one is refused, naming its folder.
    pub fn load(dir: &Path) -> Result<McrPolicies, AgentError> {
        let device = Backend::from_env()?.device()?;
        let master = load_policy(dir, PolicyModule::Nav, |c, _| {
            MasterPolicyConfig::new(c).init(&device).valid()
        })?;
        let interaction = |module: PolicyModule| {
            if !dir.join(module.name()).exists() {
                return Ok(None);
            }
            load_policy(dir, module, |c, _| {
                InteractionPolicyConfig::new(c).init(&device).valid()
            })
            .map(Some)
        };
        let shared = interaction(PolicyModule::Interact)?;
        let interactions = SubgoalKind::interactions()
            .iter()
            .map(|&k| interaction(PolicyModule::of_kind(k)))
            .collect::<Result<Vec<_>, _>>()?;
        if shared.is_some()
            && let Some(m) = interactions.iter().flatten().next()
        {
            return Err(AgentError::Model {
                path: dir.display().to_string(),
                message: format!(
                    "holds both the single interaction policy (interact/) and the {} policy: \
                     one or the other",
                    m.config.module
                ),
            });
        }
        Ok(McrPolicies {
            master,
            interactions,
            shared,
            device,
        })
    }

    /// Whether the master policy reads the OEM's class (every agent but the ablation without
    /// the OEM).
    pub fn reads_object(&self) -> bool {
        self.master.config.sizes.object_dim > 0
    }

    /// Copies the policies folder `dir` to `out` with every weight in half precision (f16), as
    /// shipped; [`McrPolicies::load`] reads either. Returns the weights' bytes before and after.
    pub fn compact(dir: &Path, out: &Path) -> Result<(u64, u64), AgentError> {
        let device = Device::flex();
        let names = ["config.json", VOCAB_FILE, "progress.json", "learning_curve.png"];
        let mut total = (0, 0);
        for module in PolicyModule::ALL
            .into_iter()
            .chain([PolicyModule::Interact, PolicyModule::Flat])
        {
            let (from, to) = (dir.join(module.name()), out.join(module.name()));
            if !from.exists() && (module != PolicyModule::Nav || FlatPolicies::in_folder(dir)) {
                continue;
            }
            let sizes = if module == PolicyModule::Flat {
                let p = load_policy(dir, module, |c, t| flat_config(c, t).init(&device))?;
                save_half(p.model, &from, &to, &names)?
            } else if module == PolicyModule::Nav {
                let p = load_policy(dir, module, |c, _| MasterPolicyConfig::new(c).init(&device))?;
                save_half(p.model, &from, &to, &names)?
            } else {
                let p = load_policy(dir, module, |c, _| InteractionPolicyConfig::new(c).init(&device))?;
                save_half(p.model, &from, &to, &names)?
            };
            total = (total.0 + sizes.0, total.1 + sizes.1);
        }
        let curve = dir.join("closed_loop.png");
        if curve.is_file() && dir != out {
            std::fs::copy(&curve, out.join("closed_loop.png")).map_err(|e| AgentError::io(&curve, e))?;
        }
        Ok(total)
    }

    /// The interaction policy of `kind`; `None` for navigation and for a policy the folder
    /// lacks.
    pub fn interaction(&self, kind: SubgoalKind) -> Option<&LoadedPolicy<InteractionPolicy>> {
        let i = kind.interaction_index()?;
        self.shared.as_ref().or(self.interactions[i].as_ref())
    }

    /// The interaction policies the folder lacks.
    pub fn missing(&self) -> Vec<PolicyModule> {
        if self.shared.is_some() {
            return Vec::new();
        }
        SubgoalKind::interactions()
            .iter()
            .zip(&self.interactions)
            .filter(|(_, p)| p.is_none())
            .map(|(&k, _)| PolicyModule::of_kind(k))
            .collect()
    }
}

/// The flat policy of the ablations without the hierarchy (`flat/`) and, for the row that keeps
/// modular interaction policies, the seven interaction policies whose class heads name its
/// targets.
#[derive(Debug)]
pub struct FlatPolicies {
    pub flat: LoadedPolicy<FlatPolicy>,
    /// In [`SubgoalKind::interactions`] order; `None` where the folder has none (the flat
    /// policy's own class head names those targets).
    pub interactions: Vec<Option<LoadedPolicy<InteractionPolicy>>>,
    pub device: Device,
}

impl FlatPolicies {
    /// Whether `dir` holds a flat policy.
    pub fn in_folder(dir: &Path) -> bool {
        dir.join(PolicyModule::Flat.name()).is_dir()
    }

    /// Loads `dir/flat` and whatever interaction policies `dir` has.
    pub fn load(dir: &Path) -> Result<FlatPolicies, AgentError> {
        let device = Backend::from_env()?.device()?;
        let flat = load_policy(dir, PolicyModule::Flat, |c, t| {
            flat_config(c, t).init(&device).valid()
        })?;
        let interactions = SubgoalKind::interactions()
            .iter()
            .map(|&k| {
                let module = PolicyModule::of_kind(k);
                if !dir.join(module.name()).exists() {
                    return Ok(None);
                }
                load_policy(dir, module, |c, _| {
                    InteractionPolicyConfig::new(c).init(&device).valid()
                })
                .map(Some)
            })
            .collect::<Result<Vec<_>, AgentError>>()?;
        Ok(FlatPolicies {
            flat,
            interactions,
            device,
        })
    }

    /// Whether the flat policy reads the OEM's class.
    pub fn reads_object(&self) -> bool {
        self.flat.config.sizes.object_dim > 0
    }

    /// Whether it reads the front view alone (else all five).
    pub fn egocentric(&self) -> bool {
        self.flat.config.sizes.flat_views == 1
    }

    /// The agent these policies make: `mcr-wo-nih` (row c), `mcr-oem-only` (row e), `seq2seq`,
    /// `moca`, or `flat` for other configurations.
    pub fn name(&self) -> &'static str {
        let factorized = self.flat.config.sizes.flat_factorized;
        match (self.reads_object(), self.egocentric(), self.modular_classes(), factorized) {
            (true, false, true, false) => "mcr-wo-nih",
            (true, false, false, false) => "mcr-oem-only",
            (false, true, false, false) => "seq2seq",
            (false, true, false, true) => "moca",
            _ => "flat",
        }
    }

    /// Whether modular interaction policies name the targets (else the flat policy's head).
    pub fn modular_classes(&self) -> bool {
        self.interactions.iter().any(Option::is_some)
    }

    /// The interaction policy naming the targets of `kind`'s subgoals, if the folder has it.
    pub fn interaction(&self, kind: SubgoalKind) -> Option<&LoadedPolicy<InteractionPolicy>> {
        kind.interaction_index()
            .and_then(|i| self.interactions[i].as_ref())
    }
}

/// The flat policy's sizes from its decoder's and its run's configuration.
pub fn flat_config(core: super::core::PolicyCoreConfig, run: &McrTrainConfig) -> FlatPolicyConfig {
    FlatPolicyConfig::new(core).with_factorized(run.sizes.flat_factorized)
}

fn load_policy<M: Module>(
    dir: &Path,
    module: PolicyModule,
    init: impl Fn(super::core::PolicyCoreConfig, &McrTrainConfig) -> M,
) -> Result<LoadedPolicy<M>, AgentError> {
    let folder = dir.join(module.name());
    let files = RunFiles::of(&folder);
    if !files.model.exists() {
        return Err(AgentError::Model {
            path: folder.display().to_string(),
            message: format!(
                "no trained {module} policy (run `hearth train mcr --module {module} --out {}`)",
                dir.display()
            ),
        });
    }
    let config: McrTrainConfig = read_json(&files.config, &folder)?;
    if config.module != module {
        return Err(AgentError::Model {
            path: folder.display().to_string(),
            message: format!("holds the {} policy, not {module}", config.module),
        });
    }
    let report: McrReport = read_json(&files.progress, &folder)?;
    let words: Vec<String> = read_json(&folder.join(VOCAB_FILE), &folder)?;
    let tokenizer = Tokenizer::from_words(words);
    let core = config
        .sizes
        .core(module, tokenizer.len(), report.channels, report.cells);
    let model = load_weights(init(core, &config), &folder)?;
    Ok(LoadedPolicy {
        model,
        tokenizer,
        config,
        shape: (report.channels, report.cells),
    })
}
