//! Posterior predictive ensembles: one flight per vortex draw (each with its
//! own parameters, `cd_scale` included), optionally with turbulence on top,
//! reduced to per-time quantile bands by [`crate::sim::ensemble`]
//! (docs/design.md §15).
//!
//! Member `i` flies `vortices[i]` with the turbulence seed
//! [`crate::sim::ensemble::member_seed`]`(seed, i)`, so the result does not
//! depend on thread count. The pressure force of a member is shared through
//! [`cached_pressure`] whenever the draws do not change it (a measured cubic
//! pressure, or a cyclostrophic one with the swirl fixed). The wind is not
//! tabulated (each member has its own, flown once). No thesis equation.
//! Left to callers: which draws to fly ([`crate::wind::Posterior::pick`])
//! and what to compare the bands with.

use super::pressure::PressureForce;
use super::{Flight, FlightModel};
use crate::aero::drag_fast::FastDragCurve;
use crate::aero::SphereQuadrature;
use crate::object::{ObjectKind, ObjectSpec, StartSpec};
use crate::sim::{run_ensemble, EnsembleSummary, SimError};
use crate::wind::{PressureModel, VortexConfig, WindField};

/// The posterior draws to fly (from
/// [`super::settings::PredictiveSettings::plan`]).
#[derive(Debug, Clone)]
pub struct PredictivePlan {
    /// One vortex per draw.
    pub vortices: Vec<VortexConfig>,
    /// Whether the sampler called the draws converged.
    pub converged: bool,
    /// The numerical values are the predictive median.
    pub median_as_numerical: bool,
}

/// Pressure tables kept by [`cached_pressure`].
const KEPT_PRESSURE_TABLES: usize = 16;

/// What to fly.
#[derive(Debug, Clone, Copy)]
pub struct PredictiveRequest<'a> {
    /// The object.
    pub object: ObjectSpec,
    /// Its start, at rest.
    pub start: StartSpec,
    /// One vortex per member.
    pub vortices: &'a [VortexConfig],
    /// Model choices; its turbulence (if any) is drawn per member, its
    /// `cd_scale` is replaced by each vortex's.
    pub model: &'a FlightModel,
    /// Output times on the flight's clock, s (increasing).
    pub times: &'a [f64],
    /// Seed of the members' turbulence.
    pub seed: u64,
}

/// Fly every vortex of `req` and summarise radial location, radius and
/// height at `req.times` (quantities 0, 1, 2).
pub fn run_predictive(
    req: &PredictiveRequest,
    progress: crate::sim::Progress<'_>,
) -> Result<EnsembleSummary, SimError> {
    let drag = FastDragCurve::new(req.model.drag.as_ref());
    run_ensemble(
        req.vortices.len(),
        req.seed,
        req.times,
        |i, member_seed, push| {
            let vortex = &req.vortices[i];
            let wind = vortex.build().map_err(|e| SimError::Member {
                index: i,
                why: e.to_string(),
            })?;
            let pressure =
                pressure_for(&req.object, wind.as_ref(), vortex, req.model.pressure_force);
            let flight = Flight::from_parts_scaled(
                req.object,
                wind.as_ref(),
                req.model,
                pressure,
                drag.clone(),
                vortex.cd_scale(),
                false,
            )?;
            flight
                .fly(&req.start, member_seed, &mut |s| {
                    let p = s.state.position_m;
                    push(s.t_s, [p.norm(), (p[0] * p[0] + p[1] * p[1]).sqrt(), p[2]]);
                })
                .map(|_| ())
        },
        progress,
    )
}

/// The pressure force of `object` in `wind` (built from `vortex`): the
/// surface quadrature at each step for a sphere in a cyclostrophic
/// pressure (it follows the draw's swirl), else [`cached_pressure`].
pub fn pressure_for(
    object: &ObjectSpec,
    wind: &dyn WindField,
    vortex: &VortexConfig,
    on: bool,
) -> PressureForce {
    if !on {
        PressureForce::Off
    } else if object.kind == ObjectKind::Sphere
        && vortex.pressure.model == PressureModel::Cyclostrophic
    {
        PressureForce::Quadrature {
            radius_m: object.diameter_m / 2.0,
            quad: SphereQuadrature::default(),
        }
    } else {
        cached_pressure(object, wind, vortex)
    }
}

/// The pressure force of `object` in `wind`, for a pressure that the
/// varied parameters do not change: built once per object and pressure
/// description (model, cubic, rc, Vmax, decay, density) and kept.
pub fn cached_pressure(
    object: &ObjectSpec,
    wind: &dyn WindField,
    vortex: &VortexConfig,
) -> PressureForce {
    use std::sync::Mutex;
    type Key = (u64, u64, String);
    static KEPT: Mutex<Vec<(Key, PressureForce)>> = Mutex::new(Vec::new());
    let key: Key = (
        object.diameter_m.to_bits(),
        object.length_m.unwrap_or(0.0).to_bits(),
        format!(
            "{:?}|{:?}|{}|{}|{}|{}",
            vortex.pressure,
            vortex.model,
            vortex.core_radius_m,
            vortex.v_theta_max_mps,
            vortex.parameters.decay_exponent,
            vortex.air_density_kgpm3
        ),
    );
    let mut kept = KEPT.lock().unwrap_or_else(|p| p.into_inner());
    if let Some((_, f)) = kept.iter().find(|(k, _)| *k == key) {
        return f.clone();
    }
    let f = PressureForce::for_object(object, wind, true);
    if kept.len() >= KEPT_PRESSURE_TABLES {
        kept.remove(0);
    }
    kept.push((key, f.clone()));
    f
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::object::RotationMode;

    #[test]
    fn identical_draws_give_a_band_of_zero_width_and_different_ones_spread() {
        let object = ObjectSpec::new(
            ObjectKind::Sphere,
            0.0254,
            None,
            0.19e-3,
            RotationMode::Fixed,
        )
        .unwrap();
        let start = StartSpec::new(&object, 0.305, 0.2795, 0.0).unwrap();
        let model = FlightModel::default();
        let times: Vec<f64> = (0..8).map(|k| k as f64 / 30.0).collect();
        let same = vec![VortexConfig::thesis_vane5(); 6];
        let req = PredictiveRequest {
            object,
            start,
            vortices: &same,
            model: &model,
            times: &times,
            seed: 1,
        };
        let band = run_predictive(&req, &crate::sim::no_progress).unwrap();
        assert_eq!(band.members, 6);
        for q in &band.quantiles {
            assert!(q[0][4] - q[0][0] <= 1e-3, "{q:?}");
        }
        let spread: Vec<VortexConfig> = (0..6)
            .map(|i| {
                let mut v = VortexConfig::thesis_vane5();
                v.parameters.updraft_mps = 0.5 * i as f64;
                v
            })
            .collect();
        let band = run_predictive(
            &PredictiveRequest {
                vortices: &spread,
                ..req
            },
            &crate::sim::no_progress,
        )
        .unwrap();
        let last = band.quantiles.last().unwrap();
        assert!(last[2][4] - last[2][0] > 0.01, "{last:?}");
    }
}
