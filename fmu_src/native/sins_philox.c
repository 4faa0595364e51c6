/* The standard-normal stream (sins_philox.h); Philox and Box-Muller are in sins_kernels.c. */
#include "sins_philox.h"

#include <string.h>

#include "sins_kernels.h"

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

/* The buffer from the block holding the next normal on. */
static void refill(SinsNormalStream *s)
{
    const uint64_t first = s->position / 4;
    sins_kernel_normals(s->seed, first, SINS_NORMAL_BUFFER / 4, s->normals);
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
