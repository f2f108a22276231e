/* The C API's behaviour and every error path, for both precisions and every model kind,
 * through the heap and the caller-storage variants; plus the thread-safety promise (separate
 * handles in separate threads give the results of a serial run). */
#include "hialpha.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "check.h"

/* Storage for caller-storage handles, aligned for any of them. */
typedef union {
    unsigned char bytes[HIALPHA_AERO_STORAGE_MAX_SIZE];
    long double ld;
    uint64_t u;
    void *p;
} max_align_storage;

#define REAL double
#define MODEL HialphaAeroModel
#define OUTPUT HialphaAeroOutput
#define FN(name) hialpha_aero_##name
#define SNAP_SIZE HIALPHA_AERO_SNAPSHOT_SIZE
#define SUFFIX(name) name##_f64
#define OTHER_FN(name) hialpha_aero_f32_##name
#define OTHER_MODEL HialphaAeroModelF32
#define FN_NAME "f64"
#include "api_cases.inc"
#undef REAL
#undef MODEL
#undef OUTPUT
#undef FN
#undef SNAP_SIZE
#undef SUFFIX
#undef OTHER_FN
#undef OTHER_MODEL
#undef FN_NAME

#define REAL float
#define MODEL HialphaAeroModelF32
#define OUTPUT HialphaAeroOutputF32
#define FN(name) hialpha_aero_f32_##name
#define SNAP_SIZE HIALPHA_AERO_F32_SNAPSHOT_SIZE
#define SUFFIX(name) name##_f32
#define OTHER_FN(name) hialpha_aero_##name
#define OTHER_MODEL HialphaAeroModel
#define FN_NAME "f32"
#include "api_cases.inc"

static void messages_and_versions(void) {
    char expected[64];
    HialphaStatus code, other;
    HialphaModelKind kind;
    const char *unknown = hialpha_status_message(-1);

    CHECK(unknown != NULL && strcmp(unknown, "unknown status code") == 0);
    CHECK(strcmp(hialpha_status_message(HIALPHA_STATUS_MAX + 1), unknown) == 0);
    CHECK(strcmp(hialpha_status_message(INT32_MIN), unknown) == 0);
    CHECK(strcmp(hialpha_status_message(HIALPHA_OK), "ok") == 0);
    for (code = HIALPHA_OK; code <= HIALPHA_STATUS_MAX; code++) {
        const char *m = hialpha_status_message(code);
        CHECK(m != NULL && strlen(m) > 1 && strcmp(m, unknown) != 0);
        for (other = HIALPHA_OK; other < code; other++) {
            CHECK(strcmp(m, hialpha_status_message(other)) != 0);
        }
    }

    snprintf(expected, sizeof expected, "%d.%d.%d", HIALPHA_VERSION_MAJOR,
             HIALPHA_VERSION_MINOR, HIALPHA_VERSION_PATCH);
    CHECK(strcmp(hialpha_version(), expected) == 0);
    CHECK(hialpha_abi_version() == HIALPHA_ABI_VERSION);

    CHECK(strcmp(hialpha_model_kind_name(HIALPHA_MODEL_QUASI_STEADY), "quasi-steady") == 0);
    CHECK(strcmp(hialpha_model_kind_name(HIALPHA_MODEL_ONERA), "onera") == 0);
    CHECK(strcmp(hialpha_model_kind_name(HIALPHA_MODEL_KIND_COUNT), "unknown") == 0);
    CHECK(strcmp(hialpha_model_kind_name(-1), "unknown") == 0);
    for (kind = 0; kind < HIALPHA_MODEL_KIND_COUNT; kind++) {
        CHECK(strcmp(hialpha_model_kind_name(kind), "unknown") != 0);
    }
}

/* One thread's work: run `kind` for 400 steps from its own handle, keep the final output. */
typedef struct {
    HialphaModelKind kind;
    HialphaAeroOutput out;
    HialphaStatus status;
} thread_job;

static void *thread_run(void *arg) {
    thread_job *job = (thread_job *)arg;
    HialphaAeroModel *m = NULL;
    int k;
    job->status = hialpha_aero_create(job->kind, &m);
    if (job->status == HIALPHA_ERR_MODEL_UNAVAILABLE) return NULL;
    if (job->status == HIALPHA_OK) job->status = hialpha_aero_reset(m, 3, 0, 25, 0);
    for (k = 1; k <= 400 && job->status == HIALPHA_OK; k++) {
        double a, q, v, d;
        flow_at_f64(k, &a, &q, &v, &d);
        job->status = hialpha_aero_step(m, 0.01, a, q, v, d);
    }
    if (job->status == HIALPHA_OK) job->status = hialpha_aero_get_output(m, &job->out);
    if (m != NULL && hialpha_aero_destroy(m) != HIALPHA_OK) job->status = -1;
    return NULL;
}

static void threads(void) {
    enum { PER_KIND = 2 };
    thread_job jobs[HIALPHA_MODEL_KIND_COUNT * PER_KIND], serial[HIALPHA_MODEL_KIND_COUNT];
    pthread_t ids[HIALPHA_MODEL_KIND_COUNT * PER_KIND];
    int i, n = HIALPHA_MODEL_KIND_COUNT * PER_KIND;
    for (i = 0; i < HIALPHA_MODEL_KIND_COUNT; i++) {
        serial[i].kind = i;
        thread_run(&serial[i]);
        CHECK(serial[i].status == HIALPHA_OK || serial[i].status == HIALPHA_ERR_MODEL_UNAVAILABLE);
    }
    for (i = 0; i < n; i++) {
        jobs[i].kind = i % HIALPHA_MODEL_KIND_COUNT;
        CHECK(pthread_create(&ids[i], NULL, thread_run, &jobs[i]) == 0);
    }
    for (i = 0; i < n; i++) {
        CHECK(pthread_join(ids[i], NULL) == 0);
        CHECK_STATUS(jobs[i].status, serial[jobs[i].kind].status);
        if (jobs[i].status == HIALPHA_OK) {
            CHECK(same_output_f64(&jobs[i].out, &serial[jobs[i].kind].out));
        }
    }
}

int main(void) {
    messages_and_versions();
    all_f64();
    all_f32();
    threads();
    return check_summary("test_api");
}
