/* The aircraft C API's behaviour and every error path: NULL pointers, dead, foreign and
 * misaligned handles, the two allocation schemes, calls before the first trim, NaN and
 * infinite inputs (refused with the flight exactly as it was), bad step sizes, bad store
 * masks, trims that cannot succeed, snapshots (roll-back repeats a flight bit for bit; every
 * single-bit corruption is either refused with nothing changed or restored canonically),
 * output flags, and independent handles in threads. Written from hialpha.h alone. */
#include "hialpha.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "check.h"

typedef union {
    unsigned char bytes[HIALPHA_AIRCRAFT_STORAGE_MAX_SIZE + 16];
    long double ld;
    uint64_t u;
    void *p;
} storage_t;

static storage_t storage_a, storage_b;

#define DT 0.005

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static int same_output(const HialphaAircraftOutput *a, const HialphaAircraftOutput *b) {
    const double *x = &a->t_s, *y = &b->t_s;
    int i;
    /* The 24 doubles are consecutive members from t_s to wing_separation. */
    for (i = 0; i < 24; i++) {
        if (!same_bits(x[i], y[i])) return 0;
    }
    return a->flags == b->flags;
}

static void snapshot(const HialphaAircraft *ac, unsigned char *buf) {
    CHECK_STATUS(hialpha_aircraft_get_snapshot(ac, buf, HIALPHA_AIRCRAFT_SNAPSHOT_SIZE), HIALPHA_OK);
}

/* A refused call must leave the flight and the held controls bit for bit as they were. */
static void check_unchanged(const HialphaAircraft *ac, const unsigned char *before) {
    unsigned char now[HIALPHA_AIRCRAFT_SNAPSHOT_SIZE];
    snapshot(ac, now);
    CHECK(memcmp(now, before, sizeof now) == 0);
}

static void sizes(void) {
    size_t size = hialpha_aircraft_storage_size(), align = hialpha_aircraft_storage_align();
    CHECK(size > 0 && size <= HIALPHA_AIRCRAFT_STORAGE_MAX_SIZE);
    CHECK(align > 0 && (align & (align - 1)) == 0 && align <= HIALPHA_AIRCRAFT_STORAGE_MAX_ALIGN);
    CHECK(hialpha_aircraft_snapshot_size() == HIALPHA_AIRCRAFT_SNAPSHOT_SIZE);
    CHECK(HIALPHA_AIRCRAFT_MAX_STEP_S == 0.05);
    CHECK(HIALPHA_STATUS_MAX == HIALPHA_ERR_INVALID_STORES);
    CHECK(strcmp(hialpha_status_message(HIALPHA_ERR_TRIM_FAILED), "unknown status code") != 0);
    CHECK(strcmp(hialpha_status_message(HIALPHA_ERR_INVALID_STORES), "unknown status code") != 0);
}

static void create_and_init_errors(void) {
    HialphaAircraft *ac = (HialphaAircraft *)&storage_a; /* must be overwritten with NULL */
    unsigned char *buf = storage_a.bytes;
    size_t size = hialpha_aircraft_storage_size();
    size_t i;
    int untouched = 1;

    CHECK_STATUS(hialpha_aircraft_create(HIALPHA_AIRCRAFT_AERO_UNSTEADY, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_create(-1, &ac), HIALPHA_ERR_INVALID_MODEL_KIND);
    CHECK(ac == NULL);
    ac = (HialphaAircraft *)&storage_a;
    CHECK_STATUS(hialpha_aircraft_create(2, &ac), HIALPHA_ERR_INVALID_MODEL_KIND);
    CHECK(ac == NULL);

    memset(buf, 0xA5, sizeof storage_a.bytes);
    CHECK_STATUS(hialpha_aircraft_init(1, buf, size, NULL), HIALPHA_ERR_NULL_POINTER);
    ac = (HialphaAircraft *)buf;
    CHECK_STATUS(hialpha_aircraft_init(1, NULL, size, &ac), HIALPHA_ERR_NULL_POINTER);
    CHECK(ac == NULL);
    CHECK_STATUS(hialpha_aircraft_init(1, buf, size - 1, &ac), HIALPHA_ERR_STORAGE_TOO_SMALL);
    CHECK(ac == NULL);
    CHECK_STATUS(hialpha_aircraft_init(1, buf, 0, &ac), HIALPHA_ERR_STORAGE_TOO_SMALL);
    if (hialpha_aircraft_storage_align() > 1) {
        CHECK_STATUS(hialpha_aircraft_init(1, buf + 1, size + 1, &ac), HIALPHA_ERR_STORAGE_MISALIGNED);
        CHECK(ac == NULL);
    }
    CHECK_STATUS(hialpha_aircraft_init(7, buf, size, &ac), HIALPHA_ERR_INVALID_MODEL_KIND);
    CHECK(ac == NULL);
    for (i = 0; i < sizeof storage_a.bytes; i++) untouched = untouched && buf[i] == 0xA5;
    CHECK(untouched); /* a refused init writes nothing into the storage */
}

/* Every function with a NULL handle, and with NULL out-pointers on a live one. */
static void null_pointers(void) {
    HialphaAircraft *ac = NULL;
    HialphaAircraftInitialCondition ic;
    HialphaAircraftControls c;
    HialphaAircraftOutput out;
    HialphaAircraftAeroMode mode;
    uint32_t n;
    unsigned char snap[HIALPHA_AIRCRAFT_SNAPSHOT_SIZE];
    const size_t S = HIALPHA_AIRCRAFT_SNAPSHOT_SIZE;

    memset(&ic, 0, sizeof ic);
    memset(&c, 0, sizeof c);
    ic.airspeed_m_s = 150.0;
    ic.altitude_m = 3000.0;
    CHECK_STATUS(hialpha_aircraft_destroy(NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_deinit(NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_aero_mode(NULL, &mode), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_store_count(NULL, &n), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_trim_level(NULL, 150, 3000, 0, 0), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_trim_turn(NULL, 150, 3000, 5, 0), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_reset(NULL, &ic, &c), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_set_controls(NULL, 0, 0, 0, 0.5), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_get_controls(NULL, &c), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_step(NULL, DT), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_release_stores(NULL, 1), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_get_output(NULL, &out), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_get_snapshot(NULL, snap, S), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_set_snapshot(NULL, snap, S), HIALPHA_ERR_NULL_POINTER);

    CHECK_STATUS(hialpha_aircraft_create(HIALPHA_AIRCRAFT_AERO_UNSTEADY, &ac), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_trim_level(ac, 150, 3000, 0, 0), HIALPHA_OK);
    snapshot(ac, snap);
    CHECK_STATUS(hialpha_aircraft_aero_mode(ac, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_store_count(ac, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_reset(ac, NULL, &c), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_reset(ac, &ic, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_get_controls(ac, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_get_output(ac, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_get_snapshot(ac, NULL, S), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(hialpha_aircraft_set_snapshot(ac, NULL, S), HIALPHA_ERR_NULL_POINTER);
    check_unchanged(ac, snap);
    CHECK_STATUS(hialpha_aircraft_destroy(ac), HIALPHA_OK);
}

/* Handles that are not live aircraft: aerodynamic models, dead handles, garbage, misaligned. */
static void invalid_handles(void) {
    HialphaAeroModel *aero = NULL;
    HialphaAircraft *ac = NULL, *dead;
    HialphaAircraftOutput out;
    unsigned char snap[HIALPHA_AIRCRAFT_SNAPSHOT_SIZE];
    static uint64_t zeros[64];
    HialphaAircraft *foreign, *zero = (HialphaAircraft *)zeros;

    CHECK_STATUS(hialpha_aero_create(HIALPHA_MODEL_QUASI_STEADY, &aero), HIALPHA_OK);
    foreign = (HialphaAircraft *)(void *)aero;
    CHECK_STATUS(hialpha_aircraft_trim_level(foreign, 150, 3000, 0, 0), HIALPHA_ERR_INVALID_HANDLE);
    CHECK_STATUS(hialpha_aircraft_step(foreign, DT), HIALPHA_ERR_INVALID_HANDLE);
    CHECK_STATUS(hialpha_aircraft_get_output(foreign, &out), HIALPHA_ERR_INVALID_HANDLE);
    CHECK_STATUS(hialpha_aircraft_destroy(foreign), HIALPHA_ERR_INVALID_HANDLE);
    CHECK_STATUS(hialpha_aircraft_step(zero, DT), HIALPHA_ERR_INVALID_HANDLE);
    CHECK_STATUS(hialpha_aircraft_deinit(zero), HIALPHA_ERR_INVALID_HANDLE);

    /* An aircraft is not an aerodynamic model either. */
    CHECK_STATUS(hialpha_aircraft_init(1, storage_b.bytes, sizeof storage_b.bytes, &ac), HIALPHA_OK);
    CHECK_STATUS(hialpha_aero_step((HialphaAeroModel *)(void *)ac, 0.01, 5, 0, 30, 0),
                 HIALPHA_ERR_INVALID_HANDLE);
    CHECK_STATUS(hialpha_aero_destroy(aero), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_step((HialphaAircraft *)(storage_b.bytes + 1), DT),
                 HIALPHA_ERR_INVALID_HANDLE);

    /* Wrong scheme, then dead. */
    CHECK_STATUS(hialpha_aircraft_destroy(ac), HIALPHA_ERR_WRONG_ALLOCATION);
    CHECK_STATUS(hialpha_aircraft_trim_level(ac, 150, 3000, 0, 0), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_deinit(ac), HIALPHA_OK);
    dead = ac;
    CHECK_STATUS(hialpha_aircraft_step(dead, DT), HIALPHA_ERR_INVALID_HANDLE);
    CHECK_STATUS(hialpha_aircraft_get_output(dead, &out), HIALPHA_ERR_INVALID_HANDLE);
    CHECK_STATUS(hialpha_aircraft_get_snapshot(dead, snap, sizeof snap), HIALPHA_ERR_INVALID_HANDLE);
    CHECK_STATUS(hialpha_aircraft_deinit(dead), HIALPHA_ERR_INVALID_HANDLE);

    CHECK_STATUS(hialpha_aircraft_create(0, &ac), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_deinit(ac), HIALPHA_ERR_WRONG_ALLOCATION);
    CHECK_STATUS(hialpha_aircraft_destroy(ac), HIALPHA_OK);
}

/* Before the first trim/reset/restore there is no flight. */
static void not_reset(void) {
    HialphaAircraft *ac = NULL;
    HialphaAircraftOutput out;
    HialphaAircraftControls c;
    HialphaAircraftAeroMode mode = -1;
    uint32_t n = 0;
    unsigned char snap[HIALPHA_AIRCRAFT_SNAPSHOT_SIZE];

    CHECK_STATUS(hialpha_aircraft_create(HIALPHA_AIRCRAFT_AERO_QUASI_STEADY, &ac), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_aero_mode(ac, &mode), HIALPHA_OK);
    CHECK(mode == HIALPHA_AIRCRAFT_AERO_QUASI_STEADY);
    CHECK_STATUS(hialpha_aircraft_store_count(ac, &n), HIALPHA_OK);
    CHECK(n == 4);
    CHECK_STATUS(hialpha_aircraft_step(ac, DT), HIALPHA_ERR_NOT_RESET);
    CHECK_STATUS(hialpha_aircraft_get_output(ac, &out), HIALPHA_ERR_NOT_RESET);
    CHECK_STATUS(hialpha_aircraft_set_controls(ac, 0, 0, 0, 0.5), HIALPHA_ERR_NOT_RESET);
    CHECK_STATUS(hialpha_aircraft_get_controls(ac, &c), HIALPHA_ERR_NOT_RESET);
    CHECK_STATUS(hialpha_aircraft_release_stores(ac, 1), HIALPHA_ERR_NOT_RESET);
    CHECK_STATUS(hialpha_aircraft_get_snapshot(ac, snap, sizeof snap), HIALPHA_ERR_NOT_RESET);
    /* A failed trim does not start a flight. */
    CHECK_STATUS(hialpha_aircraft_trim_level(ac, 10.0, 3000, 0, 0), HIALPHA_ERR_TRIM_FAILED);
    CHECK_STATUS(hialpha_aircraft_step(ac, DT), HIALPHA_ERR_NOT_RESET);
    CHECK_STATUS(hialpha_aircraft_destroy(ac), HIALPHA_OK);
}

static void set_ic_field(HialphaAircraftInitialCondition *ic, int i, double v) {
    switch (i) {
    case 0: ic->airspeed_m_s = v; break;
    case 1: ic->alpha_deg = v; break;
    case 2: ic->beta_deg = v; break;
    case 3: ic->p_deg_s = v; break;
    case 4: ic->q_deg_s = v; break;
    case 5: ic->r_deg_s = v; break;
    case 6: ic->phi_deg = v; break;
    case 7: ic->theta_deg = v; break;
    case 8: ic->psi_deg = v; break;
    case 9: ic->north_m = v; break;
    case 10: ic->east_m = v; break;
    default: ic->altitude_m = v; break;
    }
}

/* NaN and infinity everywhere an input goes in; bad steps, stores and trims. */
static void refused_inputs(void) {
    HialphaAircraft *ac = NULL;
    HialphaAircraftInitialCondition ic;
    HialphaAircraftControls c, held, held_after;
    unsigned char snap[HIALPHA_AIRCRAFT_SNAPSHOT_SIZE];
    const double bad[3] = {NAN, INFINITY, -INFINITY};
    const double bad_dt[6] = {0.0, -DT, NAN, INFINITY, 0.0500001, 1.0};
    int i, j;

    CHECK_STATUS(hialpha_aircraft_init(HIALPHA_AIRCRAFT_AERO_UNSTEADY, storage_a.bytes,
                                       sizeof storage_a.bytes, &ac),
                 HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_trim_level(ac, 150, 3000, 0, 0xF), HIALPHA_OK);
    for (i = 0; i < 40; i++) CHECK_STATUS(hialpha_aircraft_step(ac, DT), HIALPHA_OK);
    snapshot(ac, snap);
    CHECK_STATUS(hialpha_aircraft_get_controls(ac, &held), HIALPHA_OK);

    for (j = 0; j < 3; j++) {
        double x = bad[j];
        CHECK_STATUS(hialpha_aircraft_set_controls(ac, x, 0, 0, 0.5), HIALPHA_ERR_NON_FINITE_INPUT);
        CHECK_STATUS(hialpha_aircraft_set_controls(ac, 0, x, 0, 0.5), HIALPHA_ERR_NON_FINITE_INPUT);
        CHECK_STATUS(hialpha_aircraft_set_controls(ac, 0, 0, x, 0.5), HIALPHA_ERR_NON_FINITE_INPUT);
        CHECK_STATUS(hialpha_aircraft_set_controls(ac, 0, 0, 0, x), HIALPHA_ERR_NON_FINITE_INPUT);
        CHECK_STATUS(hialpha_aircraft_trim_level(ac, x, 3000, 0, 0), HIALPHA_ERR_NON_FINITE_INPUT);
        CHECK_STATUS(hialpha_aircraft_trim_level(ac, 150, x, 0, 0), HIALPHA_ERR_NON_FINITE_INPUT);
        CHECK_STATUS(hialpha_aircraft_trim_level(ac, 150, 3000, x, 0), HIALPHA_ERR_NON_FINITE_INPUT);
        CHECK_STATUS(hialpha_aircraft_trim_turn(ac, x, 3000, 5, 0), HIALPHA_ERR_NON_FINITE_INPUT);
        CHECK_STATUS(hialpha_aircraft_trim_turn(ac, 150, x, 5, 0), HIALPHA_ERR_NON_FINITE_INPUT);
        CHECK_STATUS(hialpha_aircraft_trim_turn(ac, 150, 3000, x, 0), HIALPHA_ERR_NON_FINITE_INPUT);
        for (i = 0; i < 12; i++) {
            memset(&ic, 0, sizeof ic);
            ic.airspeed_m_s = 100.0;
            ic.altitude_m = 2000.0;
            memset(&c, 0, sizeof c);
            c.throttle = 0.5;
            set_ic_field(&ic, i, x);
            CHECK_STATUS(hialpha_aircraft_reset(ac, &ic, &c), HIALPHA_ERR_NON_FINITE_INPUT);
        }
        for (i = 0; i < 4; i++) {
            double *f = &c.elevator_deg;
            memset(&ic, 0, sizeof ic);
            ic.airspeed_m_s = 100.0;
            memset(&c, 0, sizeof c);
            f[i] = x;
            CHECK_STATUS(hialpha_aircraft_reset(ac, &ic, &c), HIALPHA_ERR_NON_FINITE_INPUT);
        }
        check_unchanged(ac, snap);
    }
    for (j = 0; j < 6; j++) {
        CHECK_STATUS(hialpha_aircraft_step(ac, bad_dt[j]), HIALPHA_ERR_INVALID_STEP_SIZE);
    }
    check_unchanged(ac, snap);

    /* Store masks: only stations 0..3 exist. */
    memset(&ic, 0, sizeof ic);
    ic.airspeed_m_s = 100.0;
    ic.stores_attached = 1u << 4;
    memset(&c, 0, sizeof c);
    CHECK_STATUS(hialpha_aircraft_reset(ac, &ic, &c), HIALPHA_ERR_INVALID_STORES);
    CHECK_STATUS(hialpha_aircraft_trim_level(ac, 150, 3000, 0, 0x10), HIALPHA_ERR_INVALID_STORES);
    CHECK_STATUS(hialpha_aircraft_trim_turn(ac, 150, 3000, 5, 0x80000000u), HIALPHA_ERR_INVALID_STORES);
    CHECK_STATUS(hialpha_aircraft_release_stores(ac, 0x1F), HIALPHA_ERR_INVALID_STORES);
    check_unchanged(ac, snap);

    /* Trims that cannot succeed: too slow to fly, a turn far too tight. */
    CHECK_STATUS(hialpha_aircraft_trim_level(ac, 15.0, 3000, 0, 0), HIALPHA_ERR_TRIM_FAILED);
    CHECK_STATUS(hialpha_aircraft_trim_turn(ac, 100.0, 3000, 90.0, 0), HIALPHA_ERR_TRIM_FAILED);
    check_unchanged(ac, snap);
    CHECK_STATUS(hialpha_aircraft_get_controls(ac, &held_after), HIALPHA_OK);
    CHECK(memcmp(&held, &held_after, sizeof held) == 0);

    /* Releasing the same store twice: the second release changes nothing. */
    CHECK_STATUS(hialpha_aircraft_release_stores(ac, 0x1), HIALPHA_OK);
    snapshot(ac, snap);
    CHECK_STATUS(hialpha_aircraft_release_stores(ac, 0x1), HIALPHA_OK);
    check_unchanged(ac, snap);
    CHECK_STATUS(hialpha_aircraft_release_stores(ac, 0), HIALPHA_OK);
    check_unchanged(ac, snap);
    CHECK_STATUS(hialpha_aircraft_step(ac, HIALPHA_AIRCRAFT_MAX_STEP_S), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_deinit(ac), HIALPHA_OK);
}

/* What a trimmed aircraft reports, and what the controls and flags do. */
static void outputs_and_controls(void) {
    HialphaAircraft *ac = NULL;
    HialphaAircraftOutput o, o2;
    HialphaAircraftControls c;
    int i;

    CHECK_STATUS(hialpha_aircraft_create(HIALPHA_AIRCRAFT_AERO_UNSTEADY, &ac), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_trim_level(ac, 150, 3000, 90, 0x5), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_get_output(ac, &o), HIALPHA_OK);
    CHECK(o.t_s == 0.0 && fabs(o.airspeed_m_s - 150.0) < 1e-9 && fabs(o.altitude_m - 3000.0) < 1e-9);
    CHECK(fabs(o.psi_deg - 90.0) < 1e-9 && fabs(o.phi_deg) < 1e-9 && fabs(o.beta_deg) < 1e-9);
    CHECK(o.alpha_deg > 0.0 && o.alpha_deg < 15.0 && fabs(o.theta_deg - o.alpha_deg) < 1e-9);
    CHECK(fabs(o.nz - cos(o.theta_deg * 3.141592653589793 / 180.0)) < 1e-3);
    CHECK(o.mass_kg == 13500.0 + 2 * 500.0 && o.flags == 0 && o.thrust_n > 0.0);
    CHECK(o.wing_separation > 0.9 && o.wing_separation <= 1.0 && o.mach > 0.4 && o.mach < 0.5);
    CHECK_STATUS(hialpha_aircraft_get_controls(ac, &c), HIALPHA_OK);
    CHECK(c.throttle > 0.0 && c.throttle < 1.0 && c.aileron_deg == 0.0 && c.rudder_deg == 0.0);
    CHECK(same_bits(c.elevator_deg, o.elevator_deg) && same_bits(c.throttle, o.throttle));
    for (i = 0; i < 200; i++) CHECK_STATUS(hialpha_aircraft_step(ac, DT), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_get_output(ac, &o), HIALPHA_OK);
    CHECK(fabs(o.t_s - 1.0) < 1e-12 && fabs(o.airspeed_m_s - 150.0) < 0.1 &&
          fabs(o.altitude_m - 3000.0) < 1.0 && fabs(o.north_m) < 0.5 && fabs(o.east_m - 150.0) < 0.5);
    CHECK_STATUS(hialpha_aircraft_get_output(ac, &o2), HIALPHA_OK);
    CHECK(same_output(&o, &o2)); /* reading twice changes nothing */

    /* Controls beyond their travel are limited when applied; the held value is as commanded. */
    CHECK_STATUS(hialpha_aircraft_set_controls(ac, -90.0, 60.0, -45.0, 3.0), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_get_controls(ac, &c), HIALPHA_OK);
    CHECK(fabs(c.elevator_deg + 90.0) < 1e-12 && fabs(c.aileron_deg - 60.0) < 1e-12 &&
          fabs(c.rudder_deg + 45.0) < 1e-12 && c.throttle == 3.0);
    CHECK_STATUS(hialpha_aircraft_get_output(ac, &o), HIALPHA_OK);
    CHECK(fabs(o.elevator_deg + 35.0) < 1e-9 && fabs(o.aileron_deg - 25.0) < 1e-9 &&
          fabs(o.rudder_deg + 25.0) < 1e-9 && o.throttle == 1.0);
    /* Asymmetric release: the mass drops, a roll starts. */
    CHECK_STATUS(hialpha_aircraft_set_controls(ac, c.elevator_deg * 0.0 + o2.elevator_deg, 0, 0, o2.throttle),
                 HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_get_output(ac, &o), HIALPHA_OK);
    CHECK(o.mass_kg <= 13500.0 + 2 * 500.0 && o.mass_kg > 13500.0 + 2 * 500.0 - 50.0); /* fuel */
    {
        double before = o.mass_kg;
        CHECK_STATUS(hialpha_aircraft_release_stores(ac, 0x1), HIALPHA_OK);
        CHECK_STATUS(hialpha_aircraft_get_output(ac, &o), HIALPHA_OK);
        CHECK(fabs(before - o.mass_kg - 500.0) < 1e-9);
    }
    for (i = 0; i < 200; i++) CHECK_STATUS(hialpha_aircraft_step(ac, DT), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_get_output(ac, &o), HIALPHA_OK);
    CHECK(o.phi_deg > 1.0); /* the right-wing store pulls the right wing down */

    /* Steps too short for the 0.1 s fuel transport delay (64 samples of 1 ms hold 64 ms of
     * history) raise DELAY_HISTORY_SHORT; at 5 ms steps the history suffices again. */
    {
        HialphaAircraftInitialCondition ic;
        memset(&ic, 0, sizeof ic);
        ic.airspeed_m_s = 150.0;
        ic.altitude_m = 3000.0;
        c.elevator_deg = o2.elevator_deg, c.aileron_deg = 0.0, c.rudder_deg = 0.0, c.throttle = 0.5;
        CHECK_STATUS(hialpha_aircraft_reset(ac, &ic, &c), HIALPHA_OK);
        for (i = 0; i < 10; i++) CHECK_STATUS(hialpha_aircraft_step(ac, 0.001), HIALPHA_OK);
        CHECK_STATUS(hialpha_aircraft_get_output(ac, &o), HIALPHA_OK);
        CHECK((o.flags & HIALPHA_FLAG_DELAY_HISTORY_SHORT) != 0);
        CHECK_STATUS(hialpha_aircraft_step(ac, DT), HIALPHA_OK);
        CHECK_STATUS(hialpha_aircraft_get_output(ac, &o), HIALPHA_OK);
        CHECK((o.flags & HIALPHA_FLAG_DELAY_HISTORY_SHORT) == 0);
    }

    /* A tail slide: zero airspeed is a valid state (no singularity), flagged low airspeed. */
    {
        HialphaAircraftInitialCondition ic;
        memset(&ic, 0, sizeof ic);
        ic.theta_deg = 90.0;
        ic.altitude_m = 5000.0;
        memset(&c, 0, sizeof c);
        CHECK_STATUS(hialpha_aircraft_reset(ac, &ic, &c), HIALPHA_OK);
        CHECK_STATUS(hialpha_aircraft_get_output(ac, &o), HIALPHA_OK);
        CHECK((o.flags & HIALPHA_FLAG_LOW_AIRSPEED) != 0 && o.airspeed_m_s == 0.0);
        for (i = 0; i < 200; i++) CHECK_STATUS(hialpha_aircraft_step(ac, DT), HIALPHA_OK);
        CHECK_STATUS(hialpha_aircraft_get_output(ac, &o), HIALPHA_OK);
        CHECK(isfinite(o.alpha_deg) && o.altitude_m < 5000.0 && o.airspeed_m_s > 5.0);
    }
    CHECK_STATUS(hialpha_aircraft_destroy(ac), HIALPHA_OK);
}

/* Steps of varying length and a varying throttle, so that a snapshot must carry the fuel
 * delay line's samples and their step lengths to replay the flight. */
static void fly(HialphaAircraft *ac, int n, int k0) {
    int k;
    for (k = k0; k < k0 + n; k++) {
        double t = k * DT;
        CHECK_STATUS(hialpha_aircraft_set_controls(ac, -8.0 * sin(2.0 * t), 5.0 * sin(3.0 * t),
                                                   2.0 * cos(t), 0.6 + 0.3 * sin(7.0 * t)),
                     HIALPHA_OK);
        CHECK_STATUS(hialpha_aircraft_step(ac, DT * (1.0 + 0.5 * sin(1.3 * k))), HIALPHA_OK);
    }
}

/* Roll-back repeats the flight bit for bit, also in another handle; corrupted snapshots. */
static void snapshots(void) {
    HialphaAircraft *a = NULL, *b = NULL, *q = NULL;
    HialphaAircraftOutput oa, ob;
    unsigned char snap[HIALPHA_AIRCRAFT_SNAPSHOT_SIZE], bad[HIALPHA_AIRCRAFT_SNAPSHOT_SIZE];
    unsigned char before[HIALPHA_AIRCRAFT_SNAPSHOT_SIZE], again[HIALPHA_AIRCRAFT_SNAPSHOT_SIZE];
    const size_t S = HIALPHA_AIRCRAFT_SNAPSHOT_SIZE;
    size_t i;
    int bit;
    long refused = 0, accepted = 0;

    CHECK_STATUS(hialpha_aircraft_create(HIALPHA_AIRCRAFT_AERO_UNSTEADY, &a), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_init(HIALPHA_AIRCRAFT_AERO_UNSTEADY, storage_b.bytes,
                                       sizeof storage_b.bytes, &b),
                 HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_create(HIALPHA_AIRCRAFT_AERO_QUASI_STEADY, &q), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_trim_level(a, 160, 2500, 0, 0xF), HIALPHA_OK);
    fly(a, 150, 0);
    CHECK_STATUS(hialpha_aircraft_release_stores(a, 0x6), HIALPHA_OK);
    fly(a, 20, 150);
    snapshot(a, snap);
    fly(a, 150, 170);
    CHECK_STATUS(hialpha_aircraft_get_output(a, &oa), HIALPHA_OK);

    /* Restore into a fresh handle (never trimmed): it counts as reset. */
    CHECK_STATUS(hialpha_aircraft_set_snapshot(b, snap, S), HIALPHA_OK);
    snapshot(b, again);
    CHECK(memcmp(snap, again, S) == 0);
    fly(b, 150, 170);
    CHECK_STATUS(hialpha_aircraft_get_output(b, &ob), HIALPHA_OK);
    CHECK(same_output(&oa, &ob));
    /* And into the same handle. */
    CHECK_STATUS(hialpha_aircraft_set_snapshot(a, snap, S), HIALPHA_OK);
    fly(a, 150, 170);
    CHECK_STATUS(hialpha_aircraft_get_output(a, &ob), HIALPHA_OK);
    CHECK(same_output(&oa, &ob));

    /* Size and mode errors. */
    snapshot(b, before);
    CHECK_STATUS(hialpha_aircraft_get_snapshot(b, bad, S - 1), HIALPHA_ERR_INVALID_SNAPSHOT);
    CHECK_STATUS(hialpha_aircraft_get_snapshot(b, bad, S + 1), HIALPHA_ERR_INVALID_SNAPSHOT);
    CHECK_STATUS(hialpha_aircraft_set_snapshot(b, snap, S - 1), HIALPHA_ERR_INVALID_SNAPSHOT);
    CHECK_STATUS(hialpha_aircraft_set_snapshot(b, snap, 0), HIALPHA_ERR_INVALID_SNAPSHOT);
    CHECK_STATUS(hialpha_aircraft_set_snapshot(q, snap, S), HIALPHA_ERR_INVALID_SNAPSHOT);
    CHECK_STATUS(hialpha_aircraft_get_snapshot(q, bad, S), HIALPHA_ERR_NOT_RESET);
    memset(bad, 0, S);
    CHECK_STATUS(hialpha_aircraft_set_snapshot(b, bad, S), HIALPHA_ERR_INVALID_SNAPSHOT);
    {
        /* An aerodynamic model's snapshot is not an aircraft's. */
        HialphaAeroModel *m = NULL;
        static unsigned char aero_snap[HIALPHA_AERO_SNAPSHOT_SIZE];
        CHECK_STATUS(hialpha_aero_create(HIALPHA_MODEL_STATE_SPACE, &m), HIALPHA_OK);
        CHECK_STATUS(hialpha_aero_reset(m, 5, 0, 30, 0), HIALPHA_OK);
        CHECK_STATUS(hialpha_aero_get_snapshot(m, aero_snap, sizeof aero_snap), HIALPHA_OK);
        memcpy(bad, aero_snap, S < sizeof aero_snap ? S : sizeof aero_snap);
        CHECK_STATUS(hialpha_aircraft_set_snapshot(b, bad, S), HIALPHA_ERR_INVALID_SNAPSHOT);
        CHECK_STATUS(hialpha_aero_destroy(m), HIALPHA_OK);
    }
    check_unchanged(b, before);

    /* Every single-bit corruption: refused with nothing changed, or (a finite number changed
     * into another) accepted and then saved back to exactly the corrupted bytes. */
    for (i = 0; i < S; i++) {
        for (bit = 0; bit < 8; bit++) {
            HialphaStatus s;
            memcpy(bad, snap, S);
            bad[i] ^= (unsigned char)(1u << bit);
            s = hialpha_aircraft_set_snapshot(b, bad, S);
            if (s == HIALPHA_OK) {
                accepted++;
                snapshot(b, again);
                CHECK(memcmp(again, bad, S) == 0);
                CHECK_STATUS(hialpha_aircraft_set_snapshot(b, before, S), HIALPHA_OK);
            } else {
                refused++;
                CHECK_STATUS(s, HIALPHA_ERR_INVALID_SNAPSHOT);
                check_unchanged(b, before);
            }
        }
    }
    /* The header (magic, version, width, mode, reserved) and the store bits beyond station 3
     * are refused wherever they are hit. */
    CHECK(refused >= 8 * 8 + 28);
    CHECK(accepted > 0);
    printf("snapshot corruption: %ld single-bit flips refused, %ld accepted canonically\n", refused,
           accepted);
    /* A NaN anywhere in the numbers is refused. */
    for (i = 12; i + 8 <= S - 4; i += 8) {
        double nan = NAN;
        memcpy(bad, snap, S);
        memcpy(bad + i, &nan, sizeof nan);
        CHECK_STATUS(hialpha_aircraft_set_snapshot(b, bad, S), HIALPHA_ERR_INVALID_SNAPSHOT);
    }
    check_unchanged(b, before);

    CHECK_STATUS(hialpha_aircraft_destroy(a), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_deinit(b), HIALPHA_OK);
    CHECK_STATUS(hialpha_aircraft_destroy(q), HIALPHA_OK);
}

/* Independent handles in threads give the results of a serial run. */
typedef struct {
    int mode;
    HialphaAircraftOutput out;
    HialphaStatus status;
} job_t;

static void *job_run(void *arg) {
    job_t *job = (job_t *)arg;
    HialphaAircraft *ac = NULL;
    int k;
    job->status = hialpha_aircraft_create(job->mode, &ac);
    if (job->status == HIALPHA_OK) job->status = hialpha_aircraft_trim_turn(ac, 170, 3000, 6, 0);
    for (k = 0; k < 200 && job->status == HIALPHA_OK; k++) {
        job->status = hialpha_aircraft_set_controls(ac, -25.0 * sin(0.02 * k), 0, 0, 0.9);
        if (job->status == HIALPHA_OK) job->status = hialpha_aircraft_step(ac, DT);
    }
    if (job->status == HIALPHA_OK) job->status = hialpha_aircraft_get_output(ac, &job->out);
    if (ac != NULL && hialpha_aircraft_destroy(ac) != HIALPHA_OK) job->status = -1;
    return NULL;
}

static void threads(void) {
    job_t serial[2], jobs[4];
    pthread_t ids[4];
    int i;
    for (i = 0; i < 2; i++) {
        serial[i].mode = i;
        job_run(&serial[i]);
        CHECK_STATUS(serial[i].status, HIALPHA_OK);
    }
    CHECK(!same_output(&serial[0].out, &serial[1].out));
    for (i = 0; i < 4; i++) {
        jobs[i].mode = i % 2;
        CHECK(pthread_create(&ids[i], NULL, job_run, &jobs[i]) == 0);
    }
    for (i = 0; i < 4; i++) {
        CHECK(pthread_join(ids[i], NULL) == 0);
        CHECK_STATUS(jobs[i].status, HIALPHA_OK);
        CHECK(same_output(&jobs[i].out, &serial[i % 2].out));
    }
}

int main(void) {
    sizes();
    create_and_init_errors();
    null_pointers();
    invalid_handles();
    not_reset();
    refused_inputs();
    outputs_and_controls();
    snapshots();
    threads();
    return check_summary("test_aircraft");
}
