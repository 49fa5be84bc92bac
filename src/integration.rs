//! Mass integration over time: dm/dt = −ṁ_f(m, state(t)).
//!
//! The fuel flow depends on the mass (through C_L, L/D and the thrust), so the mass
//! history is an ODE. Over one interval the flight state is taken to vary linearly
//! between its values at the two ends (pass the same state twice to hold it constant,
//! as an FMU with non-interpolated inputs does), and the ODE is integrated with the
//! classical fourth-order Runge–Kutta scheme. Its local error is O(h⁵·ṁ''''), far below
//! the model's own uncertainty even for 10-minute steps in cruise (tested against the
//! Breguet solution); `substeps` splits long intervals further.

use crate::aircraft::Aircraft;
#[cfg(target_arch = "x86_64")]
use crate::batch::SimdCopy;
use crate::error::ModelError;
use crate::flags::LimitFlags;
use crate::gravity::vertical_acceleration_lanes;
use crate::kinematics::degrees_0_360;
use crate::lanes::{GravityLanes, PointLanes, PreparedLanes, PreparedTerms, StateLanes, LANES};
use crate::limits::check_envelope_lanes;
use crate::performance::{
    finish_points, fuel_flow_checked, AirTemperature, FlightState, GroundTrack, ModelOptions,
    PointResult, PreparedPoint,
};
use crate::point::{check_mass, check_point, CheckedPoint};

/// Result of integrating one interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassStep {
    /// Mass at the end of the interval, kg.
    pub final_mass_kg: f64,
    /// Fuel burnt over the interval, kg (= initial − final mass).
    pub fuel_burned_kg: f64,
    /// The point evaluated at the end of the interval with the final mass.
    pub end_point: PointResult,
}

#[inline]
fn lerp(a: f64, b: f64, w: f64) -> f64 {
    a + (b - a) * w
}

/// `x.rem_euclid(360.0)`, bit for bit, without its `fmod` call for x in [0, 1080) (the
/// difference of two tracks plus 540°, the usual case): there x − 360° and x − 720°
/// are exact (Sterbenz), as `fmod`'s result is, so they are the same number.
#[inline]
fn track_difference_0_360(x: f64) -> f64 {
    if (0.0..360.0).contains(&x) {
        x
    } else if (360.0..720.0).contains(&x) {
        x - 360.0
    } else if (720.0..1080.0).contains(&x) {
        x - 720.0
    } else {
        x.rem_euclid(360.0)
    }
}

/// The state a fraction `w` (0..1) of the way from `start` to `end`, with mass `mass_kg`.
///
/// Optional fields (latitude, ground track) are interpolated when both ends have them,
/// otherwise the start's value is kept; the temperature likewise when both ends use the
/// same kind, otherwise both are turned into kelvin first.
#[inline]
pub fn interpolate_state(
    start: &FlightState,
    end: &FlightState,
    w: f64,
    mass_kg: f64,
) -> FlightState {
    let temperature = match (start.temperature, end.temperature) {
        (AirTemperature::Isa, AirTemperature::Isa) => AirTemperature::Isa,
        (AirTemperature::IsaDeviation(a), AirTemperature::IsaDeviation(b)) => {
            AirTemperature::IsaDeviation(lerp(a, b, w))
        }
        (ta, tb) => AirTemperature::Kelvin(lerp(
            ta.at_flight_level(start.flight_level),
            tb.at_flight_level(end.flight_level),
            w,
        )),
    };
    let both = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => Some(lerp(a, b, w)),
        (a, _) => a,
    };
    let ground_track = match (start.ground_track, end.ground_track) {
        (Some(a), Some(b)) => {
            // Interpolate the track the short way round.
            let d = track_difference_0_360(b.track_deg - a.track_deg + 540.0) - 180.0;
            Some(GroundTrack {
                groundspeed_m_s: lerp(a.groundspeed_m_s, b.groundspeed_m_s, w),
                track_deg: degrees_0_360(a.track_deg + d * w),
            })
        }
        (a, _) => a,
    };
    FlightState {
        mass_kg,
        mach: lerp(start.mach, end.mach, w),
        flight_level: lerp(start.flight_level, end.flight_level, w),
        temperature,
        rate_of_climb_m_s: lerp(start.rate_of_climb_m_s, end.rate_of_climb_m_s, w),
        true_airspeed_rate_m_s2: lerp(
            start.true_airspeed_rate_m_s2,
            end.true_airspeed_rate_m_s2,
            w,
        ),
        tailwind_m_s: lerp(start.tailwind_m_s, end.tailwind_m_s, w),
        tailwind_rate_m_s2: lerp(start.tailwind_rate_m_s2, end.tailwind_rate_m_s2, w),
        latitude_deg: both(start.latitude_deg, end.latitude_deg),
        ground_track,
    }
}

/// Integrates the mass from `mass_kg` over `duration_s`, the state going linearly from
/// `start` to `end` (their `mass_kg` fields are ignored), with RK4 in `substeps` parts.
pub fn integrate_mass(
    aircraft: &Aircraft,
    start: &FlightState,
    end: &FlightState,
    duration_s: f64,
    mass_kg: f64,
    options: &ModelOptions,
    substeps: u32,
) -> Result<MassStep, ModelError> {
    check_duration(duration_s)?;
    options.validate()?;
    let first = check_point(aircraft, &FlightState { mass_kg, ..*start }, options)?;
    let last = if start == end {
        first
    } else {
        check_point(aircraft, &FlightState { mass_kg, ..*end }, options)?
    };
    integrate_checked(
        aircraft, &first, &last, duration_s, mass_kg, None, options, substeps,
    )
}

fn check_duration(duration_s: f64) -> Result<(), ModelError> {
    if duration_s.is_finite() && duration_s >= 0.0 {
        Ok(())
    } else {
        Err(ModelError::InvalidInput {
            field: "duration_s",
            value: duration_s,
            allowed: "finite and >= 0 s",
        })
    }
}

/// `integrate_mass` between two checked states (checked with these `options`; their
/// masses are ignored). `start_fuel_flow_kg_s` is the fuel flow at `start` with
/// `mass_kg` when the caller has it already (a trajectory's previous point), so that
/// the first stage is not evaluated again.
#[allow(clippy::too_many_arguments)]
pub fn integrate_checked(
    aircraft: &Aircraft,
    start: &CheckedPoint,
    end: &CheckedPoint,
    duration_s: f64,
    mass_kg: f64,
    start_fuel_flow_kg_s: Option<f64>,
    options: &ModelOptions,
    substeps: u32,
) -> Result<MassStep, ModelError> {
    rk4(
        aircraft,
        start,
        None,
        end,
        duration_s,
        mass_kg,
        start_fuel_flow_kg_s,
        options,
        substeps,
        |last, final_mass_kg| {
            Ok(MassStep {
                final_mass_kg,
                fuel_burned_kg: mass_kg - final_mass_kg,
                end_point: last.evaluate_at(aircraft, options, final_mass_kg)?,
            })
        },
    )
}

/// The integration of `integrate_checked` without the evaluation at the end: the end
/// state at the final mass (its `state().mass_kg`), for a caller that evaluates it
/// only when its outputs are wanted (an FMU step whose outputs nobody reads). Its
/// `evaluate_checked` is `integrate_checked`'s `end_point`, bit for bit.
#[allow(clippy::too_many_arguments)]
pub fn integrate_to_end(
    aircraft: &Aircraft,
    start: &CheckedPoint,
    end: &CheckedPoint,
    duration_s: f64,
    mass_kg: f64,
    start_fuel_flow_kg_s: Option<f64>,
    options: &ModelOptions,
    substeps: u32,
) -> Result<CheckedPoint, ModelError> {
    rk4(
        aircraft,
        start,
        None,
        end,
        duration_s,
        mass_kg,
        start_fuel_flow_kg_s,
        options,
        substeps,
        |last, final_mass_kg| last.point().with_mass(aircraft, final_mass_kg),
    )
}

/// `integrate_to_end` from a prepared start (`start.point()`, at `mass_kg`), returning
/// the end state prepared, at the final mass (its `point().state().mass_kg`): for an
/// FMU whose next step with the same inputs starts where this one ended, prepared.
/// `end` is `start.point()` itself for a constant state.
#[allow(clippy::too_many_arguments)]
pub fn integrate_prepared(
    aircraft: &Aircraft,
    start: &PreparedPoint,
    end: &CheckedPoint,
    duration_s: f64,
    mass_kg: f64,
    start_fuel_flow_kg_s: Option<f64>,
    options: &ModelOptions,
    substeps: u32,
) -> Result<PreparedPoint, ModelError> {
    rk4(
        aircraft,
        start.point(),
        Some(start),
        end,
        duration_s,
        mass_kg,
        start_fuel_flow_kg_s,
        options,
        substeps,
        |last, final_mass_kg| last.with_mass(aircraft, final_mass_kg),
    )
}

/// The RK4 scheme of the three functions above; `done` gets the end state prepared and
/// the final mass (which it checks).
///
/// Each state along the interval is checked once (`check_point`) and prepared once
/// (`PreparedPoint`, the part of the point model that does not depend on the mass),
/// then evaluated at each of its masses (`check_mass` checks the mass alone): the two
/// midpoint stages share their state, a substep starts where the last one ended, the
/// interval ends at `end` itself, and with a constant state (`start` = `end`: a cruise,
/// an FMU step without input derivatives) every stage has the same one.
#[allow(clippy::too_many_arguments)]
#[inline]
fn rk4<R>(
    aircraft: &Aircraft,
    start: &CheckedPoint,
    start_prepared: Option<&PreparedPoint>,
    end: &CheckedPoint,
    duration_s: f64,
    mass_kg: f64,
    start_fuel_flow_kg_s: Option<f64>,
    options: &ModelOptions,
    substeps: u32,
    done: impl FnOnce(&PreparedPoint, f64) -> Result<R, ModelError>,
) -> Result<R, ModelError> {
    check_duration(duration_s)?;
    let n = substeps.max(1);
    let h = duration_s / n as f64;
    let prepare = |p: &CheckedPoint| PreparedPoint::new(aircraft, p, options);
    let mut m = mass_kg;
    let mut k1_known = start_fuel_flow_kg_s;
    if start.state() == end.state() {
        let prepared;
        let p = match start_prepared {
            Some(p) => p,
            None => {
                prepared = prepare(start);
                &prepared
            }
        };
        let flow = |m: f64| p.fuel_flow_at(aircraft, options, m);
        for _ in 0..n {
            let k1 = match k1_known.take() {
                Some(k) => {
                    check_mass(aircraft, m)?;
                    k
                }
                None => flow(m)?,
            };
            m = rk4_stages(m, h, k1, flow, flow)?;
        }
        return done(p, m);
    }
    // The state a fraction `w` of the way, checked at mass `m`, prepared.
    let between = |w: f64, m: f64| -> Result<PreparedPoint, ModelError> {
        Ok(prepare(&check_point(
            aircraft,
            &interpolate_state(start.state(), end.state(), w, m),
            options,
        )?))
    };
    // The interval's end (preparing cannot fail), and the state at the start of a
    // substep after the first: where the last one ended.
    let last = prepare(end);
    let mut from: Option<PreparedPoint> = None;
    for i in 0..n {
        let k1 = match (k1_known.take(), &from, start_prepared) {
            (Some(k), _, _) => {
                check_mass(aircraft, m)?;
                k
            }
            (None, Some(p), _) | (None, None, Some(p)) => p.fuel_flow_at(aircraft, options, m)?,
            // `start` is needed at this one mass only.
            (None, None, None) => {
                fuel_flow_checked(aircraft, &start.with_mass(aircraft, m)?, options)
            }
        };
        let mid = between((i as f64 + 0.5) / n as f64, m - 0.5 * h * k1)?;
        let k2 = mid.fuel_flow_kg_s(aircraft, options);
        let k3 = mid.fuel_flow_at(aircraft, options, m - 0.5 * h * k2)?;
        let k4 = if i + 1 == n {
            last.fuel_flow_at(aircraft, options, m - h * k3)?
        } else {
            let p4 = between((i as f64 + 1.0) / n as f64, m - h * k3)?;
            let k4 = p4.fuel_flow_kg_s(aircraft, options);
            from = Some(p4);
            k4
        };
        // `rk4_stages`' sums, with the midpoint built at k2's mass.
        m -= h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    done(&last, m)
}

/// Stages 2–4 of one RK4 step of dm/dt = −ṁ_f over `h` from mass `m`, whose first
/// stage `k1` is known: `mid` is the fuel flow at the step's midpoint state at a given
/// mass (k2, k3), `end` at its end state (k4). Returns the mass at the step's end.
#[inline(always)]
fn rk4_stages(
    m: f64,
    h: f64,
    k1: f64,
    mid: impl Fn(f64) -> Result<f64, ModelError>,
    end: impl FnOnce(f64) -> Result<f64, ModelError>,
) -> Result<f64, ModelError> {
    let k2 = mid(m - 0.5 * h * k1)?;
    let k3 = mid(m - 0.5 * h * k2)?;
    let k4 = end(m - h * k3)?;
    Ok(m - h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4))
}

/// One RK4 interval of `integrate_checked` (one substep) from its midpoint and end
/// state prepared beforehand, lanes `mid` and `end` of `prepared` (their masses are
/// not read): the same stages at the same masses, each checked as there, so the same
/// final mass and end point, bit for bit, and an error exactly when
/// `integrate_checked` fails. For the whole-flight integration, which prepares the
/// states of several intervals at once ([`prepare_lanes`]) before it knows their
/// masses. `mid` is the state halfway (`interpolate_state` at ½) between the
/// interval's start and `end`; the fuel flow at the start with `mass_kg` is
/// `start_fuel_flow_kg_s`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn integrate_prepared_interval<const N: usize>(
    aircraft: &Aircraft,
    prepared: &PreparedLanes<N>,
    mid: usize,
    end: usize,
    duration_s: f64,
    mass_kg: f64,
    start_fuel_flow_kg_s: f64,
    options: &ModelOptions,
) -> Result<(f64, PointResult), ModelError> {
    check_duration(duration_s)?;
    // `rk4` with n = 1: h = duration / 1, the midpoint at (0 + ½)/1.
    let h = duration_s / 1.0;
    let m = mass_kg;
    let k1 = start_fuel_flow_kg_s;
    check_mass(aircraft, m)?;
    // Lane `k` at mass `m` (checked): every output, for the interval's end.
    let finish = |k: usize, m: f64| {
        let p = prepared.lane(k);
        let mut out = p.outputs;
        finish_points(aircraft, options, &p.terms, &[m], &mut out);
        out
    };
    let flow = |k: usize, m: f64| -> Result<f64, ModelError> {
        check_mass(aircraft, m)?;
        Ok(prepared.lane_fuel_flow_kg_s(aircraft, options, k, m))
    };
    let final_mass_kg = rk4_stages(m, h, k1, |m| flow(mid, m), |m| flow(end, m))?;
    check_mass(aircraft, final_mass_kg)?;
    Ok((final_mass_kg, finish(end, final_mass_kg).result(0)))
}

/// One interval of a chain for [`integrate_prepared_chain`]: the lanes of its midpoint
/// and end state in the prepared lanes, and its duration (one RK4 step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainInterval {
    pub mid: usize,
    pub end: usize,
    pub duration_s: f64,
}

/// The point model's outputs of [`integrate_prepared_chain`]'s predictor passes (kept
/// between calls for their room) and, lane `end` of each interval integrated, the end
/// point at the interval's final mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainLanes {
    passes: PointLanes<LANES>,
    pub end_points: PointLanes<LANES>,
}

impl ChainLanes {
    pub fn zeroed() -> Self {
        ChainLanes {
            passes: PointLanes::zeroed(),
            end_points: PointLanes::zeroed(),
        }
    }
}

/// What [`integrate_prepared_chain`] keeps of a predictor pass, per lane.
#[derive(Debug, Clone, Copy)]
struct Pass {
    fuel_flow_kg_s: [f64; LANES],
    /// A of Eq. (13): T + B ṁ.
    a_n: [f64; LANES],
    idle: [bool; LANES],
    /// At idle: Eq. (19) at the idle thrust (the fuel flow the engine map would give)
    /// below idle by more than `CHAIN_IDLE_MARGIN`.
    below_idle: [bool; LANES],
}

impl Pass {
    #[inline(always)]
    fn of(out: &PointLanes<LANES>, terms: &PreparedTerms<LANES>) -> Self {
        let mut p = Pass {
            fuel_flow_kg_s: out.fuel_flow_kg_s,
            a_n: [0.0; LANES],
            idle: out.flight_idle,
            below_idle: [false; LANES],
        };
        for k in 0..LANES {
            p.a_n[k] = out.thrust_n[k] + terms.b_term[k] * out.fuel_flow_kg_s[k];
            let g = out.thrust_n[k] * terms.flow_per_watt[k] / out.map_overall_efficiency[k];
            p.below_idle[k] = g < (1.0 - CHAIN_IDLE_MARGIN) * out.flight_idle_fuel_flow_kg_s[k];
        }
        p
    }
}

/// Masses closer than this, kg, would make the secant of [`integrate_prepared_chain`]
/// a difference of two nearly equal fuel flows; its second mass is then moved this far
/// from the first. Small against the aircraft's mass (the secant's error grows with
/// the spread), large against the kernel's own noise (the Newton iteration stops
/// within `MASS_LOSS_TOLERANCE`, which moves ṁ by far less than 1e-12 relative).
const CHAIN_MIN_SPREAD_KG: f64 = 0.01;

/// The longest interval [`integrate_prepared_chain`] takes, s. The secant's error
/// grows with the fifth power of the step (the predicted masses' errors grow with its
/// square and cube): below 5e-13 of the mass per step up to 10 s, ~1e-10 at 30 s. The
/// 1-Hz records that are most of the work are well inside; coarser ones take the exact
/// stages.
const CHAIN_MAX_STEP_S: f64 = 10.0;

/// How far from zero, relative to its size, A of Eq. (13) must be for
/// [`integrate_prepared_chain`] to trust which side of a kink of ṁ a stage is on: far
/// above the secant's error and the Newton iteration's noise (~1e-10 relative).
const CHAIN_A_MARGIN: f64 = 1e-6;

/// Each lane's fuel flow and A of Eq. (13) as lines in the mass, through the two
/// predictor passes of [`integrate_prepared_chain`] (one array per quantity, so
/// that they are found for all lanes at once); `idle_in_both`, `idle_in_neither`:
/// at flight idle in both passes, in neither.
#[derive(Debug, Clone, Copy)]
struct Lines {
    mass_kg: [f64; LANES],
    fuel_flow_kg_s: [f64; LANES],
    fuel_flow_slope: [f64; LANES],
    a_n: [f64; LANES],
    a_slope: [f64; LANES],
    a_margin_n: [f64; LANES],
    idle_in_both: [bool; LANES],
    idle_in_neither: [bool; LANES],
    /// At idle in both passes, Eq. (19) at the idle thrust gives a fuel flow below
    /// idle by more than `CHAIN_IDLE_MARGIN` in both.
    below_idle: [bool; LANES],
}

/// How far below flight idle (relative) the engine map's fuel flow at the idle thrust
/// must be for [`integrate_prepared_chain`] to take a stage near the passes' masses
/// (within `CHAIN_IDLE_NEAR_KG`) at idle without evaluating it: a kilogram moves the
/// fuel flow by ~3e-5 of itself (the induced drag, ~2 ṁ/m), far less than this.
const CHAIN_IDLE_MARGIN: f64 = 1e-3;
const CHAIN_IDLE_NEAR_KG: f64 = 1.0;

/// The RK4 steps of consecutive intervals from `mass_kg` (where the fuel flow is
/// `start_fuel_flow_kg_s`), whose midpoints and ends are prepared in `prepared`
/// (lanes `mid` and `end`, distinct, their masses not read), the point model run for
/// all of them at once in the SIMD lanes instead of at each stage in turn.
///
/// The stages of an RK4 step need the masses that the earlier stages give, so they
/// cannot be computed together as they are. A predictor–corrector over the mass makes
/// them independent:
/// 1. every lane at a predicted mass, from the start's fuel flow held constant (one
///    kernel call for all lanes);
/// 2. the RK4 recurrence with each lane's fuel flow held at that value, which predicts
///    every stage's mass to within grams; every lane again there (one more call);
/// 3. the RK4 recurrence with each stage's fuel flow from the secant through the two
///    evaluations of its lane: f(m) ≈ f(m₂) + (m − m₂)(f(m₂) − f(m₁))/(m₂ − m₁);
/// 4. the end points at their final masses (`end_points`, one kernel call).
///
/// The secant's error is ½|f''| |m − m₁| |m − m₂|: the fuel flow's curvature in the
/// mass is that of the induced drag, |f''| ≲ 2 f/m², m − m₂ is grams and m − m₁ at most
/// kilograms, so each final mass is within 5e-13 of the exact stages'
/// ([`integrate_prepared_interval`]) for steps up to `CHAIN_MAX_STEP_S` (tested).
/// Flight idle and zero thrust are kinks of ṁ, where a secant does not hold: a lane at
/// idle in both passes is taken at idle where that is sure (A of Eq. 13, itself a line
/// through the passes, says so with a margin), a lane at idle in neither takes the
/// secant where A stays positive and the value above idle, and every other stage is
/// evaluated exactly. The end points are the point model at the final masses, so
/// every output is consistent with the mass reported.
///
/// Returns how many intervals, from the first, were integrated (their final masses in
/// `final_mass_kg`): the chain stops before an interval that is not positive in time
/// or longer than `CHAIN_MAX_STEP_S`, or whose mass would fail the checks of
/// [`integrate_prepared_interval`] or fall below `floor_mass_kg`.
///
/// Compiled for the fastest instructions this processor has, kernel passes and
/// secants alike (as [`prepare_lanes`]; the copies give the same bits).
#[allow(clippy::too_many_arguments)]
pub fn integrate_prepared_chain(
    aircraft: &Aircraft,
    options: &ModelOptions,
    prepared: &PreparedLanes<LANES>,
    intervals: &[ChainInterval],
    mass_kg: f64,
    start_fuel_flow_kg_s: f64,
    floor_mass_kg: f64,
    lanes: &mut ChainLanes,
    final_mass_kg: &mut [f64],
) -> usize {
    #[cfg(target_arch = "x86_64")]
    {
        match SimdCopy::selected() {
            // SAFETY: `selected` names only copies whose features this processor has.
            SimdCopy::Avx512 => {
                return unsafe {
                    chain_avx512(
                        aircraft,
                        options,
                        prepared,
                        intervals,
                        mass_kg,
                        start_fuel_flow_kg_s,
                        floor_mass_kg,
                        lanes,
                        final_mass_kg,
                    )
                }
            }
            SimdCopy::Avx2 => {
                return unsafe {
                    chain_avx2(
                        aircraft,
                        options,
                        prepared,
                        intervals,
                        mass_kg,
                        start_fuel_flow_kg_s,
                        floor_mass_kg,
                        lanes,
                        final_mass_kg,
                    )
                }
            }
            SimdCopy::Portable => {}
        }
    }
    chain_portable(
        aircraft,
        options,
        prepared,
        intervals,
        mass_kg,
        start_fuel_flow_kg_s,
        floor_mass_kg,
        lanes,
        final_mass_kg,
    )
}

/// The body of [`integrate_prepared_chain`], for its compiled copies.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn chain_portable(
    aircraft: &Aircraft,
    options: &ModelOptions,
    prepared: &PreparedLanes<LANES>,
    intervals: &[ChainInterval],
    mass_kg: f64,
    start_fuel_flow_kg_s: f64,
    floor_mass_kg: f64,
    lanes: &mut ChainLanes,
    final_mass_kg: &mut [f64],
) -> usize {
    // `check_mass` and the floor, as one range.
    let (lightest, heaviest) = aircraft.mass_range_kg();
    let lightest = lightest.max(floor_mass_kg);
    let ok = |m: f64| {
        let ok = m >= lightest && m <= heaviest;
        debug_assert!(!ok || check_mass(aircraft, m).is_ok());
        ok
    };
    if !ok(mass_kg) || !start_fuel_flow_kg_s.is_finite() {
        return 0;
    }
    let mut n = intervals.len().min(final_mass_kg.len()).min(LANES / 2);
    if let Some(bad) = intervals[..n]
        .iter()
        .position(|c| !(c.duration_s > 0.0 && c.duration_s <= CHAIN_MAX_STEP_S))
    {
        n = bad;
    }
    if n == 0 {
        return 0;
    }

    // 1. Every lane at the mass the start's fuel flow predicts (the lanes outside the
    // chain at the start mass: valid, unused).
    let mut masses = [mass_kg; LANES];
    let mut t = 0.0;
    for (i, c) in intervals[..n].iter().enumerate() {
        let m_mid = mass_kg - start_fuel_flow_kg_s * (t + 0.5 * c.duration_s);
        t += c.duration_s;
        let m_end = mass_kg - start_fuel_flow_kg_s * t;
        if !ok(m_mid) || !ok(m_end) {
            n = i;
            break;
        }
        masses[c.mid] = m_mid;
        masses[c.end] = m_end;
    }
    if n == 0 {
        return 0;
    }
    finish_lanes_portable(
        aircraft,
        options,
        prepared,
        &masses,
        &mut lanes.passes,
        LaneFinish::FirstPass,
    );
    let first_masses = masses;
    let a = Pass::of(&lanes.passes, &prepared.terms);

    // 2. The recurrence with each lane's fuel flow at that mass: every stage's mass
    // nearly; every lane again there (at least `CHAIN_MIN_SPREAD_KG` away).
    let f1 = &a.fuel_flow_kg_s;
    let mut m = mass_kg;
    let mut k1 = start_fuel_flow_kg_s;
    for (i, c) in intervals[..n].iter().enumerate() {
        let h = c.duration_s;
        let (k2, k4) = (f1[c.mid], f1[c.end]);
        let m_mid = m - 0.25 * h * (k1 + k2);
        m -= h / 6.0 * (k1 + 4.0 * k2 + k4);
        let mut spread = |k: usize, target: f64| {
            masses[k] = if (target - first_masses[k]).abs() >= CHAIN_MIN_SPREAD_KG {
                target
            } else {
                first_masses[k] - CHAIN_MIN_SPREAD_KG
            };
            ok(masses[k])
        };
        if !(spread(c.mid, m_mid) & spread(c.end, m)) {
            n = i;
            break;
        }
        k1 = k4;
    }
    if n == 0 {
        return 0;
    }
    // (In place: the kernel reads only the mass-independent outputs.)
    finish_lanes_portable(
        aircraft,
        options,
        prepared,
        &masses,
        &mut lanes.passes,
        LaneFinish::SecondPass(&a.fuel_flow_kg_s),
    );
    let b = Pass::of(&lanes.passes, &prepared.terms);

    // The secant of each lane's fuel flow and of its thrust without the mass-loss term
    // (A of Eq. 13, T + B ṁ), where they hold.
    let idle_fuel_flow_kg_s = &lanes.passes.flight_idle_fuel_flow_kg_s;
    let mut line = Lines {
        mass_kg: masses,
        fuel_flow_kg_s: b.fuel_flow_kg_s,
        fuel_flow_slope: [0.0; LANES],
        a_n: b.a_n,
        a_slope: [0.0; LANES],
        a_margin_n: [0.0; LANES],
        idle_in_both: [false; LANES],
        idle_in_neither: [false; LANES],
        below_idle: [false; LANES],
    };
    for k in 0..LANES {
        let spread = masses[k] - first_masses[k];
        let (a_1, a_2) = (a.a_n[k], b.a_n[k]);
        line.fuel_flow_slope[k] = (b.fuel_flow_kg_s[k] - a.fuel_flow_kg_s[k]) / spread;
        line.a_slope[k] = (a_2 - a_1) / spread;
        line.a_margin_n[k] = CHAIN_A_MARGIN * a_1.abs().max(a_2.abs());
        line.idle_in_both[k] = a.idle[k] & b.idle[k];
        line.idle_in_neither[k] = !(a.idle[k] | b.idle[k]);
        line.below_idle[k] = a.below_idle[k] & b.below_idle[k];
    }
    let secants = Secants {
        aircraft,
        options,
        prepared,
        line: &line,
        idle_fuel_flow_kg_s,
        lightest,
        heaviest,
    };
    // 3. The RK4 steps (`rk4_stages`' sums) with the stages from the secants.
    let mut end_masses = masses;
    let mut m = mass_kg;
    let mut k1 = start_fuel_flow_kg_s;
    let mut done = 0;
    for (c, out) in intervals[..n].iter().zip(final_mass_kg.iter_mut()) {
        let h = c.duration_s;
        let Some(k2) = secants.flow(c.mid, m - 0.5 * h * k1) else {
            break;
        };
        let Some(k3) = secants.flow(c.mid, m - 0.5 * h * k2) else {
            break;
        };
        let Some(k4) = secants.flow(c.end, m - h * k3) else {
            break;
        };
        let next = m - h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        let Some(k1_next) = secants.flow(c.end, next) else {
            break;
        };
        m = next;
        k1 = k1_next;
        *out = m;
        end_masses[c.end] = m;
        done += 1;
    }
    if done == 0 {
        return 0;
    }

    // 4. The end points at their final masses (the other lanes at valid masses): only
    // the first half of the lanes when the ends are all there (the whole-flight
    // window's layout), every lane otherwise.
    let what = if intervals[..done].iter().all(|c| c.end < LANES / 2) {
        LaneFinish::EndPointsFirstHalf
    } else {
        LaneFinish::EndPoints
    };
    finish_lanes_portable(
        aircraft,
        options,
        prepared,
        &end_masses,
        &mut lanes.end_points,
        what,
    );
    done
}

/// The secants of [`integrate_prepared_chain`] (`Line`, one per lane), with what
/// their stages need.
struct Secants<'a> {
    aircraft: &'a Aircraft,
    options: &'a ModelOptions,
    prepared: &'a PreparedLanes<LANES>,
    line: &'a Lines,
    idle_fuel_flow_kg_s: &'a [f64; LANES],
    /// `check_mass` and the floor, as one range.
    lightest: f64,
    heaviest: f64,
}

impl Secants<'_> {
    /// In a descent with the flight-idle floor.
    #[inline(always)]
    fn idle_floor(&self, k: usize) -> bool {
        self.options.flight_idle_floor && self.prepared.terms.rate_of_climb_m_s[k] < 0.0
    }

    /// The fuel flow of lane `k` at `m`: from the secant where it surely holds, else
    /// the point model; `None` outside the mass range.
    #[inline(always)]
    fn flow(&self, k: usize, m: f64) -> Option<f64> {
        let ok = m >= self.lightest && m <= self.heaviest;
        debug_assert!(!ok || check_mass(self.aircraft, m).is_ok());
        if !ok {
            return None;
        }
        let l = self.line;
        let dm = m - l.mass_kg[k];
        let a_n = l.a_n[k] + dm * l.a_slope[k];
        let margin = l.a_margin_n[k];
        let idle = self.idle_fuel_flow_kg_s[k];
        if l.idle_in_neither[k] && a_n > margin {
            // Clear of both kinks: the thrust positive, the fuel flow above idle.
            let f = l.fuel_flow_kg_s[k] + dm * l.fuel_flow_slope[k];
            if f > idle && f.is_finite() {
                return Some(f);
            }
        } else if l.idle_in_both[k]
            // Surely at idle: no thrust (A ≤ 0), or in a descent with the floor, A ≤ B
            // ṁ_idle (then the converged ṁ is below idle: T = A − B ṁ > 0), or the
            // engine map at the idle thrust well below idle in both passes and the
            // mass near them (ṁ moves by ~3e-5 of itself per kg).
            && (a_n < -margin
                || (self.idle_floor(k)
                    && (a_n - self.prepared.terms.b_term[k] * idle < -margin
                        || (l.below_idle[k] && dm.abs() <= CHAIN_IDLE_NEAR_KG))))
        {
            return Some(idle);
        }
        Some(exact_lane_fuel_flow_kg_s(
            self.aircraft,
            self.options,
            self.prepared,
            k,
            m,
        ))
    }
}

/// `PreparedLanes::lane_fuel_flow_kg_s`, out of line: the chain's stages where the
/// secant does not hold (few), so that the test of the others stays small.
#[inline(never)]
fn exact_lane_fuel_flow_kg_s(
    aircraft: &Aircraft,
    options: &ModelOptions,
    prepared: &PreparedLanes<LANES>,
    k: usize,
    mass_kg: f64,
) -> f64 {
    prepared.lane_fuel_flow_kg_s(aircraft, options, k, mass_kg)
}

/// What [`finish_lanes_portable`] computes for [`integrate_prepared_chain`].
#[derive(Debug, Clone, Copy, PartialEq)]
enum LaneFinish<'a> {
    /// `PreparedLanes::finish_thrust` (what `Pass::of` reads), into fresh lanes (the
    /// mass-loss iteration from ṁ = 0: the start's fuel flow is no better a guess).
    FirstPass,
    /// The same into the lanes of the first pass, at other masses (from its fuel flows:
    /// grams of mass away, one Newton step fewer than from ṁ = 0).
    SecondPass(&'a [f64; LANES]),
    /// `PreparedLanes::finish`: every output.
    EndPoints,
    /// The same of lanes `0..LANES / 2` alone (the other lanes are not written).
    EndPointsFirstHalf,
}

/// `PreparedLanes::finish` or `finish_thrust` of every lane (`what`), inlined into the
/// compiled copies of [`integrate_prepared_chain`].
#[inline(always)]
fn finish_lanes_portable(
    aircraft: &Aircraft,
    options: &ModelOptions,
    prepared: &PreparedLanes<LANES>,
    mass_kg: &[f64; LANES],
    out: &mut PointLanes<LANES>,
    what: LaneFinish,
) {
    match what {
        LaneFinish::FirstPass => {
            prepared.finish_thrust(aircraft, options, mass_kg, out, true, &[0.0; LANES])
        }
        LaneFinish::SecondPass(start) => {
            prepared.finish_thrust(aircraft, options, mass_kg, out, false, start)
        }
        LaneFinish::EndPoints => prepared.finish(aircraft, options, mass_kg, out),
        LaneFinish::EndPointsFirstHalf => {
            // Each lane is computed on its own: the same bits as in all lanes.
            const HALF: usize = LANES / 2;
            let terms: PreparedTerms<HALF> = prepared.terms.head();
            let mut half: PointLanes<HALF> = prepared.outputs.head();
            let masses: [f64; HALF] = std::array::from_fn(|k| mass_kg[k]);
            finish_points(aircraft, options, &terms, &masses, &mut half);
            out.set_head(&half);
        }
    }
}

/// Declares `$name`, a copy of the `#[inline(always)]` function `$portable` compiled
/// for the given target features (the lane loops then use those instructions).
macro_rules! compiled_copy {
    ($name:ident, $features:literal, $portable:ident($($arg:ident: $ty:ty),*) $(-> $ret:ty)?) => {
        /// # Safety
        /// The processor must support the features named in `target_feature`.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        #[allow(clippy::too_many_arguments)]
        unsafe fn $name($($arg: $ty),*) $(-> $ret)? {
            $portable($($arg),*)
        }
    };
}

/// The arguments of `chain_portable`, for its compiled copies.
macro_rules! chain_copy {
    ($name:ident, $features:literal) => {
        compiled_copy!(
            $name,
            $features,
            chain_portable(
                aircraft: &Aircraft,
                options: &ModelOptions,
                prepared: &PreparedLanes<LANES>,
                intervals: &[ChainInterval],
                mass_kg: f64,
                start_fuel_flow_kg_s: f64,
                floor_mass_kg: f64,
                lanes: &mut ChainLanes,
                final_mass_kg: &mut [f64]
            ) -> usize
        );
    };
}

chain_copy!(chain_avx512, "avx512f,avx512dq,avx512vl,avx2,fma");
chain_copy!(chain_avx2, "avx2,fma");

/// The operating limits of the chain's end points in lanes `0..LANES / 2`
/// (`limits::check_envelope_lanes`, `relaxed` or not), at their states' Mach numbers
/// and flight levels (lanes `0..LANES / 2` of `states`): lane `k` the flags of
/// `check_envelope` of that end point. Compiled for the fastest instructions this
/// processor has (as [`prepare_lanes`]; the copies give the same bits).
pub fn end_point_limits(
    aircraft: &Aircraft,
    states: &StateLanes<LANES>,
    chain: &ChainLanes,
    relaxed: bool,
) -> [LimitFlags; LANES / 2] {
    #[cfg(target_arch = "x86_64")]
    {
        match SimdCopy::selected() {
            // SAFETY: `selected` names only copies whose features this processor has.
            SimdCopy::Avx512 => {
                return unsafe { end_point_limits_avx512(aircraft, states, chain, relaxed) }
            }
            SimdCopy::Avx2 => {
                return unsafe { end_point_limits_avx2(aircraft, states, chain, relaxed) }
            }
            SimdCopy::Portable => {}
        }
    }
    end_point_limits_portable(aircraft, states, chain, relaxed)
}

#[inline(always)]
fn end_point_limits_portable(
    aircraft: &Aircraft,
    states: &StateLanes<LANES>,
    chain: &ChainLanes,
    relaxed: bool,
) -> [LimitFlags; LANES / 2] {
    const HALF: usize = LANES / 2;
    let mach: [f64; HALF] = std::array::from_fn(|k| states.mach[k]);
    let fl: [f64; HALF] = std::array::from_fn(|k| states.flight_level[k]);
    let points: PointLanes<HALF> = chain.end_points.head();
    check_envelope_lanes(aircraft, &mach, &fl, &points, relaxed)
}

/// The arguments of `end_point_limits_portable`, for its compiled copies.
macro_rules! limits_copy {
    ($name:ident, $features:literal) => {
        compiled_copy!(
            $name,
            $features,
            end_point_limits_portable(
                aircraft: &Aircraft,
                states: &StateLanes<LANES>,
                chain: &ChainLanes,
                relaxed: bool
            ) -> [LimitFlags; LANES / 2]
        );
    };
}

limits_copy!(
    end_point_limits_avx512,
    "avx512f,avx512dq,avx512vl,avx2,fma"
);
limits_copy!(end_point_limits_avx2, "avx2,fma");

/// `PreparedLanes::prepare` of `LANES` states (checked with these `options`; their
/// masses are not read) into `out`, compiled for the fastest instructions this processor has
/// (`batch::SimdCopy::selected`; the copies give the same bits).
pub fn prepare_lanes(
    aircraft: &Aircraft,
    options: &ModelOptions,
    states: &StateLanes<LANES>,
    out: &mut PreparedLanes<LANES>,
) {
    #[cfg(target_arch = "x86_64")]
    {
        match SimdCopy::selected() {
            // SAFETY: `selected` names only copies whose features this processor has.
            SimdCopy::Avx512 => {
                return unsafe { prepare_lanes_avx512(aircraft, options, states, out) }
            }
            SimdCopy::Avx2 => return unsafe { prepare_lanes_avx2(aircraft, options, states, out) },
            SimdCopy::Portable => {}
        }
    }
    prepare_lanes_portable(aircraft, options, states, out)
}

#[inline(always)]
fn prepare_lanes_portable(
    aircraft: &Aircraft,
    options: &ModelOptions,
    states: &StateLanes<LANES>,
    out: &mut PreparedLanes<LANES>,
) {
    out.prepare(aircraft, options, states);
}

/// The arguments of `prepare_lanes_portable`, for its compiled copies.
macro_rules! prepare_copy {
    ($name:ident, $features:literal) => {
        compiled_copy!(
            $name,
            $features,
            prepare_lanes_portable(
                aircraft: &Aircraft,
                options: &ModelOptions,
                states: &StateLanes<LANES>,
                out: &mut PreparedLanes<LANES>
            )
        );
    };
}

prepare_copy!(prepare_lanes_avx512, "avx512f,avx512dq,avx512vl,avx2,fma");
prepare_copy!(prepare_lanes_avx2, "avx2,fma");

/// `gravity::vertical_acceleration_lanes` of `LANES` states into `out`, compiled for
/// the fastest instructions this processor has (as [`prepare_lanes`]; the copies give
/// the same bits).
pub fn gravity_lanes(lanes: &GravityLanes<LANES>, out: &mut [f64; LANES]) {
    #[cfg(target_arch = "x86_64")]
    {
        match SimdCopy::selected() {
            // SAFETY: `selected` names only copies whose features this processor has.
            SimdCopy::Avx512 => return unsafe { gravity_lanes_avx512(lanes, out) },
            SimdCopy::Avx2 => return unsafe { gravity_lanes_avx2(lanes, out) },
            SimdCopy::Portable => {}
        }
    }
    gravity_lanes_portable(lanes, out)
}

#[inline(always)]
fn gravity_lanes_portable(lanes: &GravityLanes<LANES>, out: &mut [f64; LANES]) {
    vertical_acceleration_lanes(lanes, out);
}

/// The arguments of `gravity_lanes_portable`, for its compiled copies.
macro_rules! gravity_copy {
    ($name:ident, $features:literal) => {
        compiled_copy!(
            $name,
            $features,
            gravity_lanes_portable(lanes: &GravityLanes<LANES>, out: &mut [f64; LANES])
        );
    };
}

gravity_copy!(gravity_lanes_avx512, "avx512f,avx512dq,avx512vl,avx2,fma");
gravity_copy!(gravity_lanes_avx2, "avx2,fma");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aircraft::AircraftDatabase;

    #[test]
    fn long_cruise_step_matches_fine_integration() {
        // One 20-minute RK4 step against 1-second Euler-free RK4 steps: same fuel to 1 g.
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        let s = FlightState::steady(65_000.0, 0.78, 350.0);
        let o = ModelOptions::default();
        let coarse = integrate_mass(a, &s, &s, 1200.0, 65_000.0, &o, 1).unwrap();
        let fine = integrate_mass(a, &s, &s, 1200.0, 65_000.0, &o, 1200).unwrap();
        assert!((coarse.fuel_burned_kg - fine.fuel_burned_kg).abs() < 1e-3);
        assert!(
            (coarse.fuel_burned_kg - 800.0).abs() < 100.0,
            "{}",
            coarse.fuel_burned_kg
        );
        assert!((coarse.final_mass_kg + coarse.fuel_burned_kg - 65_000.0).abs() < 1e-9);
    }

    #[test]
    fn track_difference_is_rem_euclid() {
        let mut cases = vec![
            0.0, -0.0, 180.0, 359.5, 360.0, 540.0, 720.0, 1080.0, -1.0, 1e17,
        ];
        for edge in [0.0f64, 360.0, 720.0, 1080.0] {
            cases.push(f64::from_bits(edge.to_bits() + 1));
            cases.push(f64::from_bits(edge.to_bits().max(1) - 1));
        }
        // Differences of tracks across the accepted range (-360..720) plus 540.
        let mut x = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let u = (x >> 11) as f64 / (1u64 << 53) as f64;
            let v = (x.rotate_left(21) >> 11) as f64 / (1u64 << 53) as f64;
            cases.push((-360.0 + 1080.0 * u) - (-360.0 + 1080.0 * v) + 540.0);
            cases.push(1080.0 * u);
        }
        for c in cases {
            assert_eq!(
                track_difference_0_360(c).to_bits(),
                c.rem_euclid(360.0).to_bits(),
                "{c}"
            );
        }
    }

    #[test]
    fn prepared_interval_gives_the_bits_of_integrate_checked() {
        // Climbs, descents and turns (tracks across North) of an A320 over 1 to 60 s,
        // with latitude and ground track (the Eötvös term), ISA and kelvin: the lanes
        // path against the one-state path, bit for bit, and the same errors.
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        let o = ModelOptions::default();
        let mut uniform = crate::test_rng::uniform(0x9e37_79b9_7f4a_7c15u64);
        let mut compared = 0;
        for _ in 0..400 {
            let mut states = [FlightState::steady(0.0, 0.0, 0.0); 2];
            for s in &mut states {
                *s = FlightState::steady(0.0, 0.3 + 0.5 * uniform(), 50.0 + 350.0 * uniform());
                s.rate_of_climb_m_s = -15.0 + 30.0 * uniform();
                s.true_airspeed_rate_m_s2 = -0.5 + uniform();
                s.tailwind_m_s = -40.0 + 80.0 * uniform();
                s.latitude_deg = Some(-80.0 + 160.0 * uniform());
                s.ground_track = Some(GroundTrack {
                    groundspeed_m_s: 100.0 + 150.0 * uniform(),
                    track_deg: if uniform() < 0.5 {
                        350.0 + 9.0 * uniform()
                    } else {
                        10.0 * uniform()
                    },
                });
                if uniform() < 0.3 {
                    s.temperature = AirTemperature::Kelvin(210.0 + 60.0 * uniform());
                }
            }
            let dt = 1.0 + 59.0 * uniform();
            let m0 = a.mtom_kg * (0.45 + 0.6 * uniform());
            let (start, end) = (&states[0], &states[1]);
            let Ok(c_end) = crate::point::check_point_except_mass(end, &o) else {
                continue;
            };
            let mid_state = interpolate_state(start, end, 0.5, 0.0);
            let Ok(c_mid) = crate::point::check_point_except_mass(&mid_state, &o) else {
                continue;
            };
            let mut lanes = StateLanes::<LANES>::zeroed();
            lanes.set(0, c_mid.point_ignoring_mass());
            lanes.set(1, c_end.point_ignoring_mass());
            for k in 2..LANES {
                lanes.copy_lane(0, k);
            }
            let mut prepared = PreparedLanes {
                outputs: crate::lanes::PointLanes::zeroed(),
                terms: crate::lanes::PreparedTerms::zeroed(),
            };
            prepare_lanes(a, &o, &lanes, &mut prepared);
            let Ok(c_start) = check_point(
                a,
                &FlightState {
                    mass_kg: m0,
                    ..*start
                },
                &o,
            ) else {
                continue;
            };
            let k1 = fuel_flow_checked(a, &c_start, &o);
            let Ok(c_end_m) = c_end.at_mass(a, m0) else {
                continue;
            };
            let reference = integrate_checked(a, &c_start, &c_end_m, dt, m0, Some(k1), &o, 1);
            let fast = integrate_prepared_interval(a, &prepared, 0, 1, dt, m0, k1, &o);
            match (reference, fast) {
                (Ok(r), Ok((m, p))) => {
                    assert_eq!(r.final_mass_kg.to_bits(), m.to_bits());
                    assert_eq!(format!("{:?}", r.end_point), format!("{p:?}"));
                    compared += 1;
                }
                (Err(e), Err(f)) => assert_eq!(e, f),
                (r, f) => panic!("{r:?} vs {f:?}"),
            }
        }
        assert!(compared > 200, "{compared}");
    }

    /// The fuel flow at the chain's start, `state` at `mass_kg`, if it passes the checks.
    fn start_fuel_flow(
        a: &crate::aircraft::Aircraft,
        state: &FlightState,
        mass_kg: f64,
        o: &ModelOptions,
    ) -> Option<f64> {
        let start = check_point(a, &FlightState { mass_kg, ..*state }, o).ok()?;
        Some(fuel_flow_checked(a, &start, o))
    }

    #[test]
    fn chain_with_its_ends_in_the_first_half_gives_the_same_bits() {
        // The whole-flight window's layout (ends in lanes 0..8, midpoints in 8..16,
        // whose end points are finished in those 8 lanes alone) against the same
        // intervals interleaved (mid, end, mid, end, ...: every lane finished): the
        // same final masses and end points, bit for bit, on climbs and descents.
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        let o = ModelOptions::default();
        let mut uniform = crate::test_rng::uniform(0x2545_f491_4f6c_dd1du64);
        let mut compared = 0;
        for _ in 0..100 {
            let mut s = FlightState::steady(0.0, 0.4 + 0.4 * uniform(), 50.0 + 330.0 * uniform());
            let climb = uniform() < 0.5;
            let mut states = Vec::new();
            for _ in 0..9 {
                s.mach = (s.mach + 0.01 * (uniform() - 0.5)).clamp(0.3, 0.82);
                s.rate_of_climb_m_s = if climb {
                    5.0 + 5.0 * uniform()
                } else {
                    -15.0 * uniform()
                };
                s.flight_level = (s.flight_level + 0.2 * s.rate_of_climb_m_s).clamp(20.0, 400.0);
                s.true_airspeed_rate_m_s2 = -0.3 + 0.6 * uniform();
                states.push(s);
            }
            let checked = |s: &FlightState| crate::point::check_point_except_mass(s, &o);
            let (Ok(ends), Ok(mids)) = (
                (1..9)
                    .map(|i| checked(&states[i]))
                    .collect::<Result<Vec<_>, _>>(),
                (0..8)
                    .map(|i| checked(&interpolate_state(&states[i], &states[i + 1], 0.5, 0.0)))
                    .collect::<Result<Vec<_>, _>>(),
            ) else {
                continue;
            };
            let dt: Vec<f64> = (0..8).map(|_| 1.0 + 4.0 * uniform()).collect();
            let m0 = a.mtom_kg * (0.6 + 0.3 * uniform());
            let Some(k1) = start_fuel_flow(a, &states[0], m0, &o) else {
                continue;
            };
            let run = |mid_lane: fn(usize) -> usize, end_lane: fn(usize) -> usize| {
                let mut lanes = StateLanes::<LANES>::zeroed();
                let mut intervals = Vec::new();
                for i in 0..8 {
                    lanes.set(mid_lane(i), mids[i].point_ignoring_mass());
                    lanes.set(end_lane(i), ends[i].point_ignoring_mass());
                    intervals.push(ChainInterval {
                        mid: mid_lane(i),
                        end: end_lane(i),
                        duration_s: dt[i],
                    });
                }
                let mut prepared = PreparedLanes {
                    outputs: PointLanes::zeroed(),
                    terms: PreparedTerms::zeroed(),
                };
                prepare_lanes(a, &o, &lanes, &mut prepared);
                let mut chain = ChainLanes::zeroed();
                let mut final_mass_kg = [0.0; LANES / 2];
                let n = integrate_prepared_chain(
                    a,
                    &o,
                    &prepared,
                    &intervals,
                    m0,
                    k1,
                    0.4 * a.mtom_kg,
                    &mut chain,
                    &mut final_mass_kg,
                );
                let points: Vec<String> = (0..n)
                    .map(|i| format!("{:?}", chain.end_points.result(end_lane(i))))
                    .collect();
                (final_mass_kg[..n].to_vec(), points)
            };
            let split = run(|i| LANES / 2 + i, |i| i);
            let interleaved = run(|i| 2 * i, |i| 2 * i + 1);
            assert_eq!(split, interleaved);
            // The end points are the point model at the final masses.
            for (i, m) in split.0.iter().enumerate() {
                let end = ends[i].at_mass(a, *m).unwrap();
                let reference = crate::performance::evaluate_checked(a, &end, &o);
                assert_eq!(format!("{reference:?}"), split.1[i]);
            }
            compared += split.0.len();
        }
        assert!(compared > 400, "{compared}");
    }

    #[test]
    fn chain_matches_the_exact_steps() {
        // Runs of 8 intervals of 1 to 10 s (climbs, descents at and near
        // flight idle, turns), with and without the idle floor: the chain's final
        // masses against `integrate_prepared_interval` step by step (the exact stages),
        // its end points against the point model at its masses, bit for bit.
        let a = AircraftDatabase::embedded().get("A320").unwrap();
        let mut uniform = crate::test_rng::uniform(0x51_7cc1_b727_220au64);
        let (mut chains, mut steps, mut worst) = (0, 0, 0.0f64);
        for run in 0..300 {
            let o = ModelOptions {
                flight_idle_floor: run % 3 != 0,
                ..ModelOptions::default()
            };
            let mut s = FlightState::steady(0.0, 0.3 + 0.5 * uniform(), 20.0 + 380.0 * uniform());
            let descent = uniform() < 0.4;
            let mut states = Vec::new();
            for _ in 0..9 {
                s.mach = (s.mach + 0.01 * (uniform() - 0.5)).clamp(0.25, 0.85);
                s.rate_of_climb_m_s = if descent {
                    (s.rate_of_climb_m_s.min(0.0) - 3.0 + 6.0 * uniform()).clamp(-20.0, 0.0)
                } else {
                    (s.rate_of_climb_m_s + 4.0 * (uniform() - 0.5)).clamp(-2.0, 15.0)
                };
                s.flight_level = (s.flight_level + 0.2 * s.rate_of_climb_m_s).clamp(5.0, 410.0);
                s.true_airspeed_rate_m_s2 = -0.5 + uniform();
                s.tailwind_m_s = -30.0 + 60.0 * uniform();
                states.push(s);
            }
            let dt: Vec<f64> = (0..8).map(|_| 1.0 + 9.0 * uniform()).collect();
            let mut lanes = StateLanes::<LANES>::zeroed();
            let mut intervals = Vec::new();
            let mut filled = 0;
            for i in 0..8 {
                let mid = interpolate_state(&states[i], &states[i + 1], 0.5, 0.0);
                let (Ok(c_mid), Ok(c_end)) = (
                    crate::point::check_point_except_mass(&mid, &o),
                    crate::point::check_point_except_mass(&states[i + 1], &o),
                ) else {
                    break;
                };
                lanes.set(2 * i, c_mid.point_ignoring_mass());
                lanes.set(2 * i + 1, c_end.point_ignoring_mass());
                intervals.push(ChainInterval {
                    mid: 2 * i,
                    end: 2 * i + 1,
                    duration_s: dt[i],
                });
                filled = 2 * i + 2;
            }
            if filled == 0 {
                continue;
            }
            for k in filled..LANES {
                lanes.copy_lane(0, k);
            }
            let mut prepared = PreparedLanes {
                outputs: PointLanes::zeroed(),
                terms: PreparedTerms::zeroed(),
            };
            prepare_lanes(a, &o, &lanes, &mut prepared);
            let m0 = a.mtom_kg * (0.5 + 0.5 * uniform());
            let Some(k1) = start_fuel_flow(a, &states[0], m0, &o) else {
                continue;
            };
            let floor = 0.4 * a.mtom_kg;
            let mut chain = ChainLanes::zeroed();
            let mut final_mass_kg = [0.0; LANES / 2];
            let n = integrate_prepared_chain(
                a,
                &o,
                &prepared,
                &intervals,
                m0,
                k1,
                floor,
                &mut chain,
                &mut final_mass_kg,
            );
            // The exact steps, each from the chain's own start (the mass and the end
            // point's fuel flow of the step before), so that each error is the step's.
            let (mut m, mut f) = (m0, k1);
            for (i, c) in intervals.iter().enumerate() {
                let Ok((m_exact, p)) =
                    integrate_prepared_interval(a, &prepared, c.mid, c.end, c.duration_s, m, f, &o)
                else {
                    assert!(n <= i, "the chain went past a failing step");
                    break;
                };
                if i >= n {
                    // The chain stops only where a stage or the end would leave the
                    // mass range or pass the floor.
                    assert!(m_exact < floor + 1.0 || i > 0 || n == 0, "{run} {i} {n}");
                    break;
                }
                let err = (final_mass_kg[i] - m_exact).abs() / m_exact;
                worst = worst.max(err);
                // Far below the model's and RK4's own errors (1e-11 of the mass is
                // half a gram).
                assert!(
                    err < 1e-11,
                    "run {run} step {i}: {} vs {m_exact}",
                    final_mass_kg[i]
                );
                let end = crate::point::check_point_except_mass(&states[i + 1], &o)
                    .unwrap()
                    .at_mass(a, final_mass_kg[i])
                    .unwrap();
                let reference = crate::performance::evaluate_checked(a, &end, &o);
                assert_eq!(
                    format!("{reference:?}"),
                    format!("{:?}", chain.end_points.result(c.end))
                );
                steps += 1;
                let _ = p;
                (m, f) = (final_mass_kg[i], reference.fuel_flow_kg_s);
            }
            chains += 1;
        }
        assert!(chains > 150 && steps > 1000, "{chains} {steps}");
        assert!(worst > 0.0 && worst < 1e-11, "{worst}");
    }

    #[test]
    fn interpolation_halfway() {
        let mut a = FlightState::steady(1.0, 0.5, 100.0);
        let mut b = FlightState::steady(1.0, 0.7, 300.0);
        a.ground_track = Some(GroundTrack {
            groundspeed_m_s: 200.0,
            track_deg: 350.0,
        });
        b.ground_track = Some(GroundTrack {
            groundspeed_m_s: 220.0,
            track_deg: 10.0,
        });
        let m = interpolate_state(&a, &b, 0.5, 7.0);
        assert!((m.mach - 0.6).abs() < 1e-12 && (m.flight_level - 200.0).abs() < 1e-12);
        assert_eq!(m.mass_kg, 7.0);
        let gt = m.ground_track.unwrap();
        assert!(gt.track_deg.abs() < 1e-9 || (gt.track_deg - 360.0).abs() < 1e-9);
        assert!((gt.groundspeed_m_s - 210.0).abs() < 1e-12);
    }
}
