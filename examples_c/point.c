/*
 * One point: an A320 in cruise (65 t, M0.78, FL350, ISA), through the C API, checked
 * against published values and against the model's own equations; then every aircraft
 * of the embedded database at its design optimum, where C_L must equal (C_L)_DO.
 */
#include <string.h>

#include "example_check.h"

int main(void) {
    /* The header and the library loaded at run time must be the same version. */
    CHECK(psm_version_number() == PSM_VERSION_NUMBER, "library %u, header %u",
          (unsigned)psm_version_number(), (unsigned)PSM_VERSION_NUMBER);
    CHECK(strcmp(psm_version(), PSM_VERSION_STRING) == 0, "library %s", psm_version());

    PsmAircraft *a320 = NULL;
    CHECK_OK(psm_aircraft_new("A320", &a320));
    if (a320 == NULL) {
        return check_finish("point");
    }
    PsmFlightState state = psm_flight_state_steady(65000.0, 0.78, 350.0);
    PsmOptions options = psm_options_default();
    PsmPointResult r;
    CHECK_OK(psm_point_evaluate(a320, &state, &options, &r));
    printf("A320, 65 t, M0.78, FL350 ISA:\n");
    printf("  fuel flow %.4f kg/s (%.3f t/h), thrust %.0f N, L/D %.2f, eta_o %.4f\n",
           r.fuel_flow_kg_s, r.fuel_flow_kg_s * 3.6, r.thrust_n, r.lift_to_drag,
           r.overall_efficiency_in_service);
    printf("  C_L %.4f, Cd %.5f, T %.2f K, p %.1f Pa, TAS %.2f m/s, flags 0x%x\n",
           r.lift_coefficient, r.drag_coefficient, r.air_temperature_k,
           r.static_pressure_pa, r.true_airspeed_m_s, (unsigned)r.model_flags);

    /* Published A320 cruise burn 2.2-2.7 t/h, L/D 15-19; no out-of-model flag. */
    CHECK(r.fuel_flow_kg_s * 3.6 > 2.2 && r.fuel_flow_kg_s * 3.6 < 2.7, "%g", r.fuel_flow_kg_s);
    CHECK(r.lift_to_drag > 15.0 && r.lift_to_drag < 19.0, "%g", r.lift_to_drag);
    CHECK(r.model_flags == 0, "0x%x", (unsigned)r.model_flags);
    /* ISA at FL350: 218.81 K, 23 842 Pa; V = M (1.4 R T)^0.5. */
    CHECK(fabs(r.air_temperature_k - 218.808) < 1e-3, "%.6f", r.air_temperature_k);
    CHECK(fabs(r.static_pressure_pa - 23842.3) < 1.0, "%.3f", r.static_pressure_pa);
    CHECK(close_rel(r.true_airspeed_m_s, 0.78 * sqrt(1.4 * 287.05287 * r.air_temperature_k),
                    1e-12),
          "%.9f", r.true_airspeed_m_s);
    /* Eq. (16): C_L = m g cos(theta) / (0.7 p M^2 S), level flight, S = 122.4 m^2. */
    CHECK(close_rel(r.lift_coefficient,
                    65000.0 * 9.80665 / (0.7 * r.static_pressure_pa * 0.78 * 0.78 * 122.4),
                    1e-12),
          "%.12f", r.lift_coefficient);
    /* Eq. (19)/(1): fuel flow = thrust V / (eta_o LCV). */
    CHECK(close_rel(r.fuel_flow_kg_s,
                    r.thrust_n * r.true_airspeed_m_s /
                        (r.overall_efficiency_in_service * options.lower_calorific_value_j_kg),
                    1e-12),
          "%.12f", r.fuel_flow_kg_s);

    /* The same point given by true airspeed. */
    PsmFlightState by_tas = state;
    by_tas.speed_kind = PSM_SPEED_KIND_TRUE_AIRSPEED;
    by_tas.true_airspeed_m_s = r.true_airspeed_m_s;
    PsmPointResult r2;
    CHECK_OK(psm_point_evaluate(a320, &by_tas, &options, &r2));
    CHECK(fabs(r2.mach - 0.78) < 1e-12, "%.15f", r2.mach);
    CHECK(close_rel(r2.fuel_flow_kg_s, r.fuel_flow_kg_s, 1e-11), "%.12f", r2.fuel_flow_kg_s);
    psm_aircraft_free(a320);

    /* Every aircraft at its design optimum (0.8 MTOM, M_DO, p_DO of Eq. 48, ISA). */
    size_t n = psm_database_count();
    CHECK(n == 67, "%zu aircraft", n);
    for (size_t i = 0; i < n; i++) {
        const char *code = NULL;
        PsmAircraft *a = NULL;
        PsmAircraftInfo info;
        PsmEnvelope env;
        CHECK_OK(psm_database_code(i, &code));
        CHECK_OK(psm_aircraft_new(code, &a));
        if (a == NULL) {
            continue;
        }
        CHECK_OK(psm_aircraft_info(a, &info));
        CHECK_OK(psm_envelope_compute(a, 0.8 * info.mtom_kg, 0.0, 0, info.m_do, &env));
        PsmFlightState s = psm_flight_state_steady(env.design_optimum_mass_kg,
                                                   env.design_optimum_mach,
                                                   env.design_optimum_flight_level);
        PsmPointResult d;
        CHECK_OK(psm_point_evaluate(a, &s, &options, &d));
        /* Eqs (48)-(49) make C_L exactly (C_L)_DO there (FL round trip: 1e-9). */
        CHECK(close_rel(d.lift_coefficient, info.c_l_do, 1e-9), "%s: C_L %.9f vs %.9f", code,
              d.lift_coefficient, info.c_l_do);
        psm_aircraft_free(a);
    }
    return check_finish("point");
}
