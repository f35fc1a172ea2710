//! The burn backend the language modules train and predict on: flex (pure Rust) by default,
//! ndarray or LibTorch when built with the `ndarray` or `tch` feature, chosen with the
//! `HEARTH_BURN_BACKEND` environment variable (`flex`, `ndarray`, `tch`). The README records the
//! measurement behind the default.

use burn::tensor::Device;

use crate::error::AgentError;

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flex_is_always_available() {
        assert!(Backend::Flex.device().is_ok());
    }
}
