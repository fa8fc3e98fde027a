/* A run drawn as PNG frames or a video (movie.h). */
#include "movie.h"

#include "frame_pipe.h"
#include "gfx.h"
#include "hud.h"
#include "png_ring.h"

#include "channels.h"
#include "params.h"
#include "scene_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct mg_movie_config mg_movie_config_default(void)
{
	return (struct mg_movie_config){.out_dir = ".",
	                                .png = true,
	                                .video_fd = -1,
	                                .video_stall_s = 60.0,
	                                .width = 1280,
	                                .height = 720,
	                                .samples = 4,
	                                .fps = 30.0,
	                                .slowmo = 1.0,
	                                .exaggerate = 0.0,
	                                .view = MG_VIEW_SIDE,
	                                .span = 0,
	                                .backend = mg_backend_default(),
	                                .first = 0,
	                                .last = -1,
	                                .workers = 2};
}

int mg_movie_frame_count(const struct mg_movie_config *cfg, double t_end)
{
	double dtf = 1.0 / (cfg->fps * cfg->slowmo);
	return (int)floor(t_end / dtf + 1e-9) + 1;
}

/* ---- the run's whole history, before any frame ---- */

/* What the strip charts show, per accepted step of the run, and its extremes: the
 * charts' scale is fixed from these, so it is one scale for every frame. */
struct history {
	double *t, *acc, *gap; /* s, m/s^2 (the first car's body, up), m (the train's least) */
	int n;
	size_t cap;
	double acc_peak; /* m/s^2, the largest |acc| */
	double x_last;   /* m, the furthest x_front */
	double x_first;  /* m, the least x_front (0, or -run.approach at the start) */
	double heave;    /* m, the largest |heave| of any car's frame or body */
};

/* The train's least gap now: the least of its cars' (channels.def h_min), m. */
static double least_gap(const struct mg_sim *sim, int cars)
{
	double g = INFINITY;
	for (int c = 0; c < cars; c++)
		g = fmin(g, mg_channel_value(MG_CH_GAP_MIN, sim, c));
	return g;
}

static void record(struct history *h, const struct mg_sim *sim, int cars)
{
	const struct mg_frame *f = mg_sim_frame(sim);
	if ((size_t)h->n >= h->cap)
		return;
	h->t[h->n] = f->t;
	h->acc[h->n] = mg_channel_value(MG_CH_BODY_ACC, sim, 0); /* the first car's a_v */
	h->gap[h->n] = least_gap(sim, cars);
	h->acc_peak = fmax(h->acc_peak, fabs(h->acc[h->n]));
	h->x_last = fmax(h->x_last, f->x_front);
	h->x_first = fmin(h->x_first, f->x_front);
	for (int c = 0; c < cars; c++)
		h->heave = fmax(h->heave, fmax(fabs(f->car[c].frame[0]), fabs(f->car[c].body[0])));
	h->n++;
}

/*
 * Runs the scene once through to its end, as the drawing pass will (the same scene on
 * the same rail gives the same steps, bit for bit): a run is milliseconds beside its
 * frames, and only then is the whole run's scale known before the first frame.
 */
static enum mg_movie_status run_history(const struct mg_scene *scene, const struct mg_rail *rail,
                                        const struct mg_cancel *cancel, struct history *h,
                                        char *err, size_t errlen)
{
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create_on(scene, rail, &st);
	if (!sim) {
		snprintf(err, errlen, "%s", mg_status_str(st));
		return MG_MOVIE_ERR_NOMEM;
	}
	int cars = mg_sim_derived(sim)->cars;
	record(h, sim, cars);
	for (long k = 1;; k++) {
		st = mg_sim_step(sim);
		if (st == MG_ERR_DIVERGED) /* the step was not accepted */
			break;
		record(h, sim, cars);
		if (st != MG_OK)
			break;
		if (k % 4096 == 0 && mg_cancel_asked(cancel, 0.0)) {
			mg_sim_destroy(sim);
			snprintf(err, errlen, "cancelled");
			return MG_MOVIE_CANCELLED;
		}
	}
	mg_sim_destroy(sim);
	return MG_MOVIE_OK;
}

/* ---- stepping the drawing pass ---- */

/* The solver's state at a step, as far as a frame needs it: the guideway's profile
 * is taken only for the steps around a frame's instant. */
struct step_state {
	struct mg_frame f;
	float *profile; /* mg_world_profile_size() */
	bool has_profile;
};

/* The drawing pass's sim and the two steps around the next frame's instant. */
struct stepper {
	struct mg_sim *sim;
	const struct mg_world *w;
	struct step_state prev, cur;
	size_t np;
	double dt;
	bool ended;
};

static void take(struct step_state *s, const struct mg_sim *sim)
{
	s->f = *mg_sim_frame(sim);
	s->has_profile = false;
}

static void take_profile(struct step_state *s, const struct mg_world *w, const struct mg_sim *sim)
{
	mg_world_profile(w, sim, s->profile);
	s->has_profile = true;
}

static void stepper_start(struct stepper *s)
{
	take(&s->cur, s->sim);
	take_profile(&s->cur, s->w, s->sim);
	s->prev.f = s->cur.f;
	memcpy(s->prev.profile, s->cur.profile, s->np * sizeof *s->prev.profile);
	s->prev.has_profile = true;
}

/* Steps until the frame at tf lies between prev and cur, both profiled; false if the
 * run ended before it. */
static bool stepper_reach(struct stepper *s, double tf)
{
	while (s->cur.f.t < tf - 1e-9 && !s->ended) {
		/* the step that reaches the frame's instant: both its ends are drawn */
		bool brackets = s->cur.f.t + s->dt >= tf - 1e-9;
		if (brackets && !s->cur.has_profile)
			take_profile(&s->cur, s->w, s->sim);
		struct step_state keep = s->prev;
		s->prev = s->cur;
		s->cur = keep; /* swap the buffers, then fill cur */
		enum mg_status st = mg_sim_step(s->sim);
		if (st == MG_ERR_DIVERGED) {
			s->cur = s->prev; /* the step was not accepted */
			s->ended = true;
			break;
		}
		take(&s->cur, s->sim);
		if (brackets)
			take_profile(&s->cur, s->w, s->sim);
		if (st != MG_OK)
			s->ended = true;
	}
	if (s->cur.f.t < tf - 1e-9)
		return false;
	if (!s->cur.has_profile) /* the sim is at cur (a step not taken leaves it there) */
		take_profile(&s->cur, s->w, s->sim);
	if (!s->prev.has_profile) {
		memcpy(s->prev.profile, s->cur.profile, s->np * sizeof *s->prev.profile);
		s->prev.has_profile = true;
	}
	return true;
}

/* The instant tf, linearly between prev and cur; the profile goes into p_draw. */
static void view_state_at(const struct stepper *s, double tf, int cars, int loads, float *p_draw,
                          struct mg_view_state *vs)
{
	const struct mg_frame *pf = &s->prev.f, *cf = &s->cur.f;
	double span = cf->t - pf->t;
	double a = span > 0 ? (tf - pf->t) / span : 1.0;
	a = fmin(fmax(a, 0.0), 1.0);
	memset(vs, 0, sizeof *vs);
	vs->t = tf;
#define LERP(x, y) ((x) + a * ((y) - (x)))
	vs->x_front = LERP(pf->x_front, cf->x_front);
	vs->cars = cars;
	for (int c = 0; c < cars; c++) {
		const struct mg_car_state *pc = &pf->car[c], *cc = &cf->car[c];
		vs->car[c].frame_heave = LERP(pc->frame[0], cc->frame[0]);
		vs->car[c].frame_pitch = LERP(pc->frame_pitch[0], cc->frame_pitch[0]);
		vs->car[c].body_heave = LERP(pc->body[0], cc->body[0]);
		vs->car[c].body_pitch = LERP(pc->body_pitch[0], cc->body_pitch[0]);
	}
	for (int k = 0; k < loads; k++)
		vs->gap[k] = LERP(pf->gap[k], cf->gap[k]);
	for (size_t i = 0; i < s->np; i++)
		p_draw[i] = (float)LERP(s->prev.profile[i], s->cur.profile[i]);
#undef LERP
	vs->profile = p_draw;
}

/* ---- the outputs of a frame ---- */

struct outputs {
	struct mg_png_ring *ring;   /* NULL: no PNG files */
	struct mg_frame_pipe *pipe; /* NULL: no video */
	size_t frame_bytes;
};

/* Reads the frame back into each output's buffer and hands it on. */
static enum mg_movie_status frame_out(struct mg_gfx *g, struct outputs *o, const char *path,
                                      char *err, size_t errlen)
{
	unsigned char *png = NULL, *video = NULL;
	if (o->ring && !(png = mg_png_ring_acquire(o->ring)))
		return MG_MOVIE_ERR_IO; /* a worker failed; its message comes at finish */
	if (o->pipe && !(video = mg_frame_pipe_acquire(o->pipe))) {
		if (png)
			mg_png_ring_release(o->ring);
		/* Ctrl-C while the encoder was not taking frames */
		return mg_frame_pipe_cancelled(o->pipe) ? MG_MOVIE_CANCELLED : MG_MOVIE_ERR_IO;
	}
	if (!mg_gfx_read(g, png ? png : video, err, errlen)) {
		if (png)
			mg_png_ring_release(o->ring);
		if (video)
			mg_frame_pipe_release(o->pipe);
		return MG_MOVIE_ERR_GL;
	}
	if (png && video)
		memcpy(video, png, o->frame_bytes);
	if (png)
		mg_png_ring_submit(o->ring, path);
	if (video)
		mg_frame_pipe_submit(o->pipe);
	return MG_MOVIE_OK;
}

/* Waits for the outputs; the first failure (if any) goes into err. */
static bool outputs_finish(struct outputs *o, int *written, char *err, size_t errlen)
{
	bool ok_png = true, ok_video = true;
	char e1[512] = "", e2[256] = "";
	int n_png = mg_png_ring_finish(o->ring, &ok_png, e1, sizeof e1);
	int n_video = mg_frame_pipe_finish(o->pipe, &ok_video, e2, sizeof e2);
	*written = o->ring ? n_png : n_video;
	if (!ok_png)
		snprintf(err, errlen, "%s", e1);
	else if (!ok_video)
		snprintf(err, errlen, "video: %s", e2);
	return ok_png && ok_video;
}

/* ---- the frame loop ---- */

/* Everything a frame is drawn from. */
struct movie {
	const struct mg_scene *scene;
	const struct mg_movie_config *cfg;
	struct mg_gfx *g;
	struct mg_world *w;
	struct stepper st;
	struct history h;
	struct outputs out;
	float *profiles, *p_draw; /* prev's, cur's and the drawn one, np each */
	int cars, loads;
	double t_end, acc_range;
	double exag, disp; /* the drawing's magnification; the run's largest vertical
	                      displacement (settlement or heave), m */
	bool exag_chosen;  /* exag is the overview's, chosen for disp */
	unsigned bearings; /* hud.h MG_HUD_RESTRAINED | MG_HUD_CLAMPED: the route's supports */
	bool early;        /* the run ends before its t_end: t_end is when, and a frame shows it */
};

/* Draws the frame at tf; *x_front is where the train's front is then. */
static void draw_frame(struct movie *m, double tf, char *status, size_t status_len, double *x_front)
{
	const struct mg_movie_config *cfg = m->cfg;
	struct mg_view_state vs;
	view_state_at(&m->st, tf, m->cars, m->loads, m->p_draw, &vs);
	vs.span = cfg->span;
	static const float sky[3] = {0.8f, 0.87f, 0.93f};
	mg_gfx_begin(m->g, sky);
	mg_world_draw(m->w, cfg->view, &vs);
	const struct mg_event *ev = mg_sim_event(m->st.sim);
	char status_short[64] = "";
	if (ev->status == MG_ERR_CONTACT && m->st.cur.f.t >= ev->t) {
		snprintf(status, status_len,
		         "CONTACT: magnet %d (car %d) touched the rail at t = %.4f s", ev->magnet,
		         ev->car, ev->t);
		snprintf(status_short, sizeof status_short, "CONTACT: magnet %d, %.4f s",
		         ev->magnet, ev->t);
	}
	/* the chart shows the steps up to this frame's instant */
	int n_show = m->h.n;
	while (n_show > 1 && m->h.t[n_show - 1] > tf + 1e-9)
		n_show--;
	char where[16], model[32];
	mg_param_get_text(m->scene, mg_param_find("vehicle.model"), model, sizeof model);
	const char *scale_at = NULL;
	double ppm = mg_world_scale(m->w, cfg->view, &vs, &scale_at);
	struct mg_hud hud = {
	    .t = tf,
	    .t_end = m->t_end,
	    .speed = mg_run_speed_at(&m->scene->run, tf), /* M-1.2 */
	    .x_front = vs.x_front,
	    .x_last = m->h.x_last,
	    .x_first = m->h.x_first,
	    .where = mg_span_name(m->scene, mg_span_at(m->scene, vs.x_front), where, sizeof where),
	    .exag = m->exag,
	    .exag_for = m->exag_chosen ? m->disp : 0.0,
	    .h0 = m->scene->vehicle.gap,
	    .gap_limit = isfinite(mg_gap_limit(m->scene)) ? mg_gap_limit(m->scene) : 0.0,
	    .view = mg_view_name(cfg->view),
	    .status = status[0] ? status : NULL,
	    .status_short = status_short[0] ? status_short : NULL,
	    .hist_t = m->h.t,
	    .hist_body_acc = m->h.acc,
	    .hist_gap_min = m->h.gap,
	    .n_hist = n_show,
	    .acc_range = m->acc_range,
	    .px_per_m = ppm,
	    .scale_at = scale_at,
	    .cars = m->cars,
	    .bearings = m->bearings,
	    .lacks = MG_HAS_MASK & ~mg_model_has(m->scene),
	    .model = model};
	mg_hud_draw(m->g, &hud, NULL);
	*x_front = vs.x_front;
}

/* The magnification: asked, or chosen from the whole run (the overview's: the supports'
 * settlement or a car's heave on it, whichever is larger). */
static void choose_exag(struct movie *m)
{
	const struct mg_movie_config *cfg = m->cfg;
	m->disp = m->h.heave;
	for (int j = 0; j <= m->scene->guideway.n_spans; j++)
		m->disp = fmax(m->disp, fabs(mg_support_settlement(m->scene, j)));
	m->exag_chosen = cfg->exaggerate == 0.0 && cfg->view == MG_VIEW_OVERVIEW;
	m->exag = cfg->exaggerate > 0 ? cfg->exaggerate : MG_WORLD_EXAG;
	if (m->exag_chosen)
		m->exag = mg_world_overview_exag(m->scene, m->disp, cfg->width, cfg->height);
}

/* The world at that magnification, and the stepper's profiles of it. */
static enum mg_movie_status movie_world(struct movie *m, char *err, size_t errlen)
{
	if (!(m->w = mg_world_create(m->g, m->scene, m->exag, err, errlen)))
		return MG_MOVIE_ERR_GL;
	m->st.w = m->w;
	m->st.np = mg_world_profile_size(m->w);
	m->st.dt = m->scene->run.dt;
	float *profiles = m->profiles = malloc(3 * m->st.np * sizeof *profiles);
	if (!profiles) {
		snprintf(err, errlen, "out of memory");
		return MG_MOVIE_ERR_NOMEM;
	}
	m->st.prev.profile = profiles;
	m->st.cur.profile = profiles + m->st.np;
	m->p_draw = profiles + 2 * m->st.np;
	return MG_MOVIE_OK;
}

/* Sets up what the frames are drawn with: the context, the rail and the drawing pass's
 * sim, the whole run's history, then the world; a message in err if not MG_MOVIE_OK. */
static enum mg_movie_status movie_open(struct movie *m, struct mg_rail **rail, char *err,
                                       size_t errlen)
{
	const struct mg_movie_config *cfg = m->cfg;
	struct mg_gfx_config gc = {cfg->backend, cfg->width, cfg->height, cfg->samples, NULL};
	if (!(m->g = mg_gfx_create(&gc, err, errlen)))
		return MG_MOVIE_ERR_GL;
	/* one rail for both passes: its synthesis is the slow part of a rich one's set-up */
	enum mg_status st;
	*rail = mg_rail_for_scene_cancellable(m->scene, cfg->cancel, &st);
	if (*rail)
		m->st.sim = mg_sim_create_on(m->scene, *rail, &st);
	if (!*rail || !m->st.sim) {
		snprintf(err, errlen, "%s", mg_status_str(st));
		return st == MG_CANCELLED ? MG_MOVIE_CANCELLED : MG_MOVIE_ERR_NOMEM;
	}
	const struct mg_derived *d = mg_sim_derived(m->st.sim);
	m->cars = d->cars;
	m->loads = d->loads;
	m->t_end = d->t_end;
	m->h.cap = (size_t)d->n_steps + 2;
	m->h.t = malloc(3 * m->h.cap * sizeof *m->h.t);
	if (!m->h.t) {
		snprintf(err, errlen, "out of memory");
		return MG_MOVIE_ERR_NOMEM;
	}
	m->h.acc = m->h.t + m->h.cap;
	m->h.gap = m->h.acc + m->h.cap;
	enum mg_movie_status ms = run_history(m->scene, *rail, cfg->cancel, &m->h, err, errlen);
	if (ms != MG_MOVIE_OK)
		return ms;
	m->acc_range = mg_hud_acc_range(m->h.acc_peak);
	/* a run that ends early (contact, lost, diverged): the charts span what it lasted, and
	 * one last frame shows its end */
	if (m->h.n > 0 && m->h.t[m->h.n - 1] < d->t_end - 0.5 * m->scene->run.dt) {
		m->t_end = m->h.t[m->h.n - 1];
		m->early = true;
	}
	choose_exag(m);
	for (int j = 0; j <= m->scene->guideway.n_spans; j++) { /* M-6.5b */
		double kr = mg_support_rotation(m->scene, j);
		m->bearings |= isinf(kr) ? MG_HUD_CLAMPED : kr > 0.0 ? MG_HUD_RESTRAINED : 0u;
	}
	return movie_world(m, err, errlen);
}

static enum mg_movie_status outputs_open(struct movie *m, char *err, size_t errlen)
{
	const struct mg_movie_config *cfg = m->cfg;
	m->out.frame_bytes = (size_t)cfg->width * (size_t)cfg->height * 3;
	if (cfg->png && !(m->out.ring = mg_png_ring_create(cfg->width, cfg->height, 3, cfg->workers,
	                                                   err, errlen)))
		return MG_MOVIE_ERR_NOMEM;
	if (cfg->video_fd >= 0 &&
	    !(m->out.pipe = mg_frame_pipe_create(cfg->video_fd, m->out.frame_bytes, 3,
	                                         cfg->video_stall_s, cfg->cancel, err, errlen)))
		return MG_MOVIE_ERR_NOMEM;
	return MG_MOVIE_OK;
}

static void movie_close(struct movie *m)
{
	mg_sim_destroy(m->st.sim);
	free(m->h.t);
	free(m->profiles);
	mg_world_destroy(m->w);
	mg_gfx_destroy(m->g);
}

enum mg_movie_status mg_movie_render(const struct mg_scene *scene,
                                     const struct mg_movie_config *cfg, mg_movie_fn fn, void *user,
                                     struct mg_movie_result *out, char *err, size_t errlen)
{
	memset(out, 0, sizeof *out);
	if (!(cfg->fps > 0.0 && cfg->fps <= 1000.0) ||
	    !(cfg->slowmo >= 1e-3 && cfg->slowmo <= 1e6) ||
	    !(cfg->exaggerate == 0.0 || (cfg->exaggerate >= 1.0 && cfg->exaggerate <= 1e5)) ||
	    cfg->workers < 1 || cfg->span < 0 || cfg->span > scene->guideway.n_spans ||
	    !(cfg->video_stall_s > 0.0) || (!cfg->png && cfg->video_fd < 0)) {
		snprintf(
		    err, errlen,
		    "fps must be in (0, 1000], slowmo in [0.001, 1e6], exaggerate 0 (chosen) or "
		    "in [1, 1e5], "
		    "span in [0, %d], and there must be PNG frames or a video to write",
		    scene->guideway.n_spans);
		return MG_MOVIE_ERR_INPUT;
	}
	double t0 = mg_now_s();
	struct movie m = {.scene = scene, .cfg = cfg};
	struct mg_rail *rail = NULL;
	enum mg_movie_status result = movie_open(&m, &rail, err, errlen);
	if (m.g) {
		snprintf(out->gl_version, sizeof out->gl_version, "%s", mg_gfx_version(m.g));
		snprintf(out->gl_renderer, sizeof out->gl_renderer, "%s", mg_gfx_renderer(m.g));
	}
	if (result != MG_MOVIE_OK)
		goto done;
	out->acc_range = m.acc_range;
	out->acc_peak = m.h.acc_peak;
	out->exaggerate = m.exag;
	out->exag_chosen = m.exag_chosen;
	out->displacement = m.disp;
	int total = mg_movie_frame_count(cfg, m.t_end);
	if (m.early && (total - 1) / (cfg->fps * cfg->slowmo) < m.t_end - 1e-9)
		total++; /* its last frame at the end itself */
	int first = cfg->first, last = cfg->last < 0 || cfg->last >= total ? total - 1 : cfg->last;
	out->total = total;
	out->first = first;
	out->frame_dt = 1.0 / (cfg->fps * cfg->slowmo);
	if (first < 0 || first > last) {
		snprintf(err, errlen, "frames %d:%d: the run has frames 0 to %d at this rate",
		         cfg->first, cfg->last, total - 1);
		result = MG_MOVIE_ERR_INPUT;
		goto done;
	}
	if ((result = outputs_open(&m, err, errlen)) != MG_MOVIE_OK)
		goto done;
	stepper_start(&m.st);
	char status[96] = "", path[4200], where[16];
	int queued = 0;
	for (int f = 0; f <= last; f++) {
		double tf = fmin(f * out->frame_dt, m.t_end);
		if (!stepper_reach(&m.st, tf))
			break; /* the run ended before this frame */
		if (f < first)
			continue;
		double x;
		draw_frame(&m, tf, status, sizeof status, &x);
		snprintf(path, sizeof path, "%s/frame_%05d.png", cfg->out_dir ? cfg->out_dir : ".",
		         f);
		if ((result = frame_out(m.g, &m.out, path, err, errlen)) != MG_MOVIE_OK)
			break;
		queued++;
		out->last = f;
		struct mg_movie_progress p = {
		    f,
		    queued,
		    last - first + 1,
		    mg_now_s() - t0,
		    tf,
		    x,
		    mg_span_name(scene, mg_span_at(scene, x), where, sizeof where)};
		if (fn && !fn(&p, user)) {
			result = MG_MOVIE_CANCELLED;
			break;
		}
	}
done:;
	char werr[512] = "";
	if (!outputs_finish(&m.out, &out->written, werr, sizeof werr)) {
		snprintf(err, errlen, "%s", werr);
		result = MG_MOVIE_ERR_IO;
	}
	if (m.st.sim)
		out->event = *mg_sim_event(m.st.sim);
	out->elapsed = mg_now_s() - t0;
	movie_close(&m);
	mg_rail_destroy(rail);
	return result;
}
