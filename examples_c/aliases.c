/*
 * The deprecated names of 0.2 (#define aliases in the header) still compile and behave
 * exactly as the uniform names of 0.3: every alias is called next to its new name and
 * the results compared bit for bit; the A320 cruise point gives the published fuel flow
 * either way, and an error through an alias names the new function.
 */
#include <string.h>

#include "example_check.h"

#define SAME(a, b) (memcmp(&(a), &(b), sizeof(a)) == 0)

/* Every number of two point results equal (field by field: the struct has padding). */
static int same_point(const PsmPointResult *a, const PsmPointResult *b) {
    return a->lift_coefficient == b->lift_coefficient &&
           a->drag_coefficient == b->drag_coefficient && a->thrust_n == b->thrust_n &&
           a->overall_efficiency_new == b->overall_efficiency_new &&
           a->overall_efficiency_in_service == b->overall_efficiency_in_service &&
           a->fuel_flow_kg_s == b->fuel_flow_kg_s && a->flight_idle == b->flight_idle &&
           a->model_flags == b->model_flags && a->iterations == b->iterations;
}

int main(void) {
    PsmAircraft *a320 = NULL;
    CHECK_OK(psm_aircraft_new("A320", &a320));
    if (a320 == NULL) {
        return check_finish("aliases");
    }
    PsmOptions options = psm_options_default();
    PsmFlightState state = psm_flight_state_steady(65000.0, 0.78, 350.0);

    PsmPointResult r_new, r_old;
    memset(&r_new, 0, sizeof r_new);
    memset(&r_old, 0, sizeof r_old);
    CHECK_OK(psm_point_evaluate(a320, &state, &options, &r_new));
    CHECK_OK(psm_evaluate(a320, &state, &options, &r_old));
    CHECK(same_point(&r_new, &r_old), "psm_evaluate differs from psm_point_evaluate");
    /* Published A320 cruise fuel flow at these conditions: 2.2-2.7 t/h. */
    CHECK(r_old.fuel_flow_kg_s * 3.6 > 2.2 && r_old.fuel_flow_kg_s * 3.6 < 2.7, "%g kg/s",
          r_old.fuel_flow_kg_s);

    PsmFlightState states[3] = {state, state, state};
    states[1].mach = 0.70;
    states[2].flight_level = 2000.0; /* out of range: a failed row */
    PsmPointResult ra_new[3], ra_old[3];
    uint32_t sa_new[3], sa_old[3];
    memset(ra_new, 0, sizeof ra_new);
    memset(ra_old, 0, sizeof ra_old);
    PsmStatus st_new = psm_point_evaluate_array(a320, &options, 3, states, ra_new, sa_new);
    PsmStatus st_old = psm_evaluate_array(a320, &options, 3, states, ra_old, sa_old);
    CHECK(st_new == PSM_ERR_ROWS_FAILED && st_old == st_new, "%d %d", st_new, st_old);
    CHECK(same_point(&ra_new[0], &ra_old[0]) && same_point(&ra_new[1], &ra_old[1]) &&
              SAME(sa_new, sa_old),
          "psm_evaluate_array differs");
    CHECK(sa_old[2] == PSM_ERR_OUT_OF_RANGE, "%u", sa_old[2]);

    double mass[3] = {60000.0, 65000.0, 70000.0}, mach[3] = {0.74, 0.78, 0.80};
    double fl[3] = {310.0, 350.0, 370.0};
    double fuel_new[3], fuel_old[3], fuel_par[3], fuel_par_old[3];
    uint32_t s_new[3], s_old[3], s_par[3], s_par_old[3];
    PsmBatchInput in;
    memset(&in, 0, sizeof in);
    in.mass_kg = mass;
    in.mach = mach;
    in.flight_level = fl;
    PsmBatchOutput out;
    memset(&out, 0, sizeof out);
    out.status = s_new;
    out.fuel_flow_kg_s = fuel_new;
    CHECK_OK(psm_batch_evaluate(a320, &options, 3, &in, &out));
    out.status = s_old;
    out.fuel_flow_kg_s = fuel_old;
    CHECK_OK(psm_evaluate_batch(a320, &options, 3, &in, &out));
    CHECK(SAME(fuel_new, fuel_old) && SAME(s_new, s_old), "psm_evaluate_batch differs");
    CHECK(fuel_new[1] == r_new.fuel_flow_kg_s, "batch %.17g vs point %.17g", fuel_new[1],
          r_new.fuel_flow_kg_s);
    out.status = s_par;
    out.fuel_flow_kg_s = fuel_par;
    CHECK_OK(psm_batch_evaluate_parallel(a320, &options, 3, &in, &out, 2));
    out.status = s_par_old;
    out.fuel_flow_kg_s = fuel_par_old;
    CHECK_OK(psm_evaluate_batch_parallel(a320, &options, 3, &in, &out, 2));
    CHECK(SAME(fuel_par, fuel_new) && SAME(fuel_par_old, fuel_new) && SAME(s_par_old, s_new),
          "psm_evaluate_batch_parallel differs");

    uint32_t flags_new = 7, flags_old = 9;
    CHECK_OK(psm_limits_check(a320, &state, &options, 0, &flags_new));
    CHECK_OK(psm_check_limits(a320, &state, &options, 0, &flags_old));
    CHECK(flags_new == flags_old, "%u %u", flags_new, flags_old);

    PsmEnvelope e_new, e_old;
    memset(&e_new, 0, sizeof e_new);
    memset(&e_old, 0, sizeof e_old);
    CHECK_OK(psm_envelope_compute(a320, 65000.0, 0.0, 0, 0.78, &e_new));
    CHECK_OK(psm_envelope(a320, 65000.0, 0.0, 0, 0.78, &e_old));
    CHECK(SAME(e_new, e_old), "psm_envelope differs");

    double t_new = 0, c_new = 0, t_old = 1, c_old = 1;
    CHECK_OK(psm_climb_capability_compute(a320, 65000.0, 0.0, 0, 0.78, 350.0, &t_new, &c_new));
    CHECK_OK(psm_climb_capability(a320, 65000.0, 0.0, 0, 0.78, 350.0, &t_old, &c_old));
    CHECK(SAME(t_new, t_old) && SAME(c_new, c_old), "psm_climb_capability differs");

    double idle_new = 0, idle_old = 1;
    CHECK_OK(psm_flight_idle_compute(a320, 350.0, &idle_new));
    CHECK_OK(psm_flight_idle_fuel_flow(a320, 350.0, &idle_old));
    CHECK(SAME(idle_new, idle_old) && idle_new > 0.0, "%g %g", idle_new, idle_old);

    PsmLto l_new, l_old;
    memset(&l_new, 0, sizeof l_new);
    memset(&l_old, 0, sizeof l_old);
    CHECK_OK(psm_lto_compute(a320, &l_new));
    CHECK_OK(psm_lto(a320, &l_old));
    CHECK(SAME(l_new, l_old), "psm_lto differs");

    double isa_new = 0, isa_old = 1;
    CHECK_OK(psm_isa_temperature_from_flight_level(350.0, &isa_new));
    CHECK_OK(psm_isa_temperature(350.0, &isa_old));
    /* ISA at FL350: 288.15 - 6.5 K/km x 10.668 km = 218.808 K. */
    CHECK(isa_new == isa_old && fabs(isa_new - 218.808) < 1e-3, "%g %g", isa_new, isa_old);

    PsmAirProperties p_new, p_old;
    memset(&p_new, 0, sizeof p_new);
    memset(&p_old, 0, sizeof p_old);
    CHECK_OK(psm_air_properties_compute(23842.3, 218.808, &p_new));
    CHECK_OK(psm_air_properties(23842.3, 218.808, &p_old));
    CHECK(SAME(p_new, p_old), "psm_air_properties differs");

    /* Errors through an alias: the same status, the message names the new function. */
    CHECK(psm_evaluate(NULL, &state, &options, &r_old) == PSM_ERR_NULL_POINTER, "NULL");
    CHECK(strstr(psm_last_error_message(), "psm_point_evaluate") != NULL, "%s",
          psm_last_error_message());

    psm_aircraft_free(a320);
    return check_finish("aliases");
}
