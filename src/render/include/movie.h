/*
 * A run drawn as a PNG frame sequence or a video: frames at fixed
 * intervals of simulated time, each interpolated linearly between the
 * solver's steps around it (no step is skipped or repeated), drawn by
 * world.h and hud.h, encoded by png_ring.h, or written raw to an
 * encoder's pipe by frame_pipe.h, while the next one draws.  The scene is
 * run once before the first frame, so that the display's charts have the
 * whole run's scale from the start.
 */
#ifndef MG_RENDER_MOVIE_H
#define MG_RENDER_MOVIE_H

#include "context.h"
#include "mg.h"
#include "world.h"

#include <stdbool.h>
#include <stddef.h>

struct mg_movie_config {
	const char *out_dir;  /* existing, writable folder (used if png) */
	bool png;             /* write out_dir/frame_NNNNN.png */
	int video_fd;         /* >= 0: each frame's RGB rows (bottom-up, width * height * 3
	                         bytes) are written to it in order, e.g. ffmpeg's stdin; -1 none */
	double video_stall_s; /* s a frame's write may go without a byte taken: a stalled
	                         encoder, an error (60) */
	int width, height;    /* px */
	int samples;          /* multisampling, 4 */
	double fps;           /* frames per second of the video */
	double slowmo;        /* the video runs this many times slower than the run, >= 1e-3 */
	double exaggerate;    /* vertical magnification, >= 1; 0: chosen (the overview's
	                         mg_world_overview_exag(), the other views' MG_WORLD_EXAG) */
	enum mg_view view;
	int span; /* span view: the 1-based span to frame; 0: the one under the car */
	enum mg_backend backend;
	int first, last; /* frame numbers to write, inclusive; last < 0: to the end */
	int workers;     /* PNG encoder threads, >= 1 */
	const struct mg_cancel
	    *cancel; /* stops the set-up (a rich rail takes seconds); NULL: never */
};

/** The defaults: PNG frames in ".", 1280x720, 4x MSAA, 30 fps, real time, magnification
 * chosen, side view,
 * OSMesa, every frame. */
struct mg_movie_config mg_movie_config_default(void);

struct mg_movie_progress {
	int frame;         /* number of the frame just queued */
	int done;          /* frames queued so far */
	int total;         /* frames to write (if the run goes to t_end) */
	double elapsed;    /* s of wall time */
	double t;          /* s, the frame's instant */
	double x_front;    /* m, the train's front then */
	const char *where; /* what the front is on then, as the display says it */
};

/** Called after each frame; returning false stops the rendering (Ctrl-C). */
typedef bool (*mg_movie_fn)(const struct mg_movie_progress *p, void *user);

enum mg_movie_status {
	MG_MOVIE_OK,
	MG_MOVIE_CANCELLED, /* fn or cancel asked to stop; the frames written are whole */
	MG_MOVIE_ERR_INPUT, /* a bad configuration (message in err) */
	MG_MOVIE_ERR_GL,    /* no context, old GL, a shader, a framebuffer, the font */
	MG_MOVIE_ERR_IO,    /* a frame could not be written (disk full...) */
	MG_MOVIE_ERR_NOMEM,
};

struct mg_movie_result {
	int written;           /* PNG files written (without them: video frames) */
	int first, last;       /* their frame numbers */
	int total;             /* frames of the whole run at this rate */
	double frame_dt;       /* s of simulated time between frames */
	struct mg_event event; /* how the run ended (contact...) */
	double acc_peak;       /* m/s^2, the run's largest |body acceleration| (first car) */
	double acc_range;      /* m/s^2, the acceleration chart's half-height in every frame */
	double exaggerate;     /* the vertical magnification drawn (asked or chosen) */
	bool exag_chosen;      /* it is the overview's, chosen for displacement */
	double displacement;   /* m, the run's largest vertical displacement: settlement or a
	                          car's |heave|, what the overview's is chosen for */
	double elapsed;        /* s of wall time */
	char gl_version[128], gl_renderer[128];
};

/** Frames of a run of t_end seconds at the config's rate: frame 0 at t = 0. */
int mg_movie_frame_count(const struct mg_movie_config *cfg, double t_end);

/**
 * Runs the scene (one mg_scene_check() accepted) and writes out_dir/frame_NNNNN.png
 * and/or the video pipe's frames for the requested frames.  written counts
 * the PNG files (or, without them, the video's frames).  A message is in
 * err unless MG_MOVIE_OK.
 */
enum mg_movie_status mg_movie_render(const struct mg_scene *scene,
                                     const struct mg_movie_config *cfg, mg_movie_fn fn, void *user,
                                     struct mg_movie_result *out, char *err, size_t errlen);

#endif
