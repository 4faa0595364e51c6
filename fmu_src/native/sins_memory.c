/* Aligned allocations (see sins_memory.h). */
#if !defined(_POSIX_C_SOURCE) || _POSIX_C_SOURCE < 200112L
#undef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200112L /* posix_memalign */
#endif
#include "sins_memory.h"

#include <stdlib.h>
#include <string.h>

void *sins_alloc(size_t size)
{
#if SINS_ALIGNMENT > 0
    void *p = NULL;
    if (posix_memalign(&p, SINS_ALIGNMENT, size) != 0) {
        return NULL;
    }
    memset(p, 0, size);
    return p;
#else
    return calloc(1, size);
#endif
}

void sins_release(void *p)
{
    free(p);
}
