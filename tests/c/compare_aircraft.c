/* Replays the Rust core's aircraft flights (ffi/examples/aircraft_reference.rs, file in
 * argv[1]) through the C API — flights alternately on the heap and in caller storage —
 * feeding the very same input bits, and demands every status and every output bit for bit:
 * the C API flies the core's aircraft, it does not approximate it. Prints the number of
 * values compared. */
#include "hialpha.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

#define N_OUT 24

static long values = 0, steps = 0, flights = 0;

static union {
    unsigned char bytes[HIALPHA_AIRCRAFT_STORAGE_MAX_SIZE];
    uint64_t align;
} storage;

static int parse_f64(const char *tok, double *out) {
    char *end;
    unsigned long long u;
    uint64_t b;
    if (tok == NULL) return 0;
    errno = 0;
    u = strtoull(tok, &end, 16);
    if (errno != 0 || *end != '\0') return 0;
    b = (uint64_t)u;
    memcpy(out, &b, sizeof *out);
    return 1;
}

static int parse_u32(const char *tok, uint32_t *out) {
    char *end;
    unsigned long u;
    if (tok == NULL) return 0;
    errno = 0;
    u = strtoul(tok, &end, 16);
    if (errno != 0 || *end != '\0' || u > 0xffffffffUL) return 0;
    *out = (uint32_t)u;
    return 1;
}

static HialphaStatus expected_status(const char *tok) {
    if (tok == NULL) return -1;
    if (strcmp(tok, "ok") == 0) return HIALPHA_OK;
    if (strcmp(tok, "TrimFailed") == 0) return HIALPHA_ERR_TRIM_FAILED;
    if (strcmp(tok, "InvalidStepSize") == 0) return HIALPHA_ERR_INVALID_STEP_SIZE;
    if (strcmp(tok, "NonFiniteInput") == 0) return HIALPHA_ERR_NON_FINITE_INPUT;
    return -1;
}

/* The output fields in the reference's order (the trajectory.csv columns). */
static void fields(const HialphaAircraftOutput *o, double *v) {
    double a[N_OUT];
    a[0] = o->t_s, a[1] = o->airspeed_m_s, a[2] = o->alpha_deg, a[3] = o->beta_deg;
    a[4] = o->p_deg_s, a[5] = o->q_deg_s, a[6] = o->r_deg_s, a[7] = o->phi_deg;
    a[8] = o->theta_deg, a[9] = o->psi_deg, a[10] = o->north_m, a[11] = o->east_m;
    a[12] = o->altitude_m, a[13] = o->nz, a[14] = o->elevator_deg, a[15] = o->aileron_deg;
    a[16] = o->rudder_deg, a[17] = o->throttle, a[18] = o->thrust_n, a[19] = o->spool;
    a[20] = o->fuel_flow_kg_s, a[21] = o->mach, a[22] = o->mass_kg, a[23] = o->wing_separation;
    memcpy(v, a, sizeof a);
}

static void compare_output(HialphaAircraft *ac, long line) {
    static const char *names[N_OUT] = {
        "t_s", "airspeed_m_s", "alpha_deg", "beta_deg", "p_deg_s", "q_deg_s", "r_deg_s",
        "phi_deg", "theta_deg", "psi_deg", "north_m", "east_m", "altitude_m", "nz",
        "elevator_deg", "aileron_deg", "rudder_deg", "throttle", "thrust_n", "spool",
        "fuel_flow_kg_s", "mach", "mass_kg", "wing_separation"};
    HialphaAircraftOutput out;
    double c[N_OUT];
    char *tok = strtok(NULL, " \n");
    int i;
    if (tok != NULL && strcmp(tok, "none") == 0) {
        CHECK_STATUS(hialpha_aircraft_get_output(ac, &out), HIALPHA_ERR_NOT_RESET);
        return;
    }
    CHECK_STATUS(hialpha_aircraft_get_output(ac, &out), HIALPHA_OK);
    fields(&out, c);
    for (i = 0; i < N_OUT; i++) {
        double rust;
        if (i > 0) tok = strtok(NULL, " \n");
        if (!parse_f64(tok, &rust)) {
            fprintf(stderr, "line %ld: bad output field %d\n", line, i);
            CHECK(0);
            return;
        }
        values++;
        if (memcmp(&c[i], &rust, sizeof rust) != 0) {
            fprintf(stderr, "line %ld: %s: C %.17g, Rust %.17g\n", line, names[i], c[i], rust);
            CHECK(0);
        } else {
            CHECK(1);
        }
    }
    {
        uint32_t flags;
        CHECK(parse_u32(strtok(NULL, " \n"), &flags));
        CHECK(out.flags == flags);
        values++;
    }
}

static void end_flight(HialphaAircraft **ac, int heap) {
    if (*ac == NULL) return;
    if (heap) {
        CHECK_STATUS(hialpha_aircraft_destroy(*ac), HIALPHA_OK);
    } else {
        CHECK_STATUS(hialpha_aircraft_deinit(*ac), HIALPHA_OK);
    }
    *ac = NULL;
}

int main(int argc, char **argv) {
    char buf[1024];
    long line = 0;
    int heap = 0;
    HialphaAircraft *ac = NULL;
    FILE *f;
    if (argc != 2 || (f = fopen(argv[1], "r")) == NULL) {
        fprintf(stderr, "usage: compare_aircraft REFERENCE.txt (from the aircraft_reference example)\n");
        return 2;
    }
    while (fgets(buf, sizeof buf, f) != NULL) {
        char *tok = strtok(buf, " \n");
        line++;
        if (tok == NULL) continue;
        if (strcmp(tok, "A") == 0) {
            int mode = atoi(strtok(NULL, " \n"));
            end_flight(&ac, heap);
            heap = !heap;
            flights++;
            if (heap) {
                CHECK_STATUS(hialpha_aircraft_create(mode, &ac), HIALPHA_OK);
            } else {
                CHECK_STATUS(hialpha_aircraft_init(mode, storage.bytes, sizeof storage.bytes, &ac),
                             HIALPHA_OK);
            }
            if (ac == NULL) break;
        } else if (strcmp(tok, "L") == 0 || strcmp(tok, "N") == 0) {
            double v, alt, x;
            uint32_t stores;
            int level = tok[0] == 'L';
            CHECK(parse_f64(strtok(NULL, " \n"), &v) && parse_f64(strtok(NULL, " \n"), &alt) &&
                  parse_f64(strtok(NULL, " \n"), &x) && parse_u32(strtok(NULL, " \n"), &stores));
            CHECK_STATUS(level ? hialpha_aircraft_trim_level(ac, v, alt, x, stores)
                               : hialpha_aircraft_trim_turn(ac, v, alt, x, stores),
                         expected_status(strtok(NULL, " \n")));
        } else if (strcmp(tok, "I") == 0) {
            double x[12];
            HialphaAircraftInitialCondition ic;
            HialphaAircraftControls c;
            int i, ok = 1;
            for (i = 0; i < 12; i++) ok = ok && parse_f64(strtok(NULL, " \n"), &x[i]);
            ok = ok && parse_u32(strtok(NULL, " \n"), &ic.stores_attached);
            ok = ok && parse_f64(strtok(NULL, " \n"), &c.elevator_deg) &&
                 parse_f64(strtok(NULL, " \n"), &c.aileron_deg) &&
                 parse_f64(strtok(NULL, " \n"), &c.rudder_deg) &&
                 parse_f64(strtok(NULL, " \n"), &c.throttle);
            CHECK(ok);
            ic.airspeed_m_s = x[0], ic.alpha_deg = x[1], ic.beta_deg = x[2];
            ic.p_deg_s = x[3], ic.q_deg_s = x[4], ic.r_deg_s = x[5];
            ic.phi_deg = x[6], ic.theta_deg = x[7], ic.psi_deg = x[8];
            ic.north_m = x[9], ic.east_m = x[10], ic.altitude_m = x[11];
            CHECK_STATUS(hialpha_aircraft_reset(ac, &ic, &c), expected_status(strtok(NULL, " \n")));
        } else if (strcmp(tok, "C") == 0) {
            double c[4];
            CHECK(parse_f64(strtok(NULL, " \n"), &c[0]) && parse_f64(strtok(NULL, " \n"), &c[1]) &&
                  parse_f64(strtok(NULL, " \n"), &c[2]) && parse_f64(strtok(NULL, " \n"), &c[3]));
            CHECK_STATUS(hialpha_aircraft_set_controls(ac, c[0], c[1], c[2], c[3]), HIALPHA_OK);
        } else if (strcmp(tok, "X") == 0) {
            uint32_t mask;
            CHECK(parse_u32(strtok(NULL, " \n"), &mask));
            CHECK_STATUS(hialpha_aircraft_release_stores(ac, mask), expected_status(strtok(NULL, " \n")));
        } else if (strcmp(tok, "S") == 0) {
            double dt;
            CHECK(parse_f64(strtok(NULL, " \n"), &dt));
            CHECK_STATUS(hialpha_aircraft_step(ac, dt), expected_status(strtok(NULL, " \n")));
            steps++;
        } else if (strcmp(tok, "O") == 0) {
            compare_output(ac, line);
        } else {
            fprintf(stderr, "line %ld: unknown record '%s'\n", line, tok);
            CHECK(0);
        }
    }
    fclose(f);
    end_flight(&ac, heap);
    CHECK(flights == 3 && steps > 1000);
    printf("compare_aircraft: %ld flights, %ld steps, %ld values bit-identical to the Rust core\n",
           flights, steps, values - (long)check_failed);
    return check_summary("compare_aircraft");
}
