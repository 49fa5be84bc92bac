/*
 * Points per second through the C API: single-point calls (psm_point_evaluate), the struct-
 * of-arrays batch (psm_batch_evaluate, fuel flow and status only, and all columns) and
 * the array-of-structs batch (psm_point_evaluate_array), on one thread (thread CPU time), and
 * psm_batch_evaluate_parallel on every core against the serial call (wall time).
 *
 * Usage: benchmark [POINTS] [REPEATS]   (defaults 1000000 and 5; the best repeat counts)
 * Prints the rates; checks only that the three paths give identical fuel flows, so it
 * can run as a quick smoke test with a small POINTS. Not a timed test.
 */
#define _POSIX_C_SOURCE 199309L
#include <stdlib.h>
#include <time.h>

#include "example_check.h"

static double wall_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double process_cpu_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double now_s(void) {
    struct timespec t;
    /* CPU time of this thread: steady on a shared machine, where wall time is not. */
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    size_t n = argc > 1 ? (size_t)strtoull(argv[1], NULL, 10) : 1000000;
    int repeats = argc > 2 ? atoi(argv[2]) : 5;
    if (n == 0 || repeats < 1) {
        fprintf(stderr, "usage: benchmark [POINTS>0] [REPEATS>0]\n");
        return 2;
    }
    PsmAircraft *a = NULL;
    CHECK_OK(psm_aircraft_new("A320", &a));
    if (a == NULL) {
        return check_finish("benchmark");
    }
    PsmOptions o = psm_options_default();
    double *mass = malloc(n * sizeof *mass);
    double *mach = malloc(n * sizeof *mach);
    double *fl = malloc(n * sizeof *fl);
    double *fuel = malloc(n * sizeof *fuel);
    double *fuel_single = malloc(n * sizeof *fuel_single);
    uint32_t *status = malloc(n * sizeof *status);
    PsmFlightState *states = malloc(n * sizeof *states);
    PsmPointResult *results = malloc(n * sizeof *results);
    double *all = malloc(30 * n * sizeof *all);
    uint32_t *all_int = malloc(3 * n * sizeof *all_int);
    if (!mass || !mach || !fl || !fuel || !fuel_single || !status || !states || !results ||
        !all || !all_int) {
        fprintf(stderr, "out of memory\n");
        return 1;
    }
    /* Cruise-like points: 55-70 t, M0.70-0.78, FL300-380. */
    for (size_t i = 0; i < n; i++) {
        double f = (double)(i % 1000) / 1000.0;
        mass[i] = 55000.0 + 15000.0 * f;
        mach[i] = 0.70 + 0.08 * f;
        fl[i] = 300.0 + 80.0 * f;
        states[i] = psm_flight_state_steady(mass[i], mach[i], fl[i]);
    }
    PsmBatchInput in = {0};
    in.mass_kg = mass;
    in.mach = mach;
    in.flight_level = fl;
    PsmBatchOutput few = {0};
    few.status = status;
    few.fuel_flow_kg_s = fuel;
    PsmBatchOutput every = {0};
    every.status = status;
    double **cols[] = {&every.mach,
                       &every.static_pressure_pa,
                       &every.air_temperature_k,
                       &every.density_kg_m3,
                       &every.speed_of_sound_m_s,
                       &every.dynamic_viscosity_pa_s,
                       &every.true_airspeed_m_s,
                       &every.gravity_m_s2,
                       &every.climb_angle_rad,
                       &every.reynolds_number,
                       &every.skin_friction_coefficient,
                       &every.zero_lift_drag_coefficient,
                       &every.oswald_factor,
                       &every.lift_dependent_drag_factor,
                       &every.crest_critical_mach,
                       &every.wave_drag_variable,
                       &every.wave_drag_coefficient,
                       &every.lift_coefficient,
                       &every.drag_coefficient,
                       &every.lift_to_drag,
                       &every.thrust_n,
                       &every.thrust_coefficient,
                       &every.best_overall_efficiency,
                       &every.thrust_coefficient_at_best_efficiency,
                       &every.normalised_thrust,
                       &every.map_overall_efficiency,
                       &every.overall_efficiency_new,
                       &every.overall_efficiency_in_service,
                       &every.fuel_flow_kg_s,
                       &every.flight_idle_fuel_flow_kg_s};
    for (size_t k = 0; k < sizeof cols / sizeof cols[0]; k++) {
        *cols[k] = all + k * n;
    }
    every.flight_idle = all_int;
    every.model_flags = all_int + n;
    every.iterations = all_int + 2 * n;

    double best_single = 1e30, best_few = 1e30, best_every = 1e30, best_array = 1e30;
    for (int rep = 0; rep < repeats; rep++) {
        double t0 = now_s();
        for (size_t i = 0; i < n; i++) {
            PsmPointResult r;
            if (psm_point_evaluate(a, &states[i], &o, &r) != PSM_OK) {
                check_failures++;
            }
            fuel_single[i] = r.fuel_flow_kg_s;
        }
        double t1 = now_s();
        CHECK_OK(psm_batch_evaluate(a, &o, n, &in, &few));
        double t2 = now_s();
        CHECK_OK(psm_batch_evaluate(a, &o, n, &in, &every));
        double t3 = now_s();
        CHECK_OK(psm_point_evaluate_array(a, &o, n, states, results, status));
        double t4 = now_s();
        best_single = t1 - t0 < best_single ? t1 - t0 : best_single;
        best_few = t2 - t1 < best_few ? t2 - t1 : best_few;
        best_every = t3 - t2 < best_every ? t3 - t2 : best_every;
        best_array = t4 - t3 < best_array ? t4 - t3 : best_array;
    }
    /* Every core: wall and process CPU time of the parallel call against the serial one
       (the speed-up needs an idle machine to show). */
    double best_wall_serial = 1e30, best_wall_parallel = 1e30, cpu_parallel = 0.0;
    for (int rep = 0; rep < repeats; rep++) {
        double w0 = wall_s();
        CHECK_OK(psm_batch_evaluate(a, &o, n, &in, &few));
        double w1 = wall_s(), c1 = process_cpu_s();
        CHECK_OK(psm_batch_evaluate_parallel(a, &o, n, &in, &few, 0));
        double w2 = wall_s(), c2 = process_cpu_s();
        best_wall_serial = w1 - w0 < best_wall_serial ? w1 - w0 : best_wall_serial;
        if (w2 - w1 < best_wall_parallel) {
            best_wall_parallel = w2 - w1;
            cpu_parallel = c2 - c1;
        }
    }
    for (size_t i = 0; i < n; i++) {
        if (fuel[i] != fuel_single[i] || results[i].fuel_flow_kg_s != fuel_single[i] ||
            every.fuel_flow_kg_s[i] != fuel_single[i]) {
            CHECK(0, "row %zu differs between the paths", i);
            break;
        }
    }
    printf("%zu points, best of %d, one thread:\n", n, repeats);
    printf("  psm_point_evaluate (single-point calls)      %7.2f M points/s  %6.1f ns/point\n",
           n / best_single / 1e6, best_single / n * 1e9);
    printf("  psm_batch_evaluate (fuel flow, status) %7.2f M points/s  %6.1f ns/point\n",
           n / best_few / 1e6, best_few / n * 1e9);
    printf("  psm_batch_evaluate (all 33 columns)    %7.2f M points/s  %6.1f ns/point\n",
           n / best_every / 1e6, best_every / n * 1e9);
    printf("  psm_point_evaluate_array (array of structs)  %7.2f M points/s  %6.1f ns/point\n",
           n / best_array / 1e6, best_array / n * 1e9);
    printf("  psm_batch_evaluate_parallel (all cores) %5.2f x the serial call by wall time "
           "(process CPU %.1f ms for %.1f ms wall)\n",
           best_wall_serial / best_wall_parallel, cpu_parallel * 1e3, best_wall_parallel * 1e3);
    free(mass);
    free(mach);
    free(fl);
    free(fuel);
    free(fuel_single);
    free(status);
    free(states);
    free(results);
    free(all);
    free(all_int);
    psm_aircraft_free(a);
    return check_finish("benchmark");
}
