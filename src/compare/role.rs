//! Whether a compared flight was in the data its vortex was fitted to: the
//! label that keeps in-sample figures from standing as predictions (issue
//! 19, point 7).
//!
//! `fit --write-vortex` records, in the vortex file's `[provenance]`, the
//! key [`FITTED_DATA_KEY`]: the hex BLAKE3 hashes of the bytes of every
//! experiment file it fitted. [`fit_role`] hashes the experiment's bytes
//! (as already read for the comparison: the file is not opened again) and
//! looks them up. A vortex with no provenance was never fitted (the
//! as-printed vortices), so every flight is a prediction for it; a fitted
//! vortex without the key cannot tell. Left to callers: where the label is
//! shown.

use crate::wind::VortexConfig;

/// The `[provenance]` key listing the hashes of the fitted data files.
pub const FITTED_DATA_KEY: &str = "fitted_data_blake3";

/// A flight's place with respect to its vortex's fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitRole {
    /// The vortex was fitted to this flight: its figures are in-sample.
    InSample,
    /// The vortex was not fitted to this flight (or never fitted).
    Predicted,
    /// A fitted vortex that does not record its data.
    Unknown,
}

impl FitRole {
    /// The short label: "in-sample", "predicted" or "fit data unknown".
    pub fn label(self) -> &'static str {
        match self {
            FitRole::InSample => "in-sample",
            FitRole::Predicted => "predicted",
            FitRole::Unknown => "fit data unknown",
        }
    }

    /// One sentence for headers.
    pub fn describe(self) -> &'static str {
        match self {
            FitRole::InSample => "in-sample: the vortex was fitted to this flight's data, so its figures measure the fit, not a prediction",
            FitRole::Predicted => "predicted: the vortex was not fitted to this flight's data",
            FitRole::Unknown => "fitted vortex; whether this flight was in its data is not recorded",
        }
    }
}

/// The hex BLAKE3 hash of `bytes`, as [`FITTED_DATA_KEY`] lists them.
pub fn data_hash(bytes: &[u8]) -> String {
    blake3::hash(bytes).to_hex().to_string()
}

/// The role of the experiment whose file holds `experiment_bytes` for
/// `vortex` (see the module doc).
pub fn fit_role(vortex: &VortexConfig, experiment_bytes: &[u8]) -> FitRole {
    let Some(prov) = &vortex.provenance else {
        return FitRole::Predicted;
    };
    let Some(list) = prov.get(FITTED_DATA_KEY).and_then(|v| v.as_array()) else {
        return FitRole::Unknown;
    };
    let hash = data_hash(experiment_bytes);
    if list
        .iter()
        .filter_map(|v| v.as_str())
        .any(|h| h.trim().eq_ignore_ascii_case(&hash))
    {
        FitRole::InSample
    } else {
        FitRole::Predicted
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_role_follows_the_recorded_hashes() {
        let mut v = VortexConfig::thesis_vane5();
        v.provenance = None;
        assert_eq!(fit_role(&v, b"a"), FitRole::Predicted);
        let mut prov = std::collections::BTreeMap::new();
        prov.insert("objective".to_string(), toml::Value::from("x"));
        v.provenance = Some(prov.clone());
        assert_eq!(fit_role(&v, b"a"), FitRole::Unknown);
        prov.insert(
            FITTED_DATA_KEY.to_string(),
            toml::Value::Array(vec![toml::Value::from(data_hash(b"a"))]),
        );
        v.provenance = Some(prov);
        assert_eq!(fit_role(&v, b"a"), FitRole::InSample);
        assert_eq!(fit_role(&v, b"b"), FitRole::Predicted);
        assert_eq!(FitRole::InSample.label(), "in-sample");
    }
}
