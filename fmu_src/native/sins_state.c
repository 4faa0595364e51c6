/* Serialization of the instance state, versioned little-endian layout (see sins_state.h). */
#include "sins_state.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char MAGIC[16] = {'S', 'i', 'n', 's', 'E', 'r', 'r', 'o',
                               'r', 's', 'N', 'a', 't', 'i', 'v', 'e'};

static void put_u32(unsigned char *p, uint32_t v)
{
    int i;
    for (i = 0; i < 4; ++i) {
        p[i] = (unsigned char)(v >> (8 * i));
    }
}

static void put_u64(unsigned char *p, uint64_t v)
{
    int i;
    for (i = 0; i < 8; ++i) {
        p[i] = (unsigned char)(v >> (8 * i));
    }
}

static void put_f64(unsigned char *p, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    put_u64(p, bits);
}

static uint32_t get_u32(const unsigned char *p)
{
    uint32_t v = 0;
    int i;
    for (i = 3; i >= 0; --i) {
        v = (v << 8) | p[i];
    }
    return v;
}

static uint64_t get_u64(const unsigned char *p)
{
    uint64_t v = 0;
    int i;
    for (i = 7; i >= 0; --i) {
        v = (v << 8) | p[i];
    }
    return v;
}

static double get_f64(const unsigned char *p)
{
    const uint64_t bits = get_u64(p);
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

static size_t size_for(uint32_t n)
{
    return SINS_STATE_HEADER + 8u * ((size_t)n + (size_t)n * n);
}

size_t sins_state_size(const SinsModel *m)
{
    return size_for(m->has_run ? (uint32_t)m->run.sys.n : 0u);
}

void sins_state_write(const SinsModel *m, unsigned char *buf)
{
    const uint32_t n = m->has_run ? (uint32_t)m->run.sys.n : 0u;
    SinsParams params = m->params;
    unsigned i;
    memcpy(buf + SINS_STATE_AT_MAGIC, MAGIC, sizeof MAGIC);
    put_u32(buf + SINS_STATE_AT_VERSION, SINS_STATE_VERSION);
    put_u32(buf + SINS_STATE_AT_SIZE, (uint32_t)size_for(n));
    put_u32(buf + SINS_STATE_AT_PHASE, m->phase);
    put_u32(buf + SINS_STATE_AT_N, n);
    for (i = 0; i < SINS_N_INTEGER_PARAMS; ++i) {
        const unsigned vr = sins_integer_vrs[i];
        put_u32(buf + SINS_STATE_AT_INTEGERS + 4 * i,
                (uint32_t)*sins_int_parameter(&params, vr, sins_parameters[vr].type));
    }
    for (i = 0; i < SINS_N_REAL_PARAMS; ++i) {
        put_f64(buf + SINS_STATE_AT_REALS + 8 * i, *sins_real_parameter(&params, sins_real_vrs[i]));
    }
    for (i = 0; i < SINS_N_INPUT_VARS; ++i) {
        put_f64(buf + SINS_STATE_AT_INPUTS + 8 * i, m->inputs[i]);
    }
    put_f64(buf + SINS_STATE_AT_TIME, m->has_run ? m->run.time : 0.0);
    put_u64(buf + SINS_STATE_AT_STEPS, m->has_run ? m->run.steps : 0u);
    put_u64(buf + SINS_STATE_AT_NORMALS, m->has_run ? m->run.normals.position : 0u);
    for (i = 0; i < SINS_N_INPUTS; ++i) {
        put_f64(buf + SINS_STATE_AT_EXTERNAL + 8 * i, m->has_run ? m->run.external[i] : 0.0);
    }
    for (i = 0; i < n; ++i) {
        put_f64(buf + SINS_STATE_HEADER + 8 * i, sins_stepper_states(&m->run)[i]);
    }
    if (m->has_run) {
        const SinsCovariance *c = &m->run.covariance;
        const double *origin = sins_covariance_origin(c);
        put_f64(buf + SINS_STATE_AT_BLOCK_STEP, sins_covariance_block_step(c));
        put_f64(buf + SINS_STATE_AT_LAST_STEP, c->last_step);
        put_u64(buf + SINS_STATE_AT_BLOCK_OFFSET, (uint64_t)c->offset);
        for (i = 0; i < n * n; ++i) {
            put_f64(buf + SINS_STATE_HEADER + 8 * (n + i), origin[i]);
        }
    } else {
        memset(buf + SINS_STATE_AT_BLOCK_STEP, 0, SINS_STATE_HEADER - SINS_STATE_AT_BLOCK_STEP);
    }
}

static int fail(char *msg, size_t size, const char *reason)
{
    snprintf(msg, size, "%s", reason);
    return -1;
}

int sins_state_check(const unsigned char *buf, size_t size, char *msg, size_t msg_size)
{
    uint32_t n;
    size_t i;
    if (buf == NULL || size < SINS_STATE_HEADER || memcmp(buf, MAGIC, sizeof MAGIC) != 0) {
        return fail(msg, msg_size, "not a SinsErrors native FMU state (magic missing)");
    }
    if (get_u32(buf + SINS_STATE_AT_VERSION) != SINS_STATE_VERSION) {
        snprintf(msg, msg_size, "unsupported state version %u (expected %u)",
                 (unsigned)get_u32(buf + SINS_STATE_AT_VERSION), SINS_STATE_VERSION);
        return -1;
    }
    n = get_u32(buf + SINS_STATE_AT_N);
    /* n (n + 1) <= (size - header) / 8 first: size_for(n) cannot overflow */
    if ((size - SINS_STATE_HEADER) / 8u / ((size_t)n + 1u) < n ||
        get_u32(buf + SINS_STATE_AT_SIZE) != size_for(n) || size != size_for(n)) {
        return fail(msg, msg_size, "malformed state: size does not match its header");
    }
    if (get_u32(buf + SINS_STATE_AT_PHASE) < 1 || get_u32(buf + SINS_STATE_AT_PHASE) > 4) {
        return fail(msg, msg_size, "malformed state: unknown life-cycle phase");
    }
    for (i = SINS_STATE_AT_REALS; i < size; i += 8) {
        if (i != SINS_STATE_AT_BLOCK_OFFSET && !isfinite(get_f64(buf + i))) { /* an integer */
            return fail(msg, msg_size, "malformed state: non-finite value");
        }
    }
    {
        const double block_step = get_f64(buf + SINS_STATE_AT_BLOCK_STEP);
        const double last_step = get_f64(buf + SINS_STATE_AT_LAST_STEP);
        const uint64_t offset = get_u64(buf + SINS_STATE_AT_BLOCK_OFFSET);
        if (block_step < 0.0 || last_step < 0.0 || offset > SINS_BLOCK ||
            (offset > 0) != (block_step > 0.0)) {
            return fail(msg, msg_size, "malformed state: covariance block fields");
        }
    }
    return 0;
}

int sins_state_read(SinsModel *m, const unsigned char *buf, size_t size, char *msg,
                    size_t msg_size)
{
    SinsModel *next;
    uint32_t n;
    unsigned i;
    char why[256];
    if (sins_state_check(buf, size, msg, msg_size) != 0) {
        return -1;
    }
    n = get_u32(buf + SINS_STATE_AT_N);
    next = sins_alloc(sizeof *next);
    if (next == NULL) {
        snprintf(msg, msg_size, "out of memory restoring the state");
        return -2;
    }
    next->phase = get_u32(buf + SINS_STATE_AT_PHASE);
    next->params = m->params;
    for (i = 0; i < SINS_N_INTEGER_PARAMS; ++i) {
        const unsigned vr = sins_integer_vrs[i];
        *sins_int_parameter(&next->params, vr, sins_parameters[vr].type) =
            (int)get_u32(buf + SINS_STATE_AT_INTEGERS + 4 * i);
    }
    for (i = 0; i < SINS_N_REAL_PARAMS; ++i) {
        *sins_real_parameter(&next->params, sins_real_vrs[i]) =
            get_f64(buf + SINS_STATE_AT_REALS + 8 * i);
    }
    for (i = 0; i < SINS_N_INPUT_VARS; ++i) {
        next->inputs[i] = get_f64(buf + SINS_STATE_AT_INPUTS + 8 * i);
    }
    next->has_run = n > 0;
    if (next->has_run) {
        double ext[SINS_N_INPUTS];
        if (sins_params_validate(&next->params, why, sizeof why) != 0) {
            sins_release(next);
            snprintf(msg, msg_size, "malformed state: invalid parameters (%s)", why);
            return -1;
        }
        /* same model: keep its discretisation cache */
        const int same = m->has_run &&
                         memcmp(&m->run.params, &next->params, sizeof next->params) == 0;
        double *values; /* z, then the origin P0 */
        if ((same ? sins_stepper_clone(&next->run, &m->run)
                  : sins_stepper_init(&next->run, &next->params)) != 0) {
            sins_release(next);
            snprintf(msg, msg_size, "out of memory restoring the state");
            return -2;
        }
        if ((uint32_t)next->run.sys.n != n) {
            sins_stepper_release(&next->run);
            sins_release(next);
            return fail(msg, msg_size,
                        "state belongs to a model with different states (other parameters)");
        }
        values = malloc(((size_t)n + (size_t)n * n) * sizeof *values);
        if (values == NULL) {
            sins_stepper_release(&next->run);
            sins_release(next);
            snprintf(msg, msg_size, "out of memory restoring the state");
            return -2;
        }
        for (i = 0; i < n + n * n; ++i) {
            values[i] = get_f64(buf + SINS_STATE_HEADER + 8 * i);
        }
        sins_stepper_set_states(&next->run, values);
        {
            const double block_step = get_f64(buf + SINS_STATE_AT_BLOCK_STEP);
            const SinsDiscretisation *block = NULL;
            if (block_step > 0.0 &&
                (block = sins_stepper_discretisation(&next->run, block_step)) == NULL) {
                free(values);
                sins_stepper_release(&next->run);
                sins_release(next);
                return fail(msg, msg_size, "state's step size cannot be discretised");
            }
            sins_covariance_restore(&next->run.covariance, values + n,
                                    (int)get_u64(buf + SINS_STATE_AT_BLOCK_OFFSET),
                                    get_f64(buf + SINS_STATE_AT_LAST_STEP), block);
        }
        free(values);
        next->run.time = get_f64(buf + SINS_STATE_AT_TIME);
        next->run.steps = get_u64(buf + SINS_STATE_AT_STEPS);
        sins_normals_seek(&next->run.normals, get_u64(buf + SINS_STATE_AT_NORMALS));
        for (i = 0; i < SINS_N_INPUTS; ++i) {
            ext[i] = get_f64(buf + SINS_STATE_AT_EXTERNAL + 8 * i);
        }
        sins_stepper_set_external(&next->run, ext);
    }
    if (next->has_run) {
        sins_stepper_release(&m->run); /* next->run has its own arena */
        memcpy(m, next, sizeof *m);
    } else {
        /* no run to copy: keep the (large) run buffer of m untouched */
        m->phase = next->phase;
        m->params = next->params;
        memcpy(m->inputs, next->inputs, sizeof m->inputs);
        m->has_run = 0;
    }
    sins_release(next);
    return 0;
}
