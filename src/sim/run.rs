//! The run loop: integrate from a start state until ground impact or the time
//! limit, emitting samples to a sink.

use super::config::{RunConfig, SampleMode};
use super::dynamics::derivative;
use super::events::locate_impact;
use super::integrate::{DormandPrince, Integrator, Rk4, Step, Stepper, ThesisStep, N_TRANSLATION};
use super::output::{RateClock, Sample, SampleKind};
use super::state::{State, N};
use super::{Dynamics, SimError};
use nalgebra::UnitQuaternion;

/// Slack on the last sample time at the time limit, in seconds per second
/// of run time (so `t0 + k / hz` equal to the end time up to rounding is
/// still emitted).
pub const END_SAMPLE_SLACK_REL: f64 = 1e-12;

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// The object reached the floor.
    Ground {
        /// Impact time, s.
        t_s: f64,
        /// State at impact (ground clearance ≈ 0).
        state: State,
    },
    /// The time limit was reached in flight.
    TimeLimit {
        /// End time `t0 + t_max_s`, s.
        t_s: f64,
        /// State at that time.
        state: State,
    },
}

impl End {
    /// Time of the end, s.
    pub fn t_s(&self) -> f64 {
        match *self {
            End::Ground { t_s, .. } | End::TimeLimit { t_s, .. } => t_s,
        }
    }

    /// State at the end.
    pub fn state(&self) -> State {
        match *self {
            End::Ground { state, .. } | End::TimeLimit { state, .. } => state,
        }
    }

    /// Whether the run ended on the floor.
    pub fn landed(&self) -> bool {
        matches!(self, End::Ground { .. })
    }
}

/// The result of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// How it ended.
    pub end: End,
    /// Accepted steps.
    pub steps: usize,
    /// Steps rejected by error control (adaptive only).
    pub rejected_steps: usize,
    /// Samples handed to the sink.
    pub samples: usize,
}

/// Integrate `dynamics` from state `s0` at time `t0` under `cfg`, handing each
/// sample to `sink` (the last one is the impact when the object lands).
///
/// Errors: a bad `cfg`, `t0` or `s0` ([`SimError::Config`]); a start below
/// the floor ([`SimError::StartBelowFloor`]); a non-finite state,
/// acceleration or clearance, or a speed over [`super::MAX_SPEED_MPS`]
/// ([`SimError::Diverged`]); an adaptive step below its floor
/// ([`SimError::StepTooSmall`]); more than `cfg.max_steps` steps
/// ([`SimError::TooManySteps`] before the start for a fixed step,
/// [`SimError::StepLimit`] when reached). The loop itself does not allocate.
pub fn simulate<D: Dynamics + ?Sized>(
    dynamics: &D,
    s0: State,
    t0: f64,
    cfg: &RunConfig,
    sink: &mut dyn FnMut(&Sample),
) -> Result<Outcome, SimError> {
    cfg.validate()?;
    if !t0.is_finite() {
        return Err(SimError::Config {
            what: "start time t0 (finite)",
            value: t0,
        });
    }
    let mut s0 = s0;
    // The caller's quaternion need not be unit (`new_unchecked`); rescale it.
    let q = s0.attitude.into_inner();
    let qn = q.norm();
    if !(qn > 0.0 && qn.is_finite()) {
        return Err(SimError::Config {
            what: "initial attitude (finite, non-zero quaternion)",
            value: qn,
        });
    }
    s0.attitude = UnitQuaternion::new_unchecked(q * (1.0 / qn));
    if !s0.is_finite() || s0.check(t0).is_err() {
        return Err(SimError::Config {
            what: "initial state (finite, speeds below the divergence limits)",
            value: s0.speed_mps(),
        });
    }
    let c0 = dynamics.ground_clearance(&s0);
    if c0.is_nan() {
        return Err(s0.diverged(t0, "ground clearance is NaN".into()));
    }
    if c0 < 0.0 {
        return Err(SimError::StartBelowFloor { clearance_m: c0 });
    }
    let t_end = t0 + cfg.t_max_s;
    let rotates = dynamics.rotates();
    // One monomorphised loop per integrator and per rotating / translating
    // state size.
    macro_rules! run {
        ($stepper:expr) => {
            drive(dynamics, $stepper, s0, c0, (t0, t_end), cfg, sink)
        };
    }
    match cfg.integrator {
        Integrator::Thesis { dt } => run!(ThesisStep::new(t0, dt, rotates)),
        Integrator::Rk4 { dt } if rotates => run!(Rk4::<N>::new(t0, dt)),
        Integrator::Rk4 { dt } => run!(Rk4::<N_TRANSLATION>::new(t0, dt)),
        Integrator::Adaptive {
            rtol,
            atol,
            dt_initial,
            dt_max,
        } => {
            if rotates {
                run!(DormandPrince::<N>::new(rtol, atol, dt_initial, dt_max))
            } else {
                run!(DormandPrince::<N_TRANSLATION>::new(
                    rtol, atol, dt_initial, dt_max
                ))
            }
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn drive<D: Dynamics + ?Sized, S: Stepper>(
    d: &D,
    mut stepper: S,
    s0: State,
    c0: f64,
    (t0, t_end): (f64, f64),
    cfg: &RunConfig,
    sink: &mut dyn FnMut(&Sample),
) -> Result<Outcome, SimError> {
    let mode = cfg.sample;
    let dense = stepper.dense();
    let mut clock = match mode {
        SampleMode::Rate(hz) => Some(RateClock::new(t0, hz)),
        SampleMode::EveryStep => None,
    };
    let mut samples = 0usize;
    let mut emit = |t_s: f64, state: State, kind: SampleKind| {
        sink(&Sample { t_s, state, kind });
        samples += 1;
    };
    let first_kind = match clock.as_mut() {
        Some(c) => {
            c.advance();
            SampleKind::Rate
        }
        None => SampleKind::Step,
    };
    emit(t0, s0, first_kind);

    let end_slack = END_SAMPLE_SLACK_REL * (t_end - t0).max(t_end.abs());
    let (mut t, mut y, mut c) = (t0, s0.to_y(), c0);
    let mut f = derivative(d, t, &y)?;
    let mut steps = 0usize;
    loop {
        let (t1, y1, f1) = stepper.advance(d, t, &y, &f, t_end)?;
        steps += 1;
        let s1 = State::from_y(&y1);
        s1.check(t1)?;
        let c1 = d.ground_clearance(&s1);
        if c1.is_nan() {
            return Err(s1.diverged(t1, "ground clearance is NaN".into()));
        }
        let step = Step {
            t0: t,
            y0: &y,
            f0: &f,
            t1,
            y1: &y1,
            f1: &f1,
        };
        let lands = c1 < 0.0 || (c1 == 0.0 && c > 0.0);
        let impact = lands.then(|| locate_impact(d, &step, dense, c, c1));
        if let Some(rc) = clock.as_mut() {
            loop {
                let ts = rc.peek();
                // Before an impact only samples strictly earlier than it;
                // otherwise up to the step end (with slack at the time limit).
                let inside = match impact {
                    Some((t_imp, _)) => ts < t_imp,
                    None if t1 >= t_end => ts <= t1 + end_slack,
                    None => ts <= t1,
                };
                if !inside {
                    break;
                }
                let s = if ts >= t1 {
                    s1
                } else {
                    State::from_y_unit(&step.at(dense, ts))
                };
                emit(ts, s, SampleKind::Rate);
                rc.advance();
            }
        }
        if let Some((t_imp, s_imp)) = impact {
            emit(t_imp, s_imp, SampleKind::Impact);
            return Ok(Outcome {
                end: End::Ground {
                    t_s: t_imp,
                    state: s_imp,
                },
                steps,
                rejected_steps: stepper.rejected(),
                samples,
            });
        }
        if clock.is_none() {
            emit(t1, s1, SampleKind::Step);
        }
        if t1 >= t_end {
            return Ok(Outcome {
                end: End::TimeLimit { t_s: t1, state: s1 },
                steps,
                rejected_steps: stepper.rejected(),
                samples,
            });
        }
        let taken = (steps as u64).saturating_add(stepper.rejected() as u64);
        if taken >= cfg.max_steps {
            return Err(SimError::StepLimit {
                t_s: t1,
                max_steps: cfg.max_steps,
            });
        }
        t = t1;
        y = y1;
        f = f1;
        c = c1;
    }
}
