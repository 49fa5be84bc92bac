/*
 * A fleet inventory in one call: tests/data/fleet_sample.csv (four aircraft, rows
 * interleaved in time, with icao24 and typecode columns) read here in C into columns
 * with a flight-id column and a designator index per row, and run by psm_fleet_run:
 * types resolved (A320 modelled, A19N a synonym computed as the A20N, AT76 not
 * modelled, ZZZZ unknown), masses set, fuel and emissions. Checked: the A320 flight
 * equals psm_flight_run on its rows alone, CO2 = fuel x index, 1 and 2 threads give
 * the same bytes, and bad arguments give error codes.
 *
 * Usage: fleet FLEET_SAMPLE_CSV
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "example_check.h"

enum { COL_ICAO24, COL_TYPE, COL_TIME, COL_LAT, COL_LON, COL_ALT_FT, COL_MACH, NCOLS };
static const char *const COLUMN_NAMES[NCOLS] = {
    "icao24", "typecode", "timestamp", "latitude_deg", "longitude_deg",
    "pressure_altitude_ft", "mach"};

#define MAX_ROWS 4096
#define MAX_IDS 16

typedef struct {
    size_t n;
    uint64_t flight_id[MAX_ROWS];
    uint32_t type_index[MAX_ROWS];
    double time_s[MAX_ROWS], flight_level[MAX_ROWS], mach[MAX_ROWS];
    double latitude_deg[MAX_ROWS], longitude_deg[MAX_ROWS];
    /* Distinct icao24 values (the flight ids are their indices) and designators. */
    char ids[MAX_IDS][16];
    size_t id_count;
    char designators[MAX_IDS][16];
    const char *designator_ptrs[MAX_IDS];
    size_t designator_count;
} Fleet;

/* Days since 1970-01-01 of a civil date (proleptic Gregorian). */
static long days_from_civil(long y, long m, long d) {
    y -= m <= 2;
    long era = (y >= 0 ? y : y - 399) / 400;
    long yoe = y - era * 400;
    long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
    long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return era * 146097 + doe - 719468;
}

static double parse_time(const char *s) {
    int y, mo, d, h, mi;
    double sec;
    if (sscanf(s, "%d-%d-%dT%d:%d:%lfZ", &y, &mo, &d, &h, &mi, &sec) != 6) {
        return nan("");
    }
    return (double)days_from_civil(y, mo, d) * 86400.0 + h * 3600.0 + mi * 60.0 + sec;
}

/* The index of `s` in `table` (added if new). */
static size_t intern(char table[][16], size_t width, size_t *count, const char *s) {
    for (size_t i = 0; i < *count; i++) {
        if (strncmp(table[i], s, width - 1) == 0) {
            return i;
        }
    }
    strncpy(table[*count], s, width - 1);
    table[*count][width - 1] = '\0';
    return (*count)++;
}

static int read_fleet(const char *path, Fleet *f) {
    FILE *file = fopen(path, "r");
    if (file == NULL) {
        perror(path);
        return 1;
    }
    char line[1024];
    int index[NCOLS];
    if (fgets(line, sizeof line, file) == NULL) {
        fclose(file);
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
            fclose(file);
            return 1;
        }
    }
    f->n = 0;
    while (fgets(line, sizeof line, file) != NULL && f->n < MAX_ROWS) {
        line[strcspn(line, "\r\n")] = '\0';
        const char *cell[32] = {0};
        int k = 0;
        for (char *p = line; k < 32;) {
            cell[k++] = p;
            char *comma = strchr(p, ',');
            if (comma == NULL) {
                break;
            }
            *comma = '\0';
            p = comma + 1;
        }
        size_t i = f->n++;
        f->flight_id[i] = intern(f->ids, 16, &f->id_count, cell[index[COL_ICAO24]]);
        f->type_index[i] = (uint32_t)intern(f->designators, 16,
                                            &f->designator_count, cell[index[COL_TYPE]]);
        f->time_s[i] = parse_time(cell[index[COL_TIME]]);
        f->flight_level[i] = atof(cell[index[COL_ALT_FT]]) / 100.0;
        f->mach[i] = atof(cell[index[COL_MACH]]);
        f->latitude_deg[i] = atof(cell[index[COL_LAT]]);
        f->longitude_deg[i] = atof(cell[index[COL_LON]]);
    }
    fclose(file);
    for (size_t k = 0; k < f->designator_count; k++) {
        f->designator_ptrs[k] = f->designators[k];
    }
    return 0;
}

static PsmFleetInput fleet_input(const Fleet *f) {
    PsmFleetInput in;
    memset(&in, 0, sizeof in);
    in.trajectory.time_s = f->time_s;
    in.trajectory.flight_level = f->flight_level;
    in.trajectory.mach = f->mach;
    in.trajectory.latitude_deg = f->latitude_deg;
    in.flight_id = f->flight_id;
    in.type_index = f->type_index;
    in.designators = f->designator_ptrs;
    in.designator_count = f->designator_count;
    in.longitude_deg = f->longitude_deg;
    return in;
}

static Fleet fleet;
static Fleet one;

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s FLEET_SAMPLE_CSV\n", argv[0]);
        return 2;
    }
    if (read_fleet(argv[1], &fleet) != 0) {
        return 1;
    }
    CHECK(fleet.n == 892 && fleet.id_count == 4 && fleet.designator_count == 4,
          "%zu rows, %zu ids, %zu types", fleet.n, fleet.id_count, fleet.designator_count);
    PsmFleetInput in = fleet_input(&fleet);
    PsmFleetOptions opts = psm_fleet_options_default();
    opts.mass_rule = PSM_FLEET_MASS_RULE_FRACTION_OF_MTOM;
    opts.initial_mass_fraction = 0.8;
    opts.threads = 1;

    /* How many flights, then the flights. */
    size_t count = 0;
    CHECK_OK(psm_fleet_run(&opts, fleet.n, &in, NULL, 0, &count));
    CHECK(count == 4, "%zu flights", count);
    PsmFleetFlight flights[8], flights2[8];
    memset(flights, 0, sizeof flights);
    memset(flights2, 0, sizeof flights2);
    CHECK_OK(psm_fleet_run(&opts, fleet.n, &in, flights, 8, &count));
    static const struct {
        const char *icao24, *aircraft;
        uint32_t status, resolution;
    } expected[4] = {
        {"3c6444", "A320", PSM_FLEET_STATUS_COMPUTED, PSM_TYPE_RESOLUTION_MODELLED},
        {"4ca7b3", "A20N", PSM_FLEET_STATUS_COMPUTED, PSM_TYPE_RESOLUTION_SYNONYM},
        {"39856a", "", PSM_FLEET_STATUS_NOT_MODELLED, PSM_TYPE_RESOLUTION_NOT_MODELLED},
        {"400a1f", "", PSM_FLEET_STATUS_UNKNOWN_TYPE, PSM_TYPE_RESOLUTION_UNKNOWN_TYPE},
    };
    for (size_t k = 0; k < 4 && k < count; k++) {
        const PsmFleetFlight *fl = &flights[k];
        /* In the order of the first rows: the flight ids 0, 1, 2, 3. */
        CHECK(fl->flight_id == k, "flight %zu has id %llu", k,
              (unsigned long long)fl->flight_id);
        CHECK(strcmp(fleet.ids[k], expected[k].icao24) == 0, "%s", fleet.ids[k]);
        CHECK(strcmp(fl->aircraft, expected[k].aircraft) == 0, "%s", fl->aircraft);
        CHECK(fl->status == expected[k].status, "%u: %s", fl->status, fl->reason);
        CHECK(fl->type_resolution == expected[k].resolution, "%u", fl->type_resolution);
        CHECK(fl->points == 223, "%llu points", (unsigned long long)fl->points);
        if (fl->status == PSM_FLEET_STATUS_COMPUTED) {
            /* Emissions are fuel x the default indices, to the bit. */
            CHECK(fl->co2_kg == 3.16 * fl->trip_fuel_kg, "%.17g", fl->co2_kg);
            CHECK(fl->h2o_kg == 1.23 * fl->trip_fuel_kg, "%.17g", fl->h2o_kg);
            /* The sample's 1 h 51 min record (taxi included) of an A320-family
               aircraft at 0.8 MTOM, in ISA without wind: 3-6 t (cruise at about
               2.4 t/h). */
            CHECK(fl->trip_fuel_kg > 3000.0 && fl->trip_fuel_kg < 6000.0, "%g",
                  fl->trip_fuel_kg);
            CHECK(fl->mass_source == PSM_MASS_SOURCE_FRACTION, "%u", fl->mass_source);
            /* The track (Frankfurt to about 750 km away and back into the sample's
               area) is a few hundred km at least. */
            CHECK(fl->distance_km > 300.0, "%g km", fl->distance_km);
        } else {
            CHECK(isnan(fl->trip_fuel_kg) && fl->reason[0] != '\0', "%g", fl->trip_fuel_kg);
        }
    }
    CHECK(strstr(flights[2].reason, "turboprop") != NULL, "%s", flights[2].reason);

    /* Two threads: the same bytes. */
    opts.threads = 2;
    CHECK_OK(psm_fleet_run(&opts, fleet.n, &in, flights2, 8, &count));
    CHECK(memcmp(flights, flights2, sizeof flights) == 0, "threads 1 and 2 differ");

    /* The A320 alone through psm_flight_run at the same mass: the same trip fuel. */
    one.n = 0;
    for (size_t i = 0; i < fleet.n; i++) {
        if (fleet.flight_id[i] == 0) {
            size_t j = one.n++;
            one.time_s[j] = fleet.time_s[i];
            one.flight_level[j] = fleet.flight_level[i];
            one.mach[j] = fleet.mach[i];
            one.latitude_deg[j] = fleet.latitude_deg[i];
        }
    }
    PsmAircraft *a320 = NULL;
    CHECK_OK(psm_aircraft_new("A320", &a320));
    PsmAircraftInfo info;
    CHECK_OK(psm_aircraft_info(a320, &info));
    PsmFlightInput fin;
    memset(&fin, 0, sizeof fin);
    fin.time_s = one.time_s;
    fin.flight_level = one.flight_level;
    fin.mach = one.mach;
    fin.latitude_deg = one.latitude_deg;
    PsmFlightOutput fout;
    memset(&fout, 0, sizeof fout);
    PsmFlightSummary summary;
    PsmFlightOptions fopts = psm_flight_options_default();
    CHECK_OK(psm_flight_run(a320, &fopts, 0.8 * info.mtom_kg, one.n, &fin, &fout, &summary));
    CHECK(summary.trip_fuel_kg == flights[0].trip_fuel_kg, "%.17g vs %.17g",
          summary.trip_fuel_kg, flights[0].trip_fuel_kg);
    CHECK(summary.points_computed == flights[0].points_computed, "%llu",
          (unsigned long long)summary.points_computed);
    psm_aircraft_free(a320);

    /* The mass estimate (the default rule): within the A320's limits. */
    PsmFleetOptions est = psm_fleet_options_default();
    CHECK_OK(psm_fleet_run(&est, fleet.n, &in, flights2, 8, &count));
    CHECK(flights2[0].mass_source == PSM_MASS_SOURCE_ESTIMATE, "%u", flights2[0].mass_source);
    CHECK(flights2[0].initial_mass_kg > 55000.0 && flights2[0].initial_mass_kg < 70000.0,
          "%g", flights2[0].initial_mass_kg);

    /* Bad arguments: error codes, nothing written. */
    size_t untouched = 12345;
    CHECK(psm_fleet_run(NULL, fleet.n, &in, flights, 8, &count) == PSM_ERR_NULL_POINTER, "%s", psm_last_error_message());
    CHECK(psm_fleet_run(&opts, fleet.n, NULL, flights, 8, &count) == PSM_ERR_NULL_POINTER, "%s", psm_last_error_message());
    CHECK(psm_fleet_run(&opts, fleet.n, &in, flights, 8, NULL) == PSM_ERR_NULL_POINTER, "%s", psm_last_error_message());
    CHECK(psm_fleet_run(&opts, fleet.n, &in, NULL, 8, &untouched) == PSM_ERR_NULL_POINTER,
          "%s", psm_last_error_message());
    PsmFleetInput bad = in;
    bad.flight_id = NULL;
    CHECK(psm_fleet_run(&opts, fleet.n, &bad, flights, 8, &untouched) == PSM_ERR_NULL_POINTER,
          "%s", psm_last_error_message());
    CHECK(strstr(psm_last_error_message(), "input->flight_id") != NULL, "%s",
          psm_last_error_message());
    bad = in;
    bad.designator_count = 2; /* rows with type index 2 and 3 point past it */
    CHECK(psm_fleet_run(&opts, fleet.n, &bad, flights, 8, &untouched) ==
              PSM_ERR_INVALID_ARGUMENT, "%s", psm_last_error_message());
    CHECK(strstr(psm_last_error_message(), "type_index") != NULL, "%s",
          psm_last_error_message());
    PsmFleetOptions wrong = opts;
    wrong.mass_rule = 7;
    CHECK(psm_fleet_run(&wrong, fleet.n, &in, flights, 8, &untouched) ==
              PSM_ERR_INVALID_ARGUMENT, "%s", psm_last_error_message());
    wrong = est;
    wrong.load_factor = 1.5;
    CHECK(psm_fleet_run(&wrong, fleet.n, &in, flights, 8, &untouched) ==
              PSM_ERR_OUT_OF_RANGE, "%s", psm_last_error_message());
    CHECK(strstr(psm_last_error_message(), "options.load_factor = 1.5") != NULL, "%s",
          psm_last_error_message());
    CHECK(untouched == 12345, "%zu", untouched);
    /* A mass out of the type's range fails that flight alone (a status, PSM_OK). */
    wrong = opts;
    wrong.mass_rule = PSM_FLEET_MASS_RULE_PER_FLIGHT;
    double masses[MAX_ROWS];
    for (size_t i = 0; i < fleet.n; i++) {
        masses[i] = fleet.flight_id[i] == 0 ? 1.0 : nan("");
    }
    bad = in;
    bad.mass_kg = masses;
    CHECK_OK(psm_fleet_run(&wrong, fleet.n, &bad, flights2, 8, &count));
    CHECK(flights2[0].status == PSM_FLEET_STATUS_FAILED, "%u", flights2[0].status);
    CHECK(strstr(flights2[0].reason, "initial_mass_kg") != NULL, "%s", flights2[0].reason);
    CHECK(flights2[1].status == PSM_FLEET_STATUS_COMPUTED &&
              flights2[1].mass_source == PSM_MASS_SOURCE_FRACTION, "%u", flights2[1].status);
    return check_finish("fleet");
}
