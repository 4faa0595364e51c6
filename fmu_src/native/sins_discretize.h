/* Exact zero-order-hold discretisation of the error model (DESIGN 3.4), a port of
 * fmu_src/sinsfmu/discretize.py:
 *  - Phi = expm(F h), Gamma = int_0^h expm(F s) ds B, from one exponential of the augmented
 *    matrix [[F, B], [0, 0]] h (inputs held over the step);
 *  - Qd by Van Loan: expm([[-F, Qc], [0, F^T]] h) = [[., M12], [0, M22]], Qd = Phi M12,
 *    with Qc scaled to O(1) first (Van Loan is linear in Qc) and symmetrised after;
 *  - S with S S^T = Qd by sins_psd_sqrt, exact when Qd is singular. */
#ifndef SINS_DISCRETIZE_H
#define SINS_DISCRETIZE_H

#include "sins_kernels.h"
#include "sins_memory.h"
#include "sins_model.h"

/* Relative Cholesky pivot below which a direction of Qd is treated as noise-free. */
#define SINS_PIVOT_TOLERANCE 1e-12


typedef struct {
    double step; /* h [s] */
    double phi[SINS_MAX_STATES * SINS_MAX_STATES];
    double gamma[SINS_MAX_STATES * SINS_N_INPUTS]; /* stride SINS_N_INPUTS */
    double qd[SINS_MAX_STATES * SINS_MAX_STATES];
    double sqrt_qd[SINS_MAX_STATES * SINS_MAX_STATES]; /* lower triangular */
    SinsSampleColumns sample; /* [Phi Gamma S] for the sample step z+ = [Phi Gamma S] v */
} SinsDiscretisation;

/* Lower-triangular s (n x n) with s s^T = q for symmetric positive semi-definite q:
 * Cholesky, in natural order, of the correlation form D^-1 q D^-1 (D = sqrt(diag q)); a
 * pivot <= tolerance leaves its column zero; no jitter (discretize.psd_sqrt). */
void sins_psd_sqrt(int n, const double *q, double *s, double pivot_tolerance);

/* Discretise sys for the step h [s] (finite, > 0). Returns 0, or -1 on failure
 * (allocation, singular Pade denominator). */
int sins_discretise(const SinsSystem *sys, double h, SinsDiscretisation *out);

#endif
