/* Test cases for one precision of the API, included twice by test_api.c with these macros:
 *   REAL         double | float
 *   MODEL        HialphaAeroModel | HialphaAeroModelF32
 *   OUTPUT       HialphaAeroOutput | HialphaAeroOutputF32
 *   FN(name)     hialpha_aero_##name | hialpha_aero_f32_##name
 *   SNAP_SIZE    HIALPHA_AERO_SNAPSHOT_SIZE | HIALPHA_AERO_F32_SNAPSHOT_SIZE
 *   SUFFIX(name) name##_f64 | name##_f32 (names of the static functions defined here)
 *   OTHER_FN(name), OTHER_MODEL: the other precision, for cross-handle checks.
 *   FN_NAME      "f64" | "f32", for messages. */

static int SUFFIX(finite_output)(const OUTPUT *o) {
    return isfinite(o->cl) && isfinite(o->cd) && isfinite(o->cm) && isfinite(o->x_sep);
}

/* Bit-for-bit equality of every field (not memcmp of the struct: padding is undefined). */
static int SUFFIX(same_output)(const OUTPUT *a, const OUTPUT *b) {
    return memcmp(&a->cl, &b->cl, sizeof a->cl) == 0 && memcmp(&a->cd, &b->cd, sizeof a->cd) == 0 &&
           memcmp(&a->cm, &b->cm, sizeof a->cm) == 0 &&
           memcmp(&a->x_sep, &b->x_sep, sizeof a->x_sep) == 0 && a->flags == b->flags;
}

/* A smooth pitching manoeuvre through stall: alpha from 0 to 50 deg and back. */
static void SUFFIX(flow_at)(int k, REAL *alpha_deg, REAL *q_deg_s, REAL *airspeed_m_s,
                            REAL *canard_deg) {
    double t = 0.01 * k;
    *alpha_deg = (REAL)(25.0 - 25.0 * cos(2.0 * 3.141592653589793 * 0.5 * t));
    *q_deg_s = (REAL)(25.0 * 3.141592653589793 * sin(2.0 * 3.141592653589793 * 0.5 * t));
    *airspeed_m_s = (REAL)(20.0 + 1.0 * sin(t));
    *canard_deg = (REAL)(4.0 * sin(3.0 * t));
}

static void SUFFIX(run)(MODEL *m, int from, int to) {
    int k;
    for (k = from; k < to; k++) {
        REAL a, q, v, d;
        SUFFIX(flow_at)(k, &a, &q, &v, &d);
        CHECK_STATUS(FN(step)(m, (REAL)0.01, a, q, v, d), HIALPHA_OK);
    }
}

static void SUFFIX(snapshot)(const MODEL *m, unsigned char *buf) {
    CHECK_STATUS(FN(get_snapshot)(m, buf, SNAP_SIZE), HIALPHA_OK);
}

/* Every refused call must leave state and outputs bit for bit as they were. */
static void SUFFIX(check_unchanged)(const MODEL *m, const unsigned char *snap_before,
                                    const OUTPUT *out_before) {
    unsigned char snap[SNAP_SIZE];
    OUTPUT out;
    SUFFIX(snapshot)(m, snap);
    CHECK(memcmp(snap, snap_before, SNAP_SIZE) == 0);
    CHECK_STATUS(FN(get_output)(m, &out), HIALPHA_OK);
    CHECK(SUFFIX(same_output)(&out, out_before));
}

static void SUFFIX(sizes)(void) {
    size_t size = FN(storage_size)(), align = FN(storage_align)();
    CHECK(size > 0 && size <= HIALPHA_AERO_STORAGE_MAX_SIZE);
    CHECK(align > 0 && (align & (align - 1)) == 0 && align <= HIALPHA_AERO_STORAGE_MAX_ALIGN);
    CHECK(FN(snapshot_size)() == SNAP_SIZE);
}

static void SUFFIX(init_errors)(void) {
    static max_align_storage storage;
    unsigned char *buf = storage.bytes;
    MODEL *m = (MODEL *)buf; /* must be overwritten with NULL on error */
    size_t size = FN(storage_size)();

    CHECK_STATUS(FN(init)(0, buf, size, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(init)(0, NULL, size, &m), HIALPHA_ERR_NULL_POINTER);
    CHECK(m == NULL);
    m = (MODEL *)buf;
    CHECK_STATUS(FN(init)(0, buf, size - 1, &m), HIALPHA_ERR_STORAGE_TOO_SMALL);
    CHECK(m == NULL);
    CHECK_STATUS(FN(init)(0, buf, 0, &m), HIALPHA_ERR_STORAGE_TOO_SMALL);
    if (FN(storage_align)() > 1) {
        CHECK_STATUS(FN(init)(0, buf + 1, size + 1, &m), HIALPHA_ERR_STORAGE_MISALIGNED);
        CHECK(m == NULL);
    }
    CHECK_STATUS(FN(init)(-1, buf, size, &m), HIALPHA_ERR_INVALID_MODEL_KIND);
    CHECK_STATUS(FN(init)(HIALPHA_MODEL_KIND_COUNT, buf, size, &m),
                 HIALPHA_ERR_INVALID_MODEL_KIND);
    CHECK_STATUS(FN(init)(INT32_MAX, buf, size, &m), HIALPHA_ERR_INVALID_MODEL_KIND);
    CHECK_STATUS(FN(init)(INT32_MIN, buf, size, &m), HIALPHA_ERR_INVALID_MODEL_KIND);
    CHECK(m == NULL);
    /* A handle that was never initialised (zeroed storage) is refused. */
    memset(buf, 0, sizeof storage);
    CHECK_STATUS(FN(step)((MODEL *)buf, (REAL)0.01, 1, 0, 20, 0), HIALPHA_ERR_INVALID_HANDLE);

    m = NULL;
    CHECK_STATUS(FN(create)(0, NULL), HIALPHA_ERR_NULL_POINTER);
    m = (MODEL *)buf;
    CHECK_STATUS(FN(create)(-7, &m), HIALPHA_ERR_INVALID_MODEL_KIND);
    CHECK(m == NULL);
}

/* NULL in every pointer argument of every function that takes one. */
static void SUFFIX(null_pointers)(MODEL *m) {
    REAL r;
    HialphaModelKind kind;
    OUTPUT out;
    unsigned char snap[SNAP_SIZE];
    CHECK_STATUS(FN(deinit)(NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(destroy)(NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(kind)(NULL, &kind), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(kind)(m, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(set_tau1)(NULL, 1), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(set_tau2)(NULL, 1), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(set_reference_length_m)(NULL, 1), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(get_tau1)(NULL, &r), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(get_tau1)(m, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(get_tau2)(NULL, &r), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(get_tau2)(m, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(get_reference_length_m)(NULL, &r), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(get_reference_length_m)(m, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(reset)(NULL, 1, 0, 20, 0), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(reset_on_branch)(NULL, 1, 0, 20, 0, 1), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(step)(NULL, (REAL)0.01, 1, 0, 20, 0), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(get_output)(NULL, &out), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(get_output)(m, NULL), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(get_snapshot)(NULL, snap, SNAP_SIZE), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(get_snapshot)(m, NULL, SNAP_SIZE), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(set_snapshot)(NULL, snap, SNAP_SIZE), HIALPHA_ERR_NULL_POINTER);
    CHECK_STATUS(FN(set_snapshot)(m, NULL, SNAP_SIZE), HIALPHA_ERR_NULL_POINTER);
}

static void SUFFIX(parameters)(MODEL *m, HialphaModelKind kind) {
    static const REAL bad_length[] = {0, -1, -0.0, (REAL)NAN, (REAL)INFINITY, (REAL)-INFINITY};
    static const REAL bad_tau1[] = {-1, (REAL)-1e-30, (REAL)NAN, (REAL)INFINITY};
    static const REAL bad_tau2[] = {(REAL)NAN, (REAL)INFINITY, (REAL)-INFINITY};
    REAL c_before, tau1_before = -1, tau2_before = -1, got;
    size_t i;
    HialphaStatus tau_status = kind == HIALPHA_MODEL_STATE_SPACE ? HIALPHA_OK
                                                                 : HIALPHA_ERR_NO_SUCH_PARAMETER;

    CHECK_STATUS(FN(get_reference_length_m)(m, &c_before), HIALPHA_OK);
    CHECK(isfinite(c_before) && c_before > 0);
    /* Only the separation-lag kind has its own tau1/tau2. */
    CHECK_STATUS(FN(get_tau1)(m, &tau1_before), tau_status);
    CHECK_STATUS(FN(get_tau2)(m, &tau2_before), tau_status);
    for (i = 0; i < sizeof bad_length / sizeof bad_length[0]; i++) {
        CHECK_STATUS(FN(set_reference_length_m)(m, bad_length[i]), HIALPHA_ERR_INVALID_PARAMETER);
    }
    for (i = 0; i < sizeof bad_tau1 / sizeof bad_tau1[0]; i++) {
        CHECK_STATUS(FN(set_tau1)(m, bad_tau1[i]), HIALPHA_ERR_INVALID_PARAMETER);
    }
    for (i = 0; i < sizeof bad_tau2 / sizeof bad_tau2[0]; i++) {
        CHECK_STATUS(FN(set_tau2)(m, bad_tau2[i]), HIALPHA_ERR_INVALID_PARAMETER);
    }
    /* Refused values change nothing. */
    CHECK_STATUS(FN(get_reference_length_m)(m, &got), HIALPHA_OK);
    CHECK(got == c_before);
    if (kind == HIALPHA_MODEL_STATE_SPACE) {
        CHECK_STATUS(FN(get_tau1)(m, &got), HIALPHA_OK);
        CHECK(got == tau1_before);
        CHECK_STATUS(FN(get_tau2)(m, &got), HIALPHA_OK);
        CHECK(got == tau2_before);
    } else {
        CHECK_STATUS(FN(get_tau1)(m, &got), HIALPHA_ERR_NO_SUCH_PARAMETER);
    }

    CHECK_STATUS(FN(set_tau1)(m, (REAL)4.5), HIALPHA_OK);
    CHECK_STATUS(FN(get_tau1)(m, &got), HIALPHA_OK);
    CHECK(got == (REAL)4.5);
    CHECK_STATUS(FN(set_tau1)(m, 0), HIALPHA_OK); /* 0 is allowed: no lag */
    CHECK_STATUS(FN(set_tau1)(m, (REAL)4.5), HIALPHA_OK);
    CHECK_STATUS(FN(set_tau2)(m, (REAL)-0.5), HIALPHA_OK); /* any finite tau2 */
    CHECK_STATUS(FN(set_tau2)(m, (REAL)1.25), HIALPHA_OK);
    CHECK_STATUS(FN(get_tau2)(m, &got), HIALPHA_OK);
    CHECK(got == (REAL)1.25);
    CHECK_STATUS(FN(set_reference_length_m)(m, (REAL)0.35), HIALPHA_OK);
    CHECK_STATUS(FN(get_reference_length_m)(m, &got), HIALPHA_OK);
    CHECK(got == (REAL)0.35);
}

/* The full life of one model of `kind` in `m` (fresh from create or init). */
static void SUFFIX(life)(MODEL *m, HialphaModelKind kind) {
    HialphaModelKind got_kind = -1;
    OUTPUT out, before, a_end, b_end;
    unsigned char snap[SNAP_SIZE], snap_mid[SNAP_SIZE], bad[SNAP_SIZE];
    REAL a, q, v, d;
    int k;

    CHECK_STATUS(FN(kind)(m, &got_kind), HIALPHA_OK);
    CHECK(got_kind == kind);

    /* Before the first reset there is no initial condition. */
    CHECK_STATUS(FN(step)(m, (REAL)0.01, 1, 0, 20, 0), HIALPHA_ERR_NOT_RESET);
    CHECK_STATUS(FN(get_output)(m, &out), HIALPHA_ERR_NOT_RESET);
    CHECK_STATUS(FN(get_snapshot)(m, snap, SNAP_SIZE), HIALPHA_ERR_NOT_RESET);
    CHECK_STATUS(FN(reset)(m, (REAL)NAN, 0, 20, 0), HIALPHA_ERR_NON_FINITE_INPUT);
    CHECK_STATUS(FN(get_output)(m, &out), HIALPHA_ERR_NOT_RESET);

    SUFFIX(null_pointers)(m);
    SUFFIX(parameters)(m, kind);

    SUFFIX(flow_at)(0, &a, &q, &v, &d);
    CHECK_STATUS(FN(reset)(m, a, q, v, d), HIALPHA_OK);
    CHECK_STATUS(FN(get_output)(m, &out), HIALPHA_OK);
    CHECK(SUFFIX(finite_output)(&out));

    SUFFIX(run)(m, 1, 120);
    CHECK_STATUS(FN(get_output)(m, &before), HIALPHA_OK);
    CHECK(SUFFIX(finite_output)(&before));
    SUFFIX(snapshot)(m, snap);

    /* Refused steps: non-finite inputs in every argument, bad step sizes. */
    SUFFIX(flow_at)(120, &a, &q, &v, &d);
    CHECK_STATUS(FN(step)(m, (REAL)0.01, (REAL)NAN, q, v, d), HIALPHA_ERR_NON_FINITE_INPUT);
    CHECK_STATUS(FN(step)(m, (REAL)0.01, a, (REAL)INFINITY, v, d), HIALPHA_ERR_NON_FINITE_INPUT);
    CHECK_STATUS(FN(step)(m, (REAL)0.01, a, q, (REAL)-INFINITY, d), HIALPHA_ERR_NON_FINITE_INPUT);
    CHECK_STATUS(FN(step)(m, (REAL)0.01, a, q, v, (REAL)NAN), HIALPHA_ERR_NON_FINITE_INPUT);
    CHECK_STATUS(FN(step)(m, 0, a, q, v, d), HIALPHA_ERR_INVALID_STEP_SIZE);
    CHECK_STATUS(FN(step)(m, (REAL)-0.01, a, q, v, d), HIALPHA_ERR_INVALID_STEP_SIZE);
    CHECK_STATUS(FN(step)(m, (REAL)NAN, a, q, v, d), HIALPHA_ERR_INVALID_STEP_SIZE);
    CHECK_STATUS(FN(step)(m, (REAL)INFINITY, a, q, v, d), HIALPHA_ERR_INVALID_STEP_SIZE);
    CHECK_STATUS(FN(reset)(m, a, q, (REAL)NAN, d), HIALPHA_ERR_NON_FINITE_INPUT);
    CHECK_STATUS(FN(reset_on_branch)(m, a, (REAL)NAN, v, d, 1), HIALPHA_ERR_NON_FINITE_INPUT);
    SUFFIX(check_unchanged)(m, snap, &before);

    /* Refused snapshots: wrong size, corrupted header, wrong kind, NaN outputs. */
    CHECK_STATUS(FN(get_snapshot)(m, bad, SNAP_SIZE - 1), HIALPHA_ERR_INVALID_SNAPSHOT);
    CHECK_STATUS(FN(set_snapshot)(m, snap, SNAP_SIZE + 1), HIALPHA_ERR_INVALID_SNAPSHOT);
    CHECK_STATUS(FN(set_snapshot)(m, snap, 0), HIALPHA_ERR_INVALID_SNAPSHOT);
    memcpy(bad, snap, SNAP_SIZE);
    bad[0] ^= 0xFF;
    CHECK_STATUS(FN(set_snapshot)(m, bad, SNAP_SIZE), HIALPHA_ERR_INVALID_SNAPSHOT);
    memcpy(bad, snap, SNAP_SIZE);
    bad[6] = (unsigned char)((kind + 1) % HIALPHA_MODEL_KIND_COUNT);
    CHECK_STATUS(FN(set_snapshot)(m, bad, SNAP_SIZE), HIALPHA_ERR_INVALID_SNAPSHOT);
    memcpy(bad, snap, SNAP_SIZE);
    memset(bad + 8, 0xFF, sizeof(REAL)); /* first state field (after the 8-byte header) = NaN */
    CHECK_STATUS(FN(set_snapshot)(m, bad, SNAP_SIZE), HIALPHA_ERR_INVALID_SNAPSHOT);
    memcpy(bad, snap, SNAP_SIZE);
    bad[7] = 1; /* reserved header byte: only canonical snapshots are accepted */
    CHECK_STATUS(FN(set_snapshot)(m, bad, SNAP_SIZE), HIALPHA_ERR_INVALID_SNAPSHOT);
    memset(bad, 0, SNAP_SIZE);
    CHECK_STATUS(FN(set_snapshot)(m, bad, SNAP_SIZE), HIALPHA_ERR_INVALID_SNAPSHOT);
    SUFFIX(check_unchanged)(m, snap, &before);

    /* Snapshot round trip: the continuation after a restore repeats bit for bit. */
    SUFFIX(run)(m, 120, 200);
    CHECK_STATUS(FN(get_output)(m, &a_end), HIALPHA_OK);
    SUFFIX(snapshot)(m, snap_mid);
    CHECK_STATUS(FN(set_snapshot)(m, snap, SNAP_SIZE), HIALPHA_OK);
    SUFFIX(check_unchanged)(m, snap, &before);
    SUFFIX(run)(m, 120, 200);
    CHECK_STATUS(FN(get_output)(m, &b_end), HIALPHA_OK);
    CHECK(SUFFIX(same_output)(&a_end, &b_end));
    SUFFIX(snapshot)(m, snap);
    CHECK(memcmp(snap, snap_mid, SNAP_SIZE) == 0);

    /* A reset restarts: the same run from the same reset gives the same outputs. */
    SUFFIX(flow_at)(0, &a, &q, &v, &d);
    CHECK_STATUS(FN(reset)(m, a, q, v, d), HIALPHA_OK);
    SUFFIX(run)(m, 1, 120);
    CHECK_STATUS(FN(get_output)(m, &out), HIALPHA_OK);
    CHECK(SUFFIX(same_output)(&out, &before));
    /* The shipped models have no hysteresis block: a reset on either branch is the reset. */
    for (k = 0; k < 2; k++) {
        SUFFIX(flow_at)(0, &a, &q, &v, &d);
        CHECK_STATUS(FN(reset_on_branch)(m, a, q, v, d, k), HIALPHA_OK);
        SUFFIX(run)(m, 1, 120);
        CHECK_STATUS(FN(get_output)(m, &out), HIALPHA_OK);
        CHECK(SUFFIX(same_output)(&out, &before));
    }

    /* Extreme but finite inputs are accepted and flagged, never crash. */
    CHECK_STATUS(FN(step)(m, (REAL)0.01, 170, 5000, (REAL)0.0, -80), HIALPHA_OK);
    CHECK_STATUS(FN(get_output)(m, &out), HIALPHA_OK);
    CHECK(SUFFIX(finite_output)(&out));
    CHECK((out.flags & HIALPHA_FLAG_LOW_AIRSPEED) != 0);
    CHECK((out.flags & ~(uint32_t)(HIALPHA_FLAG_TABLE_CLAMPED | HIALPHA_FLAG_LOW_AIRSPEED |
                                   HIALPHA_FLAG_DELAY_HISTORY_SHORT |
                                   HIALPHA_FLAG_NETWORK_EXTRAPOLATED |
                                   HIALPHA_FLAG_RATE_LIMITED)) == 0);
    /* q c / (2 V) = 1e6 deg/s * c / 1 m/s is far beyond the core's reduced-rate limit. */
    CHECK_STATUS(FN(step)(m, (REAL)0.01, 10, (REAL)1e6, (REAL)0.5, 0), HIALPHA_OK);
    CHECK_STATUS(FN(get_output)(m, &out), HIALPHA_OK);
    CHECK(SUFFIX(finite_output)(&out));
    CHECK((out.flags & HIALPHA_FLAG_RATE_LIMITED) != 0);
    for (k = 0; k < 50; k++) {
        CHECK_STATUS(FN(step)(m, (REAL)1e3, (REAL)(-90 + 4 * k), 0, (REAL)300, 0), HIALPHA_OK);
    }
    CHECK_STATUS(FN(get_output)(m, &out), HIALPHA_OK);
    CHECK(SUFFIX(finite_output)(&out));
}

/* Handles are independent: interleaving two models gives what each gives alone. */
static void SUFFIX(independence)(HialphaModelKind kind) {
    MODEL *a = NULL, *b = NULL, *solo = NULL;
    OUTPUT oa, ob, os;
    int k;
    CHECK_STATUS(FN(create)(kind, &a), HIALPHA_OK);
    CHECK_STATUS(FN(create)(kind, &b), HIALPHA_OK);
    CHECK_STATUS(FN(create)(kind, &solo), HIALPHA_OK);
    CHECK_STATUS(FN(reset)(a, 2, 0, 20, 0), HIALPHA_OK);
    CHECK_STATUS(FN(reset)(b, 40, 0, 15, 0), HIALPHA_OK);
    CHECK_STATUS(FN(reset)(solo, 2, 0, 20, 0), HIALPHA_OK);
    for (k = 1; k < 100; k++) {
        REAL al, q, v, d;
        SUFFIX(flow_at)(k, &al, &q, &v, &d);
        CHECK_STATUS(FN(step)(a, (REAL)0.01, al, q, v, d), HIALPHA_OK);
        CHECK_STATUS(FN(step)(b, (REAL)0.02, 40 - al, -q, v, -d), HIALPHA_OK);
        CHECK_STATUS(FN(step)(solo, (REAL)0.01, al, q, v, d), HIALPHA_OK);
    }
    CHECK_STATUS(FN(get_output)(a, &oa), HIALPHA_OK);
    CHECK_STATUS(FN(get_output)(b, &ob), HIALPHA_OK);
    CHECK_STATUS(FN(get_output)(solo, &os), HIALPHA_OK);
    CHECK(SUFFIX(same_output)(&oa, &os));
    CHECK(!SUFFIX(same_output)(&oa, &ob));
    CHECK_STATUS(FN(destroy)(a), HIALPHA_OK);
    CHECK_STATUS(FN(destroy)(b), HIALPHA_OK);
    CHECK_STATUS(FN(destroy)(solo), HIALPHA_OK);
}

static void SUFFIX(all_kinds)(void) {
    static max_align_storage storage;
    HialphaModelKind kind;
    int available = 0;
    for (kind = 0; kind < HIALPHA_MODEL_KIND_COUNT; kind++) {
        MODEL *heap = NULL, *mine = NULL;
        OUTPUT o;
        REAL r;
        HialphaStatus s = FN(create)(kind, &heap);

        if (s == HIALPHA_ERR_MODEL_UNAVAILABLE) {
            /* Kinds the built-in model set lacks are refused the same way by both variants. */
            printf("%s: kind %d (%s) not in the built-in model set\n", FN_NAME, (int)kind,
                   hialpha_model_kind_name(kind));
            CHECK(heap == NULL);
            CHECK_STATUS(FN(init)(kind, storage.bytes, sizeof storage.bytes, &mine),
                         HIALPHA_ERR_MODEL_UNAVAILABLE);
            CHECK(mine == NULL);
            continue;
        }
        available++;

        /* Heap variant. */
        CHECK_STATUS(s, HIALPHA_OK);
        CHECK(heap != NULL);
        if (heap == NULL) continue;
        SUFFIX(life)(heap, kind);
        CHECK_STATUS(FN(deinit)(heap), HIALPHA_ERR_WRONG_ALLOCATION);
        /* A handle of the other precision is refused, not misread. */
        CHECK_STATUS(OTHER_FN(step)((OTHER_MODEL *)(void *)heap, 1, 1, 0, 20, 0),
                     HIALPHA_ERR_INVALID_HANDLE);
        CHECK_STATUS(OTHER_FN(deinit)((OTHER_MODEL *)(void *)heap), HIALPHA_ERR_INVALID_HANDLE);
        CHECK_STATUS(FN(destroy)(heap), HIALPHA_OK);

        /* Caller-storage variant: no heap involved. */
        CHECK_STATUS(FN(init)(kind, storage.bytes, sizeof storage.bytes, &mine), HIALPHA_OK);
        CHECK((void *)mine == (void *)storage.bytes);
        SUFFIX(life)(mine, kind);
        CHECK_STATUS(FN(destroy)(mine), HIALPHA_ERR_WRONG_ALLOCATION);
        CHECK_STATUS(FN(deinit)(mine), HIALPHA_OK);
        /* Dead handles are refused by every kind of call. */
        CHECK_STATUS(FN(deinit)(mine), HIALPHA_ERR_INVALID_HANDLE);
        CHECK_STATUS(FN(step)(mine, (REAL)0.01, 1, 0, 20, 0), HIALPHA_ERR_INVALID_HANDLE);
        CHECK_STATUS(FN(get_output)(mine, &o), HIALPHA_ERR_INVALID_HANDLE);
        CHECK_STATUS(FN(get_reference_length_m)(mine, &r), HIALPHA_ERR_INVALID_HANDLE);
        CHECK_STATUS(FN(set_tau1)(mine, 1), HIALPHA_ERR_INVALID_HANDLE);
        CHECK_STATUS(FN(destroy)(mine), HIALPHA_ERR_INVALID_HANDLE);

        SUFFIX(independence)(kind);
    }
    /* The shipped set has at least the quasi-steady and the state-space model. */
    CHECK(available >= 2);
}

static void SUFFIX(all)(void) {
    SUFFIX(sizes)();
    SUFFIX(init_errors)();
    SUFFIX(all_kinds)();
}
