/*
 * A whole flight from a CSV file: the repository's sample A320 flight
 * (data/sample_flight.csv: ISO 8601 time, pressure altitude in feet, Mach, static air
 * temperature, wind, latitude, heading, track; 1 Hz, 1 h 51 min) read here in C,
 * converted to the API's units and processed by psm_flight_run, with and without the
 * Section 8 LTO fuel flows below FL 30; then the sample twice in one record (a
 * ground stop between) through psm_flight_run_flights, flight by flight.
 *
 * Usage: flight SAMPLE_FLIGHT_CSV
 */
#include <stdlib.h>
#include <string.h>

#include "example_check.h"

enum { COL_TIME, COL_LAT, COL_ALT_FT, COL_MACH, COL_TRACK, COL_HEADING, COL_TEMP,
       COL_WIND, COL_WIND_DIR, NCOLS };
static const char *const COLUMN_NAMES[NCOLS] = {
    "timestamp", "latitude_deg", "pressure_altitude_ft", "mach", "track_deg",
    "heading_deg", "air_temperature_k", "wind_speed_m_s", "wind_direction_deg"};

/* Days since 1970-01-01 of a civil date (proleptic Gregorian). */
static long days_from_civil(long y, long m, long d) {
    y -= m <= 2;
    long era = (y >= 0 ? y : y - 399) / 400;
    long yoe = y - era * 400;
    long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
    long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return era * 146097 + doe - 719468;
}

/* "2024-05-14T06:00:00Z" to Unix seconds; NaN if it does not parse. */
static double parse_time(const char *s) {
    int y, mo, d, h, mi;
    double sec;
    if (sscanf(s, "%d-%d-%dT%d:%d:%lfZ", &y, &mo, &d, &h, &mi, &sec) != 6) {
        return nan("");
    }
    return (double)days_from_civil(y, mo, d) * 86400.0 + h * 3600.0 + mi * 60.0 + sec;
}

typedef struct {
    size_t n, cap;
    double *col[NCOLS];
} Table;

/* Reads the CSV into columns (the time as Unix seconds). Returns 0 on success. */
static int read_csv(const char *path, Table *t) {
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        perror(path);
        return 1;
    }
    char line[1024];
    int index[NCOLS];
    if (fgets(line, sizeof line, f) == NULL) {
        fclose(f);
        return 1;
    }
    line[strcspn(line, "\r\n")] = '\0';
    for (int c = 0; c < NCOLS; c++) {
        index[c] = -1;
    }
    int pos = 0;
    for (char *tok = strtok(line, ","); tok != NULL; tok = strtok(NULL, ","), pos++) {
        for (int c = 0; c < NCOLS; c++) {
            if (strcmp(tok, COLUMN_NAMES[c]) == 0) {
                index[c] = pos;
            }
        }
    }
    for (int c = 0; c < NCOLS; c++) {
        if (index[c] < 0) {
            fprintf(stderr, "%s: no column %s\n", path, COLUMN_NAMES[c]);
            fclose(f);
            return 1;
        }
    }
    t->n = 0;
    t->cap = 0;
    for (int c = 0; c < NCOLS; c++) {
        t->col[c] = NULL;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        line[strcspn(line, "\r\n")] = '\0';
        if (t->n == t->cap) {
            t->cap = t->cap ? 2 * t->cap : 1024;
            for (int c = 0; c < NCOLS; c++) {
                double *grown = realloc(t->col[c], t->cap * sizeof *grown);
                if (grown == NULL) {
                    fclose(f);
                    return 1;
                }
                t->col[c] = grown;
            }
        }
        for (int c = 0; c < NCOLS; c++) {
            t->col[c][t->n] = nan(""); /* a missing cell stays NaN: psm_flight_run bridges it */
        }
        pos = 0;
        char *cursor = line;
        for (;;) {
            char *comma = strchr(cursor, ',');
            if (comma != NULL) {
                *comma = '\0';
            }
            for (int c = 0; c < NCOLS; c++) {
                if (index[c] == pos && *cursor != '\0') {
                    t->col[c][t->n] = c == COL_TIME ? parse_time(cursor) : strtod(cursor, NULL);
                }
            }
            if (comma == NULL) {
                break;
            }
            cursor = comma + 1;
            pos++;
        }
        t->n++;
    }
    fclose(f);
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: flight SAMPLE_FLIGHT_CSV\n");
        return 2;
    }
    Table t;
    if (read_csv(argv[1], &t) != 0 || t.n < 100) {
        fprintf(stderr, "cannot read %s\n", argv[1]);
        return 1;
    }
    size_t n = t.n;
    double *fl = malloc(n * sizeof *fl);
    double *mass = malloc(n * sizeof *mass);
    double *fuel_flow = malloc(n * sizeof *fuel_flow);
    double *ld = malloc(n * sizeof *ld);
    uint32_t *status = malloc(n * sizeof *status);
    uint32_t *phase = malloc(n * sizeof *phase);
    uint32_t *unchecked = malloc(n * sizeof *unchecked);
    uint32_t *lto_mode = malloc(n * sizeof *lto_mode);
    uint32_t *context = malloc(n * sizeof *context);
    double *refused = malloc(n * sizeof *refused);
    if (!fl || !mass || !fuel_flow || !ld || !status || !phase || !unchecked || !lto_mode ||
        !context || !refused) {
        return 1;
    }
    for (size_t i = 0; i < n; i++) {
        fl[i] = t.col[COL_ALT_FT][i] / 100.0; /* pressure altitude, ft -> flight level */
    }

    PsmAircraft *a320 = NULL;
    CHECK_OK(psm_aircraft_new("A320", &a320));
    if (a320 == NULL) {
        return check_finish("flight");
    }
    PsmFlightInput in = {0};
    in.time_s = t.col[COL_TIME];
    in.flight_level = fl;
    in.mach = t.col[COL_MACH];
    in.air_temperature_k = t.col[COL_TEMP];
    in.wind_speed_m_s = t.col[COL_WIND];
    in.wind_from_deg = t.col[COL_WIND_DIR];
    in.latitude_deg = t.col[COL_LAT];
    in.heading_deg = t.col[COL_HEADING];
    in.track_deg = t.col[COL_TRACK];
    PsmFlightOutput out = {0};
    out.mass_kg = mass;
    out.fuel_flow_kg_s = fuel_flow;
    out.lift_to_drag = ld;
    out.point_status = status;
    out.phase = phase;
    out.spike_unchecked = unchecked;
    out.lto_mode = lto_mode;
    out.bad_data_context = context;
    out.bad_data_value = refused;

    const double initial_mass_kg = 68000.0;
    for (uint32_t lto = 0; lto <= 1; lto++) {
        PsmFlightOptions options = psm_flight_options_default();
        options.lto = lto;
        PsmFlightSummary s;
        CHECK_OK(psm_flight_run(a320, &options, initial_mass_kg, n, &in, &out, &s));
        printf("A320 sample flight, %zu points, %.0f s, %s:\n", n, s.duration_s,
               lto ? "LTO fuel flows below FL30" : "clean model everywhere");
        printf("  trip fuel %.1f kg (climb %.1f, cruise %.1f, descent %.1f), final mass %.1f kg\n",
               s.trip_fuel_kg, s.phase_fuel_kg[PSM_PHASE_CLIMB], s.phase_fuel_kg[PSM_PHASE_CRUISE],
               s.phase_fuel_kg[PSM_PHASE_DESCENT], s.final_mass_kg);
        printf("  cruise: L/D %.2f, eta_o %.4f, %.3f kg/s; %llu computed, %llu LTO, %llu ground, "
               "%llu bridged\n",
               s.cruise_mean_lift_to_drag, s.cruise_mean_overall_efficiency_in_service,
               s.cruise_mean_fuel_flow_kg_s, (unsigned long long)s.points_computed,
               (unsigned long long)s.points_lto, (unsigned long long)s.points_ground,
               (unsigned long long)s.points_bridged);

        CHECK(s.points == n, "%llu points", (unsigned long long)s.points);
        /* A 1 h 51 min A320 trip burns 3-6 t; cruise L/D 15-19 near the Table 2 optimum. */
        CHECK(s.trip_fuel_kg > 3000.0 && s.trip_fuel_kg < 6000.0, "%g", s.trip_fuel_kg);
        CHECK(s.cruise_mean_lift_to_drag > 15.0 && s.cruise_mean_lift_to_drag < 19.0, "%g",
              s.cruise_mean_lift_to_drag);
        CHECK(fabs(s.initial_mass_kg - s.final_mass_kg - s.trip_fuel_kg) < 1e-9, "mass balance");
        double phases = 0.0;
        for (int p = 0; p < 7; p++) {
            phases += s.phase_fuel_kg[p];
        }
        CHECK(fabs(phases - s.trip_fuel_kg) < 1e-6 * s.trip_fuel_kg, "%g vs %g", phases,
              s.trip_fuel_kg);
        /* The sample is clean: almost every row is used. */
        CHECK(s.points_bridged * 100 < n, "%llu bridged", (unsigned long long)s.points_bridged);
        /* At 1 Hz every row has the neighbours for the spike test. */
        CHECK(s.points_spike_unchecked == 0, "%llu unchecked",
              (unsigned long long)s.points_spike_unchecked);
        size_t unchecked_rows = 0;
        for (size_t i = 0; i < n; i++) {
            unchecked_rows += unchecked[i] != 0;
        }
        CHECK(unchecked_rows == 0, "%zu rows spike_unchecked", unchecked_rows);
        /* Mass never rises, and the phases come in flight order. */
        size_t climb = 0, cruise = 0, descent = 0;
        for (size_t i = 1; i < n; i++) {
            CHECK(mass[i] <= mass[i - 1] + 1e-9, "mass rises at row %zu", i);
            if (check_failures > 20) {
                break;
            }
        }
        for (size_t i = 0; i < n; i++) {
            if (phase[i] == PSM_PHASE_CLIMB && climb == 0) climb = i;
            if (phase[i] == PSM_PHASE_CRUISE && cruise == 0) cruise = i;
            if (phase[i] == PSM_PHASE_DESCENT && descent == 0) descent = i;
        }
        CHECK(0 < climb && climb < cruise && cruise < descent, "%zu %zu %zu", climb, cruise,
              descent);
        /* Each Section 8 row names its mode, every other row none: with lto the
           take-off, climb-out and approach modes all occur, without it take-off only. */
        size_t by_mode[4] = {0, 0, 0, 0};
        for (size_t i = 0; i < n; i++) {
            int is_lto = status[i] == PSM_FLIGHT_POINT_STATUS_LTO;
            CHECK(is_lto ? lto_mode[i] >= PSM_LTO_MODE_KIND_TAKE_OFF &&
                               lto_mode[i] <= PSM_LTO_MODE_KIND_APPROACH
                         : lto_mode[i] == PSM_LTO_MODE_KIND_NONE,
                  "row %zu: status %u, mode %u", i, (unsigned)status[i], (unsigned)lto_mode[i]);
            by_mode[lto_mode[i] & 3]++;
        }
        CHECK(by_mode[1] + by_mode[2] + by_mode[3] == s.points_lto, "%llu LTO rows",
              (unsigned long long)s.points_lto);
        CHECK(by_mode[PSM_LTO_MODE_KIND_TAKE_OFF] > 0, "no take-off rows");
        CHECK(lto ? by_mode[PSM_LTO_MODE_KIND_CLIMB_OUT] > 0 && by_mode[PSM_LTO_MODE_KIND_APPROACH] > 0
                  : by_mode[PSM_LTO_MODE_KIND_CLIMB_OUT] + by_mode[PSM_LTO_MODE_KIND_APPROACH] == 0,
              "climb-out %zu, approach %zu", by_mode[2], by_mode[3]);
        if (lto) {
            CHECK(s.points_lto > 0, "%llu", (unsigned long long)s.points_lto);
        } else {
            /* Without lto only the take-off roll (about 40 s of 1 Hz rows) uses Section 8's
               take-off fuel flow, and nothing is added for a missing LTO part. */
            CHECK(s.points_lto > 0 && s.points_lto < 120 && s.lto_added_fuel_kg == 0.0, "%llu",
                  (unsigned long long)s.points_lto);
        }
    }

    /* A row with a missing Mach number is bridged, not fatal. */
    t.col[COL_MACH][n / 2] = nan("");
    PsmFlightOptions options = psm_flight_options_default();
    PsmFlightSummary s;
    CHECK_OK(psm_flight_run(a320, &options, initial_mass_kg, n, &in, &out, &s));
    CHECK(status[n / 2] == PSM_FLIGHT_POINT_STATUS_BRIDGED, "%u", (unsigned)status[n / 2]);
    /* Its detail: the value was missing (NaN), outside the accepted range. */
    CHECK((context[n / 2] == PSM_BAD_DATA_CONTEXT_ALLOWED ||
           context[n / 2] == PSM_BAD_DATA_CONTEXT_RANGE) &&
              isnan(refused[n / 2]),
          "%u %g", (unsigned)context[n / 2], refused[n / 2]);
    CHECK(context[n / 2 - 1] == PSM_BAD_DATA_CONTEXT_NONE && isnan(refused[n / 2 - 1]), "%u",
          (unsigned)context[n / 2 - 1]);
    CHECK(s.bridged_by_reason[PSM_BAD_DATA_INVALID_SPEED] >= 1, "%llu",
          (unsigned long long)s.bridged_by_reason[PSM_BAD_DATA_INVALID_SPEED]);

    /* The sample flown twice, an hour apart on the ground, with the on-ground flag of
       the second copy's first taxi rows set: psm_flight_run_flights reports two
       flights, each from the initial mass, each with the single flight's trip fuel. */
    {
        size_t n2 = 2 * n;
        double *cols[NCOLS];
        double *fl2 = malloc(n2 * sizeof *fl2);
        uint32_t *flight = malloc(n2 * sizeof *flight);
        uint8_t *on_ground = malloc(n2);
        int ok = fl2 && flight && on_ground;
        for (int c = 0; c < NCOLS; c++) {
            cols[c] = malloc(n2 * sizeof *cols[c]);
            ok = ok && cols[c];
        }
        if (!ok) {
            return 1;
        }
        double shift = t.col[COL_TIME][n - 1] - t.col[COL_TIME][0] + 3600.0;
        for (size_t i = 0; i < n2; i++) {
            size_t k = i % n;
            for (int c = 0; c < NCOLS; c++) {
                cols[c][i] = t.col[c][k] + (c == COL_TIME && i >= n ? shift : 0.0);
            }
            fl2[i] = fl[k];
            on_ground[i] = (i >= n && k < 60) ? 1 : 2; /* 2: unknown */
        }
        PsmFlightInput in2 = in;
        in2.time_s = cols[COL_TIME];
        in2.flight_level = fl2;
        in2.mach = cols[COL_MACH];
        in2.air_temperature_k = cols[COL_TEMP];
        in2.wind_speed_m_s = cols[COL_WIND];
        in2.wind_from_deg = cols[COL_WIND_DIR];
        in2.latitude_deg = cols[COL_LAT];
        in2.heading_deg = cols[COL_HEADING];
        in2.track_deg = cols[COL_TRACK];
        in2.on_ground = on_ground;
        PsmFlightOutput none = {0};
        PsmFlightSummary one, total;
        PsmRecordFlight flights[4];
        size_t count = 0;
        CHECK_OK(psm_flight_run(a320, &options, initial_mass_kg, n, &in, &none, &one));
        CHECK_OK(psm_flight_run_flights(a320, &options, initial_mass_kg, n2, &in2, &none,
                                        flight, &total, flights, 4, &count));
        printf("the sample twice, an hour apart: %zu flights, trip fuel %.1f + %.1f kg\n", count,
               count > 0 ? flights[0].trip_fuel_kg : 0.0,
               count > 1 ? flights[1].trip_fuel_kg : 0.0);
        CHECK(count == 2, "%zu flights", count);
        for (size_t f = 0; f < count && f < 4; f++) {
            CHECK(flights[f].flight == f + 1, "%u", (unsigned)flights[f].flight);
            CHECK(flights[f].initial_mass_kg == initial_mass_kg, "%g", flights[f].initial_mass_kg);
            CHECK(fabs(flights[f].trip_fuel_kg - one.trip_fuel_kg) < 1e-6 * one.trip_fuel_kg,
                  "flight %zu: %g vs %g", f + 1, flights[f].trip_fuel_kg, one.trip_fuel_kg);
        }
        CHECK(count < 2 || flights[1].start_reason == PSM_FLIGHT_START_GROUND_STOP, "%u",
              (unsigned)flights[1].start_reason);
        CHECK(fabs(total.trip_fuel_kg - 2.0 * one.trip_fuel_kg) < 1e-5 * one.trip_fuel_kg, "%g",
              total.trip_fuel_kg);
        CHECK(flight[0] == 1 && flight[n2 - 1] == 2, "%u %u", (unsigned)flight[0],
              (unsigned)flight[n2 - 1]);
        for (int c = 0; c < NCOLS; c++) {
            free(cols[c]);
        }
        free(fl2);
        free(flight);
        free(on_ground);
    }

    for (int c = 0; c < NCOLS; c++) {
        free(t.col[c]);
    }
    free(fl);
    free(mass);
    free(fuel_flow);
    free(ld);
    free(status);
    free(phase);
    free(unchecked);
    free(lto_mode);
    free(context);
    free(refused);
    psm_aircraft_free(a320);
    return check_finish("flight");
}
