/*
 * How psm_batch_evaluate_parallel scales with the cores: the serial call and the parallel
 * one on the same points (fuel flow and status), interleaved round by round, into output
 * columns that were written before (reused) and into freshly malloc'd ones (whose pages
 * the kernel maps and zeroes on first touch, inside the timed call). For each: wall time,
 * process CPU time (all threads), minor page faults and involuntary context switches
 * (a sign of other processes on the cores), best wall time of the rounds. Then the fixed
 * cost of starting the threads: the parallel call on two threads' minimum of rows
 * against the serial call on the same rows. And, as a check of the host rather than of the
 * library, the documented threading pattern by hand: two threads each calling
 * psm_batch_evaluate on its half, each timing its own CPU, which shows whether the same
 * work costs a thread more CPU time when the other vCPU is busy too.
 *
 * Usage: parallel_benchmark [POINTS] [ROUNDS] [THREADS]   (defaults 10000000, 7, 0 = every
 * core). Checks only that every call gives the serial call's bits, so it also runs as a
 * smoke test with a small POINTS. Not a timed test; the figures are in benches/README.md.
 */
#define _DEFAULT_SOURCE
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "example_check.h"

static double wall_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* What one call cost: wall and process CPU seconds, minor faults, involuntary switches. */
typedef struct {
    double wall, cpu;
    long faults, switches;
} Cost;

static Cost usage_now(void) {
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    Cost c;
    c.wall = wall_s();
    c.cpu = (double)(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
            1e-6 * (double)(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
    c.faults = u.ru_minflt;
    c.switches = u.ru_nivcsw;
    return c;
}

static Cost cost_since(Cost a) {
    Cost b = usage_now();
    Cost d = {b.wall - a.wall, b.cpu - a.cpu, b.faults - a.faults, b.switches - a.switches};
    return d;
}

/* The best (least wall time) of the rounds of one way of calling. */
typedef struct {
    const char *name;
    Cost best;
} Way;

static void keep(Way *w, Cost c) {
    if (c.wall < w->best.wall) {
        w->best = c;
    }
}

typedef struct {
    PsmAircraft *aircraft;
    PsmOptions options;
    PsmBatchInput input;
    size_t n;
    size_t threads;
    const double *reference; /* the serial call's fuel flows, to compare with */
} Job;

/* How a call is made: psm_batch_evaluate, psm_batch_evaluate_parallel(job->threads),
   or two threads of our own calling psm_batch_evaluate, each on its half (HALVES) or
   each taking the next part of 4096 rows when it has finished one (PARTS). */
typedef enum { SERIAL, PARALLEL, HALVES, PARTS } Mode;

/* The next row of a PARTS call not yet taken by a thread. */
static size_t next_row;
static pthread_mutex_t next_row_lock = PTHREAD_MUTEX_INITIALIZER;

/* One thread of a HALVES call (its rows start..start+len) or of a PARTS call. */
typedef struct {
    const Job *job;
    int take_parts;
    size_t start, len;
    double *fuel;
    uint32_t *status;
    PsmStatus result;
    double cpu; /* this thread's CPU seconds */
} Half;

/* psm_batch_evaluate on rows start..start+len of the job. */
static PsmStatus evaluate_rows(const Half *h, size_t start, size_t len) {
    PsmBatchInput in = h->job->input;
    in.mass_kg += start;
    in.mach += start;
    in.flight_level += start;
    PsmBatchOutput out = {0};
    out.fuel_flow_kg_s = h->fuel + start;
    out.status = h->status + start;
    return psm_batch_evaluate(h->job->aircraft, &h->job->options, len, &in, &out);
}

static void *evaluate_half(void *arg) {
    Half *h = arg;
    struct timespec t0, t1;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
    if (!h->take_parts) {
        h->result = evaluate_rows(h, h->start, h->len);
    } else {
        for (;;) {
            pthread_mutex_lock(&next_row_lock);
            size_t start = next_row;
            next_row += 4096;
            pthread_mutex_unlock(&next_row_lock);
            if (start >= h->job->n) {
                break;
            }
            size_t len = h->job->n - start < 4096 ? h->job->n - start : 4096;
            PsmStatus s = evaluate_rows(h, start, len);
            h->result = h->result != PSM_OK ? h->result : s;
        }
    }
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
    h->cpu = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    return NULL;
}

/* The halves' CPU seconds of the last HALVES call. */
static double half_cpu[2];

/* One call into `fuel`/`status`; checks the bits against the reference. */
static Cost run(const Job *job, Mode mode, double *fuel, uint32_t *status) {
    PsmBatchOutput out = {0};
    out.fuel_flow_kg_s = fuel;
    out.status = status;
    int parts = mode == PARTS;
    Half halves[2] = {{job, parts, 0, job->n / 2, fuel, status, PSM_OK, 0.0},
                      {job, parts, job->n / 2, job->n - job->n / 2, fuel, status, PSM_OK, 0.0}};
    next_row = 0;
    pthread_t other;
    Cost start = usage_now();
    PsmStatus s = PSM_OK;
    if (mode == SERIAL) {
        s = psm_batch_evaluate(job->aircraft, &job->options, job->n, &job->input, &out);
    } else if (mode == PARALLEL) {
        s = psm_batch_evaluate_parallel(job->aircraft, &job->options, job->n, &job->input, &out,
                                        job->threads);
    } else if (pthread_create(&other, NULL, evaluate_half, &halves[1]) == 0) {
        evaluate_half(&halves[0]);
        pthread_join(other, NULL);
        s = halves[0].result != PSM_OK ? halves[0].result : halves[1].result;
    } else {
        CHECK(0, "pthread_create failed");
    }
    Cost c = cost_since(start);
    half_cpu[0] = halves[0].cpu;
    half_cpu[1] = halves[1].cpu;
    CHECK_OK(s);
    if (job->reference != NULL && memcmp(fuel, job->reference, job->n * sizeof *fuel) != 0) {
        CHECK(0, "the call (mode %d) differs from the serial call", (int)mode);
    }
    return c;
}

/* The same call into columns malloc'd just before it and freed after it. */
static Cost run_fresh(const Job *job, Mode mode) {
    double *fuel = malloc(job->n * sizeof *fuel);
    uint32_t *status = malloc(job->n * sizeof *status);
    Cost c = {0};
    if (fuel != NULL && status != NULL) {
        c = run(job, mode, fuel, status);
    } else {
        CHECK(0, "out of memory");
    }
    free(fuel);
    free(status);
    return c;
}

static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of `n` values (sorted in place). */
static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof *v, by_value);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static void print_way(const Way *w, size_t n) {
    printf("  %-34s %8.1f ms wall %8.1f ms CPU %6.2f M points/s %7ld faults %5ld switches\n",
           w->name, w->best.wall * 1e3, w->best.cpu * 1e3, (double)n / w->best.wall / 1e6,
           w->best.faults, w->best.switches);
}

int main(int argc, char **argv) {
    size_t n = argc > 1 ? (size_t)strtoull(argv[1], NULL, 10) : 10000000;
    int rounds = argc > 2 ? atoi(argv[2]) : 7;
    size_t threads = argc > 3 ? (size_t)strtoull(argv[3], NULL, 10) : 0;
    if (n == 0 || rounds < 1) {
        fprintf(stderr, "usage: parallel_benchmark [POINTS>0] [ROUNDS>0] [THREADS]\n");
        return 2;
    }
    Job job = {0};
    CHECK_OK(psm_aircraft_new("A320", &job.aircraft));
    if (job.aircraft == NULL) {
        return check_finish("parallel_benchmark");
    }
    job.options = psm_options_default();
    job.n = n;
    double *mass = malloc(n * sizeof *mass);
    double *mach = malloc(n * sizeof *mach);
    double *fl = malloc(n * sizeof *fl);
    double *reference = malloc(n * sizeof *reference);
    double *fuel = malloc(n * sizeof *fuel);
    uint32_t *status = malloc(n * sizeof *status);
    if (!mass || !mach || !fl || !reference || !fuel || !status) {
        fprintf(stderr, "out of memory\n");
        return 1;
    }
    /* Cruise-like points: 55-70 t, M0.70-0.78, FL300-380 (as benchmark.c). */
    for (size_t i = 0; i < n; i++) {
        double f = (double)(i % 1000) / 1000.0;
        mass[i] = 55000.0 + 15000.0 * f;
        mach[i] = 0.70 + 0.08 * f;
        fl[i] = 300.0 + 80.0 * f;
    }
    job.input.mass_kg = mass;
    job.input.mach = mach;
    job.input.flight_level = fl;
    job.threads = threads;
    run(&job, SERIAL, reference, status); /* the reference, and every page touched once */
    job.reference = reference;
    run(&job, PARALLEL, fuel, status);

    Way serial = {"serial, reused columns", {1e30, 0, 0, 0}};
    Way parallel = {"parallel, reused columns", {1e30, 0, 0, 0}};
    Way serial_fresh = {"serial, fresh columns", {1e30, 0, 0, 0}};
    Way parallel_fresh = {"parallel, fresh columns", {1e30, 0, 0, 0}};
    Way halves = {"own two threads, halves, reused", {1e30, 0, 0, 0}};
    double halves_cpu[2] = {0, 0};
    /* Each round's serial / parallel wall time: the host's speed drifts between rounds,
       so the ratio within a round is steadier than the ratio of the bests. */
    double *speedup = malloc(4 * (size_t)rounds * sizeof *speedup);
    if (speedup == NULL) {
        fprintf(stderr, "out of memory\n");
        return 1;
    }
    double *speedup_fresh = speedup + rounds, *speedup_halves = speedup + 2 * rounds;
    double *speedup_parts = speedup + 3 * rounds;
    Way parts = {"own two threads, parts, reused", {1e30, 0, 0, 0}};
    for (int r = 0; r < rounds; r++) {
        /* The library's parallel call and our own parts swap places every round. */
        Cost s = run(&job, SERIAL, fuel, status);
        Cost q = r % 2 ? run(&job, PARTS, fuel, status) : (Cost){0, 0, 0, 0};
        Cost p = run(&job, PARALLEL, fuel, status);
        if (r % 2 == 0) {
            q = run(&job, PARTS, fuel, status);
        }
        Cost h = run(&job, HALVES, fuel, status);
        double h_cpu[2] = {half_cpu[0], half_cpu[1]};
        Cost sf = run_fresh(&job, SERIAL);
        Cost pf = run_fresh(&job, PARALLEL);
        keep(&serial, s);
        keep(&parallel, p);
        keep(&serial_fresh, sf);
        keep(&parallel_fresh, pf);
        keep(&parts, q);
        if (h.wall < halves.best.wall) {
            halves_cpu[0] = h_cpu[0];
            halves_cpu[1] = h_cpu[1];
        }
        keep(&halves, h);
        speedup[r] = s.wall / p.wall;
        speedup_fresh[r] = sf.wall / pf.wall;
        speedup_halves[r] = s.wall / h.wall;
        speedup_parts[r] = s.wall / q.wall;
    }

    /* The fixed cost: two threads' minimum of rows (PSM_BATCH_MIN_ROWS_PER_THREAD each). */
    Job small = job;
    small.n = n < 2 * 4096 ? n : 2 * 4096;
    small.reference = NULL;
    double small_serial = 1e30, small_parallel = 1e30;
    for (int r = 0; r < 20 * rounds; r++) {
        Cost s = run(&small, SERIAL, fuel, status);
        small.threads = 2;
        Cost p = run(&small, PARALLEL, fuel, status);
        small_serial = s.wall < small_serial ? s.wall : small_serial;
        small_parallel = p.wall < small_parallel ? p.wall : small_parallel;
    }

    double load[3] = {0, 0, 0};
    FILE *f = fopen("/proc/loadavg", "r");
    if (f != NULL) {
        if (fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) {
            load[0] = -1;
        }
        fclose(f);
    }
    printf("%zu points, %d rounds interleaved, best wall time of each; threads %zu "
           "(0: every core); load average %.2f\n",
           n, rounds, threads, load[0]);
    print_way(&serial, n);
    print_way(&parallel, n);
    print_way(&serial_fresh, n);
    print_way(&parallel_fresh, n);
    print_way(&halves, n);
    print_way(&parts, n);
    printf("  the halves' own CPU: %.1f + %.1f ms (the serial call's half: %.1f ms)\n",
           halves_cpu[0] * 1e3, halves_cpu[1] * 1e3, serial.best.cpu / 2 * 1e3);
    printf("  parallel / serial by wall time: best %.2f x reused, %.2f x fresh; median of the "
           "rounds %.2f x reused, %.2f x fresh (own halves %.2f x, own parts %.2f x)\n",
           serial.best.wall / parallel.best.wall, serial_fresh.best.wall / parallel_fresh.best.wall,
           median(speedup, rounds), median(speedup_fresh, rounds), median(speedup_halves, rounds), median(speedup_parts, rounds));
    printf("  CPU of the parallel call / the serial call's: %.2f reused, %.2f fresh\n",
           parallel.best.cpu / serial.best.cpu, parallel_fresh.best.cpu / serial_fresh.best.cpu);
    printf("  %zu rows: serial %.1f us, on 2 threads %.1f us (starting the thread: %.1f us)\n",
           small.n, small_serial * 1e6, small_parallel * 1e6,
           (small_parallel - small_serial / 2) * 1e6);
    free(speedup);
    free(mass);
    free(mach);
    free(fl);
    free(reference);
    free(fuel);
    free(status);
    psm_aircraft_free(job.aircraft);
    return check_finish("parallel_benchmark");
}
