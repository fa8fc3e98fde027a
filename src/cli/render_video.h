/*
 * maglev render's videos: the ffmpeg command printed for the PNG frames,
 * every word quoted for a POSIX shell, and `--video FILE`, which feeds the
 * frames to ffmpeg through a pipe as they are drawn (as matplotlib's
 * FFMpegWriter does), H.264 in yuv420p.
 */
#ifndef MG_RENDER_VIDEO_H
#define MG_RENDER_VIDEO_H

#include <stdbool.h>
#include <stddef.h>
#include <sys/types.h>

/**
 * Appends a space and s to buf (size n, NUL-terminated) as one word of a
 * POSIX shell: in single quotes (a quote inside as '\'') when quote is
 * set or s has any character other than letters, digits and _%+,-./:=@.
 * False if buf is too short (buf is then unchanged).
 */
bool mg_sh_append(char *buf, size_t n, const char *s, bool quote);

/**
 * The command that makes out from dir/frame_%05d.png (frames from first on)
 * at fps; frames of an odd width or height are padded by a pixel, which
 * yuv420p needs.
 */
void mg_ffmpeg_command(char *buf, size_t n, const char *dir, int first, double fps, int width,
                       int height, const char *out);

/** The first executable name on PATH, into path (size n); false if there is none. */
bool mg_find_program(const char *name, char *path, size_t n);

/* ffmpeg encoding frames from a pipe into a temporary file beside the target. */
struct mg_encoder {
	pid_t pid;
	int fd; /* the pipe's write end: width x height x 3 bytes a frame, rows bottom-up */
	char target[4096], tmp[4200];
};

/**
 * Starts ffmpeg (the program at path) reading rgb24 frames of width x
 * height at fps from e->fd and writing target's container (by its
 * extension) through a temporary name; its messages go to stderr, it is
 * in a process group of its own (Ctrl-C stops the render, which then ends
 * the video), SIGPIPE is ignored here from now on.  False with why in err.
 */
bool mg_encoder_start(struct mg_encoder *e, const char *path, const char *target, int width,
                      int height, double fps, char *err, size_t errlen);

/**
 * Closes the pipe and waits for ffmpeg.  If it succeeded and keep is set,
 * the video is renamed into place and true returned; else the temporary
 * file is removed and err says why (unless !keep).
 */
bool mg_encoder_finish(struct mg_encoder *e, bool keep, char *err, size_t errlen);

#endif
