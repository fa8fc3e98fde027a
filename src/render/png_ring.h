/*
 * PNG frames encoded in worker threads while the next frame draws.  A ring
 * of frame slots owns the pixel buffers: the drawing thread reads the GL
 * framebuffer straight into a free slot (no copy), hands it over, and the
 * workers encode it with libpng to a temporary name beside its target and
 * rename it, so a file is either whole or absent.  The encoding is fixed
 * (zlib level, filter, no time or text chunks): same pixels, same bytes.
 */
#ifndef MG_RENDER_PNG_RING_H
#define MG_RENDER_PNG_RING_H

#include <stdbool.h>
#include <stddef.h>

struct mg_png_ring;

/**
 * Starts `workers` threads and `slots` buffers of width x height RGB
 * pixels.  NULL with a message if memory or threads are short.
 */
struct mg_png_ring *mg_png_ring_create(int width, int height, int slots, int workers, char *err,
                                       size_t errlen);
/**
 * Waits for a free slot and returns its pixel buffer (width * height * 3
 * bytes, rows bottom-up).  NULL if a worker has failed (see mg_png_ring_finish).
 */
unsigned char *mg_png_ring_acquire(struct mg_png_ring *r);
/** Queues the acquired buffer for writing to path (copied). */
void mg_png_ring_submit(struct mg_png_ring *r, const char *path);
/** Gives the acquired buffer back unwritten. */
void mg_png_ring_release(struct mg_png_ring *r);
/**
 * Waits until every queued frame is written, stops the workers and frees
 * the ring (NULL does nothing).  Returns the number of files written;
 * *ok is false, with the first failure in err, if any write failed.
 */
int mg_png_ring_finish(struct mg_png_ring *r, bool *ok, char *err, size_t errlen);

/**
 * Writes one PNG (RGB, rows bottom-up when flip) through mg_file_open()
 * (src/scene/include/atomic_file.h: a temporary file and rename; a symlink written
 * through, a device in place).  Thread-safe.  Returns false with
 * "PATH: REASON" in err, nothing left behind.
 */
bool mg_png_write(const char *path, const unsigned char *rgb, int width, int height, bool flip,
                  char *err, size_t errlen);

#endif
