/* What the C masters in tests/fmu (fmu_driver.c, cosim_trace.c) share: loading an FMU's shared
 * library and looking up its entry points by name, as an importer does (dlopen/dlsym on POSIX,
 * LoadLibrary/GetProcAddress on Windows), the few FMI types they use, and the logger callbacks
 * (messages to stderr, counted; fmu_quiet counts without printing). Include after <stdarg.h>,
 * <stdio.h> and <stdlib.h>. */
#ifndef HIALPHA_TESTS_FMI_LOADER_H
#define HIALPHA_TESTS_FMI_LOADER_H

#ifdef _WIN32
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
static HMODULE fmu_lib;
static void *fmu_load(const char *path) { return (void *)(fmu_lib = LoadLibraryA(path)); }
static void *fmu_lookup(const char *n) { return (void *)GetProcAddress(fmu_lib, n); }
static void fmu_unload(void) { FreeLibrary(fmu_lib); }
static const char *fmu_load_error(void) { return "LoadLibrary failed"; }
#else
#include <dlfcn.h>
static void *fmu_lib;
static void *fmu_load(const char *path) { return fmu_lib = dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *fmu_lookup(const char *n) { return dlsym(fmu_lib, n); }
static void fmu_unload(void) { dlclose(fmu_lib); }
static const char *fmu_load_error(void) { return dlerror(); }
#endif

typedef void *comp;
typedef unsigned int vr_t;
typedef int status_t;
typedef struct {
    void (*logger)(void *, const char *, status_t, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, status_t);
    void *componentEnvironment;
} callbacks2_t;

static long fmu_n_logged; /* messages received */
static int fmu_quiet;     /* count messages instead of printing them */

static void logger2(void *env, const char *name, status_t s, const char *cat, const char *fmt, ...) {
    (void)env;
    fmu_n_logged++;
    if (fmu_quiet) return;
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "[%s %d %s] ", name, s, cat);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}
static void logger3(void *env, status_t s, const char *cat, const char *msg) {
    (void)env;
    fmu_n_logged++;
    if (fmu_quiet) return;
    fprintf(stderr, "[fmi3 %d %s] %s\n", s, cat, msg);
}

/* The entry point `n`; exits with status 2 if the library lacks it. */
static void *sym(const char *n) {
    void *p = fmu_lookup(n);
    if (!p) {
        fprintf(stderr, "missing symbol %s\n", n);
        exit(2);
    }
    return p;
}

/* Exit with status 1, naming the call, unless it returned fmiOK (0). */
#define CHECK(call)                                                                      \
    do {                                                                                 \
        int s_ = (call);                                                                 \
        if (s_ != 0) {                                                                   \
            fprintf(stderr, "%s:%d: %s returned %d\n", __FILE__, __LINE__, #call, s_); \
            exit(1);                                                                     \
        }                                                                                \
    } while (0)

#endif
