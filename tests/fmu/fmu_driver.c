/* A plain C importer of the hialpha_aero FMU binary, loaded with dlopen.
 *
 *   fmu_driver leak SO TOKEN N   N instantiate/initialize/step/state/free cycles through
 *                                FMI 2.0 and N through FMI 3.0 (run it under valgrind)
 *   fmu_driver time SO TOKEN N   N communication steps of 1 ms (set 4 inputs, doStep, get
 *                                4 outputs) and N bare doSteps; prints ns per call
 *
 * Uses the standard headers only for types: the entry points are looked up by name, as an
 * importer does. Exit status 0 = every call returned the expected status. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi_loader.h"

static const vr_t IN_VR[4] = {1, 2, 3, 4};
static const vr_t OUT_VR[4] = {5, 6, 7, 8};

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: %s leak|time SO TOKEN N\n", argv[0]);
        return 2;
    }
    const char *mode = argv[1], *token = argv[3];
    long n = atol(argv[4]);
    if (!fmu_load(argv[2])) {
        fprintf(stderr, "dlopen: %s\n", fmu_load_error());
        return 2;
    }
    comp (*inst2)(const char *, int, const char *, const char *, const callbacks2_t *, int, int) = sym("fmi2Instantiate");
    void (*free2)(comp) = sym("fmi2FreeInstance");
    status_t (*setup2)(comp, int, double, double, int, double) = sym("fmi2SetupExperiment");
    status_t (*enter2)(comp) = sym("fmi2EnterInitializationMode");
    status_t (*exit2)(comp) = sym("fmi2ExitInitializationMode");
    status_t (*term2)(comp) = sym("fmi2Terminate");
    status_t (*setr2)(comp, const vr_t *, size_t, const double *) = sym("fmi2SetReal");
    status_t (*getr2)(comp, const vr_t *, size_t, double *) = sym("fmi2GetReal");
    status_t (*step2)(comp, double, double, int) = sym("fmi2DoStep");
    status_t (*gets2)(comp, void **) = sym("fmi2GetFMUstate");
    status_t (*sets2)(comp, void *) = sym("fmi2SetFMUstate");
    status_t (*frees2)(comp, void **) = sym("fmi2FreeFMUstate");
    status_t (*size2)(comp, void *, size_t *) = sym("fmi2SerializedFMUstateSize");
    status_t (*ser2)(comp, void *, char *, size_t) = sym("fmi2SerializeFMUstate");
    status_t (*deser2)(comp, const char *, size_t, void **) = sym("fmi2DeSerializeFMUstate");
    comp (*inst3)(const char *, const char *, const char *, int, int, int, int, const vr_t *, size_t, void *,
                  void (*)(void *, status_t, const char *, const char *), void *) = sym("fmi3InstantiateCoSimulation");
    void (*free3)(comp) = sym("fmi3FreeInstance");
    status_t (*enter3)(comp, int, double, double, int, double) = sym("fmi3EnterInitializationMode");
    status_t (*exit3)(comp) = sym("fmi3ExitInitializationMode");
    status_t (*term3)(comp) = sym("fmi3Terminate");
    status_t (*setr3)(comp, const vr_t *, size_t, const double *, size_t) = sym("fmi3SetFloat64");
    status_t (*step3)(comp, double, double, int, int *, int *, int *, double *) = sym("fmi3DoStep");
    status_t (*gets3)(comp, void **) = sym("fmi3GetFMUState");
    status_t (*frees3)(comp, void **) = sym("fmi3FreeFMUState");

    callbacks2_t cb = {logger2, calloc, free, NULL, NULL};
    double in[4] = {12.0, 0.0, 30.0, 0.0}, out[4];

    if (strcmp(mode, "leak") == 0) {
        char *buf = NULL;
        fmu_quiet = 1;
        for (long i = 0; i < n; i++) {
            comp c = inst2("leak", 1, token, "file:///tmp/a%20b/resources", &cb, 0, 0);
            if (!c) return 1;
            CHECK(setup2(c, 0, 0.0, 0.0, 0, 0.0));
            CHECK(enter2(c));
            CHECK(setr2(c, IN_VR, 4, in));
            CHECK(exit2(c));
            for (int k = 0; k < 3; k++) {
                in[0] = 12.0 + k;
                CHECK(setr2(c, IN_VR, 4, in));
                CHECK(step2(c, k * 1e-3, 1e-3, 1));
            }
            CHECK(getr2(c, OUT_VR, 4, out));
            void *st = NULL, *st2 = NULL;
            size_t sz = 0;
            CHECK(gets2(c, &st));
            CHECK(size2(c, st, &sz));
            buf = realloc(buf, sz);
            CHECK(ser2(c, st, buf, sz));
            CHECK(deser2(c, buf, sz, &st2));
            CHECK(sets2(c, st2));
            CHECK(frees2(c, &st));
            CHECK(frees2(c, &st2));
            /* A refused call (logs a message) must not leak either. */
            if (step2(c, 1.0, -1.0, 1) != 3) return 1;
            CHECK(term2(c));
            free2(c);
            /* An instance freed straight after instantiation. */
            comp d = inst2("leak-b", 1, token, NULL, &cb, 0, 0);
            if (!d) return 1;
            free2(d);

            comp e = inst3("leak3", token, NULL, 0, 0, 0, 0, NULL, 0, NULL, logger3, NULL);
            if (!e) return 1;
            CHECK(enter3(e, 0, 0.0, 0.0, 0, 0.0));
            CHECK(setr3(e, IN_VR, 4, in, 4));
            CHECK(exit3(e));
            int ev, te, er;
            double last;
            CHECK(step3(e, 0.0, 1e-3, 1, &ev, &te, &er, &last));
            void *s3 = NULL;
            CHECK(gets3(e, &s3));
            CHECK(frees3(e, &s3));
            CHECK(term3(e));
            free3(e);
        }
        free(buf);
        fmu_unload();
        if (fmu_n_logged != n) {
            fprintf(stderr, "expected %ld error messages, got %ld\n", n, fmu_n_logged);
            return 1;
        }
        printf("leak: %ld cycles done, %ld error messages logged as expected\n", n, fmu_n_logged);
        return 0;
    }
    if (strcmp(mode, "time") == 0) {
        comp c = inst2("time", 1, token, NULL, &cb, 0, 0);
        if (!c) return 1;
        CHECK(setup2(c, 0, 0.0, 0.0, 0, 0.0));
        CHECK(enter2(c));
        CHECK(setr2(c, IN_VR, 4, in));
        CHECK(exit2(c));
        double t = 0.0, h = 1e-3, sink = 0.0;
        double t0 = now_s();
        for (long i = 0; i < n; i++) {
            in[0] = 14.0 + 16.0 * __builtin_sin(8.0 * t);
            CHECK(setr2(c, IN_VR, 4, in));
            CHECK(step2(c, t, h, 1));
            CHECK(getr2(c, OUT_VR, 4, out));
            sink += out[0];
            t += h;
        }
        double t1 = now_s();
        for (long i = 0; i < n; i++) {
            CHECK(step2(c, t, h, 1));
            t += h;
        }
        double t2 = now_s();
        printf("set4+doStep+get4_ns %.1f\ndoStep_ns %.1f\ncheck %g\n", 1e9 * (t1 - t0) / n, 1e9 * (t2 - t1) / n, sink);
        CHECK(term2(c));
        free2(c);
        return 0;
    }
    fprintf(stderr, "unknown mode %s\n", mode);
    return 2;
}
