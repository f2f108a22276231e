/* A plain C co-simulation master for the hialpha FMU binaries, portable to every platform the
 * FMUs ship for: the library is loaded with dlopen (POSIX) or LoadLibrary (Windows) and its
 * entry points are looked up by name, as an importer does.
 *
 *   cosim_trace AERO_LIB AERO_TOKEN AIRCRAFT_LIB AIRCRAFT_TOKEN
 *
 * Drives both plants through FMI 2.0 and FMI 3.0 on a fixed input sequence: the aerodynamic
 * FMU with each of its five models through a pitch ramp past stall and back, the aircraft with
 * both wing-strip aerodynamics through an elevator doublet and an aileron pulse, and each run
 * once more from an FMU state taken half-way. Every output is printed as the hex bit pattern of
 * its double (or as the integer), so that runs of the same trace built for different platforms
 * can be compared bit for bit. The inputs are made of additions and multiplications only (no
 * libm call in this program, and no contraction: build with -ffp-contract=off), so every
 * platform feeds the FMU the same bits. Exit status 0 = every call returned fmiOK. */
#include <inttypes.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#endif

#include "fmi_loader.h"

/* FMI 2.0 */
static struct {
    comp (*instantiate)(const char *, int, const char *, const char *, const callbacks2_t *, int, int);
    void (*free_instance)(comp);
    status_t (*setup)(comp, int, double, double, int, double);
    status_t (*enter_init)(comp);
    status_t (*exit_init)(comp);
    status_t (*terminate)(comp);
    status_t (*set_real)(comp, const vr_t *, size_t, const double *);
    status_t (*get_real)(comp, const vr_t *, size_t, double *);
    status_t (*set_integer)(comp, const vr_t *, size_t, const int *);
    status_t (*get_integer)(comp, const vr_t *, size_t, int *);
    status_t (*do_step)(comp, double, double, int);
    status_t (*get_state)(comp, void **);
    status_t (*set_state)(comp, void *);
    status_t (*free_state)(comp, void **);
} f2;

/* FMI 3.0 */
typedef void (*logger3_t)(void *, status_t, const char *, const char *);
static struct {
    comp (*instantiate)(const char *, const char *, const char *, bool, bool, bool, bool, const vr_t *, size_t,
                        void *, logger3_t, void *);
    void (*free_instance)(comp);
    status_t (*enter_init)(comp, bool, double, double, bool, double);
    status_t (*exit_init)(comp);
    status_t (*terminate)(comp);
    status_t (*set_f64)(comp, const vr_t *, size_t, const double *, size_t);
    status_t (*get_f64)(comp, const vr_t *, size_t, double *, size_t);
    status_t (*set_i32)(comp, const vr_t *, size_t, const int32_t *, size_t);
    status_t (*get_i32)(comp, const vr_t *, size_t, int32_t *, size_t);
    status_t (*do_step)(comp, double, double, bool, bool *, bool *, bool *, double *);
    status_t (*get_state)(comp, void **);
    status_t (*set_state)(comp, void *);
    status_t (*free_state)(comp, void **);
} f3;

static void bind_all(void) {
    f2.instantiate = sym("fmi2Instantiate");
    f2.free_instance = sym("fmi2FreeInstance");
    f2.setup = sym("fmi2SetupExperiment");
    f2.enter_init = sym("fmi2EnterInitializationMode");
    f2.exit_init = sym("fmi2ExitInitializationMode");
    f2.terminate = sym("fmi2Terminate");
    f2.set_real = sym("fmi2SetReal");
    f2.get_real = sym("fmi2GetReal");
    f2.set_integer = sym("fmi2SetInteger");
    f2.get_integer = sym("fmi2GetInteger");
    f2.do_step = sym("fmi2DoStep");
    f2.get_state = sym("fmi2GetFMUstate");
    f2.set_state = sym("fmi2SetFMUstate");
    f2.free_state = sym("fmi2FreeFMUstate");
    f3.instantiate = sym("fmi3InstantiateCoSimulation");
    f3.free_instance = sym("fmi3FreeInstance");
    f3.enter_init = sym("fmi3EnterInitializationMode");
    f3.exit_init = sym("fmi3ExitInitializationMode");
    f3.terminate = sym("fmi3Terminate");
    f3.set_f64 = sym("fmi3SetFloat64");
    f3.get_f64 = sym("fmi3GetFloat64");
    f3.set_i32 = sym("fmi3SetInt32");
    f3.get_i32 = sym("fmi3GetInt32");
    f3.do_step = sym("fmi3DoStep");
    f3.get_state = sym("fmi3GetFMUState");
    f3.set_state = sym("fmi3SetFMUState");
    f3.free_state = sym("fmi3FreeFMUState");
}

/* One instance of either FMI version behind the same few calls. */
typedef struct {
    int fmi;
    comp c;
} inst_t;

static inst_t instantiate(int fmi, const char *name, const char *token) {
    static const callbacks2_t cb = {logger2, calloc, free, NULL, NULL};
    inst_t i = {fmi, NULL};
    if (fmi == 2) {
        i.c = f2.instantiate(name, 1, token, NULL, &cb, 0, 0);
        if (i.c) CHECK(f2.setup(i.c, 0, 0.0, 0.0, 0, 0.0));
        if (i.c) CHECK(f2.enter_init(i.c));
    } else {
        i.c = f3.instantiate(name, token, NULL, false, false, false, false, NULL, 0, NULL, logger3, NULL);
        if (i.c) CHECK(f3.enter_init(i.c, false, 0.0, 0.0, false, 0.0));
    }
    if (!i.c) {
        fprintf(stderr, "%s: FMI %d instantiation failed\n", name, fmi);
        exit(1);
    }
    return i;
}
static void set_real(inst_t i, const vr_t *vr, size_t n, const double *v) {
    if (i.fmi == 2) CHECK(f2.set_real(i.c, vr, n, v));
    else CHECK(f3.set_f64(i.c, vr, n, v, n));
}
static void get_real(inst_t i, const vr_t *vr, size_t n, double *v) {
    if (i.fmi == 2) CHECK(f2.get_real(i.c, vr, n, v));
    else CHECK(f3.get_f64(i.c, vr, n, v, n));
}
static void set_int(inst_t i, vr_t vr, int v) {
    int32_t v3 = v;
    if (i.fmi == 2) CHECK(f2.set_integer(i.c, &vr, 1, &v));
    else CHECK(f3.set_i32(i.c, &vr, 1, &v3, 1));
}
static int get_int(inst_t i, vr_t vr) {
    int v = 0;
    int32_t v3 = 0;
    if (i.fmi == 2) CHECK(f2.get_integer(i.c, &vr, 1, &v));
    else {
        CHECK(f3.get_i32(i.c, &vr, 1, &v3, 1));
        v = v3;
    }
    return v;
}
static void exit_init(inst_t i) {
    if (i.fmi == 2) CHECK(f2.exit_init(i.c));
    else CHECK(f3.exit_init(i.c));
}
static void do_step(inst_t i, double t, double h) {
    if (i.fmi == 2) {
        CHECK(f2.do_step(i.c, t, h, 1));
    } else {
        bool ev = false, term = false, early = false;
        double last = 0.0;
        CHECK(f3.do_step(i.c, t, h, true, &ev, &term, &early, &last));
        if (ev || term || early) {
            fprintf(stderr, "fmi3DoStep at t=%g: event %d terminate %d early %d\n", t, ev, term, early);
            exit(1);
        }
    }
}
static void *get_state(inst_t i) {
    void *s = NULL;
    if (i.fmi == 2) CHECK(f2.get_state(i.c, &s));
    else CHECK(f3.get_state(i.c, &s));
    return s;
}
static void set_state(inst_t i, void *s) {
    if (i.fmi == 2) CHECK(f2.set_state(i.c, s));
    else CHECK(f3.set_state(i.c, s));
}
static void finish(inst_t i, void *s) {
    if (i.fmi == 2) {
        CHECK(f2.free_state(i.c, &s));
        CHECK(f2.terminate(i.c));
        f2.free_instance(i.c);
    } else {
        CHECK(f3.free_state(i.c, &s));
        CHECK(f3.terminate(i.c));
        f3.free_instance(i.c);
    }
}

/* The line of one step: label, step number, every real output as bits, the status flags. */
static void print_step(const char *label, int k, const double *v, size_t n, int flags) {
    printf("%s %d", label, k);
    for (size_t j = 0; j < n; j++) {
        uint64_t b;
        memcpy(&b, &v[j], sizeof b);
        printf(" %016" PRIx64, b);
    }
    printf(" %d\n", flags);
}

/* Aerodynamic FMU: alpha ramps from 2 deg up at 80 deg/s to 50 deg and back, q follows, the
 * airspeed drifts, the canard switches; 5 ms steps. */
#define AERO_STEPS 240
#define AERO_H 0.005
static void aero_input(int k, double *in) {
    int up = k <= AERO_STEPS / 2;
    double kk = up ? k : AERO_STEPS - k;
    in[0] = 2.0 + 0.4 * kk;
    in[1] = up ? 80.0 : -80.0;
    in[2] = 30.0 + 0.02 * k;
    in[3] = (k / 30) % 2 ? 4.0 : -2.0;
}
static void aero_run(int fmi, int model, const char *token) {
    static const vr_t in_vr[4] = {1, 2, 3, 4}, out_vr[4] = {5, 6, 7, 8}, tau1_vr = 12;
    char label[32];
    double in[4], out[4], tau1 = 3.5;
    inst_t i = instantiate(fmi, "aero", token);
    set_int(i, 10, model);
    set_real(i, &tau1_vr, 1, &tau1);
    aero_input(0, in);
    set_real(i, in_vr, 4, in);
    exit_init(i);
    void *mid = NULL;
    for (int pass = 0; pass < 2; pass++) {
        snprintf(label, sizeof label, "aero%d.%d%s", fmi, model, pass ? "r" : "");
        for (int k = pass ? AERO_STEPS / 2 + 1 : 1; k <= AERO_STEPS; k++) {
            aero_input(k, in);
            set_real(i, in_vr, 4, in);
            do_step(i, (k - 1) * AERO_H, AERO_H);
            get_real(i, out_vr, 4, out);
            print_step(label, k, out, 4, get_int(i, 9));
            if (!pass && k == AERO_STEPS / 2) mid = get_state(i);
        }
        set_state(i, mid);
    }
    finish(i, mid);
}

/* Aircraft FMU: level trim at 140 m/s and 1000 m, then an elevator doublet (nose up first)
 * and an aileron pulse; 5 ms steps. */
#define AC_STEPS 400
#define AC_H 0.005
#define AC_OUT 15
static void aircraft_run(int fmi, int aero_model, const char *token) {
    static const vr_t in_vr[4] = {1, 2, 3, 4}, trim_vr[2] = {21, 22}, trim_out_vr[2] = {18, 19};
    vr_t out_vr[AC_OUT];
    char label[32];
    double trim_par[2] = {140.0, 1000.0}, trim[2], in[4], out[AC_OUT];
    for (int j = 0; j < AC_OUT; j++) out_vr[j] = 5 + (vr_t)j;
    inst_t i = instantiate(fmi, "aircraft", token);
    set_real(i, trim_vr, 2, trim_par);
    set_int(i, 23, aero_model);
    exit_init(i);
    get_real(i, trim_out_vr, 2, trim);
    void *mid = NULL;
    for (int pass = 0; pass < 2; pass++) {
        snprintf(label, sizeof label, "aircraft%d.%d%s", fmi, aero_model, pass ? "r" : "");
        for (int k = pass ? AC_STEPS / 2 + 1 : 1; k <= AC_STEPS; k++) {
            in[0] = trim[0] + (k > 40 && k <= 140 ? -12.0 : k > 140 && k <= 220 ? 6.0 : 0.0);
            in[1] = k > 160 && k <= 200 ? 8.0 : 0.0;
            in[2] = k > 260 && k <= 300 ? -4.0 : 0.0;
            in[3] = trim[1] + (k > 300 ? 0.25 : 0.0);
            set_real(i, in_vr, 4, in);
            do_step(i, (k - 1) * AC_H, AC_H);
            get_real(i, out_vr, AC_OUT, out);
            print_step(label, k, out, AC_OUT, get_int(i, 20));
            if (!pass && k == AC_STEPS / 2) mid = get_state(i);
        }
        set_state(i, mid);
    }
    finish(i, mid);
}

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: %s AERO_LIB AERO_TOKEN AIRCRAFT_LIB AIRCRAFT_TOKEN\n", argv[0]);
        return 2;
    }
#ifdef _WIN32
    _setmode(_fileno(stdout), _O_BINARY); /* the same bytes as elsewhere: no CR before LF */
#endif
    for (int plant = 0; plant < 2; plant++) {
        const char *path = argv[1 + 2 * plant], *token = argv[2 + 2 * plant];
        if (!fmu_load(path)) {
            fprintf(stderr, "cannot load %s: %s\n", path, fmu_load_error());
            return 2;
        }
        bind_all();
        for (int fmi = 2; fmi <= 3; fmi++) {
            if (plant == 0)
                for (int model = 0; model <= 4; model++) aero_run(fmi, model, token);
            else
                for (int aero = 0; aero <= 1; aero++) aircraft_run(fmi, aero, token);
        }
        fmu_unload();
    }
    printf("end\n");
    return 0;
}
