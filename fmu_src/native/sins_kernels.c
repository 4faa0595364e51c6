/* The kernels of sins_kernels_body.h for each instruction set, and the choice among them. */
#include "sins_kernels.h"

#include <math.h>
#include <string.h>

#include "sins_model.h"
#include "sins_philox.h"

typedef char padded_rows_hold_the_states[SINS_PADDED >= SINS_MAX_STATES ? 1 : -1];
typedef char blocks_are_whole_sigma_chunks[SINS_BLOCK % SINS_SIGMA_CHUNK == 0 ? 1 : -1];

static const uint64_t PHILOX_M0 = 0xD2E7470EE14C6C93ULL, PHILOX_M1 = 0xCA5A826395121157ULL;
static const uint64_t PHILOX_W0 = 0x9E3779B97F4A7C15ULL, PHILOX_W1 = 0xBB67AE8584CAA73BULL;
static const double TWO_52 = 4503599627370496.0;
static const double TWO_M53 = 1.0 / 9007199254740992.0;
static const double TAU = 6.283185307179586; /* float64 2 pi, as Python's math.tau */
/* fdlibm e_log.c */
static const double LN2_HI = 6.93147180369123816490e-01, LN2_LO = 1.90821492927058770002e-10;
static const double LG1 = 6.666666666666735130e-01, LG2 = 3.999999999940941908e-01,
                    LG3 = 2.857142874366239149e-01, LG4 = 2.222219843214978396e-01,
                    LG5 = 1.818357216161805012e-01, LG6 = 1.531383769920937332e-01,
                    LG7 = 1.479819860511658591e-01;
/* fdlibm k_sin.c and k_cos.c, on [-pi/4, pi/4] */
static const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                    S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                    S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
static const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                    C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                    C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;

#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12 && defined(__x86_64__) && \
    !defined(SINS_NO_MULTIVERSION)
#define SINS_MULTIVERSION 1

#pragma GCC push_options
#pragma GCC target("arch=x86-64-v4")
#define SINS_KERNEL(name) v4_##name
#define SINS_LANE_BYTES 64
#define SINS_SAMPLE_SETS 2
#define SINS_SIGMA_ROWS 3   /* 3 x 8 accumulators + 4 of the 32 registers */
#define SINS_SIGMA_GROUPS 8
#define SINS_IN_REGISTER(x) __asm__("" : "+v"(x))
#define SINS_CONVERTS_INT64 1 /* AVX-512DQ vcvtqq2pd */
#include "sins_kernels_body.h"
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("arch=x86-64-v3")
#define SINS_KERNEL(name) v3_##name
#define SINS_LANE_BYTES 32
#define SINS_SAMPLE_SETS 1
#define SINS_SIGMA_ROWS 2   /* 2 x 4 accumulators + 3 of the 16 registers (3 rows spill) */
#define SINS_SIGMA_GROUPS 4
#define SINS_IN_REGISTER(x) __asm__("" : "+x"(x))
#define SINS_CONVERTS_INT64 0
#include "sins_kernels_body.h"
#pragma GCC pop_options
#else
#define SINS_MULTIVERSION 0
#endif

#define SINS_KERNEL(name) baseline_##name
#if defined(__GNUC__)
#define SINS_LANE_BYTES 16
#else
#define SINS_LANE_BYTES 8
#endif
#define SINS_SAMPLE_SETS 1
#define SINS_SIGMA_ROWS 2
#define SINS_SIGMA_GROUPS 4
#if defined(__GNUC__) && defined(__x86_64__)
#define SINS_IN_REGISTER(x) __asm__("" : "+x"(x))
#else
#define SINS_IN_REGISTER(x) ((void)0)
#endif
#define SINS_CONVERTS_INT64 0
#include "sins_kernels_body.h"

static int forced_isa = -1;

static int cpu_runs(int isa)
{
#if SINS_MULTIVERSION
    /* libgcc's constructor has read the CPU's features when the library was loaded */
    if (isa == SINS_ISA_X86_64_V4) {
        return __builtin_cpu_supports("x86-64-v4") != 0;
    }
    if (isa == SINS_ISA_X86_64_V3) {
        return __builtin_cpu_supports("x86-64-v3") != 0;
    }
#endif
    return isa == SINS_ISA_BASELINE;
}

int sins_kernel_isa(void)
{
    if (forced_isa >= 0) {
        return forced_isa;
    }
    return cpu_runs(SINS_ISA_X86_64_V4)   ? SINS_ISA_X86_64_V4
           : cpu_runs(SINS_ISA_X86_64_V3) ? SINS_ISA_X86_64_V3
                                          : SINS_ISA_BASELINE;
}

int sins_kernel_force_isa(int isa)
{
    if (isa >= 0 && !cpu_runs(isa)) {
        return -1;
    }
    forced_isa = isa;
    return 0;
}

#if SINS_MULTIVERSION
#define DISPATCH(name, args)                                                                   \
    switch (sins_kernel_isa()) {                                                              \
    case SINS_ISA_X86_64_V4:                                                                  \
        v4_##name args;                                                                       \
        return;                                                                               \
    case SINS_ISA_X86_64_V3:                                                                  \
        v3_##name args;                                                                       \
        return;                                                                               \
    default:                                                                                  \
        baseline_##name args;                                                                 \
    }
#else
#define DISPATCH(name, args) baseline_##name args;
#endif

void sins_kernel_sample(const SinsSampleColumns *m, int with_noise, const double *v,
                        double *z_next)
{
    DISPATCH(sample, (m, with_noise, v, z_next))
}

void sins_kernel_sparse_rows(int n, const double *a, const int *start, const int *col,
                             const double *b, double *out)
{
    DISPATCH(sparse_rows, (n, a, start, col, b, out))
}

void sins_kernel_block_sigmas(int n, int m, const double *w, const int *dense, int dense_count,
                              const int *diagonal, int diagonal_count, const double *a_rows,
                              const double *q_diag, int first, int steps, double *out)
{
    DISPATCH(block_sigmas, (n, m, w, dense, dense_count, diagonal, diagonal_count, a_rows,
                            q_diag, first, steps, out))
}

void sins_kernel_normals(uint64_t seed, uint64_t first_block, unsigned blocks, double *out)
{
    DISPATCH(normals, (seed, first_block, blocks, out))
}

void sins_philox4x64_10(const uint64_t ctr[4], const uint64_t key[2], uint64_t out[4])
{
    uint64_t c[4];
    memcpy(c, ctr, sizeof c);
    baseline_philox(c, key[0], key[1]);
    memcpy(out, c, sizeof c);
}

double sins_kernel_log_u53(uint64_t m)
{
    return baseline_log_uniform((double)m * TWO_M53);
}

void sins_kernel_sincos_turns_u53(uint64_t m, double *cosine, double *sine)
{
    baseline_sincos_turns((double)m * TWO_M53, cosine, sine);
}
