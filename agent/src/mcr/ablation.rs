//! The rows of MCR-Agent's ablation table (a–f) and the baselines (Seq2Seq, MOCA): which
//! policies a row has and how each is configured. (The rows that change only how the agent runs, without the
//! loop escape module or with oracle perception, are evaluation switches of the full agent.)

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::config::McrTrainConfig;
use super::module::PolicyModule;
use crate::error::AgentError;

/// A trained row of the ablation table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Ablation {
    /// MCR-Agent: the master policy with the OEM's class, seven interaction policies (row a).
    #[default]
    Full,
    /// Without the object encoding module (row b): the master policy reads no object class and
    /// has no subgoal monitor (the paper ablates both), and hands over whenever it predicts
    /// `Manipulate`, having no target to look for.
    WoOem,
    /// Without the navigation–interaction hierarchy (row c): the flat policy takes every
    /// action over the concatenated instructions, the five views and the OEM's class; the
    /// modular interaction policies' class heads name its targets.
    WoNih,
    /// Without modular interaction policies (row d): one interaction policy learns every
    /// interaction subgoal from its instruction.
    WoMip,
    /// The OEM alone (row e): the flat policy, naming its targets with its own class head.
    OemOnly,
    /// The hierarchy alone (row f): the master policy without the OEM, one interaction policy.
    NihOnly,
    /// ALFRED's Seq2Seq baseline: the flat policy on the egocentric view alone, without the
    /// OEM and the monitors; one decoder predicts the action and the target class.
    Seq2Seq,
    /// The MOCA baseline: as Seq2Seq, with the class predicted by a perception stream of its
    /// own (factorised action and perception).
    Moca,
}

impl Ablation {
    /// Every trained row, in the paper's order.
    pub const ALL: [Ablation; 8] = [
        Ablation::Full,
        Ablation::WoOem,
        Ablation::WoNih,
        Ablation::WoMip,
        Ablation::OemOnly,
        Ablation::NihOnly,
        Ablation::Seq2Seq,
        Ablation::Moca,
    ];

    /// Its name on the command line and as a folder.
    pub fn name(self) -> &'static str {
        match self {
            Ablation::Full => "full",
            Ablation::WoOem => "wo-oem",
            Ablation::WoNih => "wo-nih",
            Ablation::WoMip => "wo-mip",
            Ablation::OemOnly => "oem-only",
            Ablation::NihOnly => "nih-only",
            Ablation::Seq2Seq => "seq2seq",
            Ablation::Moca => "moca",
        }
    }

    /// Its name in tables, as the paper names it.
    pub fn label(self) -> &'static str {
        match self {
            Ablation::Full => "MCR-Agent",
            Ablation::WoOem => "w/o OEM",
            Ablation::WoNih => "w/o NIH",
            Ablation::WoMip => "w/o MIP",
            Ablation::OemOnly => "OEM only",
            Ablation::NihOnly => "NIH only",
            Ablation::Seq2Seq => "Seq2Seq",
            Ablation::Moca => "MOCA",
        }
    }

    /// The policies it trains: the master policy first.
    pub fn modules(self) -> Vec<PolicyModule> {
        let mut modular = PolicyModule::ALL.to_vec();
        match self {
            Ablation::Full | Ablation::WoOem => modular,
            Ablation::WoNih => {
                modular[0] = PolicyModule::Flat;
                modular
            }
            Ablation::WoMip | Ablation::NihOnly => vec![PolicyModule::Nav, PolicyModule::Interact],
            Ablation::OemOnly | Ablation::Seq2Seq | Ablation::Moca => vec![PolicyModule::Flat],
        }
    }

    /// `config` (one policy's training run) as this row trains it; rows share a policy exactly
    /// when they configure it alike.
    pub fn configure(self, mut config: McrTrainConfig) -> McrTrainConfig {
        let no_oem = matches!(self, Ablation::WoOem | Ablation::NihOnly);
        if no_oem && config.module == PolicyModule::Nav {
            config.sizes.object_dim = 0;
            config.subgoal_aux = 0.0;
        }
        let baseline = matches!(self, Ablation::Seq2Seq | Ablation::Moca);
        if baseline && config.module == PolicyModule::Flat {
            config.sizes.flat_views = 1;
            config.sizes.object_dim = 0;
            config.sizes.flat_factorized = self == Ablation::Moca;
            config.subgoal_aux = 0.0;
            config.progress_aux = 0.0;
        }
        config
    }
}

impl fmt::Display for Ablation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Ablation {
    type Err = AgentError;

    fn from_str(s: &str) -> Result<Ablation, AgentError> {
        Ablation::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| {
                AgentError::Invalid(format!(
                    "unknown row {s:?}: one of full, wo-oem, wo-nih, wo-mip, oem-only, nih-only, \
                     seq2seq, moca"
                ))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_share_the_policies_they_configure_alike() {
        let nav = McrTrainConfig::for_module(PolicyModule::Nav);
        let put = McrTrainConfig::for_module(PolicyModule::Put);
        assert_eq!(
            Ablation::WoMip.configure(nav.clone()),
            Ablation::Full.configure(nav.clone())
        );
        assert_ne!(
            Ablation::WoOem.configure(nav.clone()),
            Ablation::Full.configure(nav.clone())
        );
        assert_eq!(Ablation::WoOem.configure(nav).sizes.object_dim, 0);
        assert_eq!(Ablation::WoOem.configure(put.clone()), put);
        assert_eq!(
            Ablation::WoMip.modules(),
            [PolicyModule::Nav, PolicyModule::Interact]
        );
        // Row f shares its master policy with row b and its interaction policy with row d;
        // rows c and e share the flat policy.
        let interact = McrTrainConfig::for_module(PolicyModule::Interact);
        let nav = McrTrainConfig::for_module(PolicyModule::Nav);
        assert_eq!(
            Ablation::NihOnly.configure(nav.clone()),
            Ablation::WoOem.configure(nav)
        );
        assert_eq!(
            Ablation::NihOnly.configure(interact.clone()),
            Ablation::WoMip.configure(interact)
        );
        let flat = McrTrainConfig::for_module(PolicyModule::Flat);
        assert_eq!(
            Ablation::WoNih.configure(flat.clone()),
            Ablation::OemOnly.configure(flat)
        );
        assert_eq!(Ablation::OemOnly.modules(), [PolicyModule::Flat]);
        let s2s = Ablation::Seq2Seq.configure(McrTrainConfig::for_module(PolicyModule::Flat));
        let moca = Ablation::Moca.configure(McrTrainConfig::for_module(PolicyModule::Flat));
        assert_eq!(
            (
                s2s.sizes.flat_views,
                s2s.sizes.object_dim,
                s2s.sizes.flat_factorized
            ),
            (1, 0, false)
        );
        assert!(moca.sizes.flat_factorized && moca.sizes.flat_views == 1);
        assert_eq!(Ablation::WoNih.modules()[1..], PolicyModule::ALL[1..]);
        for a in Ablation::ALL {
            assert_eq!(a.name().parse::<Ablation>().unwrap(), a);
        }
        assert!("wo-lem".parse::<Ablation>().is_err());
    }
}
