"""A drop-in for pycontrails' Poll-Schumann model, computed by libpsmodel.

Switch with one line::

    from pycontrails.models.ps_model import PSFlight   # before
    from psmodel.pycontrails import PSFlight           # after

:class:`PSModelFlight` (also importable as ``PSFlight``) is a pycontrails
``AircraftPerformance`` model: ``PSFlight(met=...).eval(flight)`` takes a pycontrails
``Flight`` and adds the fields pycontrails' own ``PSFlight`` adds -- ``fuel_flow``
(kg/s), ``thrust`` (N), ``engine_efficiency`` (in-service overall efficiency),
``aircraft_mass`` (kg), ``fuel_burn`` (kg per segment), ``rocd`` (ft/min) -- and the
attributes ``total_fuel_burn`` (kg), ``n_engine``, ``wingspan``, ``max_mach``,
``max_altitude``. The air temperature and true airspeed come from the flight or the
met data exactly as in pycontrails (its base class does that part).

The numbers come from ``psm_flight_run`` (psmodel's whole-flight processing), so they
differ from pycontrails' on purpose where psmodel follows the 2025 paper or cleans
recorded data (see python/README.md, "pycontrails"):

- thrust includes the mass-loss term of Eq. (13), solved self-consistently (~0.3 % of
  cruise thrust);
- the rate of climb and the acceleration come from a centred window (30 s by default,
  ``smoothing_window_s``) instead of forward differences between waypoints;
- spikes, duplicate times and impossible values are bridged, not evaluated; speeds
  below 50 m/s are ground points; the fuel is integrated with RK4 between good points;
- the flight-idle floor (Eq. 65) and the engine map's low-thrust branch (Appendix C)
  replace pycontrails' ``correct_fuel_flow`` clipping and ``eta_over_eta_b_min``;
- psmodel's aircraft database is the paper's Tables 1 and 2 (67 types); types known
  only to pycontrails are mapped through pycontrails' synonym list when possible.

The take-off mass is ``flight.attrs["takeoff_mass"]`` when set; otherwise it is
estimated as pycontrails does (its payload, reserve-fuel and mass-update functions,
``n_iter`` passes), with psmodel's fuel burn.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Optional

import numpy as np
import pandas as pd

try:
    from pycontrails.core.aircraft_performance import (
        AircraftPerformance,
        AircraftPerformanceData,
        AircraftPerformanceParams,
    )
    from pycontrails.core.flight import Flight
    from pycontrails.models.ps_model.ps_aircraft_params import load_aircraft_engine_params
    from pycontrails.models.ps_model.ps_model import get_aircraft_synonym_dict_ps
    from pycontrails.physics import jet
except ImportError as exc:  # pragma: no cover - the optional extra is missing
    raise ImportError(
        "psmodel.pycontrails needs pycontrails: pip install 'psmodel[pycontrails]'"
    ) from exc

from .aircraft import Aircraft, codes, get
from .evaluate import evaluate
from .flight import flight as run_flight

FOOT_M = 0.3048


@dataclasses.dataclass
class PSModelFlightParams(AircraftPerformanceParams):
    """Parameters of :class:`PSModelFlight` (pycontrails' plus psmodel's flight options)."""

    #: Width of psmodel's centred derivative window, s (0: central differences).
    smoothing_window_s: float = 30.0
    #: Use the Section 8 LTO fuel flows below FL 30 (``psmodel flight --lto``).
    lto: bool = False
    #: Bridge points outside the relaxed envelope (``--filter-envelope``).
    filter_envelope: bool = False
    #: Lower calorific value of the fuel, J/kg (None: the flight's ``fuel.q_fuel``).
    lower_calorific_value_j_kg: Optional[float] = None


class PSModelFlight(AircraftPerformance):
    """Poll-Schumann aircraft performance by libpsmodel, with pycontrails' interface."""

    name = "PSModelFlight"
    long_name = "Poll-Schumann aircraft performance model (psmodel, libpsmodel)"
    default_params = PSModelFlightParams

    def __init__(self, met=None, params=None, **params_kwargs: Any) -> None:
        super().__init__(met=met, params=params, **params_kwargs)
        self._pycontrails_params = load_aircraft_engine_params()
        self._synonyms = get_aircraft_synonym_dict_ps()
        self._codes = set(codes())

    def psmodel_aircraft(self, aircraft_type: str) -> Aircraft:
        """The psmodel aircraft for an ICAO type (or pycontrails' PS synonym of it)."""
        code = aircraft_type.strip().upper()
        if code not in self._codes:
            code = self._synonyms.get(code, code)
        return get(code)

    def eval_flight(self, fl: Flight) -> Flight:
        try:
            aircraft_type = fl.get_constant("aircraft_type")
        except KeyError as exc:
            raise KeyError("`aircraft_type` required on flight attrs") from exc
        aircraft = self.psmodel_aircraft(aircraft_type)
        info = aircraft.info()
        deterioration = self.get_engine_deterioration_factor(fl, aircraft_type)
        fl.attrs.setdefault("aircraft_performance_model", "psmodel")
        fl.attrs.setdefault("aircraft_type_ps", aircraft.code)
        known = self._pycontrails_params.get(aircraft.code)
        if known is not None:
            fl.attrs.setdefault("n_engine", known.n_engine)
        fl.attrs.setdefault("wingspan", info["wing_span_m"])
        fl.attrs.setdefault("max_mach", info["m_mo"])
        fl.attrs.setdefault("max_altitude", info["fl_mo"] * 100.0 * FOOT_M)

        frame = pd.DataFrame(
            {
                "time_s": _seconds(fl["time"]),
                "flight_level": np.asarray(fl.altitude_ft, dtype=np.float64) / 100.0,
                "true_airspeed_m_s": np.asarray(fl["true_airspeed"], dtype=np.float64),
                "air_temperature_k": np.asarray(fl["air_temperature"], dtype=np.float64),
            }
        )
        options = self._options(fl, deterioration)
        takeoff_mass = fl.attrs.get("takeoff_mass")
        if takeoff_mass is None:
            takeoff_mass = self._estimate_takeoff_mass(fl, aircraft, frame, options)
        points, summary = run_flight(frame, aircraft, float(takeoff_mass), **options)

        cumulative = points["fuel_burned_kg"].to_numpy()
        fuel_burn = np.full(len(points), np.nan)
        fuel_burn[:-1] = np.diff(cumulative)
        values = {
            "aircraft_mass": points["mass_kg"].to_numpy(),
            "engine_efficiency": points["overall_efficiency_in_service"].to_numpy(),
            "fuel_flow": points["fuel_flow_kg_s"].to_numpy(),
            "fuel_burn": fuel_burn,
            "thrust": points["thrust_n"].to_numpy(),
            "rocd": points["rate_of_climb_m_s"].to_numpy() * 60.0 / FOOT_M,
        }
        for name, value in values.items():  # as PSFlight: existing fields are kept
            fl.setdefault(name, value)
        fl.attrs["total_fuel_burn"] = summary["trip_fuel_kg"]
        fl.attrs["psmodel_summary"] = summary
        self._cleanup_indices()
        return fl

    def _options(self, fl: Flight, deterioration: float) -> dict:
        lcv = self.params["lower_calorific_value_j_kg"] or fl.fuel.q_fuel
        return {
            "smoothing_window_s": self.params["smoothing_window_s"],
            "lto": self.params["lto"],
            "filter_envelope": self.params["filter_envelope"],
            # pycontrails divides eta by (1 + f); psmodel multiplies it (Eq. 66).
            "deterioration_factor": 1.0 / (1.0 + deterioration),
            "lower_calorific_value_j_kg": lcv,
        }

    def _estimate_takeoff_mass(self, fl, aircraft, frame, options) -> float:
        """pycontrails' iteration (payload, reserve fuel, mass update) on psmodel's fuel."""
        params = self._pycontrails_params.get(aircraft.code)
        if params is None:
            raise KeyError(
                f"{aircraft.code}: no takeoff_mass on the flight and no pycontrails mass "
                "data to estimate it; set flight.attrs['takeoff_mass']"
            )
        oew = fl.attrs.get("amass_oew", params.amass_oew)
        mtow = fl.attrs.get("amass_mtow", params.amass_mtow)
        mpl = fl.attrs.get("amass_mpl", params.amass_mpl)
        payload = self.estimate_payload(fl, fl.get_constant("aircraft_type"), mpl)
        mass = oew + 0.8 * (mtow - oew)  # pycontrails' starting guess
        altitude_ft = frame["flight_level"].to_numpy() * 100.0
        for _ in range(self.params["n_iter"]):
            points, _ = run_flight(frame, aircraft, float(mass), **options)
            cumulative = points["fuel_burned_kg"].to_numpy()
            burn = np.append(np.diff(cumulative), np.nan)
            rocd = points["rate_of_climb_m_s"].to_numpy() * 60.0 / FOOT_M
            reserve = jet.reserve_fuel_requirements(
                rocd, altitude_ft, points["fuel_flow_kg_s"].to_numpy(), burn
            )
            masses = jet.update_aircraft_mass(
                amass_oew=oew,
                amass_mtow=mtow,
                payload=payload,
                fuel_burn=burn,
                total_reserve_fuel=reserve,
                takeoff_mass=None,
            )
            mass = float(masses[0])
        return mass

    def calculate_aircraft_performance(
        self,
        *,
        aircraft_type,
        altitude_ft,
        air_temperature,
        time,
        true_airspeed,
        aircraft_mass,
        engine_efficiency,
        fuel_flow,
        thrust,
        q_fuel,
        **kwargs,
    ) -> AircraftPerformanceData:
        """Point-wise performance at given masses (pycontrails' array interface).

        With ``time`` None the points are steady, level and unaccelerated (as in
        pycontrails); with times, rates of climb and accelerations are not derived here
        (use :meth:`eval` for whole flights). Given thrust, efficiency or fuel flow
        are not supported (psmodel computes them).
        """
        if time is not None or any(x is not None for x in (engine_efficiency, fuel_flow, thrust)):
            raise NotImplementedError(
                "PSModelFlight.calculate_aircraft_performance takes time=None and no given "
                "thrust/efficiency/fuel flow; use eval() for whole flights"
            )
        aircraft = self.psmodel_aircraft(aircraft_type)
        deterioration = kwargs.get(
            "engine_deterioration_factor", self.params["engine_deterioration_factor"]
        )
        r = evaluate(
            aircraft,
            aircraft_mass,
            flight_level=np.asarray(altitude_ft) / 100.0,
            true_airspeed_m_s=true_airspeed,
            air_temperature_k=air_temperature,
            columns=[
                "fuel_flow_kg_s",
                "thrust_n",
                "overall_efficiency_in_service",
                "true_airspeed_m_s",
            ],
            deterioration_factor=1.0 / (1.0 + deterioration),
            lower_calorific_value_j_kg=q_fuel,
            output="numpy",
        )
        shape = r["fuel_flow_kg_s"].shape
        return AircraftPerformanceData(
            fuel_flow=r["fuel_flow_kg_s"],
            aircraft_mass=np.broadcast_to(np.asarray(aircraft_mass, dtype=float), shape).copy(),
            true_airspeed=r["true_airspeed_m_s"],
            thrust=r["thrust_n"],
            fuel_burn=np.full(shape, np.nan),
            engine_efficiency=r["overall_efficiency_in_service"],
            rocd=np.zeros(shape),
        )


def _seconds(time) -> np.ndarray:
    """datetime64 times as Unix seconds (nanoseconds x 1e-9, as psmodel.flight)."""
    ns = np.asarray(time).astype("datetime64[ns]").view(np.int64)
    return ns.astype(np.float64) * 1e-9


#: The one-line switch: ``from psmodel.pycontrails import PSFlight``.
PSFlight = PSModelFlight

__all__ = ["PSFlight", "PSModelFlight", "PSModelFlightParams"]
