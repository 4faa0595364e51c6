/* One instruction set's kernels (see sins_kernels.h). Included by sins_kernels.c once per
 * set, with SINS_KERNEL(name) naming its functions, SINS_LANE_BYTES its vector width in
 * bytes (8: plain doubles), SINS_SAMPLE_SETS the number of accumulator sets of the sample
 * kernel, SINS_SIGMA_ROWS x SINS_SIGMA_GROUPS the accumulators of the block kernel (sized
 * to the set's registers), and SINS_IN_REGISTER(x) a barrier that keeps a loaded vector
 * in a register (GCC would otherwise load it again for each use, and the loads, not the
 * multiply-adds, would bound the kernel); no include guard, on purpose, and it undefines
 * those parameters at its end.
 *
 * Accumulators are GCC/Clang vector values, which stay in registers; a double array is read
 * as vectors through a cast (vector types alias their element type; aligned(8) makes the
 * loads unaligned ones). */

#if SINS_LANE_BYTES > 8
typedef double SINS_KERNEL(Lanes) __attribute__((vector_size(SINS_LANE_BYTES), aligned(8)));
#else
typedef double SINS_KERNEL(Lanes);
#endif
#define LANES SINS_KERNEL(Lanes)
#define LANE_WIDTH (SINS_LANE_BYTES / 8)
#define ZERO ((LANES){0.0}) /* every lane zero (not memset: GCC makes that a slow rep stos) */
typedef char SINS_KERNEL(sigma_chunks_are_whole)[SINS_SIGMA_CHUNK % (SINS_SIGMA_GROUPS *
                                                                    LANE_WIDTH) == 0 ? 1 : -1];

/* The columns of one class (rows groups first .. last) into acc; first and last are
 * constants where it is called, so acc stays in registers. */
static inline void SINS_KERNEL(sample_class)(int first, int last, int count,
                                             const double *restrict data,
                                             const int *restrict source,
                                             const double *restrict v,
                                             LANES acc[SINS_SAMPLE_SETS][SINS_PADDED / LANE_WIDTH])
{
    enum { PER_GROUP = SINS_ROW_GROUP / LANE_WIDTH, SETS = SINS_SAMPLE_SETS };
    const int width = (last - first + 1) * PER_GROUP; /* vectors per column */
    int k = 0, set, g;
    for (; k + SETS <= count; k += SETS) {
        for (set = 0; set < SETS; ++set) {
            const double x = v[source[k + set]];
            const LANES *column = (const LANES *)(data + (k + set) * width * LANE_WIDTH);
            for (g = 0; g < width; ++g) {
                acc[set][first * PER_GROUP + g] += x * column[g];
            }
        }
    }
    for (; k < count; ++k) {
        const double x = v[source[k]];
        const LANES *column = (const LANES *)(data + k * width * LANE_WIDTH);
        for (g = 0; g < width; ++g) {
            acc[0][first * PER_GROUP + g] += x * column[g];
        }
    }
}

static void SINS_KERNEL(sample)(const SinsSampleColumns *restrict m, int with_noise,
                                const double *restrict v, double *restrict z_next)
{
    /* several sets, so that consecutive columns do not wait on each other's additions */
    enum { GROUPS = SINS_PADDED / LANE_WIDTH, SETS = SINS_SAMPLE_SETS };
    LANES acc[SETS][GROUPS];
    int set, g;
    for (set = 0; set < SETS; ++set) {
        for (g = 0; g < GROUPS; ++g) {
            acc[set][g] = ZERO;
        }
    }
#define SAMPLE_CLASS(q, first, last)                                                         \
    SINS_KERNEL(sample_class)(first, last, with_noise ? m->count[q] : m->mean_count[q],     \
                              m->data + m->data_start[q], m->source + m->start[q], v, acc)
#if SINS_ROW_GROUPS == 4 /* up to 32 states: the ten ranges spelled out, each call constant */
    SAMPLE_CLASS(0, 0, 0);
    SAMPLE_CLASS(1, 0, 1);
    SAMPLE_CLASS(2, 0, 2);
    SAMPLE_CLASS(3, 0, 3);
    SAMPLE_CLASS(4, 1, 1);
    SAMPLE_CLASS(5, 1, 2);
    SAMPLE_CLASS(6, 1, 3);
    SAMPLE_CLASS(7, 2, 2);
    SAMPLE_CLASS(8, 2, 3);
    SAMPLE_CLASS(9, 3, 3);
#else /* a larger model (another error source): every range, in class order */
    {
        int q = 0, first, last;
        for (first = 0; first < SINS_ROW_GROUPS; ++first) {
            for (last = first; last < SINS_ROW_GROUPS; ++last) {
                SAMPLE_CLASS(q, first, last);
                ++q;
            }
        }
    }
#endif
#undef SAMPLE_CLASS
    for (set = 1; set < SETS; ++set) {
        for (g = 0; g < GROUPS; ++g) {
            acc[0][g] += acc[set][g];
        }
    }
    memcpy(z_next, acc[0], sizeof acc[0]);
}

static void SINS_KERNEL(sparse_rows)(int n, const double *restrict a, const int *restrict start,
                                     const int *restrict col, const double *restrict b,
                                     double *restrict out)
{
    enum { GROUPS = SINS_PADDED / LANE_WIDTH };
    int i, e, g;
    for (i = 0; i < n; ++i) {
        LANES row[GROUPS];
        for (g = 0; g < GROUPS; ++g) {
            row[g] = ZERO;
        }
        for (e = start[i]; e < start[i + 1]; ++e) {
            const double x = a[i * SINS_PADDED + col[e]];
            const LANES *source = (const LANES *)(b + col[e] * SINS_PADDED);
            for (g = 0; g < GROUPS; ++g) {
                row[g] += x * source[g];
            }
        }
        memcpy(out + i * SINS_PADDED, row, sizeof row);
    }
}

static void SINS_KERNEL(block_sigmas)(int n, int m, const double *restrict w,
                                      const int *restrict dense, int dense_count,
                                      const int *restrict diagonal, int diagonal_count,
                                      const double *restrict a_rows,
                                      const double *restrict q_diag, int first, int steps,
                                      double *restrict out)
{
    /* SINS_SIGMA_ROWS dense rows at a time share each loaded a_k; a chunk of steps is
     * SINS_SIGMA_GROUPS vectors */
    enum { R = SINS_SIGMA_ROWS, G = SINS_SIGMA_GROUPS, CHUNK = G * LANE_WIDTH };
    int r, j0, i, k, g, q, l;
    for (r = 0; r < m; ++r) {
        const double *a = a_rows + r * SINS_MAX_STATES * SINS_BLOCK;
        for (j0 = first; j0 < first + steps; j0 += CHUNK) {
            LANES v[G], diagonal_sum[G];
            double variance[CHUNK];
            memcpy(v, q_diag + r * SINS_BLOCK + j0, sizeof v);
            for (g = 0; g < G; ++g) {
                diagonal_sum[g] = ZERO;
            }
            for (i = 0; i < dense_count; i += R) {
                const int rows = dense_count - i < R ? dense_count - i : R;
                int c[R];
                LANES t[R][G];
                for (q = 0; q < R; ++q) {
                    c[q] = dense[i + (q < rows ? q : 0)]; /* a missing row repeats the first, */
                    for (g = 0; g < G; ++g) {             /* with weight 0 */
                        t[q][g] = ZERO;
                    }
                }
                for (k = c[0]; k < n; ++k) { /* w is zero below the diagonal */
                    const LANES *a_k = (const LANES *)(a + k * SINS_BLOCK + j0);
                    double weight[R];
                    for (q = 0; q < R; ++q) {
                        weight[q] = q < rows ? w[c[q] * n + k] : 0.0;
                    }
                    for (g = 0; g < G; ++g) {
                        LANES x = a_k[g];
                        SINS_IN_REGISTER(x);
                        for (q = 0; q < R; ++q) {
                            t[q][g] += weight[q] * x;
                        }
                    }
                }
                for (q = 0; q < rows; ++q) {
                    const LANES *a_c = (const LANES *)(a + c[q] * SINS_BLOCK + j0);
                    for (g = 0; g < G; ++g) {
                        v[g] += a_c[g] * t[q][g];
                    }
                }
            }
            for (i = 0; i < diagonal_count; ++i) {
                const int c = diagonal[i];
                const double weight = w[c * n + c];
                const LANES *a_c = (const LANES *)(a + c * SINS_BLOCK + j0);
                for (g = 0; g < G; ++g) {
                    diagonal_sum[g] += weight * (a_c[g] * a_c[g]);
                }
            }
            for (g = 0; g < G; ++g) {
                v[g] += diagonal_sum[g];
            }
            memcpy(variance, v, sizeof variance);
            for (l = 0; l < CHUNK; ++l) {
                /* a variance >= 0 up to rounding; fabs keeps a rounding residue from a NaN */
                out[r * SINS_BLOCK + j0 + l] = sqrt(fabs(variance[l]));
            }
        }
    }
}

/* -- Box-Muller ---------------------------------------------------------------------------- */

/* The double of an integer v < 2^52, exactly: one instruction where the set converts 64-bit
 * lanes (SINS_CONVERTS_INT64), else from its bits (AVX2 and SSE2 lack that conversion). */
static inline double SINS_KERNEL(small_integer)(uint64_t v)
{
#if SINS_CONVERTS_INT64
    return (double)(int64_t)v;
#else
    const uint64_t bits = 0x4330000000000000ULL | v; /* 2^52 + v */
    double d;
    memcpy(&d, &bits, sizeof d);
    return d - TWO_52;
#endif
}

/* u = ((w >> 11) + 1) 2^-53 exactly: the 53-bit integer in two exact halves, or in one
 * conversion where the set has it. */
static inline double SINS_KERNEL(uniform)(uint64_t w)
{
    const uint64_t m = (w >> 11) + 1; /* 1 .. 2^53 */
#if SINS_CONVERTS_INT64
    return (double)(int64_t)m * TWO_M53;
#else
    return (SINS_KERNEL(small_integer)(m >> 26) * 67108864.0 +
            SINS_KERNEL(small_integer)(m & 0x3FFFFFFULL)) *
           TWO_M53;
#endif
}

/* log u for u in [2^-53, 1]: u = 2^k (1 + f) with 1 + f in [sqrt(1/2), sqrt(2)), exactly,
 * from the bits of u; then fdlibm's log(1 + f) = f - f^2/2 + s (f^2/2 + R(s^2)),
 * s = f / (2 + f). */
static inline double SINS_KERNEL(log_uniform)(double u)
{
    uint64_t bits, mantissa, big;
    double x, k, f, s, z, w, t1, t2, hfsq;
    memcpy(&bits, &u, sizeof bits);
    /* integer arithmetic only, no selections: GCC keeps a selected floating-point operation
     * conditional (it might trap), and then does not vectorise for AVX2 and SSE2 */
    mantissa = bits & 0x000FFFFFFFFFFFFFULL;
    big = (0x6A09E667F3BCDULL - mantissa) >> 63; /* 1 for a mantissa above sqrt(2)'s */
    mantissa |= 0x3FF0000000000000ULL - (big << 52);
    memcpy(&x, &mantissa, sizeof x); /* u / 2^k, in [sqrt(1/2), sqrt(2)) */
    k = SINS_KERNEL(small_integer)((bits >> 52) + big) - 1023.0;
    f = x - 1.0; /* exact */
    s = f / (2.0 + f);
    z = s * s;
    w = z * z;
    t1 = w * (LG2 + w * (LG4 + w * LG6));
    t2 = z * (LG1 + w * (LG3 + w * (LG5 + w * LG7)));
    hfsq = 0.5 * f * f;
    return k * LN2_HI - ((hfsq - (s * (hfsq + t1 + t2) + k * LN2_LO)) - f);
}

/* cos and sin of 2 pi u for u in (0, 1]: u = q / 4 + t with q the nearest quarter turn and
 * |t| <= 1/8, exactly; fdlibm's kernels at x = 2 pi t; then the quarter turns. */
static inline void SINS_KERNEL(sincos_turns)(double u, double *cosine, double *sine)
{
    const double shifted = 4.0 * u + TWO_52; /* 2^52 + round(4 u): q in its low bits */
    const double q = shifted - TWO_52;       /* 0 .. 4 */
    const double t = u - 0.25 * q;           /* exact */
    const double x = TAU * t, z = x * x, w = z * z;
    const double rs = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    const double sin_x = x + z * x * (S1 + z * rs);
    const double rc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    const double hz = 0.5 * z, one_minus_hz = 1.0 - hz;
    const double cos_x = one_minus_hz + (((1.0 - one_minus_hz) - hz) + z * rc);
    /* the quarter turns 0 .. 4 (4 is 0) on the bits, without branches or comparisons: an
     * odd q swaps cos and sin, bit 1 of q + 1 negates the cosine, bit 1 of q the sine */
    uint64_t quarter, sin_bits, cos_bits, odd, c, s;
    memcpy(&quarter, &shifted, sizeof quarter);
    memcpy(&sin_bits, &sin_x, sizeof sin_bits);
    memcpy(&cos_bits, &cos_x, sizeof cos_bits);
    odd = 0 - (quarter & 1); /* all ones for an odd q */
    c = ((sin_bits & odd) | (cos_bits & ~odd)) ^ (((quarter + 1) & 2) << 62);
    s = ((cos_bits & odd) | (sin_bits & ~odd)) ^ ((quarter & 2) << 62);
    memcpy(cosine, &c, sizeof c);
    memcpy(sine, &s, sizeof s);
}

/* -- Philox4x64-10 -------------------------------------------------------------------------- */

/* High and low words of the 128-bit product a * b: one instruction where the compiler has
 * a 128-bit integer, else from 32-bit halves (portable C99; philox.py's _mulhilo). */
static inline void SINS_KERNEL(mulhilo)(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo)
{
#ifdef __SIZEOF_INT128__
    __extension__ typedef unsigned __int128 u128;
    const u128 product = (u128)a * b;
    *hi = (uint64_t)(product >> 64);
    *lo = (uint64_t)product;
#else
    const uint64_t mask = 0xFFFFFFFFULL;
    const uint64_t a_lo = a & mask, a_hi = a >> 32, b_lo = b & mask, b_hi = b >> 32;
    const uint64_t t = a_hi * b_lo + ((a_lo * b_lo) >> 32);
    const uint64_t w1 = a_lo * b_hi + (t & mask);
    *lo = a * b;
    *hi = a_hi * b_hi + (t >> 32) + (w1 >> 32);
#endif
}

/* The ten rounds on the counter c in place, key (k0, k1); consecutive blocks are
 * independent, so the processor overlaps their rounds. */
static inline void SINS_KERNEL(philox)(uint64_t c[4], uint64_t k0, uint64_t k1)
{
    int round;
    for (round = 0; round < 10; ++round) {
        uint64_t hi0, lo0, hi1, lo1;
        SINS_KERNEL(mulhilo)(PHILOX_M0, c[0], &hi0, &lo0);
        SINS_KERNEL(mulhilo)(PHILOX_M1, c[2], &hi1, &lo1);
        c[0] = hi1 ^ c[1] ^ k0;
        c[1] = lo1;
        c[2] = hi0 ^ c[3] ^ k1;
        c[3] = lo0;
        k0 += PHILOX_W0;
        k1 += PHILOX_W1;
    }
}

static void SINS_KERNEL(box_muller)(unsigned count, const uint64_t *restrict radius_words,
                                    const uint64_t *restrict angle_words,
                                    double *restrict first, double *restrict second)
{
    /* two output arrays: GCC 12 does not vectorise this loop with interleaved stores */
    unsigned i;
    for (i = 0; i < count; ++i) {
        const double log_u = SINS_KERNEL(log_uniform)(SINS_KERNEL(uniform)(radius_words[i]));
        const double r = sqrt(-2.0 * log_u);
        double c, s;
        SINS_KERNEL(sincos_turns)(SINS_KERNEL(uniform)(angle_words[i]), &c, &s);
        first[i] = r * c;
        second[i] = r * s;
    }
}

static void SINS_KERNEL(normals)(uint64_t seed, uint64_t first_block, unsigned blocks,
                                 double *restrict out)
{
    uint64_t radius[2 * SINS_NORMAL_BLOCKS], angle[2 * SINS_NORMAL_BLOCKS];
    double first[2 * SINS_NORMAL_BLOCKS], second[2 * SINS_NORMAL_BLOCKS];
    unsigned b, k;
    for (b = 0; b < blocks; ++b) { /* block b: pairs (w0, w1), (w2, w3) */
        uint64_t c[4] = {0};
        c[0] = first_block + b + 1; /* numpy's counter runs one ahead */
        SINS_KERNEL(philox)(c, seed, 0);
        radius[2 * b] = c[0];
        angle[2 * b] = c[1];
        radius[2 * b + 1] = c[2];
        angle[2 * b + 1] = c[3];
    }
    SINS_KERNEL(box_muller)(2 * blocks, radius, angle, first, second);
    for (k = 0; k < 2 * blocks; ++k) { /* pair k's normals are the stream's 2k and 2k + 1 */
        out[2 * k] = first[k];
        out[2 * k + 1] = second[k];
    }
}

#undef LANES
#undef LANE_WIDTH
#undef ZERO
/* the parameters too, for the next set */
#undef SINS_KERNEL
#undef SINS_LANE_BYTES
#undef SINS_SAMPLE_SETS
#undef SINS_SIGMA_ROWS
#undef SINS_SIGMA_GROUPS
#undef SINS_IN_REGISTER
#undef SINS_CONVERTS_INT64
