/* What a new user writes from hialpha.h and its comments alone: for every model kind, create
 * a model, give it an initial condition, step it through a pitch-up and back, print the
 * coefficients, destroy it; then the same without heap, in single precision. Exit status 0
 * when every available model ran and every call succeeded. */
#include <stdio.h>

#include "hialpha.h"

/* Stop with the library's message when a call fails. */
#define TRY(call)                                                                           \
    do {                                                                                    \
        HialphaStatus status_ = (call);                                                     \
        if (status_ != HIALPHA_OK) {                                                        \
            fprintf(stderr, "%s failed: %s\n", #call, hialpha_status_message(status_));     \
            return 1;                                                                       \
        }                                                                                   \
    } while (0)

static int run_double(HialphaModelKind kind) {
    HialphaAeroModel *model = NULL;
    HialphaAeroOutput out;
    double dt_s = 0.01, alpha_deg = 0.0;
    int k;

    TRY(hialpha_aero_create(kind, &model));
    TRY(hialpha_aero_reset(model, alpha_deg, 0.0, 30.0, 0.0));
    for (k = 0; k < 400; k++) {
        /* 0 -> 60 deg in 2 s, then back; q = dalpha/dt (pure pitch). */
        double q_deg_s = k < 200 ? 30.0 : -30.0;
        alpha_deg += q_deg_s * dt_s;
        TRY(hialpha_aero_step(model, dt_s, alpha_deg, q_deg_s, 30.0, 0.0));
        if (k % 100 == 99) {
            TRY(hialpha_aero_get_output(model, &out));
            printf("  %-12s alpha %5.1f deg: cl %7.4f cd %7.4f cm %7.4f x_sep %5.3f flags %u\n",
                   hialpha_model_kind_name(kind), alpha_deg, out.cl, out.cd, out.cm, out.x_sep,
                   (unsigned)out.flags);
        }
    }
    TRY(hialpha_aero_destroy(model));
    return 0;
}

/* No malloc: the model lives in this static buffer. */
static union {
    unsigned char bytes[HIALPHA_AERO_STORAGE_MAX_SIZE];
    double align_d;
    void *align_p;
} storage;

static int run_float_no_heap(HialphaModelKind kind) {
    HialphaAeroModelF32 *model = NULL;
    HialphaAeroOutputF32 out;
    int k;

    if (hialpha_aero_f32_storage_size() > sizeof storage.bytes ||
        hialpha_aero_f32_storage_align() > HIALPHA_AERO_STORAGE_MAX_ALIGN) {
        fprintf(stderr, "storage bound too small\n");
        return 1;
    }
    TRY(hialpha_aero_f32_init(kind, storage.bytes, sizeof storage.bytes, &model));
    TRY(hialpha_aero_f32_set_reference_length_m(model, 0.3f));
    TRY(hialpha_aero_f32_reset(model, 10.0f, 0.0f, 25.0f, 2.0f));
    for (k = 1; k <= 100; k++) {
        TRY(hialpha_aero_f32_step(model, 0.005f, 10.0f + 0.2f * (float)k, 40.0f, 25.0f, 2.0f));
    }
    TRY(hialpha_aero_f32_get_output(model, &out));
    printf("  %-12s (float, no heap) cl %7.4f cd %7.4f cm %7.4f\n",
           hialpha_model_kind_name(kind), (double)out.cl, (double)out.cd, (double)out.cm);
    TRY(hialpha_aero_f32_deinit(model));
    return 0;
}

int main(void) {
    HialphaModelKind kind;
    int ran = 0;
    HialphaAeroModel *probe = NULL;

    printf("hialpha %s (ABI %u)\n", hialpha_version(), (unsigned)hialpha_abi_version());
    if (hialpha_abi_version() != HIALPHA_ABI_VERSION) {
        fprintf(stderr, "header and library do not match\n");
        return 1;
    }
    for (kind = 0; kind < HIALPHA_MODEL_KIND_COUNT; kind++) {
        HialphaStatus s = hialpha_aero_create(kind, &probe);
        if (s == HIALPHA_ERR_MODEL_UNAVAILABLE) {
            printf("  %-12s not in this library's model set\n", hialpha_model_kind_name(kind));
            continue;
        }
        TRY(s);
        TRY(hialpha_aero_destroy(probe));
        if (run_double(kind) != 0 || run_float_no_heap(kind) != 0) return 1;
        ran++;
    }
    printf("%d model kinds ran\n", ran);
    return ran > 0 ? 0 : 1;
}
