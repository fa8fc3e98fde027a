/* The explorer's background work (jobs.h). */
#include "jobs.h"

#include "term.h"
#include "units.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

/* Samples kept per run: more than any plot has dots; longer runs are decimated. */
enum { MAX_SAMPLES = 20000 };
/* The worker publishes peaks and wakes the UI at most this often (s). */
#define PUBLISH_EVERY 0.030

struct channel_info channel_info[CH_COUNT];

/* The explorer's channels are the table's live rows: as many as enum channel names. */
enum {
	N_LIVE = 0
#define MG_CHANNEL(id, name, symbol, label, si, show, per, peak, format, flags, get)               \
	+!!((flags)&MG_CH_LIVE)
#include "channels.def"
#undef MG_CHANNEL
};
_Static_assert((int)N_LIVE == (int)CH_COUNT,
               "enum channel must name every MG_CH_LIVE row of channels.def");

void channels_init(void)
{
	int n = 0;
	for (int c = 0; c < MG_CH_COUNT && n < CH_COUNT; c++) {
		const struct mg_channel *ch = &mg_channels[c];
		if (!(ch->flags & MG_CH_LIVE))
			continue;
		struct mg_unit u;
		double scale = mg_unit_parse(ch->show_unit, &u, NULL, 0) == 0 ? u.den / u.num : 1.0;
		channel_info[n++] = (struct channel_info){
		    ch->id, ch->symbol, ch->label, ch->show_unit, scale, ch->peak == MG_PEAK_MIN};
	}
}

bool channel_present(int c, const struct mg_scene *scene)
{
	return mg_channel_present(&mg_channels[channel_info[c].id], scene);
}

/* ---- runs ---- */

struct tui_run *run_create(const struct mg_scene *scene, int id, int car)
{
	struct tui_run *r = calloc(1, sizeof *r);
	if (!r)
		return NULL;
	r->id = id;
	r->cars = scene->train.cars < 1 ? 1 : scene->train.cars;
	r->car = car < 0 ? 0 : car >= r->cars ? r->cars - 1 : car;
	r->scene = *scene;
	mg_derive(scene, &r->derived);
	int steps = r->derived.n_steps + 1;
	r->stride = (steps + MAX_SAMPLES - 1) / MAX_SAMPLES;
	if (r->stride < 1)
		r->stride = 1;
	r->cap = steps / r->stride + 2;
	r->all = malloc((size_t)r->cap * (size_t)r->cars * sizeof *r->all);
	r->s = r->all ? r->all + (size_t)r->car * (size_t)r->cap : NULL;
	/* pictures at 60 a simulated second (smoother than a video), at most MAX_PICTURES: each
	 * is a profile of PIC_POINTS deflections, which on girders costs a mode shape each */
	r->pic_every = (steps + MAX_PICTURES - 1) / MAX_PICTURES;
	int per_60th = (int)lround(1.0 / (60.0 * scene->run.dt));
	if (r->pic_every < per_60th)
		r->pic_every = per_60th;
	if (r->pic_every < 1)
		r->pic_every = 1;
	r->pic_cap = steps / r->pic_every + 2;
	r->pic = malloc((size_t)r->pic_cap * sizeof *r->pic);
	/* from the train's rear at the start (on run.approach) to its front at the end */
	double lo = -scene->run.approach - r->derived.train_length,
	       hi = r->derived.route + r->derived.train_length;
	r->pic_x0 = lo;
	r->pic_dx = (hi - lo) / (PIC_POINTS - 1);
	if (!r->all || !r->pic) {
		free(r->all);
		free(r->pic);
		free(r);
		return NULL;
	}
	pthread_mutex_init(&r->lock, NULL);
	mg_peaks_init(&r->live.peaks, scene);
	atomic_init(&r->n, 0);
	atomic_init(&r->n_pic, 0);
	atomic_init(&r->state, RUN_RUNNING);
	atomic_init(&r->preparing, true);
	return r;
}

void run_destroy(struct tui_run *r)
{
	if (!r)
		return;
	pthread_mutex_destroy(&r->lock);
	free(r->all);
	free(r->pic);
	free(r);
}

void run_read_live(struct tui_run *r, struct run_live *out)
{
	pthread_mutex_lock(&r->lock);
	*out = r->live;
	pthread_mutex_unlock(&r->lock);
	memcpy(out->ch, out->car_ch[r->car], sizeof out->ch);
}

void run_show_car(struct tui_run *r, int car)
{
	r->car = car < 0 ? 0 : car >= r->cars ? r->cars - 1 : car;
	r->s = r->all + (size_t)r->car * (size_t)r->cap;
}

/* What the worker keeps while it runs. */
struct worker {
	struct runner *rn;
	struct tui_run *r;
	struct run_live live; /* private; copied to r->live when published */
	double last_publish, pace_origin, t_origin;
	int step;
};

static void publish(struct worker *w)
{
	pthread_mutex_lock(&w->r->lock);
	w->r->live = w->live;
	pthread_mutex_unlock(&w->r->lock);
	w->last_publish = mg_now_s();
	term_wake();
}

static void offer(struct ch_peak *p, double v, bool minimum, const struct sample *s)
{
	bool better = minimum ? v < p->v : fabs(v) > fabs(p->v);
	if (!p->set || better)
		*p = (struct ch_peak){.v = v, .t = s->t, .x = s->x, .span = s->span, .set = true};
}

/* The live channels of the run's car (channels.def's MG_PER_CAR rows take it as i). */
static void take_sample(const struct mg_sim *sim, int car, struct sample *s)
{
	const struct mg_frame *f = mg_sim_frame(sim);
	s->t = f->t;
	s->x = f->x_front;
	for (int c = 0; c < CH_COUNT; c++)
		s->v[c] = mg_channel_value(channel_info[c].id, sim, car);
	s->span = mg_sim_span_under(sim, car);
}

/* The crossing now, for the elevation view. */
static void take_picture(const struct mg_sim *sim, const struct tui_run *r, struct picture *p)
{
	const struct mg_frame *f = mg_sim_frame(sim);
	p->t = f->t;
	p->x = f->x_front;
	for (int i = 0; i < PIC_POINTS; i++) {
		double u;
		mg_sim_deflection(sim, r->pic_x0 + i * r->pic_dx, &u, NULL);
		p->u[i] = (float)u;
	}
	for (int c = 0; c < f->cars && c < MG_MAX_CARS; c++) {
		p->car[c][0] = (float)f->car[c].frame[0];
		p->car[c][1] = (float)f->car[c].frame_pitch[0];
		p->car[c][2] = (float)f->car[c].body[0];
		p->car[c][3] = (float)f->car[c].body_pitch[0];
	}
	double h0 = r->scene.vehicle.gap;
	for (int k = 0; k < f->magnets && k < MG_MAX_LOADS; k++) {
		double g = 64.0 * f->gap[k] / h0;
		p->gap[k] = (unsigned char)(g < 0.0 ? 0.0 : g > 255.0 ? 255.0 : g);
	}
}

static const double pace_factor[PACE_COUNT] = {0.0, 1.0, 0.1};

static bool on_step(const struct mg_sim *sim, void *user)
{
	struct worker *w = user;
	struct tui_run *r = w->r;
	struct sample s;
	atomic_store(&r->preparing, false);
	mg_peaks_update(&w->live.peaks, sim);
	int n = atomic_load_explicit(&r->n, memory_order_relaxed);
	bool keep = w->step % r->stride == 0 && n < r->cap;
	for (int car = 0; car < r->cars; car++) { /* every car's: [ ] shows another at once */
		take_sample(sim, car, &s);
		for (int c = 0; c < CH_COUNT; c++)
			offer(&w->live.car_ch[car][c], s.v[c], channel_info[c].minimum, &s);
		if (keep)
			r->all[(size_t)car * (size_t)r->cap + (size_t)n] = s;
	}
	w->live.steps = w->step;
	w->live.t = s.t;
	w->live.x = s.x;
	if (keep) {
		atomic_store_explicit(&r->n, n + 1, memory_order_release);
		if (n == 1)
			r->first_sample = mg_now_s();
	}
	int np = atomic_load_explicit(&r->n_pic, memory_order_relaxed);
	bool last = w->step >= r->derived.n_steps; /* the end is always pictured */
	if ((w->step % r->pic_every == 0 || last) && np < r->pic_cap) {
		for (int i = 0; np == 0 && i < PIC_POINTS; i++) /* it does not move: once */
			r->u_static[i] =
			    (float)mg_sim_static_deflection(sim, r->pic_x0 + i * r->pic_dx);
		take_picture(sim, r, &r->pic[np]);
		atomic_store_explicit(&r->n_pic, np + 1, memory_order_release);
	}
	w->step++;
	double now = mg_now_s();
	if (w->step == 2 || now - w->last_publish >= PUBLISH_EVERY)
		publish(w);
	struct runner *rn = w->rn;
	if (atomic_load(&rn->paused)) {
		atomic_store(&r->state, RUN_PAUSED);
		publish(w);
		double t_paused = mg_now_s();
		pthread_mutex_lock(&rn->m);
		while (atomic_load(&rn->paused) && !atomic_load(&r->cancel))
			pthread_cond_wait(&rn->cv, &rn->m);
		pthread_mutex_unlock(&rn->m);
		w->pace_origin += mg_now_s() - t_paused;
		atomic_store(&r->state, RUN_RUNNING);
	}
	/* pacing: simulated time t shows after t / factor s of wall clock */
	int pace = atomic_load(&rn->pace);
	double factor = pace_factor[pace >= 0 && pace < PACE_COUNT ? pace : 0];
	if (factor > 0.0) {
		double due = w->pace_origin + (s.t - w->t_origin) / factor;
		while (!atomic_load(&r->cancel) && mg_now_s() < due) {
			double left = fmin(due - mg_now_s(), 0.02);
			if (left > 0) {
				struct timespec ts = {0, (long)(left * 1e9)};
				nanosleep(&ts, NULL);
			}
		}
	} else {
		w->pace_origin = now;
		w->t_origin = s.t;
	}
	return !atomic_load(&r->cancel);
}

/*
 * Workers yield to the UI thread: on Linux the nice value is per thread and
 * inherited by the threads it creates (the sweep's pool), so a keystroke is
 * answered at once even with every core busy.
 */
void jobs_yield_to_ui(int nice)
{
	if (setpriority(PRIO_PROCESS, 0, nice) != 0) {
		/* not permitted or not per-thread here: the threads run at the UI's priority */
	}
}

/* The run's "stop", for its set-up (struct mg_cancel, rail_store_get). */
static bool run_cancelled(void *user)
{
	return atomic_load(&((struct tui_run *)user)->cancel);
}

static bool run_stop(void *user, double done)
{
	(void)done;
	return run_cancelled(user);
}

static void *run_thread(void *arg)
{
	struct tui_run *r = arg;
	struct runner *rn = r->runner;
	jobs_yield_to_ui(5);
	struct worker w = {.rn = rn, .r = r, .pace_origin = mg_now_s()};
	mg_peaks_init(&w.live.peaks, &r->scene);
	r->started = mg_now_s();
	enum mg_status st;
	const struct mg_rail *rail = rail_store_get(&rn->rails, &r->scene, run_cancelled, r, &st);
	if (rail) {
		struct mg_cancel cancel = {run_stop, r};
		st = mg_run_cancellable(&r->scene, rail, on_step, &w, &cancel, &r->sum);
		rail_store_put(&rn->rails, rail);
	} else {
		memset(&r->sum, 0, sizeof r->sum);
		r->sum.event.status = st;
	}
	r->wall = mg_now_s() - r->started;
	r->status = st;
	publish(&w);
	atomic_store(&r->state, st == MG_OK          ? RUN_DONE
	                        : st == MG_CANCELLED ? RUN_CANCELLED
	                                             : RUN_FAILED);
	term_wake();
	return NULL;
}

void runner_init(struct runner *rn)
{
	memset(rn, 0, sizeof *rn);
	rail_store_init(&rn->rails);
	pthread_mutex_init(&rn->m, NULL);
	pthread_cond_init(&rn->cv, NULL);
}

static bool run_going(struct tui_run *r)
{
	int st = atomic_load(&r->state);
	return st == RUN_RUNNING || st == RUN_PAUSED;
}

static void ask_to_stop(struct runner *rn, struct tui_run *r)
{
	pthread_mutex_lock(&rn->m);
	atomic_store(&r->cancel, true);
	pthread_cond_broadcast(&rn->cv);
	pthread_mutex_unlock(&rn->m);
}

static void join(struct tui_run *r)
{
	if (r->joinable) {
		pthread_join(r->thread, NULL);
		r->joinable = false;
	}
}

void runner_reap(struct runner *rn)
{
	int k = 0;
	for (int i = 0; i < rn->n_retired; i++) {
		struct tui_run *r = rn->retired[i];
		if (run_going(r)) {
			rn->retired[k] = r;
			rn->destroy[k++] = rn->destroy[i];
			continue;
		}
		join(r);
		if (rn->destroy[i])
			run_destroy(r);
	}
	rn->n_retired = k;
}

void runner_finish(struct runner *rn)
{
	rail_store_close(&rn->rails); /* every synthesis and every wait for one stops */
	if (rn->run) {
		ask_to_stop(rn, rn->run);
		join(rn->run);
	}
	for (int i = 0; i < rn->n_retired; i++) {
		ask_to_stop(rn, rn->retired[i]);
		join(rn->retired[i]);
		if (rn->destroy[i])
			run_destroy(rn->retired[i]);
	}
	rn->n_retired = 0;
	rn->run = NULL;
	rail_store_finish(&rn->rails);
	pthread_cond_destroy(&rn->cv);
	pthread_mutex_destroy(&rn->m);
}

void runner_cancel(struct runner *rn)
{
	if (rn->run)
		ask_to_stop(rn, rn->run);
}

int runner_start(struct runner *rn, struct tui_run *r, bool drop_old)
{
	struct tui_run *old = rn->run;
	runner_reap(rn);
	if (old && run_going(old) && rn->n_retired < 32) {
		ask_to_stop(rn, old);
		rn->retired[rn->n_retired] = old;
		rn->destroy[rn->n_retired++] = drop_old;
	} else if (old) {
		ask_to_stop(rn, old);
		join(old); /* ended already, or no room to keep it aside */
		if (drop_old)
			run_destroy(old);
	}
	runner_set_paused(rn, false);
	r->runner = rn;
	rn->run = r;
	if (pthread_create(&r->thread, NULL, run_thread, r) != 0) {
		atomic_store(&r->state, RUN_FAILED);
		r->status = MG_ERR_NOMEM;
		return -1;
	}
	r->joinable = true;
	return 0;
}

void runner_set_paused(struct runner *rn, bool paused)
{
	pthread_mutex_lock(&rn->m);
	atomic_store(&rn->paused, paused);
	pthread_cond_broadcast(&rn->cv);
	pthread_mutex_unlock(&rn->m);
}

bool runner_busy(struct runner *rn)
{
	return rn->run && run_going(rn->run);
}
