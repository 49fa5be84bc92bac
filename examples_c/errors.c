/*
 * The error paths: NULL pointers, an unknown aircraft, NaN and out-of-range inputs,
 * malformed selectors, a bad aircraft CSV file, a missing file and failing batch rows.
 * Each gives its status and a message naming what was wrong; outputs stay untouched.
 *
 * Usage: errors DATA_DIR (the directory holding bad_aircraft.csv)
 */
#include <stdlib.h>
#include <string.h>

#include "example_check.h"

/* The call returned `expected` and the last error message contains `part`. */
static void expect(PsmStatus got, PsmStatus expected, const char *part, const char *what) {
    const char *m = psm_last_error_message();
    CHECK(got == expected, "%s: got %s, expected %s (%s)", what, psm_status_string(got),
          psm_status_string(expected), m);
    CHECK(strstr(m, part) != NULL, "%s: message \"%s\" lacks \"%s\"", what, m, part);
    printf("  %-28s -> %-26s %s\n", what, psm_status_string(got), m);
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: errors DATA_DIR\n");
        return 2;
    }
    char bad_csv[4096];
    snprintf(bad_csv, sizeof bad_csv, "%s/bad_aircraft.csv", argv[1]);

    PsmAircraft *a = NULL;
    PsmOptions o = psm_options_default();
    PsmFlightState s = psm_flight_state_steady(65000.0, 0.78, 350.0);
    PsmPointResult r;
    memset(&r, 0xAB, sizeof r);
    PsmPointResult untouched = r;

    printf("error paths:\n");
    expect(psm_aircraft_new("A32O", &a), PSM_ERR_UNKNOWN_AIRCRAFT, "did you mean A320",
           "unknown aircraft");
    CHECK(a == NULL, "handle written on failure");
    expect(psm_aircraft_new(NULL, &a), PSM_ERR_NULL_POINTER, "code is NULL", "NULL code");
    expect(psm_aircraft_from_csv(bad_csv, "A320", &a), PSM_ERR_BAD_DATA, "psi_0",
           "bad aircraft CSV");
    expect(psm_aircraft_from_csv("/nonexistent/aircraft.csv", "A320", &a), PSM_ERR_IO,
           "/nonexistent/aircraft.csv", "missing CSV file");
    CHECK(a == NULL, "handle written on failure");

    /* A handle from a user CSV (here the repository's own database file) carries the
       same data as the embedded one. */
    {
        char good_csv[4096];
        snprintf(good_csv, sizeof good_csv, "%s/../../data/aircraft.csv", argv[1]);
        PsmAircraft *from_file = NULL;
        PsmAircraft *embedded = NULL;
        CHECK_OK(psm_aircraft_from_csv(good_csv, "b738", &from_file));
        CHECK_OK(psm_aircraft_new("B738", &embedded));
        if (from_file != NULL && embedded != NULL) {
            PsmAircraftInfo fi;
            PsmAircraftInfo ei;
            CHECK_OK(psm_aircraft_info(from_file, &fi));
            CHECK_OK(psm_aircraft_info(embedded, &ei));
            CHECK(fi.mtom_kg == ei.mtom_kg && fi.mtom_kg > 60000.0 && fi.mtom_kg < 90000.0,
                  "MTOM from file %.1f, embedded %.1f", fi.mtom_kg, ei.mtom_kg);
            printf("  %-28s -> MTOM %.0f kg (Eq. 49)\n", "B738 from the CSV file", fi.mtom_kg);
        }
        psm_aircraft_free(from_file);
        psm_aircraft_free(embedded);
    }

    CHECK_OK(psm_aircraft_new("A320", &a));
    if (a == NULL) {
        return check_finish("errors");
    }
    expect(psm_point_evaluate(NULL, &s, &o, &r), PSM_ERR_NULL_POINTER, "aircraft is NULL",
           "NULL aircraft");
    expect(psm_point_evaluate(a, NULL, &o, &r), PSM_ERR_NULL_POINTER, "state is NULL", "NULL state");
    expect(psm_point_evaluate(a, &s, NULL, &r), PSM_ERR_NULL_POINTER, "options is NULL",
           "NULL options");
    expect(psm_point_evaluate(a, &s, &o, NULL), PSM_ERR_NULL_POINTER, "result is NULL", "NULL result");

    PsmFlightState bad = s;
    bad.mass_kg = nan("");
    expect(psm_point_evaluate(a, &bad, &o, &r), PSM_ERR_OUT_OF_RANGE, "mass_kg = NaN", "NaN mass");
    bad = s;
    bad.mach = INFINITY;
    expect(psm_point_evaluate(a, &bad, &o, &r), PSM_ERR_OUT_OF_RANGE, "mach = inf", "infinite Mach");
    bad = s;
    bad.flight_level = 700.0;
    expect(psm_point_evaluate(a, &bad, &o, &r), PSM_ERR_OUT_OF_RANGE, "-20 to 650", "FL700");
    bad = s;
    bad.speed_kind = 9;
    expect(psm_point_evaluate(a, &bad, &o, &r), PSM_ERR_INVALID_ARGUMENT, "speed_kind = 9",
           "unknown speed kind");
    bad = s;
    bad.has_latitude = 2;
    expect(psm_point_evaluate(a, &bad, &o, &r), PSM_ERR_INVALID_ARGUMENT, "has_latitude = 2",
           "flag neither 0 nor 1");
    PsmOptions bad_options = o;
    bad_options.deterioration_factor = 1.5;
    expect(psm_point_evaluate(a, &s, &bad_options, &r), PSM_ERR_OUT_OF_RANGE, "deterioration_factor",
           "bad option");
    CHECK(memcmp(&r, &untouched, sizeof r) == 0, "result written by a failed call");

    /* A batch where two rows are bad: the others are computed, the two are marked. */
    double mass[4] = {65000.0, nan(""), 65000.0, 65000.0};
    double mach[4] = {0.78, 0.78, 2.0, 0.70};
    double fl[4] = {350.0, 350.0, 350.0, 300.0};
    double fuel[4] = {0};
    uint32_t status[4] = {0};
    PsmBatchInput in = {0};
    in.mass_kg = mass;
    in.mach = mach;
    in.flight_level = fl;
    PsmBatchOutput out = {0};
    out.status = status;
    out.fuel_flow_kg_s = fuel;
    expect(psm_batch_evaluate(a, &o, 4, &in, &out), PSM_ERR_ROWS_FAILED, "2 of 4 rows failed",
           "batch with bad rows");
    CHECK(status[0] == PSM_OK && status[1] == PSM_ERR_OUT_OF_RANGE &&
              status[2] == PSM_ERR_OUT_OF_RANGE && status[3] == PSM_OK,
          "%u %u %u %u", (unsigned)status[0], (unsigned)status[1], (unsigned)status[2],
          (unsigned)status[3]);
    CHECK(fuel[0] > 0.5 && isnan(fuel[1]) && isnan(fuel[2]) && fuel[3] > 0.5, "%g %g %g %g",
          fuel[0], fuel[1], fuel[2], fuel[3]);
    in.mass_kg = NULL;
    expect(psm_batch_evaluate(a, &o, 4, &in, &out), PSM_ERR_NULL_POINTER,
           "input->mass_kg is NULL", "batch without mass");

    /* Every status has a text; unknown numbers too. Freeing NULL does nothing. */
    for (uint32_t code = 0; code < 100; code++) {
        CHECK(psm_status_string(code) != NULL && strlen(psm_status_string(code)) > 0, "%u",
              (unsigned)code);
    }
    CHECK(strcmp(psm_status_string(12345), "unknown status") == 0, "%s",
          psm_status_string(12345));
    psm_aircraft_free(NULL);
    psm_aircraft_free(a);
    return check_finish("errors");
}
