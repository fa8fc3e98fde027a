/*
 * The explorer's main loop, interactive or driven by a key script, its keys'
 * dispatch and its set-up (mg_tui_run).  The session is in session.c, the
 * actions and key table in actions.c, the overlays in overlays.c, the frame
 * in frame.c, the views in views.c.
 */
#include "app.h"
#include "actions.h"
#include "atomic_file.h"
#include "autosave.h"
#include "frame.h"
#include "overlays.h"
#include "panel.h"
#include "scene_find.h"
#include "script.h"
#include "session.h"
#include "term.h"
#include "tui.h"
#include "views.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ---- keys ---- */

/* A render that ended well: where its frames are and, in that folder, how to make the video. */
static void render_finished(struct tui *t, const struct render_job *rj)
{
	char path[1100], err[300];
	snprintf(path, sizeof path, "%s/ffmpeg.txt", rj->out_dir);
	struct mg_file f;
	bool saved = *rj->video && mg_file_open(&f, path, err, sizeof err);
	if (saved) {
		fprintf(f.f, "%s\n", rj->video);
		saved = mg_file_commit(&f, err, sizeof err);
	}
	tui_message(t, R_GOOD, "render done: %d frames (%s view), %.0f s;%s %s/", rj->frames,
	            rj->view, rj->wall, saved ? " video command in ffmpeg.txt of" : "",
	            rj->out_dir);
}

static void edit_key(struct tui *t, int key)
{
	enum le_result r = le_key(&t->edit, key);
	if (r == LE_CANCEL) {
		t->mode = MODE_NORMAL;
		tui_message(t, R_DIM, "%s unchanged", t->edit_param->name);
	} else if (r == LE_DONE) {
		t->mode = MODE_NORMAL;
		tui_set_param(t, t->edit_param, t->edit.buf);
	}
}

static void prompt_key(struct tui *t, int key)
{
	enum le_result r = le_key(&t->edit, key);
	if (r == LE_CANCEL) {
		t->mode = MODE_NORMAL;
		tui_message(t, R_DIM, "cancelled");
	} else if (r == LE_DONE) {
		t->mode = MODE_NORMAL;
		t->msg[0] = '\0';
		char text[sizeof t->edit.buf];
		snprintf(text, sizeof text, "%s", t->edit.buf);
		t->prompt_done(t, text);
	}
}

static void confirm_key(struct tui *t, int key)
{
	t->mode = MODE_NORMAL;
	t->msg[0] = '\0';
	if (key == 'y' || key == 'Y')
		t->prompt_done(t, t->confirm_text);
	else
		tui_message(t, R_DIM, "cancelled: nothing written (s saves under another name)");
}

static void handle_key(struct tui *t, int key)
{
	if (key == TK_QUIT) {
		tui_take_quit(t);
		return;
	}
	if (key == TK_RESIZE || key == TK_NONE)
		return;
	t->interrupt_armed = false;
	if (tui_too_small()) { /* nothing can be seen: q quits, the rest does nothing */
		if (key == 'q')
			tui_act_quit(t);
		return;
	}
	if (key != 'q')
		t->quit_armed = false;
	switch (t->mode) {
	case MODE_EDIT: edit_key(t, key); return;
	case MODE_PROMPT: prompt_key(t, key); return;
	case MODE_MENU: tui_menu_key(t, key); return;
	case MODE_DIALOG: tui_dialog_key(t, key); return;
	case MODE_CONFIRM: confirm_key(t, key); return;
	case MODE_NORMAL: break;
	}
	t->msg[0] = '\0';
	const struct view_ops *v = views[t->view];
	if (v->key && v->key(t, key))
		return;
	if ((v->params_beside && !t->zoom) || t->view == VIEW_RUN || t->view == VIEW_SWEEP)
		if (params_key(t, key))
			return;
	for (size_t i = 0; i < tui_n_bindings; i++)
		if (tui_bindings[i].fn && tui_bindings[i].key == key &&
		    (tui_bindings[i].view < 0 || tui_bindings[i].view == (int)t->view)) {
			tui_bindings[i].fn(t);
			return;
		}
	tui_message(t, R_DIM, "no such key here: ? lists them");
}

/* A train's run ended: the explorer shows its worst car, as maglev run headlines it (the
 * largest car body acceleration, mg_peaks_worst_car), until [ or ] picks one. */
static void show_worst_car(struct tui *t)
{
	struct tui_run *r = t->run;
	if (!r || r->cars < 2 || r->worst_looked || atomic_load(&r->state) != RUN_DONE)
		return;
	r->worst_looked = true;
	int worst = mg_peaks_worst_car(&r->sum.peaks);
	if (t->car_picked || worst < 0 || worst >= r->cars || worst == t->car)
		return;
	t->car = worst;
	run_show_car(r, worst);
	if (t->pinned && t->pinned != r)
		run_show_car(t->pinned, worst);
	tui_message(t, R_GOOD, "showing car %d, the worst ride of the %d ([ ] other cars)",
	            worst + 1, r->cars);
}

/* Takes in what the jobs have done.  True while something runs. */
static bool pump(struct tui *t, bool *busy_for_wait)
{
	if (t->tuning && atomic_load(&t->tune.finished)) {
		tune_join(&t->tune);
		t->tuning = false;
		if (t->mode == MODE_NORMAL || t->mode == MODE_MENU) {
			t->mode = MODE_DIALOG;
			t->msg[0] = '\0';
		}
	}
	bool views_busy = views_poll(t);
	if (t->sweep_due > 0 && mg_now_s() >= t->sweep_due)
		tui_start_sweep(t);
	runner_reap(&t->runner);
	show_worst_car(t);
	sweep_reap(&t->sweep);
	if (t->pin_pending && t->run && !runner_busy(&t->runner)) {
		t->pin_pending = false;
		tui_act_pin(t);
	}
	if ((t->render.fd >= 0 || render_job_busy(&t->render)) && render_job_poll(&t->render)) {
		struct render_job *rj = &t->render;
		if (rj->saw_unknown)
			tui_message(t, R_ERROR,
			            "render: this maglev was built without the renderer");
		else if (rj->exit_code == 0)
			render_finished(t, rj);
		else
			tui_message(t, R_ERROR, "render failed (exit %d): %s", rj->exit_code,
			            rj->line);
	}
	bool run_busy = runner_busy(&t->runner) && atomic_load(&t->run->state) != RUN_PAUSED;
	bool sweeping = sweep_busy(&t->sweep) || t->sweep_due > 0;
	bool busy = run_busy || t->tuning || sweeping || render_job_busy(&t->render) || views_busy;
	if (busy_for_wait)
		*busy_for_wait = run_busy || t->tuning || sweeping || views_busy;
	return busy;
}

/* ---- set-up ---- */

static void build_rows(struct tui *t)
{
	const char *section = "";
	t->n_rows = 0;
	for (int i = 0; i < mg_param_count && t->n_rows + 2 <= MAX_ROWS; i++) {
		if (strcmp(mg_params[i].section, section)) {
			section = mg_params[i].section;
			t->row_param[t->n_rows] = -1;
			t->row_section[t->n_rows++] = section;
		}
		t->row_param[t->n_rows] = i;
		t->row_section[t->n_rows++] = section;
	}
	t->sel = 1;
}

static void run_script(struct tui *t, const struct script *s, const char *dump, enum mg_tui_end *rc)
{
	for (int i = 0; i < s->n && !t->quit; i++) {
		const struct script_cmd *c = &s->cmd[i];
		switch (c->op) {
		case SC_KEYS:
			for (int k = 0; k < c->n_keys && !t->quit; k++) {
				double t0 = mg_now_s();
				handle_key(t, c->keys[k]);
				pump(t, NULL);
				tui_draw(t);
				double lat = mg_now_s() - t0;
				t->lat_key_max = fmax(t->lat_key_max, lat);
				t->lat_key_sum += lat;
				t->lat_key_n++;
			}
			break;
		case SC_WAIT:
		case SC_WAIT_RENDER:
			for (;;) {
				bool busy_wait;
				bool busy = pump(t, &busy_wait);
				tui_draw(t);
				if (c->op == SC_WAIT ? !busy_wait : !busy)
					break;
				int fd = t->render.fd;
				term_wait(20, &fd, 1);
			}
			break;
		case SC_DUMP:
			pump(t, NULL);
			tui_draw(t);
			if (term_dump(c->arg) != 0) {
				fprintf(stderr, "maglev tui: %s: %s\n", c->arg, strerror(errno));
				*rc = MG_TUI_FAILED;
			}
			break;
		case SC_RESIZE:
			term_resize(c->b, c->a);
			tui_draw(t);
			break;
		case SC_SLEEP: {
			struct timespec ts = {c->a / 1000, (long)(c->a % 1000) * 1000000L};
			nanosleep(&ts, NULL);
			pump(t, NULL);
			tui_draw(t);
			break;
		}
		}
	}
	if (dump) {
		/* the final screen once the work is done; after q, the screen as it is */
		bool busy_wait = true;
		while (!t->quit && (pump(t, &busy_wait), busy_wait)) {
			int fd = -1;
			term_wait(20, &fd, 0);
		}
		tui_draw(t);
		if (term_dump(dump) != 0) {
			fprintf(stderr, "maglev tui: %s: %s\n", dump, strerror(errno));
			*rc = MG_TUI_FAILED;
		}
	}
}

static void interactive(struct tui *t)
{
	tui_draw(t);
	while (!t->quit) {
		bool busy = pump(t, NULL);
		int fd = t->render.fd;
		/* no busy loop: block until a key or a job's wake-up; redraw at most 30 Hz while
		 * busy */
		int key = term_wait(busy ? 33 : -1, &fd, 1);
		double t0 = mg_now_s();
		handle_key(t, key);
		/* keys that came together (a paste, a held key, a flood) are all taken before one
		 * redraw, for up to 50 ms: a redraw per key would fall ever further behind */
		int keys = key != TK_NONE && key != TK_RESIZE;
		while (keys && !t->quit && mg_now_s() - t0 < 0.050) {
			int more = term_wait(0, NULL, 0);
			if (more == TK_NONE)
				break;
			handle_key(t, more);
			keys += more != TK_RESIZE;
		}
		pump(t, NULL);
		tui_draw(t);
		if (keys) {
			double lat = mg_now_s() - t0;
			t->lat_key_max = fmax(t->lat_key_max, lat);
			t->lat_key_sum += lat;
			t->lat_key_n++;
		}
	}
}

/* An output of the session that is one of its inputs would destroy it (say why, true). */
static bool names_input(const char *what, const char *out, const char *scene, const char *script)
{
	const char *is = scene && mg_file_same(out, scene)     ? "the scene being read"
	                 : script && mg_file_same(out, script) ? "the key script"
	                                                       : NULL;
	if (is)
		fprintf(stderr, "maglev tui: %s %s: that is %s; choose another file\n", what, out,
		        is);
	return is != NULL;
}

enum mg_tui_end mg_tui_run(const struct mg_tui_options *o, int *signal)
{
	const char *script_path = o->script_path, *dump = o->dump;
	bool headless = script_path != NULL;
	*signal = 0;
	struct script script = {0};
	char err[600];
	if (script_path && script_load(script_path, &script, err, sizeof err) != 0) {
		fprintf(stderr, "maglev tui: %s\n", err);
		return MG_TUI_REFUSED;
	}
	enum mg_tui_end rc = MG_TUI_DONE;
	struct tui *t = calloc(1, sizeof *t);
	if (t) {
		t->undo = calloc(MAX_UNDO, sizeof *t->undo);
		t->redo = calloc(MAX_UNDO, sizeof *t->redo);
	}
	if (!t || !t->undo || !t->redo || !views_init(t)) {
		fprintf(stderr, "maglev tui: out of memory\n");
		rc = MG_TUI_FAILED;
		goto out;
	}
	t->scene = o->scene;
	bool clash = dump && names_input("--dump", dump, o->scene_path, script_path);
	for (int i = 0; i < script.n && !clash; i++)
		if (script.cmd[i].op == SC_DUMP) {
			snprintf(err, sizeof err, "%s:%d: dump", script_path, script.cmd[i].line);
			clash = names_input(err, script.cmd[i].arg, o->scene_path, script_path);
		}
	if (clash) {
		rc = MG_TUI_REFUSED;
		goto out;
	}
	/* a scene of the program's own folders, by name or by path, is not the user's */
	t->installed = o->installed || (o->scene_path && mg_scene_in_scene_dirs(o->scene_path));
	t->baseline = t->scene;
	if (o->scene_path)
		snprintf(t->path, sizeof t->path, "%s", o->scene_path);
	t->modified = o->modified;
	t->exe = o->exe;
	t->headless = headless;
	build_rows(t);
	channels_init();
	t->chan_on[CH_BODY_ACC] = true;
	t->chan_on[CH_GAP_MIN] = true;
	t->chan_on[CH_SPAN_ACC] = true;
	t->sweep_on[SW_BODY] = true;
	t->sweep_on[SW_SPAN_ACC] = true;
	runner_init(&t->runner);
	sweep_init(&t->sweep);
	render_init(&t->render);
	const char *nc = getenv("NO_COLOR");
	struct term_opts to = {
	    .headless = headless, .rows = o->rows, .cols = o->cols, .no_color = nc && *nc};
	int started = term_start(&to, err, sizeof err);
	if (started != 0) {
		fprintf(stderr, "maglev tui: %s\n", err);
		rc = started == TERM_UNSUITABLE ? MG_TUI_REFUSED : MG_TUI_FAILED;
		goto stop_jobs;
	}
	autosave_offer(t);
	tui_update_stability(t);
	t->edit_at = mg_now_s();
	tui_start_run(t);
	t->edit_run = t->run ? t->run->id : 0;
	if (headless)
		run_script(t, &script, dump, &rc);
	else
		interactive(t);
	autosave_write(t, t->quit_sig); /* the signals still ours: a second cannot cut it short */
	if (t->quit_sig) { /* ended by a signal: the caller exits with 128 + it (README) */
		rc = MG_TUI_SIGNALLED;
		*signal = t->quit_sig;
	}
stop_jobs:
	/* the workers first, which takes milliseconds (each long step stops when asked): none
	 * may wake the terminal once term_stop has closed the pipe it writes to */
	runner_finish(&t->runner);
	sweep_finish(&t->sweep);
	tune_stop(&t->tune);
	tune_join(&t->tune);
	views_finish(t); /* the loop view's job among them */
	render_job_stop(&t->render);
	term_stop(); /* does nothing if it never started */
	if (o->timing)
		fprintf(stderr,
		        "maglev tui: edit to first plot: %d edits, mean %.2f ms, max %.2f ms; "
		        "key to redrawn screen: %d keys, mean %.2f ms, max %.2f ms\n",
		        t->lat_edit_n, t->lat_edit_n ? 1e3 * t->lat_edit_sum / t->lat_edit_n : 0.0,
		        1e3 * t->lat_edit_max, t->lat_key_n,
		        t->lat_key_n ? 1e3 * t->lat_key_sum / t->lat_key_n : 0.0,
		        1e3 * t->lat_key_max);
	if (t->pinned && t->pinned != t->run)
		run_destroy(t->pinned);
	run_destroy(t->run);
out:
	script_free(&script);
	if (t) {
		views_finish(t); /* a second call lets go of nothing */
		free(t->undo);
		free(t->redo);
	}
	free(t);
	return rc;
}
