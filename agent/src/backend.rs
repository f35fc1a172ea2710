//! The burn backend the language modules train and predict on: flex (pure Rust) by default,
//! ndarray or LibTorch when built with the `ndarray` or `tch` feature, chosen with the
//! `HEARTH_BURN_BACKEND` environment variable (`flex`, `ndarray`, `tch`). The README records the
//! measurement behind the default.

use std::sync::Mutex;

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::{Device, Tensor};

use crate::error::AgentError;

/// Held while a caller of [`seeded`] seeds burn's generator and draws from it.
static GENERATOR: Mutex<()> = Mutex::new(());

/// The environment variable that picks the backend.
pub const BACKEND_VAR: &str = "HEARTH_BURN_BACKEND";

/// A CPU backend of burn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// burn-flex, pure Rust: the default.
    Flex,
    /// burn-ndarray (feature `ndarray`).
    NdArray,
    /// burn-tch on LibTorch's CPU kernels (feature `tch`; needs libtorch, e.g. PyTorch 2.9.0).
    LibTorch,
}

impl Backend {
    /// The backend `HEARTH_BURN_BACKEND` names; flex when it is unset.
    pub fn from_env() -> Result<Backend, AgentError> {
        match std::env::var(BACKEND_VAR).as_deref() {
            Err(_) | Ok("") | Ok("flex") => Ok(Backend::Flex),
            Ok("ndarray") => Ok(Backend::NdArray),
            Ok("tch") => Ok(Backend::LibTorch),
            Ok(other) => Err(AgentError::Backend(format!(
                "{BACKEND_VAR}={other}: expected flex, ndarray or tch"
            ))),
        }
    }

    /// The backend's CPU device; an error when this build lacks the backend's feature.
    #[allow(deprecated, unreachable_code)] // ndarray and tch devices are deprecated in burn 0.22
    pub fn device(self) -> Result<Device, AgentError> {
        match self {
            Backend::Flex => Ok(Device::flex()),
            Backend::NdArray => {
                #[cfg(feature = "ndarray")]
                return Ok(Device::ndarray());
                Err(AgentError::Backend(
                    "ndarray: rebuild with `--features agent/ndarray`".into(),
                ))
            }
            Backend::LibTorch => {
                #[cfg(feature = "tch")]
                return Ok(Device::libtorch());
                Err(AgentError::Backend(
                    "tch: rebuild with `--features agent/tch` (and libtorch)".into(),
                ))
            }
        }
    }
}

/// The module `init` builds, with every parameter drawn right after seeding `device`'s
/// generator with `seed`, while no other caller of this function in the process can seed or
/// draw. burn's backends keep one random generator for the whole process and draw a parameter
/// lazily, at its first use, so without this two trainings side by side (tests, a Python
/// session) would interleave their draws, and a model's weights would depend on which thread
/// touched them first: the same seed would start from different weights. Every model this
/// crate trains is initialised through here.
pub fn seeded<M: Module>(device: &Device, seed: u64, init: impl FnOnce() -> M) -> M {
    let _held = GENERATOR
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    device.seed(seed);
    let model = init();
    model.visit(&mut Materialize);
    model
}

/// Draws every lazily initialised float parameter it visits.
struct Materialize;

impl ModuleVisitor for Materialize {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let _ = param.val();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flex_is_always_available() {
        assert!(Backend::Flex.device().is_ok());
    }

    /// Regression: a sharded training run repeated beside other tests started from other
    /// weights, drawn lazily at the first forward pass while the other tests drew too.
    #[test]
    fn seeded_weights_do_not_depend_on_another_thread_drawing() {
        use burn::nn::LinearConfig;
        let device = Device::flex();
        let draw = |seed| {
            let layer = seeded(&device, seed, || LinearConfig::new(16, 4).init(&device));
            // Another thread draws between the initialisation and the first use.
            std::thread::yield_now();
            layer.weight.val().into_data()
        };
        let alone = draw(1);
        std::thread::scope(|scope| {
            scope.spawn(|| {
                for _ in 0..200 {
                    draw(2);
                }
            });
            for _ in 0..200 {
                assert_eq!(draw(1), alone);
            }
        });
    }
}
