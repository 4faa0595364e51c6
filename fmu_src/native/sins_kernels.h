/* The per-step inner loops, compiled for several instruction sets and chosen at run time.
 *
 * sins_kernels_body.h is compiled once per instruction set, with vectors of that set's
 * width: on x86-64 with GCC 12 or later for x86-64-v4 (AVX-512), x86-64-v3 (AVX2 + FMA)
 * and the baseline (SSE2), and each call runs the best one the CPU supports (the CPU's features as
 * GCC's __builtin_cpu_supports reports them, OS support for the registers included);
 * elsewhere once, for the compiler's target. The versions differ only in the last bits
 * (fused multiply-adds, sums in another order), never in the algorithm.
 *
 * Row-padded operands: a column or row of SINS_PADDED doubles holds a model vector (at most
 * SINS_MAX_STATES entries) in whole vectors, with zeros after it. */
#ifndef SINS_KERNELS_H
#define SINS_KERNELS_H

#include <stdint.h>

#include "sins_memory.h"
#include "sins_model.h"

/* SINS_MAX_STATES rounded up to whole row groups (a multiple of every vector width) */
#define SINS_PADDED ((SINS_MAX_STATES + SINS_ROW_GROUP - 1) / SINS_ROW_GROUP * SINS_ROW_GROUP)
#define SINS_BLOCK 128 /* steps per covariance block (sins_covariance.h) */

#define SINS_ROW_GROUP 8                             /* rows of a column stored together */
#define SINS_ROW_GROUPS (SINS_PADDED / SINS_ROW_GROUP) /* 4 for 27 states */
/* row-group ranges [first, last], 0 <= first <= last < SINS_ROW_GROUPS (10 for 4 groups) */
#define SINS_SAMPLE_CLASSES (SINS_ROW_GROUPS * (SINS_ROW_GROUPS + 1) / 2)
#define SINS_SAMPLE_COLUMNS (2 * SINS_MAX_STATES + SINS_N_INPUTS)

/* The sample step's matrix [Phi Gamma S] by columns, each column stored only over the
 * row groups from its first to its last nonzero row (most columns of the 27-state model
 * are zero in one or two of the four groups). Columns are sorted by that range (class q:
 * the ranges in the order (0,0) (0,1) (0,2) (0,3) (1,1) (1,2) (1,3) (2,2) (2,3) (3,3)),
 * and within a class those of [Phi Gamma] come first. */
typedef struct {
    int count[SINS_SAMPLE_CLASSES];      /* columns of each class */
    int mean_count[SINS_SAMPLE_CLASSES]; /* of which from [Phi Gamma] */
    int start[SINS_SAMPLE_CLASSES];      /* first column of each class, in source */
    int data_start[SINS_SAMPLE_CLASSES]; /* first double of each class, in data */
    int source[SINS_SAMPLE_COLUMNS];     /* index in [z; u; n] of each column */
    double data[SINS_SAMPLE_COLUMNS * SINS_PADDED] SINS_ALIGNED;
} SinsSampleColumns;

/* z_next[0 .. SINS_PADDED-1] = sum over the columns k of m (those of [Phi Gamma] only when
 * with_noise is 0) of v[source[k]] times column k (rows outside its range are zero). */
void sins_kernel_sample(const SinsSampleColumns *m, int with_noise, const double *v,
                        double *z_next);

/* out = a b for n x n matrices with row stride SINS_PADDED (zeros after column n), over
 * the nonzeros of a: row i's are the columns col[start[i] .. start[i+1]-1]. Writes whole
 * padded rows of out (zeros after column n, as b has). */
void sins_kernel_sparse_rows(int n, const double *a, const int *start, const int *col,
                             const double *b, double *out);

#define SINS_SIGMA_CHUNK 64 /* steps of a block_sigmas call: whole chunks of every set */

/* For each of m rows r and step first <= j < first + steps of a block (first and steps
 * multiples of SINS_SIGMA_CHUNK, first + steps <= SINS_BLOCK), the quadratic form
 * variance[r][j] = q_diag[r][j] + sum over c <= k of w[c][k] a_c a_k, with
 * a = a_rows + r SINS_MAX_STATES SINS_BLOCK and a_c its row c (the SINS_BLOCK steps of
 * entry c), for the n x n upper triangle w (row-major, stride n; zeros below the diagonal):
 * over the full rows dense[0 .. dense_count-1] (ascending) and the diagonal-only rows
 * diagonal[0 .. diagonal_count-1], which together cover every row with a nonzero.
 * Writes out[r SINS_BLOCK + j] = sqrt(|variance|) (a row's steps together, so that the
 * square roots are vector ones). */
void sins_kernel_block_sigmas(int n, int m, const double *w, const int *dense, int dense_count,
                              const int *diagonal, int diagonal_count, const double *a_rows,
                              const double *q_diag, int first, int steps, double *out);

#define SINS_NORMAL_BLOCKS 16 /* Philox blocks per sins_kernel_normals call, at most */

/* The 4 x blocks normals of Philox blocks first_block .. first_block + blocks - 1 of the
 * stream of seed (blocks <= SINS_NORMAL_BLOCKS), in stream order into out: block b's
 * words (w0, w1, w2, w3) are the Box-Muller pairs (w0, w1) and (w2, w3) (sins_philox.h).
 * log, cos and sin are our own (the fdlibm kernels, whose polynomials are accurate to
 * < 1 ulp on the reduced ranges), because libm's scalar calls cost more than the rest of a
 * model step; the reductions are exact (log from the bits of u, the angle in turns before
 * it is multiplied by 2 pi). */
void sins_kernel_normals(uint64_t seed, uint64_t first_block, unsigned blocks, double *out);

/* The baseline kernels' log u and cos, sin of 2 pi u, for u = m 2^-53, 1 <= m <= 2^53
 * (for tests against libm). */
double sins_kernel_log_u53(uint64_t m);
void sins_kernel_sincos_turns_u53(uint64_t m, double *cosine, double *sine);

/* Instruction sets: the versions built and the one in use. */
enum { SINS_ISA_BASELINE = 0, SINS_ISA_X86_64_V3 = 3, SINS_ISA_X86_64_V4 = 4 };

/* The version the kernels run: the best supported, or the one forced. */
int sins_kernel_isa(void);

/* Force a version (for tests; -1 = choose by the CPU again). Returns 0, or -1 when that
 * version is not built or the CPU cannot run it. Not for concurrent use. */
int sins_kernel_force_isa(int isa);

#endif
