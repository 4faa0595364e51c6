/* Covariance of one run, P+ = Phi P Phi^T + Qd, propagated a block of steps at a time: a
 * port of fmu_src/sinsfmu/covariance.py (the same algebra and restorable state; blocks of
 * SINS_BLOCK = 128 steps where Python's are 64: of 64, 128 and 256, 128 gave the fastest
 * 27-state run of 18000 steps, operator build included, in benchmarks/native/bench_step.c;
 * 256 is 2.5 % faster on much longer runs, with twice the memory).
 *
 * While the step size h repeats, P after j more steps is A_j P0 A_j^T + Q_j with
 * A_j = Phi^j and Q_j = sum_{i<j} Phi^i Qd Phi^iT (exact algebra). The outputs need only
 * the variances of the navigation errors, so a block of SINS_BLOCK steps needs, per row r
 * and step j, the quadratic form a P0 a^T of the row a = A_j[r]: computed for a chunk of
 * SINS_SIGMA_CHUNK steps at once as the block reaches it, the steps in the vector lanes,
 * over the rows of P0 with an off-diagonal entry in full and over the diagonal alone for
 * the others (the sensor states are mutually uncorrelated, so most of P0 is zero). The
 * block's rows of A_j and diagonals of Q_j are computed once per step size from those rows
 * alone, and A, Q of the whole block by doubling. States that the rows
 * cannot tell apart share one coordinate: two states whose columns of Phi are equal outside
 * their own rows, with equal diagonal entries and no coupling between them (a turn-on bias
 * and the random walk of the same sensor axis), have equal entries in every A_j[r], so
 * a P0 a^T is the same form over the merged states with P0 summed over each group (exact
 * algebra; it saves a quarter of the work of the 27-state model). The full P is formed at
 * the block's end and when asked for.
 *
 * A block starts when a step size is used twice in a row; any other step size takes one
 * ordinary step. The block depends only on its origin P0, h and the offset in it, so those
 * (with the last step size) restore a run that continues bit for bit. The structure holds
 * no pointers: copying it copies the covariance. Its matrices are n x n with row stride
 * SINS_PADDED and zeros after column n (whole vectors for the kernels); the functions take
 * and give plain n x n ones. */
#ifndef SINS_COVARIANCE_H
#define SINS_COVARIANCE_H

#include "sins_discretize.h"
#include "sins_kernels.h"

/* Step sizes whose block operators are kept (about 300 kB each): a master that rotates
 * through more repeated step sizes rebuilds them, about 0.2 ms each. */
#define SINS_BLOCK_CACHE 4

/* Nonzeros of an n x n matrix by rows: columns col[start[i] .. start[i+1]-1] of row i. */
typedef struct {
    int start[SINS_MAX_STATES + 1];
    int col[SINS_MAX_STATES * SINS_MAX_STATES];
} SinsPattern;

/* A_j rows and Q_j diagonals for j = 1 .. SINS_BLOCK, and A, Q of the whole block, for
 * one step size (with its Phi and Qd, from which any A_j, Q_j is recomputed). */
typedef struct {
    double step;                                                 /* h [s]; 0 = empty slot */
    double phi[SINS_MAX_STATES * SINS_PADDED];
    double qd[SINS_MAX_STATES * SINS_PADDED];
    int groups;                  /* merged coordinates */
    int group[SINS_MAX_STATES];  /* the coordinate of each state */
    int member[SINS_MAX_STATES]; /* a state of each coordinate (its first) */
    /* entry e = c n + c2 (c <= c2) of P0 adds factor[e] P0[e] to merged entry slot[e] */
    int slot[SINS_MAX_STATES * SINS_MAX_STATES];
    double factor[SINS_MAX_STATES * SINS_MAX_STATES];
    double a_rows[SINS_N_ERROR * SINS_MAX_STATES * SINS_BLOCK] SINS_ALIGNED; /* [r][g][j-1] */
    double q_diag[SINS_N_ERROR * SINS_BLOCK];                   /* [r][j - 1] */
    double a_end[SINS_MAX_STATES * SINS_PADDED]; /* Phi^SINS_BLOCK */
    double q_end[SINS_MAX_STATES * SINS_PADDED]; /* Q_SINS_BLOCK */
    SinsPattern a_end_pattern;
} SinsBlockOperators;

typedef struct {
    int n;                      /* states */
    int m;                      /* rows whose 1-sigma is kept */
    int rows[SINS_N_ERROR];     /* their state indices */
    double base[SINS_MAX_STATES * SINS_PADDED]; /* P0: origin of the running block */
    double last_step;           /* h of the last step [s]; 0 = none */
    int offset;                 /* steps taken in the running block, 0 .. SINS_BLOCK */
    int block_slot;             /* operators of the running block, -1 when none runs */
    int next_slot;              /* slot the next new step size takes */
    unsigned long builds;       /* block operators computed (for tests of the cache) */
    SinsBlockOperators ops[SINS_BLOCK_CACHE];
    /* [r][j - 1] of the running block: at least the current step's chunk */
    double sigma_stack[SINS_N_ERROR * SINS_BLOCK];
    /* the running block's quadratic forms (sins_kernel_block_sigmas's w, dense, diagonal) */
    double weights[SINS_MAX_STATES * SINS_MAX_STATES];
    int dense[SINS_MAX_STATES], diagonal[SINS_MAX_STATES], dense_count, diagonal_count;
    double sigma_base[SINS_N_ERROR];               /* of the base itself */
    double work[6][SINS_MAX_STATES * SINS_PADDED]; /* scratch */
} SinsCovariance;

/* Set up for n states and the m rows rows[0 .. m-1]; no block operators yet. */
void sins_covariance_init(SinsCovariance *c, int n, const int *rows, int m);

/* Start again from p0 (n x n, row-major); block operators are kept. */
void sins_covariance_reset(SinsCovariance *c, const double *p0);

/* Advance by one step of d->step with d's Phi and Qd. */
void sins_covariance_step(SinsCovariance *c, const SinsDiscretisation *d);

/* The 1-sigma of row rows[r] now (r < m). */
double sins_covariance_sigma(const SinsCovariance *c, int r);

/* The current P into out (n x n; out must not be c->work). */
void sins_covariance_matrix(SinsCovariance *c, double *out);

/* The origin P0 of the running block (P itself when none runs) into out (n x n). */
void sins_covariance_origin(const SinsCovariance *c, double *out);

/* The step size of the running block [s], 0 when none runs. */
double sins_covariance_block_step(const SinsCovariance *c);

/* Restore: P0 = origin (n x n), offset steps into a block of the step size of block (its
 * discretisation; ignored when offset is 0), and the last step size. The caller checks
 * 0 <= offset <= SINS_BLOCK. */
void sins_covariance_restore(SinsCovariance *c, const double *origin, int offset,
                             double last_step, const SinsDiscretisation *block);

#endif
