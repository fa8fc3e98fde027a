/*
 * Output files written whole or not at all, for every face (the command
 * line, the explorer, the PNG encoder threads).
 *
 * mg_file_open() creates a new file beside the target, in the same folder
 * so that the final rename() is atomic, and mg_file_commit() renames it over
 * the target: a reader, or the target after a crash, a signal or a full
 * disk, sees the old file or the new one, never half of one.
 *
 *   - A symlink is kept and written through: the new file replaces the
 *     link's (final) target, even a dangling one.
 *   - A device, FIFO or socket (/dev/null, /dev/full, a named pipe) and an
 *     open descriptor (/dev/stdout, /dev/fd/N, /proc/self/fd/N, shared with
 *     the caller, offset and all) are written in place, never renamed over.
 *   - "-" is standard output, as Unix tools read it (written in place).
 *   - A directory is refused.
 *   - The new file gets the mode of the file it replaces (and its owner and
 *     group where we may give them), else 0666 less the umask.
 *   - Every write error, the first one with its errno, including those that
 *     appear only when the buffer is flushed or the file closed (ENOSPC,
 *     EDQUOT, NFS), makes the commit fail and remove the new file.
 *
 * Thread-safe: each struct mg_file is its own; no umask() (the kernel
 * applies the umask to O_CREAT), no shared buffer.
 */
#ifndef MG_ATOMIC_FILE_H
#define MG_ATOMIC_FILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

enum { MG_FILE_PATH_MAX = 4096 };

struct mg_file_sink; /* the descriptor behind f and its first write error */

/* An output being written.  Caller-owned; zero it (or let mg_file_open fill it) before use. */
struct mg_file {
	FILE *f;                     /* write here; NULL when not open */
	char name[MG_FILE_PATH_MAX]; /* the path as given, for messages */
	char path[MG_FILE_PATH_MAX]; /* the file replaced: a symlink's target */
	char tmp[MG_FILE_PATH_MAX];  /* the new file beside it; "" when written in place */
	bool direct;                 /* a device, FIFO or descriptor, written in place */
	bool replacing;              /* path existed (a regular file) when opened */
	int slot;                    /* its entry for mg_file_signal_cleanup(), -1 if none */
	struct mg_file_sink *sink;
};

/**
 * Opens path for writing as described above.  Returns true with o->f open,
 * or false with "PATH: cannot write: REASON" in err and nothing created.
 */
bool mg_file_open(struct mg_file *o, const char *path, char *err, size_t errlen);

/**
 * Flushes and closes o->f and renames the new file over the target.  If
 * any write, the flush, the close or the rename failed, removes the new
 * file instead (the target is as it was) and returns false with
 * "PATH: write failed: REASON (...)" in err.  Either way o->f is NULL after.
 */
bool mg_file_commit(struct mg_file *o, char *err, size_t errlen);

/** Closes o->f and removes the new file: the target is as it was.  Does nothing if not open. */
void mg_file_abort(struct mg_file *o);

/**
 * After a failed write (a full disk, a file size limit): closes o->f,
 * cuts the new file to its first `bytes` bytes (the whole rows written
 * before the failure) and, if replace, renames it over the target, else
 * leaves it under its temporary name (o->tmp, kept for messages).  False
 * with "PATH: cannot keep what was written: REASON" in err if that fails
 * (the new file is then removed).  Written in place (a device): only closes.
 */
/** The errno of the first write that failed so far (0: none). */
int mg_file_error(const struct mg_file *o);

bool mg_file_keep_prefix(struct mg_file *o, long long bytes, bool replace, char *err,
                         size_t errlen);

/**
 * Marks o so that mg_file_signal_cleanup() renames what it holds into place
 * instead of removing it: an output whose every write is whole by itself
 * (a sweep's rows, each flushed as it is written).
 */
void mg_file_keep_on_signal(struct mg_file *o);
/**
 * For a signal handler about to end the process (async-signal-safe: unlink
 * and rename of names kept in static storage): removes the temporary file of
 * every output still open, or renames it into place if so marked.  Up to 64
 * open outputs are covered.
 */
void mg_file_signal_cleanup(void);

/**
 * Whether a and b are one file: the same inode if both exist (symlinks and
 * hard links followed), else the same name once symlinks and folders are
 * resolved (two outputs that are yet to be written).
 */
bool mg_file_same(const char *a, const char *b);

#endif
