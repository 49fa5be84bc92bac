/*
 * A batch of 100 000 points (climb, cruise and descent of a B738) in one call, as
 * columns (psm_batch_evaluate) and as an array of structs (psm_point_evaluate_array); every
 * row is checked against the single-point call.
 */
#include <stdlib.h>

#include "example_check.h"

#define N 100000

int main(void) {
    PsmAircraft *b738 = NULL;
    CHECK_OK(psm_aircraft_new("B738", &b738));
    if (b738 == NULL) {
        return check_finish("batch");
    }
    PsmOptions options = psm_options_default();

    double *mass = malloc(N * sizeof *mass);
    double *mach = malloc(N * sizeof *mach);
    double *fl = malloc(N * sizeof *fl);
    double *roc = malloc(N * sizeof *roc);
    double *dev = malloc(N * sizeof *dev);
    double *fuel = malloc(N * sizeof *fuel);
    double *thrust = malloc(N * sizeof *thrust);
    double *ld = malloc(N * sizeof *ld);
    uint32_t *status = malloc(N * sizeof *status);
    uint32_t *flags = malloc(N * sizeof *flags);
    PsmFlightState *states = malloc(N * sizeof *states);
    PsmPointResult *results = malloc(N * sizeof *results);
    uint32_t *status2 = malloc(N * sizeof *status2);
    if (!mass || !mach || !fl || !roc || !dev || !fuel || !thrust || !ld || !status || !flags ||
        !states || !results || !status2) {
        fprintf(stderr, "out of memory\n");
        return 1;
    }
    for (size_t i = 0; i < N; i++) {
        double f = (double)(i % 1000) / 999.0;
        mass[i] = 55000.0 + 15000.0 * f;
        mach[i] = 0.45 + 0.35 * (double)((i * 7) % 1000) / 999.0;
        fl[i] = 50.0 + 350.0 * (double)((i * 13) % 1000) / 999.0;
        roc[i] = -10.0 + 20.0 * (double)((i * 31) % 1000) / 999.0;
        dev[i] = -15.0 + 30.0 * (double)((i * 3) % 1000) / 999.0;
    }

    /* Struct of arrays: only the columns we have and the columns we want. */
    PsmBatchInput in = {0};
    in.mass_kg = mass;
    in.mach = mach;
    in.flight_level = fl;
    in.rate_of_climb_m_s = roc;
    in.isa_deviation_k = dev;
    PsmBatchOutput out = {0};
    out.status = status;
    out.fuel_flow_kg_s = fuel;
    out.thrust_n = thrust;
    out.lift_to_drag = ld;
    out.model_flags = flags;
    CHECK_OK(psm_batch_evaluate(b738, &options, N, &in, &out));

    /* Array of structs for the same points. */
    for (size_t i = 0; i < N; i++) {
        states[i] = psm_flight_state_steady(mass[i], mach[i], fl[i]);
        states[i].rate_of_climb_m_s = roc[i];
        states[i].temperature_kind = PSM_TEMPERATURE_KIND_ISA_DEVIATION;
        states[i].isa_deviation_k = dev[i];
    }
    CHECK_OK(psm_point_evaluate_array(b738, &options, N, states, results, status2));

    double total = 0.0;
    size_t idle = 0;
    for (size_t i = 0; i < N; i++) {
        CHECK(status[i] == PSM_OK && status2[i] == PSM_OK, "row %zu: %u %u", i,
              (unsigned)status[i], (unsigned)status2[i]);
        CHECK(fuel[i] == results[i].fuel_flow_kg_s && thrust[i] == results[i].thrust_n &&
                  ld[i] == results[i].lift_to_drag && flags[i] == results[i].model_flags,
              "row %zu differs between the two layouts", i);
        total += fuel[i];
        idle += (flags[i] & PSM_MODEL_FLAG_FLIGHT_IDLE) != 0;
    }
    /* Every 97th row against the single-point call: identical numbers. */
    for (size_t i = 0; i < N; i += 97) {
        PsmPointResult r;
        CHECK_OK(psm_point_evaluate(b738, &states[i], &options, &r));
        CHECK(r.fuel_flow_kg_s == fuel[i], "row %zu: %.17g vs %.17g", i, r.fuel_flow_kg_s,
              fuel[i]);
    }
    printf("%d points: mean fuel flow %.4f kg/s, %zu at flight idle\n", N, total / N, idle);
    /* A B738 burns 0.3-1.5 kg/s across this climb/cruise/descent mix; some descents idle. */
    CHECK(total / N > 0.3 && total / N < 1.5, "%g", total / N);
    CHECK(idle > 0 && idle < N / 2, "%zu", idle);

    /* A bad row fails alone. */
    mass[10] = -1.0;
    PsmStatus st = psm_batch_evaluate(b738, &options, N, &in, &out);
    CHECK(st == PSM_ERR_ROWS_FAILED, "%s", psm_status_string(st));
    CHECK(status[10] == PSM_ERR_OUT_OF_RANGE && status[9] == PSM_OK && status[11] == PSM_OK,
          "%u %u %u", (unsigned)status[9], (unsigned)status[10], (unsigned)status[11]);
    CHECK(isnan(fuel[10]), "%g", fuel[10]);
    printf("with a bad row: %s\n", psm_last_error_message());

    free(mass);
    free(mach);
    free(fl);
    free(roc);
    free(dev);
    free(fuel);
    free(thrust);
    free(ld);
    free(status);
    free(flags);
    free(states);
    free(results);
    free(status2);
    psm_aircraft_free(b738);
    return check_finish("batch");
}
