/*
 * The explorer's background work: the live run (one worker thread that
 * streams samples), the speed sweep (mg_pool_run on all cores), the
 * Ziegler-Nichols tuning, and `maglev render` as a child process.  The UI
 * thread owns every object here; workers only fill them, and wake the UI
 * with term_wake().
 */
#ifndef MG_TUI_JOBS_H
#define MG_TUI_JOBS_H

#include "channels.h"
#include "control.h"
#include "mg.h"
#include "pool.h"
#include "rails.h"
#include "results.h"

#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <string.h>
#include <sys/types.h>

/* ---- channels of a live run: the rows of channels.def marked MG_CH_LIVE, in
 * their order (docs/model.md sec. 9); these names are the explorer's handles ---- */

enum channel {
	CH_BODY_ACC,      /* car body midpoint acceleration a_v, m/s^2, up */
	CH_FRAME_ACC,     /* levitation frame acceleration a_b, m/s^2, up */
	CH_GAP_FRONT,     /* gap h_1 of the front magnet, m */
	CH_GAP_REAR,      /* gap h_K of the rear magnet, m */
	CH_GAP_MIN,       /* smallest gap over the magnets, m */
	CH_CURRENT_FRONT, /* coil current i_1, A */
	CH_CURRENT_MAX,   /* largest coil current, A */
	CH_ERROR_FRONT,   /* control error e_1, A/m */
	CH_VOLTAGE_FRONT, /* coil voltage V_1, V */
	CH_SPAN_U, /* mid-span deflection u = U + u_d of the span under the car's middle, m, down */
	CH_SPAN_UD,     /* its elastic part u_d, m, down */
	CH_SPAN_ACC,    /* its mid-span deck acceleration (EN band), m/s^2, down */
	CH_SPAN_MOMENT, /* its mid-span bending moment, N m, sagging + (M-6.9) */
	CH_SPEED,       /* the train's speed v(t), m/s (M-1.2) */
	CH_COUNT
};

struct channel_info {
	enum mg_channel_id id; /* its row of channels.def */
	const char *key;       /* short name, as in docs/model.md */
	const char *label;     /* what it is */
	const char *unit;      /* shown unit */
	double scale;          /* shown = SI * scale */
	bool minimum;          /* its peak is the minimum (gaps), else the extreme by magnitude */
};

/* From the channel table, by channels_init(); read-only after it. */
extern struct channel_info channel_info[CH_COUNT];
/** Fills channel_info from channels.def (once, before the first run). */
void channels_init(void);
/** Whether a run of scene has live channel c (mg_channel_present: its vehicle model has
 * the parts the channel needs); one it has not is shown as absent, never as 0. */
bool channel_present(int c, const struct mg_scene *scene);

struct sample {
	double t, x;        /* s; the train's front (car 1's magnet 1), m */
	double v[CH_COUNT]; /* SI */
	int span;           /* the span under the car's middle, 1-based */
};

/*
 * One picture of the crossing for the elevation view (view_elev.c): the
 * guideway's deflection U + u_d (m, down) at PIC_POINTS points from x0 in
 * steps dx, each car's frame and body heave (m, up) and pitch (rad, nose up),
 * and each magnet's gap as h/h0 x 64 (clamped to 255).
 */
enum { PIC_POINTS = 256, MAX_PICTURES = 1200 };
struct picture {
	double t, x; /* s; train front, m */
	float u[PIC_POINTS];
	float car[MG_MAX_CARS][4]; /* frame heave, frame pitch, body heave, body pitch */
	unsigned char gap[MG_MAX_LOADS];
};

/* Peak of one channel: the value, when and where. */
struct ch_peak {
	double v, t, x;
	int span;
	bool set;
};

/* What the UI may read of a run in progress, under the run's lock. */
struct run_live {
	struct mg_peaks peaks;       /* exactly as mg_run() folds them */
	struct ch_peak ch[CH_COUNT]; /* the car shown's: every step, not only the sampled ones */
	struct ch_peak car_ch[MG_MAX_CARS][CH_COUNT]; /* each car's (run_read_live fills ch) */
	int steps;
	double t, x; /* the last step: s, m */
};

enum run_state { RUN_RUNNING, RUN_PAUSED, RUN_DONE, RUN_CANCELLED, RUN_FAILED };

struct tui_run {
	int id;
	int car;               /* the car shown (0-based): s and ch are its (run_show_car) */
	int cars;              /* the cars sampled: every car of the train */
	bool worst_looked;     /* its end was seen: the worst car picked (tui_show_worst) */
	struct mg_scene scene; /* checked */
	struct mg_derived derived;
	int stride;         /* every stride-th step is sampled */
	int cap;            /* samples allocated */
	struct sample *s;   /* the car shown's samples: s[0 .. n-1] are written */
	struct sample *all; /* every car's: car c's from all + c * cap */
	atomic_int n;
	int pic_every;              /* every pic_every-th step is pictured */
	int pic_cap;                /* pictures allocated */
	double pic_x0, pic_dx;      /* the pictures' profile: x0 + i dx, m */
	float u_static[PIC_POINTS]; /* the static line U there (m, down), with the first picture */
	struct picture *pic;        /* pic[0 .. n_pic-1] are written */
	atomic_int n_pic;
	atomic_int state; /* enum run_state */
	pthread_mutex_t lock;
	struct run_live live;  /* under lock */
	struct mg_summary sum; /* once DONE */
	enum mg_status status; /* mg_run()'s, once DONE or FAILED */
	double started, wall;  /* monotonic s; s the run took */
	double first_sample;   /* monotonic s of the first sample after t = 0 */
	atomic_bool cancel;    /* asks its thread to stop at the next step, or its set-up */
	atomic_bool preparing; /* its set-up (the rail table) is not done yet */
	pthread_t thread;
	bool joinable;
	struct runner *runner;
};

/** A run of a checked scene, not started, that samples every car and shows car (clamped to
 * its cars).  NULL on allocation failure. */
struct tui_run *run_create(const struct mg_scene *scene, int id, int car);
/** Shows another car of the run (clamped to its cars): its samples and peaks, no rerun. */
void run_show_car(struct tui_run *r, int car);
void run_destroy(struct tui_run *r);
/** Copies the live part under the lock. */
void run_read_live(struct tui_run *r, struct run_live *out);

enum pace { PACE_FULL, PACE_REAL, PACE_SLOW, PACE_COUNT };

/*
 * The live run's worker threads.  A run replaced while it goes on is told
 * to stop and kept aside until its thread has ended (runner_reap), so the
 * UI never waits for a thread.  Their rail tables come from one store
 * (rails.h): a new run of the same rail reads the table its predecessors
 * made or were making, and at most one table is made at a time.
 */
struct runner {
	struct rail_store rails;
	struct tui_run *run; /* the latest run started */
	struct tui_run *retired[32];
	bool destroy[32]; /* free the retired run once its thread ends */
	int n_retired;
	atomic_bool paused;
	atomic_int pace; /* enum pace */
	pthread_mutex_t m;
	pthread_cond_t cv;
};

void runner_init(struct runner *rn);
/**
 * Stops and joins every thread, at once whatever they do (the rail store
 * is closed first); destroys the retired runs (not rn->run).
 */
void runner_finish(struct runner *rn);
/**
 * Starts r (owned by the caller).  The run before it is cancelled if it
 * goes on, and destroyed once its thread ends if drop_old.  0, or -1 if
 * no thread could be made.
 */
int runner_start(struct runner *rn, struct tui_run *r, bool drop_old);
/** Asks the run in progress to stop; its state becomes RUN_CANCELLED a step later. */
void runner_cancel(struct runner *rn);
/** Joins (and frees) the retired runs whose threads have ended. */
void runner_reap(struct runner *rn);
void runner_set_paused(struct runner *rn, bool paused);
bool runner_busy(struct runner *rn);

/* ---- speed sweep ---- */

/* The runs of one sweep and the thread that runs them on the pool. */
struct sweep_pool {
	struct mg_job *jobs;
	double *speed;  /* km/h of jobs[i] (the first key's value, shown unit) */
	double *value2; /* the second key's value of jobs[i], shown unit (two keys only) */
	int *cell;      /* the grid, i1 + n1 i2 -> job, -1 where the values do not make a run */
	int n;
	pthread_t thread;
	volatile sig_atomic_t stop;
	atomic_bool finished;
	double started, wall;
};

struct sweep {
	const struct mg_param *key; /* the swept key (NULL: run.speed) */
	double from, to, step;      /* in its shown unit (km/h for run.speed) */
	int n;                      /* runs of the current pool */
	struct mg_job *jobs;        /* the current pool's */
	double *speed;              /* the swept values, shown unit */
	/* a second key: the runs are the grid of both ranges, cell[i1 + n1 i2] the job */
	const struct mg_param *key2;  /* NULL: one key */
	double from2, to2, step2;     /* in its shown unit */
	int n1, n2;                   /* the grid's values of each key */
	double *value2;               /* the current pool's */
	int *cell;                    /* the current pool's */
	int cur1, cur2;               /* the heat map's cursor, a cell */
	struct mg_resonance refs[64]; /* reference speeds inside the range (run.speed only) */
	int n_refs;
	struct mg_resonance first[16]; /* each family's order 1, wherever it lies */
	int n_first;
	double started;
	bool hold; /* hold the base scene's auto gains for every point (M-5.3, --hold-gains) */
	/* the note once every run is done (docs/model.md sec. 9.2c): a key that changes no
	 * acceleration, comfort or deck result by more than 0.1 % */
	struct mg_scene base; /* the scene the sweep started from (its gains not held) */
	bool noted;           /* the note is made (n_notes may be 0) */
	int n_notes;
	struct mg_note_line notes[2];
	struct sweep_pool *pool;        /* the current one, NULL before the first */
	struct sweep_pool *retired[16]; /* stopped, their threads not yet ended */
	int n_retired;
};

void sweep_init(struct sweep *sw);
/**
 * Sweeps sw->key (run.speed if NULL) of scene over from:to:step in its shown
 * unit, and when sw->key2 is set, every value of it over sw->from2:to2:step2
 * too (a grid, at most 2000 runs).  A sweep in progress is told to stop and set aside (sweep_reap).
 * 0, or -1 with why.
 */
int sweep_start(struct sweep *sw, const struct mg_scene *scene, double from, double to, double step,
                char *why, size_t len);
/** Asks the current sweep to stop taking and running runs; what is done stays. */
void sweep_stop(struct sweep *sw);
/** Frees the stopped sweeps whose threads have ended. */
void sweep_reap(struct sweep *sw);
/** Stops and joins everything, frees everything. */
void sweep_finish(struct sweep *sw);
/** s the current sweep took (so far, while it goes on). */
double sweep_wall(const struct sweep *sw);
int sweep_done_count(const struct sweep *sw);
/** Once every run of the sweep is done: its notes (sw->notes), made once. */
void sweep_note(struct sweep *sw);
bool sweep_busy(const struct sweep *sw);
/** The analytic reference speeds of docs/model.md sec. 9.2 in [lo, hi] m/s. */

/* ---- Ziegler-Nichols tuning ---- */

struct tune_job {
	pthread_t thread;
	bool joinable;
	atomic_bool finished;
	atomic_bool cancel; /* tune_stop: the simulations stop within a millisecond */
	struct mg_scene scene;
	struct mg_tune poles, sim;
	enum mg_status st_poles, st_sim;
};

int tune_start(struct tune_job *tj, const struct mg_scene *scene);
/** Joins a finished (or waits for an unfinished) tuning. */
void tune_join(struct tune_job *tj);
/** Asks a tuning in progress to stop (then tune_join is quick); its result is MG_CANCELLED. */
void tune_stop(struct tune_job *tj);

/* ---- the control loop's frequency response, margins and root locus (view 5) ---- */

enum { LOOP_POINTS = 240, LOCUS_GAINS = 61 };
struct loop_job {
	pthread_t thread;
	bool joinable;
	atomic_bool finished;
	struct mg_scene scene; /* what it is computed for */
	bool flexible;
	int locus_gain; /* the gain the locus scales: 0 the tuned pair (every loop), 1 Kp, 2 Ki,
	                   3 a_p, 4 a_d (each alone, from its resolved value) */
	/* out */
	enum mg_status st;
	double f[LOOP_POINTS], gain_db[LOOP_POINTS],
	    phase[LOOP_POINTS];     /* Hz, dB, deg (unwrapped) */
	struct mg_margins one, all; /* magnet 1's loop; every loop raised together */
	int n;                      /* states: poles a gain */
	double gains[LOCUS_GAINS];  /* 0.01 .. 100, log-spaced, 1 in the middle */
	double *re, *im;            /* LOCUS_GAINS x n closed-loop poles, 1/s */
	double cross;               /* the locus's first gain (above 1, else below) where the
	                               rightmost pole crosses the axis, interpolated; NAN: none */
};

/** Starts computing scene's loop (flexible: with the girder's modes); 0, or -1. */
int loop_start(struct loop_job *lj, const struct mg_scene *scene, bool flexible, int locus_gain);
/** The name of locus gain i (0 .. 4): "every loop", "Kp", "Ki", "a_p", "a_d". */
const char *loop_gain_name(int i);
/** Joins a finished (or waits for an unfinished) computation. */
void loop_join(struct loop_job *lj);
void loop_free(struct loop_job *lj);

/* ---- maglev render as a child process ---- */

struct render_job {
	pid_t pid;       /* 0 = none */
	int fd;          /* its stdout and stderr, -1 = closed */
	char line[200];  /* its last line of output */
	char video[600]; /* its "video: ffmpeg ..." line, "" until it says it */
	char view[16];   /* side, follow, span or overview */
	char buf[512];
	size_t blen;
	char out_dir[1024];
	char scene_tmp[1100];
	bool saw_unknown; /* it said "unknown command": this build has no renderer */
	int exit_code;    /* once it ended: exit status, or 128 + signal */
	bool ended;
	double started, wall;
	int frames;     /* frame_*.png files in out_dir so far */
	int frames_due; /* frames the run should give at the renderer's 30 fps */
	double counted; /* monotonic s of the last count */
};

void render_init(struct render_job *rj);
/**
 * Writes scene to a temporary file and starts `EXE render FILE --out DIR`
 * with its output on a pipe.  0, or -1 with why.
 */
int render_job_start(struct render_job *rj, const char *exe, const struct mg_scene *scene,
                     const char *out_dir, const char *view, char *why, size_t len);
/** Reads what the child wrote, counts its frames; reaps it when it ends.  True if it ended. */
bool render_job_poll(struct render_job *rj);
/**
 * Terminates a running child (SIGTERM) and reaps it; one that has not
 * ended RENDER_STOP_GRACE s later (stuck in a long set-up) is killed.
 */
void render_job_stop(struct render_job *rj);
#define RENDER_STOP_GRACE 0.25 /* s: quitting must be quick whatever the child does */
bool render_job_busy(const struct render_job *rj);

/** Copies src into dst[len], cut to fit, always terminated. */
static inline void str_copy(char *dst, size_t len, const char *src)
{
	size_t n = strlen(src);
	if (n >= len)
		n = len - 1;
	memcpy(dst, src, n);
	dst[n] = '\0';
}

/** The calling worker thread at nice (the UI keeps the terminal responsive); best effort. */
void jobs_yield_to_ui(int nice);

#endif
