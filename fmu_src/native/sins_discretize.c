/* Phi, Gamma, Qd and sqrt(Qd) for one step size (see sins_discretize.h). */
#include "sins_discretize.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sins_expm.h"

void sins_psd_sqrt(int n, const double *q, double *s, double pivot_tolerance)
{
    double scale[SINS_MAX_STATES], inv[SINS_MAX_STATES];
    double c[SINS_MAX_STATES * SINS_MAX_STATES];
    double lower[SINS_MAX_STATES * SINS_MAX_STATES];
    int i, j, k;
    for (i = 0; i < n; ++i) {
        const double d = q[i * n + i];
        scale[i] = sqrt(d > 0.0 ? d : 0.0);
        inv[i] = scale[i] > 0.0 ? 1.0 / scale[i] : 0.0;
    }
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            c[i * n + j] = q[i * n + j] * inv[i] * inv[j];
            lower[i * n + j] = 0.0;
        }
    }
    for (j = 0; j < n; ++j) {
        double pivot, root;
        if (scale[j] == 0.0) {
            continue;
        }
        pivot = c[j * n + j];
        {
            double dot = 0.0;
            for (k = 0; k < j; ++k) {
                dot += lower[j * n + k] * lower[j * n + k];
            }
            pivot -= dot;
        }
        if (pivot <= pivot_tolerance) {
            continue;
        }
        root = sqrt(pivot);
        lower[j * n + j] = root;
        for (i = j + 1; i < n; ++i) {
            double dot = 0.0;
            for (k = 0; k < j; ++k) {
                dot += lower[i * n + k] * lower[j * n + k];
            }
            lower[i * n + j] = (c[i * n + j] - dot) / root;
        }
    }
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            s[i * n + j] = lower[i * n + j] * scale[i];
        }
    }
}

/* Entry (i, k) of [Phi Gamma S]. */
static double transition_entry(int n, const SinsDiscretisation *d, int i, int k)
{
    if (k < n) {
        return d->phi[i * n + k];
    }
    if (k < n + SINS_N_INPUTS) {
        return d->gamma[i * SINS_N_INPUTS + (k - n)];
    }
    return d->sqrt_qd[i * n + (k - n - SINS_N_INPUTS)];
}

/* The class (sins_kernels.h) of the row-group range [first, last]: ranges ordered by first,
 * then last; the ranges starting before group f number f G - f (f - 1) / 2. */
static int sample_class(int first, int last)
{
    return first * SINS_ROW_GROUPS - first * (first - 1) / 2 + (last - first);
}

/* [Phi Gamma S] into d->sample: the nonzero columns by class, [Phi Gamma] first in each. */
static void pack_sample_columns(int n, SinsDiscretisation *d)
{
    SinsSampleColumns *m = &d->sample;
    int first[SINS_SAMPLE_COLUMNS], last[SINS_SAMPLE_COLUMNS];
    int k, i, q, g, column = 0, offset = 0;
    for (k = 0; k < 2 * n + SINS_N_INPUTS; ++k) {
        first[k] = -1;
        for (i = 0; i < n; ++i) {
            if (transition_entry(n, d, i, k) != 0.0) {
                first[k] = first[k] < 0 ? i / SINS_ROW_GROUP : first[k];
                last[k] = i / SINS_ROW_GROUP;
            }
        }
    }
    for (q = 0; q < SINS_SAMPLE_CLASSES; ++q) {
        m->start[q] = column;
        m->data_start[q] = offset;
        m->count[q] = m->mean_count[q] = 0;
        for (k = 0; k < 2 * n + SINS_N_INPUTS; ++k) {
            if (first[k] < 0 || sample_class(first[k], last[k]) != q) {
                continue;
            }
            for (g = first[k]; g <= last[k]; ++g) {
                for (i = g * SINS_ROW_GROUP; i < (g + 1) * SINS_ROW_GROUP; ++i) {
                    m->data[offset++] = i < n ? transition_entry(n, d, i, k) : 0.0;
                }
            }
            m->source[column++] = k;
            ++m->count[q];
            m->mean_count[q] += k < n + SINS_N_INPUTS;
        }
    }
}

int sins_discretise(const SinsSystem *sys, double h, SinsDiscretisation *out)
{
    const int n = sys->n, m = SINS_N_INPUTS, na = sys->n + SINS_N_INPUTS, nv = 2 * sys->n;
    double *aug = calloc((size_t)(na * na), sizeof *aug);
    double *exp_aug = calloc((size_t)(na * na), sizeof *exp_aug);
    double *vl = calloc((size_t)(nv * nv), sizeof *vl);
    double *exp_vl = calloc((size_t)(nv * nv), sizeof *exp_vl);
    double qc_scale = 0.0;
    int i, j, k, rc = -1;
    if (aug == NULL || exp_aug == NULL || vl == NULL || exp_vl == NULL) {
        goto done;
    }
    out->step = h;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            aug[i * na + j] = sys->F[i * n + j] * h;
        }
        for (k = 0; k < m; ++k) {
            aug[i * na + n + k] = sys->B[i * m + k] * h;
        }
    }
    if (sins_balanced_expm((size_t)na, aug, exp_aug) != 0) {
        goto done;
    }
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) {
            out->phi[i * n + j] = exp_aug[i * na + j];
        }
        for (k = 0; k < m; ++k) {
            out->gamma[i * m + k] = exp_aug[i * na + n + k];
        }
    }
    for (i = 0; i < n * n; ++i) {
        if (fabs(sys->Qc[i]) > qc_scale) {
            qc_scale = fabs(sys->Qc[i]);
        }
    }
    if (qc_scale > 0.0) {
        for (i = 0; i < n; ++i) {
            for (j = 0; j < n; ++j) {
                vl[i * nv + j] = -sys->F[i * n + j] * h;
                vl[i * nv + n + j] = (sys->Qc[i * n + j] / qc_scale) * h;
                vl[(n + i) * nv + n + j] = sys->F[j * n + i] * h;
            }
        }
        if (sins_balanced_expm((size_t)nv, vl, exp_vl) != 0) {
            goto done;
        }
        /* qd = (Phi @ M12) * qc_scale, then symmetrised */
        for (i = 0; i < n; ++i) {
            for (j = 0; j < n; ++j) {
                double sum = 0.0;
                for (k = 0; k < n; ++k) {
                    sum += out->phi[i * n + k] * exp_vl[k * nv + n + j];
                }
                out->qd[i * n + j] = sum * qc_scale;
            }
        }
        for (i = 0; i < n; ++i) {
            for (j = 0; j < i; ++j) {
                const double avg = 0.5 * (out->qd[i * n + j] + out->qd[j * n + i]);
                out->qd[i * n + j] = avg;
                out->qd[j * n + i] = avg;
            }
        }
    } else {
        memset(out->qd, 0, (size_t)(n * n) * sizeof *out->qd);
    }
    sins_psd_sqrt(n, out->qd, out->sqrt_qd, SINS_PIVOT_TOLERANCE);
    pack_sample_columns(n, out);
    rc = 0;
done:
    free(aug);
    free(exp_aug);
    free(vl);
    free(exp_vl);
    return rc;
}
