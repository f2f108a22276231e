/* The single-precision trace that must be bit-for-bit identical on the host (x86-64) and on
 * the Cortex-M4F (QEMU mps2-an386): every model kind, built in static storage (no heap), runs a
 * pitch manoeuvre through stall and prints every output as its IEEE-754 bit pattern.
 *
 * Inputs are built from exactly representable float steps (multiples of 1/4 and 1/2), so both
 * sides feed the library the same bits without depending on either C library's sin().
 * Compile with -ffp-contract=off so neither compiler fuses a multiply-add in the input
 * generation. Exit status: 0 when every call returned what was expected. */
#include "hialpha.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static union {
    unsigned char bytes[HIALPHA_AERO_STORAGE_MAX_SIZE];
    uint64_t align8;
} storage __attribute__((aligned(HIALPHA_AERO_STORAGE_MAX_ALIGN)));

static unsigned long bits(float x) {
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    return (unsigned long)u;
}

static int failures = 0;
static unsigned long lines = 0;

static void expect(HialphaStatus got, HialphaStatus want, const char *what, int kind, int k) {
    if (got != want) {
        printf("ERROR kind=%d k=%d %s: status %d (%s), expected %d\n", kind, k, what, (int)got,
               hialpha_status_message(got), (int)want);
        failures++;
    }
}

static void print_output(const HialphaAeroModelF32 *m, int kind, int k, HialphaStatus status) {
    HialphaAeroOutputF32 o;
    expect(hialpha_aero_f32_get_output(m, &o), HIALPHA_OK, "get_output", kind, k);
    printf("%d %d %d %08lx %08lx %08lx %08lx %lx\n", kind, k, (int)status, bits(o.cl), bits(o.cd),
           bits(o.cm), bits(o.x_sep), (unsigned long)o.flags);
    lines++;
}

/* Triangle wave 2 -> 42 -> 2 deg at 25 deg/s, canard sawtooth -5 .. +4.5 deg. */
static void flow(int k, float *alpha_deg, float *q_deg_s, float *airspeed_m_s, float *canard_deg) {
    int up = (k % 320) < 160;
    int j = up ? (k % 320) : 320 - (k % 320);
    *alpha_deg = 2.0f + 0.25f * (float)j;
    *q_deg_s = up ? 25.0f : -25.0f;
    *airspeed_m_s = 20.0f + 0.5f * (float)(k % 8);
    *canard_deg = 0.5f * (float)(k % 20) - 5.0f;
}

static void run_kind(int kind) {
    HialphaAeroModelF32 *m = NULL;
    unsigned char snap[HIALPHA_AERO_F32_SNAPSHOT_SIZE];
    float a, q, v, d;
    int k;
    HialphaStatus s;

    s = hialpha_aero_f32_init(kind, storage.bytes, sizeof storage.bytes, &m);
    if (s == HIALPHA_ERR_MODEL_UNAVAILABLE) {
        printf("%d unavailable\n", kind);
        return;
    }
    expect(s, HIALPHA_OK, "init", kind, 0);
    if (m == NULL) return;
    expect(hialpha_aero_f32_set_tau1(m, 2.5f), HIALPHA_OK, "set_tau1", kind, 0);
    expect(hialpha_aero_f32_set_tau2(m, 0.75f), HIALPHA_OK, "set_tau2", kind, 0);
    expect(hialpha_aero_f32_set_reference_length_m(m, 0.375f), HIALPHA_OK, "set_c", kind, 0);
    flow(0, &a, &q, &v, &d);
    expect(hialpha_aero_f32_reset(m, a, 0.0f, v, d), HIALPHA_OK, "reset", kind, 0);
    print_output(m, kind, 0, HIALPHA_OK);
    for (k = 1; k <= 400; k++) {
        flow(k, &a, &q, &v, &d);
        if (k == 100) {
            /* A refused step in the middle: NaN alpha, state kept. */
            s = hialpha_aero_f32_step(m, 0.01f, (float)NAN, q, v, d);
            expect(s, HIALPHA_ERR_NON_FINITE_INPUT, "NaN step", kind, k);
            print_output(m, kind, k, s);
        }
        if (k == 200) expect(hialpha_aero_f32_get_snapshot(m, snap, sizeof snap), HIALPHA_OK,
                             "get_snapshot", kind, k);
        if (k == 300) {
            /* Rewind to the state before step 200 and replay steps 200..299: the line printed
             * as -199 must equal line 199, the one printed as -299 line 299. */
            expect(hialpha_aero_f32_set_snapshot(m, snap, sizeof snap), HIALPHA_OK,
                   "set_snapshot", kind, k);
            print_output(m, kind, -199, HIALPHA_OK);
            for (int r = 200; r < 300; r++) {
                flow(r, &a, &q, &v, &d);
                expect(hialpha_aero_f32_step(m, 0.01f, a, q, v, d), HIALPHA_OK, "replay", kind, r);
            }
            print_output(m, kind, -299, HIALPHA_OK);
            flow(k, &a, &q, &v, &d);
        }
        s = hialpha_aero_f32_step(m, 0.01f, a, q, v, d);
        expect(s, HIALPHA_OK, "step", kind, k);
        print_output(m, kind, k, s);
    }
    expect(hialpha_aero_f32_deinit(m), HIALPHA_OK, "deinit", kind, 0);
}

int main(void) {
    int kind;
    printf("# hialpha %s, ABI %u, f32 storage %lu bytes (align %lu), snapshot %lu bytes\n",
           hialpha_version(), (unsigned)hialpha_abi_version(),
           (unsigned long)hialpha_aero_f32_storage_size(),
           (unsigned long)hialpha_aero_f32_storage_align(),
           (unsigned long)hialpha_aero_f32_snapshot_size());
    for (kind = 0; kind < HIALPHA_MODEL_KIND_COUNT; kind++) run_kind(kind);
    printf("end lines=%lu failures=%d\n", lines, failures);
    return failures == 0 ? 0 : 1;
}
