/*
 * Small checking helpers shared by the C examples: each example counts failed checks
 * and exits with status 1 if any failed, so CTest's pass/fail follows the numbers.
 */
#ifndef PSM_EXAMPLE_CHECK_H
#define PSM_EXAMPLE_CHECK_H

#include <math.h>
#include <stdio.h>

#include "psmodel.h"

static int check_failures = 0;

/* A condition that must hold; the message is printf-style. */
#define CHECK(cond, ...)                                                             \
    do {                                                                             \
        if (!(cond)) {                                                               \
            fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond); \
            fprintf(stderr, __VA_ARGS__);                                            \
            fputc('\n', stderr);                                                     \
            check_failures++;                                                        \
        }                                                                            \
    } while (0)

/* A psm_ call that must succeed. */
#define CHECK_OK(call)                                                                \
    do {                                                                              \
        PsmStatus check_status_ = (call);                                             \
        if (check_status_ != PSM_OK) {                                                \
            fprintf(stderr, "%s:%d: %s failed: %s: %s\n", __FILE__, __LINE__, #call,  \
                    psm_status_string(check_status_), psm_last_error_message());      \
            check_failures++;                                                         \
        }                                                                             \
    } while (0)

/* |a/b - 1| <= tol. */
static inline int close_rel(double a, double b, double tol) {
    return fabs(a / b - 1.0) <= tol;
}

/* The exit status of an example: 0 if every check passed. */
static inline int check_finish(const char *name) {
    if (check_failures == 0) {
        printf("%s: all checks passed\n", name);
        return 0;
    }
    fprintf(stderr, "%s: %d check(s) failed\n", name, check_failures);
    return 1;
}

#endif /* PSM_EXAMPLE_CHECK_H */
