/* The aircraft trace that must be bit-for-bit identical on the host (x86-64) and on the
 * Cortex-M4F (QEMU mps2-an386, doubles in software): the six-degree-of-freedom aircraft in
 * static storage (no heap) is trimmed with all four stores, flies a pull-up with aileron and
 * rudder, releases two stores, is rewound from a snapshot and replayed, and is trimmed in a
 * turn; every output field is printed as its IEEE-754 bit pattern.
 *
 * Control inputs are multiples of 1/4 deg (exact in binary), so both sides feed the library
 * the same bits without either C library's sin(). Compile with -ffp-contract=off. Exit
 * status: 0 when every call returned what was expected. */
#include "hialpha.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static union {
    unsigned char bytes[HIALPHA_AIRCRAFT_STORAGE_MAX_SIZE];
    uint64_t align8;
} storage __attribute__((aligned(HIALPHA_AIRCRAFT_STORAGE_MAX_ALIGN)));

static unsigned char snap[HIALPHA_AIRCRAFT_SNAPSHOT_SIZE];
static int failures = 0;
static unsigned long lines = 0;

static void expect(HialphaStatus got, HialphaStatus want, const char *what, int k) {
    if (got != want) {
        printf("ERROR k=%d %s: status %d (%s), expected %d\n", k, what, (int)got,
               hialpha_status_message(got), (int)want);
        failures++;
    }
}

/* A double's 64 bits as two 32-bit hex halves (newlib-nano's printf has no %llx). */
static void put_bits(double x) {
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    printf(" %08lx%08lx", (unsigned long)(u >> 32), (unsigned long)(u & 0xffffffffu));
}

static void print_output(const HialphaAircraft *ac, int k) {
    HialphaAircraftOutput o;
    const double *f = &o.t_s;
    int i;
    expect(hialpha_aircraft_get_output(ac, &o), HIALPHA_OK, "get_output", k);
    printf("%d", k);
    /* The 24 doubles t_s .. wing_separation are consecutive members. */
    for (i = 0; i < 24; i++) put_bits(f[i]);
    printf(" %lx\n", (unsigned long)o.flags);
    lines++;
}

/* Stick and pedal program in quarter degrees: a pull, an aileron doublet, a rudder pulse. */
static void controls(int k, double trim_elevator_deg, double trim_throttle, double *c) {
    int pull = k >= 40 && k < 160, roll = k >= 120 && k < 200;
    c[0] = trim_elevator_deg - (pull ? 0.25 * (double)(k - 40 < 48 ? k - 40 : 48) : 0.0);
    c[1] = roll ? (k < 160 ? 6.25 : -6.25) : 0.0;
    c[2] = k >= 180 && k < 220 ? 3.5 : 0.0;
    c[3] = k >= 100 ? 1.0 : trim_throttle;
}

static void fly(HialphaAircraft *ac, int from, int to, const HialphaAircraftControls *trim,
                int print) {
    int k;
    for (k = from; k < to; k++) {
        double c[4];
        controls(k, trim->elevator_deg, trim->throttle, c);
        expect(hialpha_aircraft_set_controls(ac, c[0], c[1], c[2], c[3]), HIALPHA_OK, "controls", k);
        expect(hialpha_aircraft_step(ac, 0.005), HIALPHA_OK, "step", k);
        if (print && k % 5 == 4) print_output(ac, k + 1);
    }
}

int main(void) {
    HialphaAircraft *ac = NULL;
    HialphaAircraftControls trim;
    printf("# hialpha %s, ABI %u, aircraft storage %lu bytes (align %lu), snapshot %lu bytes\n",
           hialpha_version(), (unsigned)hialpha_abi_version(),
           (unsigned long)hialpha_aircraft_storage_size(),
           (unsigned long)hialpha_aircraft_storage_align(),
           (unsigned long)hialpha_aircraft_snapshot_size());
    expect(hialpha_aircraft_init(HIALPHA_AIRCRAFT_AERO_UNSTEADY, storage.bytes, sizeof storage.bytes,
                                 &ac),
           HIALPHA_OK, "init", 0);
    if (ac == NULL) return 1;
    expect(hialpha_aircraft_trim_level(ac, 150.0, 3000.0, 30.0, 0xF), HIALPHA_OK, "trim_level", 0);
    expect(hialpha_aircraft_get_controls(ac, &trim), HIALPHA_OK, "get_controls", 0);
    print_output(ac, 0);
    fly(ac, 0, 200, &trim, 1);
    expect(hialpha_aircraft_release_stores(ac, 0x3), HIALPHA_OK, "release", 200);
    print_output(ac, 200);
    expect(hialpha_aircraft_get_snapshot(ac, snap, sizeof snap), HIALPHA_OK, "get_snapshot", 200);
    fly(ac, 200, 300, &trim, 1);
    /* Rewind to step 200 and replay: the line printed as -300 must equal line 300. */
    expect(hialpha_aircraft_set_snapshot(ac, snap, sizeof snap), HIALPHA_OK, "set_snapshot", 300);
    fly(ac, 200, 300, &trim, 0);
    print_output(ac, -300);
    /* Refused calls leave the flight as it was (line -301 equals line -300); then the same
     * handle is trimmed again, in a steady turn. */
    expect(hialpha_aircraft_set_controls(ac, 0.0, 0.0, 0.0, (double)NAN), HIALPHA_ERR_NON_FINITE_INPUT,
           "NaN controls", 300);
    expect(hialpha_aircraft_step(ac, 0.0), HIALPHA_ERR_INVALID_STEP_SIZE, "zero step", 300);
    print_output(ac, -301);
    expect(hialpha_aircraft_trim_turn(ac, 180.0, 2000.0, 8.0, 0), HIALPHA_OK, "trim_turn", 400);
    expect(hialpha_aircraft_get_controls(ac, &trim), HIALPHA_OK, "get_controls", 400);
    print_output(ac, 400);
    fly(ac, 400, 500, &trim, 1);
    expect(hialpha_aircraft_deinit(ac), HIALPHA_OK, "deinit", 500);
    printf("end lines=%lu failures=%d\n", lines, failures);
    return failures == 0 ? 0 : 1;
}
