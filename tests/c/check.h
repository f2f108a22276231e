/* Minimal test harness for the C tests: CHECK counts, reports the failing line, and
 * check_summary() prints the "N passed, N failed" closing line the CI reads. */
#ifndef HIALPHA_TEST_CHECK_H
#define HIALPHA_TEST_CHECK_H

#include <stdio.h>

static int check_passed = 0;
static int check_failed = 0;

#define CHECK(cond)                                                                         \
    do {                                                                                    \
        if (cond) {                                                                         \
            check_passed++;                                                                 \
        } else {                                                                            \
            check_failed++;                                                                 \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);       \
        }                                                                                   \
    } while (0)

/* CHECK that a call returns the expected status, printing both codes and the message. */
#define CHECK_STATUS(call, expected)                                                        \
    do {                                                                                    \
        HialphaStatus check_s_ = (call);                                                    \
        if (check_s_ == (expected)) {                                                       \
            check_passed++;                                                                 \
        } else {                                                                            \
            check_failed++;                                                                 \
            fprintf(stderr, "%s:%d: %s returned %d (%s), expected %s = %d\n", __FILE__,     \
                    __LINE__, #call, (int)check_s_, hialpha_status_message(check_s_),       \
                    #expected, (int)(expected));                                            \
        }                                                                                   \
    } while (0)

static int check_summary(const char *name) {
    printf("%s: %d passed, %d failed\n", name, check_passed, check_failed);
    return check_failed == 0 ? 0 : 1;
}

#endif
