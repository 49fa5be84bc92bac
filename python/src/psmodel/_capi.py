"""ctypes declarations of the libpsmodel C ABI (include/psmodel.h), loaded by path.

Every structure mirrors the header field for field; tests/test_abi.py compiles the
header and checks each size and offset against these. The column pointers of the batch
and flight structures (`const double *`, `uint32_t *` in C) are declared `c_void_p`
and set to numpy arrays' addresses: the same layout, and no ctypes cast per column.
Nothing here computes anything: it only describes the C functions and loads the
library bundled in the package.
"""

from __future__ import annotations

import ctypes
import os
import pathlib
import sys
from ctypes import POINTER, c_char, c_char_p, c_double, c_size_t, c_uint32, c_uint64, c_void_p

_SUFFIX = {"darwin": ".dylib", "win32": ".dll"}.get(sys.platform, ".so")


def library_path() -> pathlib.Path:
    """The libpsmodel this package uses: $PSMODEL_LIBRARY, else the bundled copy."""
    override = os.environ.get("PSMODEL_LIBRARY")
    if override:
        return pathlib.Path(override)
    return pathlib.Path(__file__).resolve().parent / ("libpsmodel" + _SUFFIX)


# Loaded by its full path, so the loader never looks for the SONAME libpsmodel.so.0.
# ctypes.CDLL (not PyDLL) releases the GIL for the duration of every foreign call.
lib = ctypes.CDLL(str(library_path()))

# Status codes (PsmStatus), fixed forever by the ABI.
PSM_OK = 0
PSM_ERR_NULL_POINTER = 1
PSM_ERR_INVALID_ARGUMENT = 2
PSM_ERR_OUT_OF_RANGE = 3
PSM_ERR_UNKNOWN_AIRCRAFT = 4
PSM_ERR_BAD_DATA = 5
PSM_ERR_IO = 6
PSM_ERR_NO_SOLUTION = 7
PSM_ERR_ROWS_FAILED = 8
PSM_ERR_INTERNAL = 99

PSM_SPEED_KIND_MACH = 0
PSM_SPEED_KIND_TRUE_AIRSPEED = 1
PSM_SPEED_KIND_CALIBRATED_AIRSPEED = 2
PSM_SPEED_KIND_EQUIVALENT_AIRSPEED = 3

PSM_TEMPERATURE_KIND_ISA = 0
PSM_TEMPERATURE_KIND_ISA_DEVIATION = 1
PSM_TEMPERATURE_KIND_STATIC_AIR_TEMPERATURE = 2


class PsmAircraft(ctypes.Structure):
    """Opaque handle."""


class PsmAircraftInfo(ctypes.Structure):
    _fields_ = [
        ("first_flight_year", c_uint32),
        ("winglets", c_uint32),
        ("nominal_opr", c_double),
        ("nominal_bpr", c_double),
        ("max_takeoff_thrust_kn", c_double),
        ("max_takeoff_fuel_flow_kg_s", c_double),
        ("flight_idle_fuel_flow_kg_s", c_double),
        ("m_ec", c_double),
        ("tr_ec", c_double),
        ("eta_o_do", c_double),
        ("eta_1", c_double),
        ("c_t_do", c_double),
        ("tet_mcc_k", c_double),
        ("wing_area_m2", c_double),
        ("wing_span_m", c_double),
        ("fuselage_width_m", c_double),
        ("sweep_deg", c_double),
        ("psi_0", c_double),
        ("psi_6", c_double),
        ("m_do", c_double),
        ("reynolds_do", c_double),
        ("c_l_do", c_double),
        ("m_tf", c_double),
        ("j_1", c_double),
        ("j_2", c_double),
        ("fl_mo", c_double),
        ("m_mo", c_double),
        ("mtom_kg", c_double),
        ("aspect_ratio", c_double),
        ("reference_length_m", c_double),
        ("max_operating_eas_m_s", c_double),
    ]


class PsmFlightState(ctypes.Structure):
    _fields_ = [
        ("mass_kg", c_double),
        ("flight_level", c_double),
        ("speed_kind", c_uint32),
        ("temperature_kind", c_uint32),
        ("mach", c_double),
        ("true_airspeed_m_s", c_double),
        ("calibrated_airspeed_m_s", c_double),
        ("equivalent_airspeed_m_s", c_double),
        ("isa_deviation_k", c_double),
        ("air_temperature_k", c_double),
        ("rate_of_climb_m_s", c_double),
        ("true_airspeed_rate_m_s2", c_double),
        ("tailwind_m_s", c_double),
        ("tailwind_rate_m_s2", c_double),
        ("has_latitude", c_uint32),
        ("has_ground_track", c_uint32),
        ("latitude_deg", c_double),
        ("groundspeed_m_s", c_double),
        ("track_deg", c_double),
    ]


class PsmOptions(ctypes.Structure):
    _fields_ = [
        ("deterioration_factor", c_double),
        ("lower_calorific_value_j_kg", c_double),
        ("flight_idle_floor", c_uint32),
        ("constant_gravity", c_uint32),
    ]


class PsmPointResult(ctypes.Structure):
    _fields_ = [
        ("mach", c_double),
        ("static_pressure_pa", c_double),
        ("air_temperature_k", c_double),
        ("density_kg_m3", c_double),
        ("speed_of_sound_m_s", c_double),
        ("dynamic_viscosity_pa_s", c_double),
        ("true_airspeed_m_s", c_double),
        ("gravity_m_s2", c_double),
        ("climb_angle_rad", c_double),
        ("reynolds_number", c_double),
        ("skin_friction_coefficient", c_double),
        ("zero_lift_drag_coefficient", c_double),
        ("oswald_factor", c_double),
        ("lift_dependent_drag_factor", c_double),
        ("crest_critical_mach", c_double),
        ("wave_drag_variable", c_double),
        ("wave_drag_coefficient", c_double),
        ("lift_coefficient", c_double),
        ("drag_coefficient", c_double),
        ("lift_to_drag", c_double),
        ("thrust_n", c_double),
        ("thrust_coefficient", c_double),
        ("best_overall_efficiency", c_double),
        ("thrust_coefficient_at_best_efficiency", c_double),
        ("normalised_thrust", c_double),
        ("map_overall_efficiency", c_double),
        ("overall_efficiency_new", c_double),
        ("overall_efficiency_in_service", c_double),
        ("fuel_flow_kg_s", c_double),
        ("flight_idle_fuel_flow_kg_s", c_double),
        ("flight_idle", c_uint32),
        ("model_flags", c_uint32),
        ("iterations", c_uint32),
    ]


class PsmBatchInput(ctypes.Structure):
    _fields_ = [
        ("mass_kg", c_void_p),
        ("flight_level", c_void_p),
        ("mach", c_void_p),
        ("true_airspeed_m_s", c_void_p),
        ("calibrated_airspeed_m_s", c_void_p),
        ("equivalent_airspeed_m_s", c_void_p),
        ("isa_deviation_k", c_void_p),
        ("air_temperature_k", c_void_p),
        ("rate_of_climb_m_s", c_void_p),
        ("true_airspeed_rate_m_s2", c_void_p),
        ("tailwind_m_s", c_void_p),
        ("tailwind_rate_m_s2", c_void_p),
        ("latitude_deg", c_void_p),
        ("groundspeed_m_s", c_void_p),
        ("track_deg", c_void_p),
        ("relaxed_limits", c_uint32),
    ]


class PsmBatchOutput(ctypes.Structure):
    _fields_ = [
        ("status", c_void_p),
        ("limit_flags", c_void_p),
        ("mach", c_void_p),
        ("static_pressure_pa", c_void_p),
        ("air_temperature_k", c_void_p),
        ("density_kg_m3", c_void_p),
        ("speed_of_sound_m_s", c_void_p),
        ("dynamic_viscosity_pa_s", c_void_p),
        ("true_airspeed_m_s", c_void_p),
        ("gravity_m_s2", c_void_p),
        ("climb_angle_rad", c_void_p),
        ("reynolds_number", c_void_p),
        ("skin_friction_coefficient", c_void_p),
        ("zero_lift_drag_coefficient", c_void_p),
        ("oswald_factor", c_void_p),
        ("lift_dependent_drag_factor", c_void_p),
        ("crest_critical_mach", c_void_p),
        ("wave_drag_variable", c_void_p),
        ("wave_drag_coefficient", c_void_p),
        ("lift_coefficient", c_void_p),
        ("drag_coefficient", c_void_p),
        ("lift_to_drag", c_void_p),
        ("thrust_n", c_void_p),
        ("thrust_coefficient", c_void_p),
        ("best_overall_efficiency", c_void_p),
        ("thrust_coefficient_at_best_efficiency", c_void_p),
        ("normalised_thrust", c_void_p),
        ("map_overall_efficiency", c_void_p),
        ("overall_efficiency_new", c_void_p),
        ("overall_efficiency_in_service", c_void_p),
        ("fuel_flow_kg_s", c_void_p),
        ("flight_idle_fuel_flow_kg_s", c_void_p),
        ("flight_idle", c_void_p),
        ("model_flags", c_void_p),
        ("iterations", c_void_p),
    ]


class PsmEnvelope(ctypes.Structure):
    _fields_ = [
        ("manoeuvre_min_pressure_pa", c_double),
        ("manoeuvre_max_flight_level", c_double),
        ("aerodynamic_ceiling_mach", c_double),
        ("aerodynamic_ceiling_flight_level", c_double),
        ("aerodynamic_ceiling_approx_mach", c_double),
        ("aerodynamic_ceiling_approx_flight_level", c_double),
        ("has_service_ceiling", c_uint32),
        ("has_service_ceiling_approx", c_uint32),
        ("service_ceiling_flight_level", c_double),
        ("service_ceiling_approx_flight_level", c_double),
        ("cabin_pressure_flight_level", c_double),
        ("max_eas_m_s", c_double),
        ("has_max_speed_min_flight_level", c_uint32),
        ("reserved", c_uint32),
        ("max_speed_min_flight_level", c_double),
        ("crossover_mach", c_double),
        ("crossover_flight_level", c_double),
        ("atc_min_flight_level", c_double),
        ("design_optimum_mass_kg", c_double),
        ("design_optimum_mach", c_double),
        ("design_optimum_pressure_pa", c_double),
        ("design_optimum_flight_level", c_double),
    ]


class PsmLtoMode(ctypes.Structure):
    _fields_ = [
        ("thrust_fraction", c_double),
        ("fuel_flow_fraction", c_double),
        ("time_s", c_double),
        ("thrust_n", c_double),
        ("fuel_flow_kg_s", c_double),
        ("fuel_kg", c_double),
    ]


class PsmLto(ctypes.Structure):
    _fields_ = [
        ("take_off", PsmLtoMode),
        ("climb_out", PsmLtoMode),
        ("approach", PsmLtoMode),
        ("airborne_fuel_kg", c_double),
    ]


class PsmAirProperties(ctypes.Structure):
    _fields_ = [
        ("density_kg_m3", c_double),
        ("speed_of_sound_m_s", c_double),
        ("dynamic_viscosity_pa_s", c_double),
    ]


class PsmAirspeeds(ctypes.Structure):
    _fields_ = [
        ("mach", c_double),
        ("true_airspeed_m_s", c_double),
        ("calibrated_airspeed_m_s", c_double),
        ("equivalent_airspeed_m_s", c_double),
        ("impact_pressure_pa", c_double),
        ("dynamic_pressure_pa", c_double),
    ]


class PsmFlightOptions(ctypes.Structure):
    _fields_ = [
        ("model", PsmOptions),
        ("smoothing_window_s", c_double),
        ("lto", c_uint32),
        ("filter_envelope", c_uint32),
        ("taxi_fuel", c_uint32),
        ("reserved", c_uint32),
    ]


class PsmFlightInput(ctypes.Structure):
    _fields_ = [
        ("time_s", c_void_p),
        ("flight_level", c_void_p),
        ("mach", c_void_p),
        ("true_airspeed_m_s", c_void_p),
        ("calibrated_airspeed_m_s", c_void_p),
        ("groundspeed_m_s", c_void_p),
        ("air_temperature_k", c_void_p),
        ("isa_deviation_k", c_void_p),
        ("rate_of_climb_m_s", c_void_p),
        ("vertical_rate_ft_min", c_void_p),
        ("wind_speed_m_s", c_void_p),
        ("wind_from_deg", c_void_p),
        ("wind_u_m_s", c_void_p),
        ("wind_v_m_s", c_void_p),
        ("latitude_deg", c_void_p),
        ("heading_deg", c_void_p),
        ("track_deg", c_void_p),
        ("on_ground", c_void_p),
    ]


class PsmFlightOutput(ctypes.Structure):
    _fields_ = [
        ("point_status", c_void_p),
        ("bad_data", c_void_p),
        ("phase", c_void_p),
        ("model_flags", c_void_p),
        ("limit_flags", c_void_p),
        ("after_gap", c_void_p),
        ("spike_unchecked", c_void_p),
        ("lto_mode", c_void_p),
        ("long_interval", c_void_p),
        ("mass_floor", c_void_p),
        ("ground_reason", c_void_p),
        ("new_flight", c_void_p),
        ("bad_data_context", c_void_p),
        ("bad_data_value", c_void_p),
        ("bad_data_reference", c_void_p),
        ("bad_data_bound", c_void_p),
        ("flight_level", c_void_p),
        ("air_temperature_k", c_void_p),
        ("mach", c_void_p),
        ("true_airspeed_m_s", c_void_p),
        ("rate_of_climb_m_s", c_void_p),
        ("true_airspeed_rate_m_s2", c_void_p),
        ("tailwind_m_s", c_void_p),
        ("tailwind_rate_m_s2", c_void_p),
        ("lift_coefficient", c_void_p),
        ("drag_coefficient", c_void_p),
        ("lift_to_drag", c_void_p),
        ("thrust_n", c_void_p),
        ("overall_efficiency_in_service", c_void_p),
        ("fuel_flow_kg_s", c_void_p),
        ("mass_kg", c_void_p),
        ("fuel_burned_kg", c_void_p),
    ]


class PsmFlightSummary(ctypes.Structure):
    _fields_ = [
        ("initial_mass_kg", c_double),
        ("final_mass_kg", c_double),
        ("trip_fuel_kg", c_double),
        ("duration_s", c_double),
        ("longest_interval_s", c_double),
        ("cruise_mean_overall_efficiency_in_service", c_double),
        ("cruise_mean_lift_to_drag", c_double),
        ("cruise_mean_fuel_flow_kg_s", c_double),
        ("lto_added_fuel_kg", c_double),
        ("lto_added_time_s", c_double),
        ("points", c_uint64),
        ("points_bridged", c_uint64),
        ("points_filtered", c_uint64),
        ("points_computed", c_uint64),
        ("points_lto", c_uint64),
        ("points_ground", c_uint64),
        ("points_outside_envelope", c_uint64),
        ("points_spike_unchecked", c_uint64),
        ("long_intervals", c_uint64),
        ("points_at_mass_floor", c_uint64),
        ("phase_fuel_kg", c_double * 7),
        ("phase_time_s", c_double * 7),
        ("phase_points", c_uint64 * 7),
        ("bridged_by_reason", c_uint64 * 18),
        ("ground_by_reason", c_uint64 * 4),
        ("warning_count", c_uint64),
        ("warnings", c_char * 512),
    ]


class PsmRecordFlight(ctypes.Structure):
    _fields_ = [
        ("flight", c_uint32),
        ("start_reason", c_uint32),
        ("start_time_s", c_double),
        ("end_time_s", c_double),
        ("duration_s", c_double),
        ("initial_mass_kg", c_double),
        ("final_mass_kg", c_double),
        ("trip_fuel_kg", c_double),
        ("lto_added_fuel_kg", c_double),
        ("lto_added_time_s", c_double),
        ("points", c_uint64),
        ("points_bridged", c_uint64),
        ("points_filtered", c_uint64),
        ("points_computed", c_uint64),
        ("points_lto", c_uint64),
        ("points_ground", c_uint64),
        ("phase_fuel_kg", c_double * 7),
        ("phase_time_s", c_double * 7),
        ("phase_points", c_uint64 * 7),
    ]


def _declare(name: str, restype, *argtypes) -> None:
    function = getattr(lib, name)
    function.restype = restype
    function.argtypes = list(argtypes)


_A = POINTER(PsmAircraft)
_D = POINTER(c_double)
_U = POINTER(c_uint32)

_declare("psm_status_string", c_char_p, c_uint32)
_declare("psm_last_error_message", c_char_p)
_declare("psm_version", c_char_p)
_declare("psm_version_number", c_uint32)
_declare("psm_database_count", c_size_t)
_declare("psm_database_code", c_uint32, c_size_t, POINTER(c_char_p))
_declare("psm_aircraft_new", c_uint32, c_char_p, POINTER(_A))
_declare("psm_aircraft_from_csv", c_uint32, c_char_p, c_char_p, POINTER(_A))
_declare("psm_aircraft_free", None, _A)
_declare("psm_aircraft_code", c_uint32, _A, POINTER(c_char_p))
_declare("psm_aircraft_info", c_uint32, _A, POINTER(PsmAircraftInfo))
_declare("psm_flight_state_steady", PsmFlightState, c_double, c_double, c_double)
_declare("psm_options_default", PsmOptions)
_declare(
    "psm_point_evaluate",
    c_uint32,
    _A,
    POINTER(PsmFlightState),
    POINTER(PsmOptions),
    POINTER(PsmPointResult),
)
_declare(
    "psm_batch_evaluate",
    c_uint32,
    _A,
    POINTER(PsmOptions),
    c_size_t,
    POINTER(PsmBatchInput),
    POINTER(PsmBatchOutput),
)
_declare(
    "psm_batch_evaluate_parallel",
    c_uint32,
    _A,
    POINTER(PsmOptions),
    c_size_t,
    POINTER(PsmBatchInput),
    POINTER(PsmBatchOutput),
    c_size_t,
)
_declare(
    "psm_limits_check",
    c_uint32,
    _A,
    POINTER(PsmFlightState),
    POINTER(PsmOptions),
    c_uint32,
    _U,
)
_declare(
    "psm_envelope_compute",
    c_uint32,
    _A,
    c_double,
    c_double,
    c_uint32,
    c_double,
    POINTER(PsmEnvelope),
)
_declare(
    "psm_climb_capability_compute",
    c_uint32,
    _A,
    c_double,
    c_double,
    c_uint32,
    c_double,
    c_double,
    _D,
    _D,
)
_declare("psm_flight_idle_compute", c_uint32, _A, c_double, _D)
_declare("psm_lto_compute", c_uint32, _A, POINTER(PsmLto))
_declare("psm_flight_options_default", PsmFlightOptions)
_declare(
    "psm_flight_run",
    c_uint32,
    _A,
    POINTER(PsmFlightOptions),
    c_double,
    c_size_t,
    POINTER(PsmFlightInput),
    POINTER(PsmFlightOutput),
    POINTER(PsmFlightSummary),
)
_declare(
    "psm_flight_run_flights",
    c_uint32,
    _A,
    POINTER(PsmFlightOptions),
    c_double,
    c_size_t,
    POINTER(PsmFlightInput),
    POINTER(PsmFlightOutput),
    c_void_p,
    POINTER(PsmFlightSummary),
    POINTER(PsmRecordFlight),
    c_size_t,
    POINTER(c_size_t),
)

STRUCTURES = (
    PsmAircraftInfo,
    PsmFlightState,
    PsmOptions,
    PsmPointResult,
    PsmBatchInput,
    PsmBatchOutput,
    PsmEnvelope,
    PsmLtoMode,
    PsmLto,
    PsmAirProperties,
    PsmAirspeeds,
    PsmFlightOptions,
    PsmFlightInput,
    PsmFlightOutput,
    PsmFlightSummary,
    PsmRecordFlight,
)


# Fleet inventories (psm_fleet_run): many flights in one call, told apart by a flight id.
class PsmFleetOptions(ctypes.Structure):
    _fields_ = [
        ("flight", PsmFlightOptions),
        ("mass_rule", c_uint32),
        ("threads", c_uint32),
        ("initial_mass_fraction", c_double),
        ("load_factor", c_double),
        ("ei_co2_kg_per_kg", c_double),
        ("ei_h2o_kg_per_kg", c_double),
        ("ei_so2_kg_per_kg", c_double),
    ]


class PsmFleetInput(ctypes.Structure):
    _fields_ = [
        ("trajectory", PsmFlightInput),
        ("flight_id", c_void_p),
        ("type_index", c_void_p),
        ("designators", POINTER(c_char_p)),
        ("designator_count", c_size_t),
        ("longitude_deg", c_void_p),
        ("mass_kg", c_void_p),
    ]


class PsmFleetFlight(ctypes.Structure):
    _fields_ = [
        ("flight_id", c_uint64),
        ("flight", c_uint32),
        ("start_reason", c_uint32),
        ("status", c_uint32),
        ("type_resolution", c_uint32),
        ("mass_source", c_uint32),
        ("type_index", c_uint32),
        ("aircraft", c_char * 8),
        ("start_time_s", c_double),
        ("end_time_s", c_double),
        ("duration_s", c_double),
        ("distance_km", c_double),
        ("initial_mass_kg", c_double),
        ("trip_fuel_kg", c_double),
        ("co2_kg", c_double),
        ("h2o_kg", c_double),
        ("so2_kg", c_double),
        ("points", c_uint64),
        ("points_computed", c_uint64),
        ("points_bridged", c_uint64),
        ("points_ground", c_uint64),
        ("reason", c_char * 160),
    ]


_declare("psm_fleet_options_default", PsmFleetOptions)
_declare(
    "psm_fleet_run",
    c_uint32,
    POINTER(PsmFleetOptions),
    c_size_t,
    POINTER(PsmFleetInput),
    POINTER(PsmFleetFlight),
    c_size_t,
    POINTER(c_size_t),
)

STRUCTURES = STRUCTURES + (PsmFleetOptions, PsmFleetInput, PsmFleetFlight)
