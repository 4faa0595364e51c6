/* Zeroed allocations aligned for the vector kernels.
 *
 * The per-step matrices are read in 64-byte vectors; a vector that straddles two cache
 * lines costs two loads, so SINS_ALIGNED puts those arrays on 64-byte boundaries (measured:
 * about 15 % of a 27-state step). The attribute promises the compiler the alignment, so
 * every object holding such an array must come from sins_alloc (or be static). Where no
 * aligned allocator is known the attribute is empty and sins_alloc is calloc. */
#ifndef SINS_MEMORY_H
#define SINS_MEMORY_H

#include <stddef.h>

#if defined(__GNUC__) && (defined(__unix__) || defined(__APPLE__))
#define SINS_ALIGNED __attribute__((aligned(64)))
#define SINS_ALIGNMENT 64
#else
#define SINS_ALIGNED
#define SINS_ALIGNMENT 0
#endif

/* size zeroed bytes on a SINS_ALIGNMENT boundary, or NULL; release with sins_release. */
void *sins_alloc(size_t size);

void sins_release(void *p);

#endif
