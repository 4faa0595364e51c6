/* Philox4x64-10 (Salmon et al. SC11, Random123 philox4x64_R(10)) and Box-Muller normals. */
#include "sins_philox.h"

#include <string.h>

#include "sins_kernels.h"

static const uint64_t M0 = 0xD2E7470EE14C6C93ULL;
static const uint64_t M1 = 0xCA5A826395121157ULL;
static const uint64_t W0 = 0x9E3779B97F4A7C15ULL;
static const uint64_t W1 = 0xBB67AE8584CAA73BULL;

/* High and low words of the 128-bit product a * b: one instruction where the compiler has
 * a 128-bit integer, else from 32-bit halves (portable C99; philox.py's _mulhilo). */
static void mulhilo(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo)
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

void sins_philox4x64_10(const uint64_t ctr[4], const uint64_t key[2], uint64_t out[4])
{
    uint64_t c0 = ctr[0], c1 = ctr[1], c2 = ctr[2], c3 = ctr[3];
    uint64_t k0 = key[0], k1 = key[1];
    int round;
    for (round = 0; round < 10; ++round) {
        uint64_t hi0, lo0, hi1, lo1;
        if (round > 0) {
            k0 += W0;
            k1 += W1;
        }
        mulhilo(M0, c0, &hi0, &lo0);
        mulhilo(M1, c2, &hi1, &lo1);
        c0 = hi1 ^ c1 ^ k0;
        c1 = lo1;
        c2 = hi0 ^ c3 ^ k1;
        c3 = lo0;
    }
    out[0] = c0;
    out[1] = c1;
    out[2] = c2;
    out[3] = c3;
}

void sins_normals_init(SinsNormalStream *s, uint64_t seed)
{
    s->seed = seed;
    sins_normals_seek(s, 0);
}

void sins_normals_seek(SinsNormalStream *s, uint64_t position)
{
    s->position = position;
    s->buffer_start = UINT64_MAX;
}

/* Blocks first + 1 and first + 2 (counters), interleaved round by round: the rounds of one
 * block wait on each other's multiplications, two blocks keep the multiplier busy. */
static void philox_two_blocks(uint64_t first, uint64_t seed, uint64_t out[8])
{
    uint64_t a0 = first + 1, a1 = 0, a2 = 0, a3 = 0, b0 = first + 2, b1 = 0, b2 = 0, b3 = 0;
    uint64_t k0 = seed, k1 = 0;
    int round;
    for (round = 0; round < 10; ++round) {
        uint64_t ahi0, alo0, ahi1, alo1, bhi0, blo0, bhi1, blo1;
        mulhilo(M0, a0, &ahi0, &alo0);
        mulhilo(M0, b0, &bhi0, &blo0);
        mulhilo(M1, a2, &ahi1, &alo1);
        mulhilo(M1, b2, &bhi1, &blo1);
        a0 = ahi1 ^ a1 ^ k0;
        b0 = bhi1 ^ b1 ^ k0;
        a1 = alo1;
        b1 = blo1;
        a2 = ahi0 ^ a3 ^ k1;
        b2 = bhi0 ^ b3 ^ k1;
        a3 = alo0;
        b3 = blo0;
        k0 += W0;
        k1 += W1;
    }
    out[0] = a0;
    out[1] = a1;
    out[2] = a2;
    out[3] = a3;
    out[4] = b0;
    out[5] = b1;
    out[6] = b2;
    out[7] = b3;
}

/* The buffer from the block holding the next normal on. */
static void refill(SinsNormalStream *s)
{
    const uint64_t first = s->position / 4;
    uint64_t radius[SINS_NORMAL_BUFFER / 2], angle[SINS_NORMAL_BUFFER / 2], w[8];
    unsigned b, k;
    for (b = 0; b < SINS_NORMAL_BUFFER / 4; b += 2) { /* pairs of words (w0, w1), (w2, w3) */
        philox_two_blocks(first + b, s->seed, w);
        for (k = 0; k < 4; ++k) {
            radius[2 * b + k] = w[2 * k];
            angle[2 * b + k] = w[2 * k + 1];
        }
    }
    {
        double first[SINS_NORMAL_BUFFER / 2], second[SINS_NORMAL_BUFFER / 2];
        sins_kernel_box_muller(SINS_NORMAL_BUFFER / 2, radius, angle, first, second);
        for (k = 0; k < SINS_NORMAL_BUFFER / 2; ++k) {
            s->normals[2 * k] = first[k];
            s->normals[2 * k + 1] = second[k];
        }
    }
    s->buffer_start = 4 * first;
}

void sins_normals_take(SinsNormalStream *s, double *out, unsigned count)
{
    while (count > 0) {
        uint64_t offset = s->position - s->buffer_start;
        unsigned available, n;
        if (s->buffer_start == UINT64_MAX || s->position < s->buffer_start ||
            offset >= SINS_NORMAL_BUFFER) {
            refill(s);
            offset = s->position - s->buffer_start;
        }
        available = SINS_NORMAL_BUFFER - (unsigned)offset;
        n = count < available ? count : available;
        memcpy(out, s->normals + offset, n * sizeof *out);
        out += n;
        count -= n;
        s->position += n;
    }
}
