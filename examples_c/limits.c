/*
 * Operating limits, envelope, climb capability, flight idle and the LTO cycle of an
 * A320, checked against the paper's relations and Table 1.
 */
#include "example_check.h"

static uint32_t limits_of(const PsmAircraft *a, double mass, double mach, double fl) {
    PsmFlightState s = psm_flight_state_steady(mass, mach, fl);
    PsmOptions o = psm_options_default();
    uint32_t flags = 0xffffffffu;
    CHECK_OK(psm_limits_check(a, &s, &o, 0, &flags));
    return flags;
}

int main(void) {
    PsmAircraft *a = NULL;
    CHECK_OK(psm_aircraft_new("A320", &a));
    if (a == NULL) {
        return check_finish("limits");
    }
    PsmAircraftInfo info;
    CHECK_OK(psm_aircraft_info(a, &info));

    /* Cruise is inside every limit; each other point breaks the one it is built to. */
    CHECK(limits_of(a, 65000.0, 0.78, 350.0) == 0, "0x%x",
          (unsigned)limits_of(a, 65000.0, 0.78, 350.0));
    CHECK(limits_of(a, 60000.0, 0.78, 420.0) & PSM_LIMIT_FLAG_CABIN_PRESSURE, "FL420 > 410");
    CHECK(limits_of(a, 65000.0, 0.86, 350.0) & PSM_LIMIT_FLAG_MAX_MACH, "M0.86 > M_MO");
    CHECK(limits_of(a, 65000.0, 0.60, 80.0) & PSM_LIMIT_FLAG_ATC_250_KT, "M0.6 at FL80");
    CHECK(limits_of(a, 73000.0, 0.78, 400.0) & PSM_LIMIT_FLAG_SERVICE_CEILING, "heavy, FL400");

    /* The envelope at 0.9 MTOM, ISA, M0.78. */
    PsmEnvelope e;
    CHECK_OK(psm_envelope_compute(a, 0.9 * info.mtom_kg, 0.0, 0, 0.78, &e));
    printf("A320 at %.0f kg, M0.78, ISA:\n", 0.9 * info.mtom_kg);
    printf("  service ceiling FL%.1f (approx. FL%.1f), aerodynamic ceiling FL%.1f at M%.3f\n",
           e.service_ceiling_flight_level, e.service_ceiling_approx_flight_level,
           e.aerodynamic_ceiling_flight_level, e.aerodynamic_ceiling_mach);
    printf("  manoeuvre limit FL%.1f, crossover FL%.1f, design optimum FL%.1f\n",
           e.manoeuvre_max_flight_level, e.crossover_flight_level,
           e.design_optimum_flight_level);
    CHECK(e.has_service_ceiling == 1, "%u", (unsigned)e.has_service_ceiling);
    CHECK(e.service_ceiling_flight_level > 340.0 && e.service_ceiling_flight_level < 460.0,
          "%g", e.service_ceiling_flight_level);
    /* Eq. (52): the aerodynamic ceiling lies at 1.035 M_DO (0.779 for the A320). */
    CHECK(fabs(e.aerodynamic_ceiling_mach - 1.035 * 0.753) < 0.002, "%g",
          e.aerodynamic_ceiling_mach);
    CHECK(e.cabin_pressure_flight_level == 410.0, "%g", e.cabin_pressure_flight_level);
    CHECK(e.crossover_mach == 0.82, "%g", e.crossover_mach);
    /* Eq. (63): (V_EAS)_MO = 0.57 (M_MO + 0.1) a_SL. */
    CHECK(fabs(e.max_eas_m_s - 0.57 * 0.92 * 340.294) < 0.01, "%g", e.max_eas_m_s);
    /* Eq. (48): p_DO = 22632.06 * 0.8 psi_6 / (C_L)_DO. */
    CHECK(close_rel(e.design_optimum_pressure_pa, 22632.06 * 0.8 * 0.656 / 0.590, 1e-12),
          "%g", e.design_optimum_pressure_pa);

    /* Climb capability: positive below the ceiling, the 300 ft/min at the ceiling. */
    double thrust = 0.0, climb = 0.0;
    CHECK_OK(psm_climb_capability_compute(a, 0.9 * info.mtom_kg, 0.0, 0, 0.78, 330.0, &thrust, &climb));
    CHECK(climb > 1.524 && climb < 20.0, "%g m/s at FL330", climb);
    CHECK_OK(psm_climb_capability_compute(a, 0.9 * info.mtom_kg, 0.0, 0, 0.78,
                                  e.service_ceiling_flight_level, &thrust, &climb));
    CHECK(fabs(climb - 300.0 * 0.3048 / 60.0) < 1e-3, "%g m/s at the ceiling", climb);

    /* Flight idle, Eq. (65), and the LTO cycle with Table 1's 2.15 kg/s. */
    double idle = 0.0;
    CHECK_OK(psm_flight_idle_compute(a, 350.0, &idle));
    CHECK(fabs(idle - 0.22 * 0.481125) < 1e-12, "%.15g", idle);
    PsmLto lto;
    CHECK_OK(psm_lto_compute(a, &lto));
    printf("  LTO airborne fuel %.1f kg (take-off %.1f, climb-out %.1f, approach %.1f)\n",
           lto.airborne_fuel_kg, lto.take_off.fuel_kg, lto.climb_out.fuel_kg,
           lto.approach.fuel_kg);
    CHECK(fabs(lto.airborne_fuel_kg - 2.15 * (42.0 + 0.82 * 132.0 + 0.28 * 240.0)) < 1e-9,
          "%.12g", lto.airborne_fuel_kg);

    /* Air data: 250 kt CAS at FL100 ISA is M0.4523 and 288.7 kt TAS. */
    double p = 0.0, t = 0.0;
    CHECK_OK(psm_pressure_from_flight_level(100.0, &p));
    CHECK_OK(psm_isa_temperature_from_flight_level(100.0, &t));
    PsmAirspeeds v;
    CHECK_OK(psm_airspeeds_from_calibrated_airspeed(250.0 * 1852.0 / 3600.0, p, t, &v));
    CHECK(fabs(v.mach - 0.4523) < 3e-4, "%g", v.mach);
    CHECK(fabs(v.true_airspeed_m_s * 3600.0 / 1852.0 - 288.7) < 0.5, "%g", v.true_airspeed_m_s);
    double fl = 0.0;
    CHECK_OK(psm_flight_level_from_pressure(p, &fl));
    CHECK(fabs(fl - 100.0) < 1e-9, "%.12g", fl);

    psm_aircraft_free(a);
    return check_finish("limits");
}
