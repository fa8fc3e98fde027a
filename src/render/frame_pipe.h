/*
 * Raw frames written in order to a pipe (an encoder's standard input, as
 * `maglev render --video` gives ffmpeg) by a thread, while the next frame
 * draws.  A small ring of buffers as in png_ring.h; the file descriptor
 * stays the caller's.
 */
#ifndef MG_RENDER_FRAME_PIPE_H
#define MG_RENDER_FRAME_PIPE_H

#include "mg.h"

#include <stdbool.h>
#include <stddef.h>

struct mg_frame_pipe;

/**
 * Starts the writer of frames of frame_bytes to fd through `slots`
 * buffers; fd is made non-blocking.  A write that has had no byte taken
 * for stall_s seconds fails (a stalled encoder); cancel (NULL: never) is
 * looked at every 100 ms while a write waits, and once asked every frame
 * not yet written is dropped.  NULL with a message if memory or a thread
 * is short.  The caller ignores SIGPIPE: a reader that quits is then an
 * error here.
 */
struct mg_frame_pipe *mg_frame_pipe_create(int fd, size_t frame_bytes, int slots, double stall_s,
                                           const struct mg_cancel *cancel, char *err,
                                           size_t errlen);
/** Waits for a free buffer (frame_bytes); NULL once a write has failed or been cancelled. */
unsigned char *mg_frame_pipe_acquire(struct mg_frame_pipe *p);
/** Whether the writer stopped for the cancel (not for a failure). */
bool mg_frame_pipe_cancelled(struct mg_frame_pipe *p);
/** Queues the acquired buffer, after the ones queued before it. */
void mg_frame_pipe_submit(struct mg_frame_pipe *p);
/** Gives the acquired buffer back unwritten. */
void mg_frame_pipe_release(struct mg_frame_pipe *p);
/**
 * Writes what is queued, stops the thread and frees the ring (NULL does
 * nothing); fd is left open.  Returns the frames written; *ok is false,
 * with why in err, if a write failed (not if it was cancelled).
 */
int mg_frame_pipe_finish(struct mg_frame_pipe *p, bool *ok, char *err, size_t errlen);

#endif
