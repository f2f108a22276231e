/* Replays the Rust core's reference run (ffi/examples/core_reference.rs, file in argv[1])
 * through the C API — double precision through the heap variant, single precision through
 * caller storage — feeding the very same input bits, and checks every status and every output
 * against the core's: |C - Rust| <= 1e-12 for each coefficient and x_sep, flags equal.
 * Prints how many values were bit-identical and the largest difference. */
#include "hialpha.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

#define TOLERANCE 1e-12

static double max_diff = 0.0;
static long values = 0, identical = 0;

/* Parse a hex bit pattern into a double (bits == 64) or float widened to double. */
static int parse_real(const char *tok, int bits, double *out) {
    char *end;
    unsigned long long u;
    errno = 0;
    u = strtoull(tok, &end, 16);
    if (errno != 0 || *end != '\0') return 0;
    if (bits == 64) {
        uint64_t b = (uint64_t)u;
        memcpy(out, &b, sizeof *out);
    } else {
        uint32_t b = (uint32_t)u;
        float f;
        memcpy(&f, &b, sizeof f);
        *out = (double)f;
    }
    return 1;
}

static HialphaStatus expected_status(const char *tok) {
    if (strcmp(tok, "ok") == 0) return HIALPHA_OK;
    if (strcmp(tok, "NonFiniteInput") == 0) return HIALPHA_ERR_NON_FINITE_INPUT;
    if (strcmp(tok, "InvalidStepSize") == 0) return HIALPHA_ERR_INVALID_STEP_SIZE;
    if (strcmp(tok, "InvalidParameter") == 0) return HIALPHA_ERR_INVALID_PARAMETER;
    return -1;
}

static void compare_value(double c, double rust, int bits, long line, const char *what) {
    double d = fabs(c - rust);
    values++;
    if (bits == 64 ? memcmp(&c, &rust, sizeof c) == 0 : (float)c == (float)rust) identical++;
    if (d > max_diff) max_diff = d;
    if (!(d <= TOLERANCE)) {
        fprintf(stderr, "line %ld: %s: C %.17g, Rust %.17g (diff %.3g)\n", line, what, c, rust, d);
    }
    CHECK(d <= TOLERANCE);
}

/* The model under test: one of the two, by precision. */
typedef struct {
    int bits;
    HialphaAeroModel *m64;
    HialphaAeroModelF32 *m32;
} model;

static union {
    unsigned char bytes[HIALPHA_AERO_STORAGE_MAX_SIZE];
    uint64_t align;
} storage32;

static HialphaStatus set_param(model *m, int which, double v) {
    if (m->bits == 64) {
        return which == 0   ? hialpha_aero_set_tau1(m->m64, v)
               : which == 1 ? hialpha_aero_set_tau2(m->m64, v)
                            : hialpha_aero_set_reference_length_m(m->m64, v);
    }
    return which == 0   ? hialpha_aero_f32_set_tau1(m->m32, (float)v)
           : which == 1 ? hialpha_aero_f32_set_tau2(m->m32, (float)v)
                        : hialpha_aero_f32_set_reference_length_m(m->m32, (float)v);
}

static HialphaStatus call(model *m, int reset, const double *x) {
    if (m->bits == 64) {
        return reset ? hialpha_aero_reset(m->m64, x[0], x[1], x[2], x[3])
                     : hialpha_aero_step(m->m64, x[0], x[1], x[2], x[3], x[4]);
    }
    return reset ? hialpha_aero_f32_reset(m->m32, (float)x[0], (float)x[1], (float)x[2],
                                          (float)x[3])
                 : hialpha_aero_f32_step(m->m32, (float)x[0], (float)x[1], (float)x[2],
                                         (float)x[3], (float)x[4]);
}

static HialphaStatus output(const model *m, double *o, uint32_t *flags) {
    HialphaStatus s;
    if (m->bits == 64) {
        HialphaAeroOutput out;
        s = hialpha_aero_get_output(m->m64, &out);
        o[0] = out.cl, o[1] = out.cd, o[2] = out.cm, o[3] = out.x_sep, *flags = out.flags;
    } else {
        HialphaAeroOutputF32 out;
        s = hialpha_aero_f32_get_output(m->m32, &out);
        o[0] = out.cl, o[1] = out.cd, o[2] = out.cm, o[3] = out.x_sep, *flags = out.flags;
    }
    return s;
}

static void end_model(model *m) {
    if (m->m64 != NULL) CHECK_STATUS(hialpha_aero_destroy(m->m64), HIALPHA_OK);
    if (m->m32 != NULL) CHECK_STATUS(hialpha_aero_f32_deinit(m->m32), HIALPHA_OK);
    m->m64 = NULL;
    m->m32 = NULL;
}

int main(int argc, char **argv) {
    static const char *names[] = {"cl", "cd", "cm", "x_sep"};
    char buf[512];
    long line = 0, models = 0, steps = 0;
    model m = {0, NULL, NULL};
    FILE *f;

    if (argc != 2) {
        fprintf(stderr, "usage: %s REFERENCE_FILE (from cargo run --example core_reference)\n",
                argv[0]);
        return 2;
    }
    f = fopen(argv[1], "r");
    if (f == NULL) {
        fprintf(stderr, "%s: cannot open: %s\n", argv[1], strerror(errno));
        return 2;
    }
    while (fgets(buf, sizeof buf, f) != NULL) {
        char *tok[20];
        int n = 0, i, bits, kind;
        line++;
        for (tok[n] = strtok(buf, " \n"); tok[n] != NULL && n < 19; tok[n] = strtok(NULL, " \n")) n++;
        if (n == 0) continue;
        if (strcmp(tok[0], "U") == 0 && n == 3) {
            HialphaAeroModel *m64 = NULL;
            HialphaAeroModelF32 *m32 = NULL;
            kind = atoi(tok[2]);
            if (atoi(tok[1]) == 64) {
                CHECK_STATUS(hialpha_aero_create(kind, &m64), HIALPHA_ERR_MODEL_UNAVAILABLE);
            } else {
                CHECK_STATUS(hialpha_aero_f32_init(kind, storage32.bytes, sizeof storage32.bytes,
                                                   &m32),
                             HIALPHA_ERR_MODEL_UNAVAILABLE);
            }
        } else if (strcmp(tok[0], "P") == 0 && n == 6) {
            end_model(&m);
            bits = atoi(tok[1]);
            kind = atoi(tok[2]);
            m.bits = bits;
            if (bits == 64) {
                CHECK_STATUS(hialpha_aero_create(kind, &m.m64), HIALPHA_OK);
            } else {
                CHECK_STATUS(hialpha_aero_f32_init(kind, storage32.bytes, sizeof storage32.bytes,
                                                   &m.m32),
                             HIALPHA_OK);
            }
            if (m.m64 == NULL && m.m32 == NULL) break;
            models++;
            for (i = 0; i < 3; i++) {
                double v;
                if (strcmp(tok[3 + i], "-") == 0) continue;
                CHECK(parse_real(tok[3 + i], bits, &v));
                CHECK_STATUS(set_param(&m, i, v), HIALPHA_OK);
            }
        } else if ((strcmp(tok[0], "R") == 0 && n == 11) || (strcmp(tok[0], "S") == 0 && n == 12)) {
            int reset = tok[0][0] == 'R', nin = reset ? 4 : 5;
            double x[5], want[4], got[4];
            uint32_t flags = 0;
            HialphaStatus want_status = expected_status(tok[1 + nin]);
            if (m.m64 == NULL && m.m32 == NULL) {
                fprintf(stderr, "line %ld: step before any model line\n", line);
                CHECK(0);
                break;
            }
            for (i = 0; i < nin; i++) CHECK(parse_real(tok[1 + i], m.bits, &x[i]));
            for (i = 0; i < 4; i++) CHECK(parse_real(tok[2 + nin + i], m.bits, &want[i]));
            CHECK(want_status >= 0);
            CHECK_STATUS(call(&m, reset, x), want_status);
            CHECK_STATUS(output(&m, got, &flags), HIALPHA_OK);
            for (i = 0; i < 4; i++) compare_value(got[i], want[i], m.bits, line, names[i]);
            CHECK(flags == (uint32_t)strtoul(tok[6 + nin], NULL, 16));
            steps++;
        } else {
            fprintf(stderr, "line %ld: malformed reference line\n", line);
            CHECK(0);
        }
    }
    end_model(&m);
    fclose(f);
    CHECK(models >= 4 && steps > 1000);
    printf("compare_core: %ld models, %ld resets/steps, %ld values: %ld bit-identical, "
           "max |C - Rust| = %.3g (tolerance %.0e)\n",
           models, steps, values, identical, max_diff, TOLERANCE);
    return check_summary("compare_core");
}
