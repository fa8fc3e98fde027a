/*
 * The explorer's actions: the prompts, what each key does, and the one key table
 * (tui_bindings) that drives both dispatch and the help screen.
 */
#include "actions.h"
#include "app.h"
#include "autosave.h"
#include "scene_find.h"
#include "scene_io.h"
#include "session.h"
#include "term.h"
#include "view_run.h"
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

/* ---- prompts ---- */

/* A prompt offering text; fresh: the first typed character replaces it (as the value
 * editor's), else typing adds to it (a file name's folder kept). */
static void tui_prompt_as(struct tui *t, const char *label, const char *text, bool fresh,
                          void (*done)(struct tui *, const char *))
{
	snprintf(t->prompt, sizeof t->prompt, "%s", label);
	le_start(&t->edit, text, fresh);
	t->prompt_done = done;
	t->mode = MODE_PROMPT;
}

static void tui_prompt(struct tui *t, const char *label, const char *text,
                       void (*done)(struct tui *, const char *))
{
	tui_prompt_as(t, label, text, false, done);
}

/*
 * Writes the scene to path as its own file edited in place (mg_scene_save:
 * only the changed keys, its comments and layout kept), or every key when
 * it has no file; then the file is the scene's.
 */
static void save_write(struct tui *t, const char *path)
{
	char err[1200];
	struct stat st;
	const char *from =
	    *t->path && stat(t->path, &st) == 0 && S_ISREG(st.st_mode) ? t->path : NULL;
	int changed = 0;
	if (mg_scene_save(from, path, &t->scene, &changed, err, sizeof err) != 0) {
		tui_message(t, R_ERROR, "not saved: %s", err);
		return;
	}
	snprintf(t->path, sizeof t->path, "%s", path);
	t->installed = false; /* a file of the user's now: save_done refused the program's own */
	t->baseline = t->scene;
	t->modified = false;
	if (from)
		tui_message(t, R_GOOD,
		            "saved %s (%d key%s edited in place): `maglev run %s` gives "
		            "this run",
		            path, changed, changed == 1 ? "" : "s", path);
	else
		tui_message(t, R_GOOD, "saved %s: `maglev run %s` gives this run", path, path);
}

/* The name typed: never into the program's scene folders; an existing file only after y. */
static void save_done(struct tui *t, const char *path)
{
	if (!*path) {
		tui_message(t, R_WARN, "not saved: no file name");
		return;
	}
	if (mg_scene_in_scene_dirs(path)) {
		tui_message(t, R_ERROR,
		            "not saved: the shipped scenes' folder is never written (%s): save "
		            "under another name",
		            path);
		return;
	}
	struct stat st;
	if (stat(path, &st) != 0) {
		save_write(t, path);
		return;
	}
	if (S_ISDIR(st.st_mode)) {
		tui_message(t, R_ERROR, "not saved: %s is a folder", path);
		return;
	}
	snprintf(t->confirm_text, sizeof t->confirm_text, "%s", path);
	snprintf(t->prompt, sizeof t->prompt, "%s exists: replace it (y/n)? ", path);
	t->prompt_done = save_write;
	t->mode = MODE_CONFIRM;
}

/* A name for a copy in the working folder: ./NAME, else ./STEM-2.scene, -3, ... */
static void free_name(const char *path, char *buf, size_t len)
{
	const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
	int stem = (int)strlen(base);
	if (stem > 6 && strcmp(base + stem - 6, ".scene") == 0)
		stem -= 6;
	snprintf(buf, len, "./%.*s.scene", stem, base);
	for (int k = 2; k < 1000 && access(buf, F_OK) == 0; k++)
		snprintf(buf, len, "./%.*s-%d.scene", stem, base, k);
}

static void open_done(struct tui *t, const char *path)
{
	struct mg_scene s = mg_scene_default();
	struct mg_diags d;
	mg_diags_init(&d);
	/* a FIFO or a device would block the screen until something writes to
	 * it: the explorer opens regular files only (the command line reads any) */
	struct stat st;
	if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
		tui_message(t, R_ERROR, "%s: not a regular file (the scene is unchanged)", path);
		return;
	}
	int errors = mg_scene_read(path, &s, &d);
	if (errors) {
		tui_message(t, R_ERROR, "%s%s (%d error%s; the scene is unchanged)",
		            d.n ? d.text[0] : path, d.n ? "" : ": unreadable", errors,
		            errors == 1 ? "" : "s");
		return;
	}
	if (autosave_restore(t, path, &s))
		return;
	char what[1100];
	snprintf(what, sizeof what, "open %s", path);
	tui_commit(t, &s, what);
	snprintf(t->path, sizeof t->path, "%s", path);
	t->installed = mg_scene_in_scene_dirs(path);
	t->baseline = s;
	t->modified = false;
	tui_message(t, R_GOOD, "opened %s   u: back to the scene before", path);
}

/* One "KEY=FROM:TO:STEP" (or "FROM:TO:STEP", the key *key) into *key, a, b, c; 0, or -1 said. */
static int parse_range(struct tui *t, const char *text, const struct mg_param **key, double abc[3])
{
	const char *eq = strchr(text, '='), *range = eq ? eq + 1 : text;
	if (eq) {
		char name[64];
		snprintf(name, sizeof name, "%.*s", (int)(eq - text), text);
		*key = mg_param_find(name);
		if (!*key || ((*key)->kind != MG_KIND_REAL && (*key)->kind != MG_KIND_INT)) {
			tui_message(t, R_ERROR,
			            "sweep: %s is not a numeric key (maglev params lists them)",
			            name);
			return -1;
		}
	}
	char tail;
	if (sscanf(range, "%lf:%lf:%lf %c", &abc[0], &abc[1], &abc[2], &tail) != 3) {
		tui_message(t, R_ERROR,
		            "sweep: got '%s', wanted KEY=FROM:TO:STEP in the key's unit, e.g. "
		            "run.speed=100:700:10, and a second for a heat map",
		            text);
		return -1;
	}
	return 0;
}

/* The word "hold" (or "--hold-gains") of the sweep prompt taken out of text: whether it
 * was there (the base scene's auto gains for every point, M-5.3). */
static bool take_hold(char *text)
{
	static const char *const words[] = {"--hold-gains", "hold"};
	for (size_t k = 0; k < 2; k++) {
		size_t n = strlen(words[k]);
		for (char *p = text; (p = strstr(p, words[k])) != NULL; p++) {
			bool starts = p == text || strchr(" \t,;", p[-1]);
			bool ends = !p[n] || strchr(" \t,;", p[n]);
			if (starts && ends) {
				memmove(p, p + n, strlen(p + n) + 1);
				size_t len = strlen(text);
				while (len && strchr(" \t,;", text[len - 1]))
					text[--len] = '\0';
				return true;
			}
		}
	}
	return false;
}

/*
 * "KEY=FROM:TO:STEP" (a numeric key, in its shown unit) or "FROM:TO:STEP" (the
 * key swept), and optionally a second "KEY=FROM:TO:STEP" after a space: the
 * grid of both, drawn as a heat map; "hold" after them holds the base scene's auto gains
 * for every point (maglev sweep --hold-gains).
 */
static void range_done(struct tui *t, const char *text)
{
	const struct mg_param *key = t->sweep.key ? t->sweep.key : mg_param_sweep_key();
	const struct mg_param *key2 = NULL;
	char first[PARAM_TEXT];
	snprintf(first, sizeof first, "%s", text);
	bool hold = take_hold(first);
	char *second = strpbrk(first, " \t,;");
	if (second) {
		*second++ = '\0';
		second += strspn(second, " \t,;");
		if (!*second)
			second = NULL;
	}
	double r1[3], r2[3] = {0};
	if (parse_range(t, first, &key, r1) != 0)
		return;
	if (second) {
		if (!strchr(second, '=')) {
			tui_message(t, R_ERROR,
			            "sweep: the second range needs its key: KEY=FROM:TO:STEP");
			return;
		}
		if (parse_range(t, second, &key2, r2) != 0)
			return;
		if (key2 == key) {
			tui_message(t, R_ERROR, "sweep: %s twice; a heat map needs two keys",
			            key->name);
			return;
		}
	}
	t->sweep.key = key;
	t->sweep.from = r1[0];
	t->sweep.to = r1[1];
	t->sweep.step = r1[2];
	t->sweep.key2 = key2;
	t->sweep.from2 = r2[0];
	t->sweep.to2 = r2[1];
	t->sweep.step2 = r2[2];
	t->sweep.hold = hold;
	tui_start_sweep(t);
}

/* The row of the parameter named exactly, by key alone, or else the first that contains text. */
static void find_done(struct tui *t, const char *text)
{
	int best = -1;
	for (int pass = 0; pass < 3 && best < 0; pass++)
		for (int row = 0; row < t->n_rows && best < 0; row++) {
			int i = t->row_param[row];
			if (i < 0)
				continue;
			const struct mg_param *p = &mg_params[i];
			if ((pass == 0 && strcmp(p->name, text) == 0) ||
			    (pass == 1 && strcmp(p->key, text) == 0) ||
			    (pass == 2 && *text && strstr(p->name, text)))
				best = row;
		}
	if (best < 0) {
		tui_message(t, R_WARN, "no parameter matches '%s' (maglev params lists them)",
		            text);
		return;
	}
	t->sel = best;
	t->refused_param = NULL;
}

/* "DIR [side|follow|span|overview]": the folder, and the camera if the last word names
 * one (the names of maglev render --view). */
static void render_done(struct tui *t, const char *text)
{
	char why[400], dir[1024], view[16] = "side";
	snprintf(dir, sizeof dir, "%s", text);
	char *sp = strrchr(dir, ' ');
	static const char *const cameras[] = {"side", "follow", "span", "overview"};
	bool named = false;
	for (size_t i = 0; sp && i < sizeof cameras / sizeof cameras[0]; i++)
		named = named || !strcmp(sp + 1, cameras[i]);
	if (named) {
		snprintf(view, sizeof view, "%s", sp + 1);
		while (sp > dir && sp[-1] == ' ')
			sp--;
		*sp = '\0';
	}
	if (!*dir) {
		tui_message(t, R_WARN, "no render: no folder");
		return;
	}
	if (render_job_start(&t->render, t->exe, &t->scene, dir, view, why, sizeof why) != 0)
		tui_message(t, R_ERROR, "render: %s", why);
	else
		tui_message(t, R_GOOD, "render (%s view) started into %s (R stops it)", view, dir);
}

/* ---- actions of the key table ---- */

static void act_help(struct tui *t)
{
	t->view = t->view == VIEW_HELP ? VIEW_RUN : VIEW_HELP;
}

static void set_view(struct tui *t, enum view_id v)
{
	t->view = v;
	if (views[v]->enter)
		views[v]->enter(t);
}

static void act_view_run(struct tui *t)
{
	set_view(t, VIEW_RUN);
}
static void act_view_peaks(struct tui *t)
{
	set_view(t, VIEW_PEAKS);
}
static void act_view_sweep(struct tui *t)
{
	set_view(t, VIEW_SWEEP);
}
static void act_view_elev(struct tui *t)
{
	set_view(t, VIEW_ELEV);
}
static void act_view_loop(struct tui *t)
{
	set_view(t, VIEW_LOOP);
}
static void act_view_modes(struct tui *t)
{
	set_view(t, VIEW_MODES);
}
static void act_next_view(struct tui *t)
{
	set_view(t, (enum view_id)((t->view + 1) % VIEW_COUNT));
}
static void act_prev_view(struct tui *t)
{
	set_view(t, (enum view_id)((t->view + VIEW_COUNT - 1) % VIEW_COUNT));
}

/* Offers the scene's own file, or for a shipped one a new name here, said in the prompt. */
static void act_save(struct tui *t)
{
	if (t->installed && *t->path) {
		char offer[1024], label[sizeof t->prompt];
		free_name(t->path, offer, sizeof offer);
		const char *base = strrchr(t->path, '/') ? strrchr(t->path, '/') + 1 : t->path;
		snprintf(label, sizeof label,
		         "save a copy (%s is shipped, not written) as: ", base);
		tui_prompt(t, label, offer, save_done);
		return;
	}
	tui_prompt(t, "save scene as: ", *t->path ? t->path : "explorer.scene", save_done);
}

static void act_open(struct tui *t)
{
	const char *offer = *t->autosave ? t->autosave : *t->path ? t->path : "scenes/";
	tui_prompt(t, "open scene: ", offer, open_done);
}

static void act_find(struct tui *t)
{
	tui_prompt(t, "go to parameter (section.key or part of it): ", "", find_done);
}

static void act_pause(struct tui *t)
{
	if (!runner_busy(&t->runner)) {
		tui_message(t, R_DIM, "no run in progress (r runs the scene again)");
		return;
	}
	bool p = !atomic_load(&t->runner.paused);
	runner_set_paused(&t->runner, p);
	tui_message(t, R_GOOD, p ? "paused: Space goes on, Esc cancels" : "going on");
}

static void act_cancel(struct tui *t)
{
	if (!runner_busy(&t->runner)) {
		t->refused_param = NULL;
		return;
	}
	runner_cancel(&t->runner);
	tui_message(t, R_WARN, "run %d cancelled (r runs it again)", t->run->id);
}

static void act_rerun(struct tui *t)
{
	t->edit_at = mg_now_s();
	tui_start_run(t);
	t->edit_run = t->run ? t->run->id : 0;
}

/* [ and ]: the car of a train whose channels and peaks are shown; a run samples every car,
 * so the last run (and the pinned one) show it at once, with no rerun. */
static void pick_car(struct tui *t, int step)
{
	int cars = t->scene.train.cars;
	if (cars < 2) {
		tui_message(t, R_WARN, "one car: [ ] pick a car of a train (train.cars)");
		return;
	}
	t->car = ((t->car + step) % cars + cars) % cars;
	t->car_picked = true;
	tui_message(t, R_GOOD, "showing car %d of %d", t->car + 1, cars);
	if (t->run)
		run_show_car(t->run, t->car);
	if (t->pinned && t->pinned != t->run)
		run_show_car(t->pinned, t->car);
}

static void act_car_next(struct tui *t)
{
	pick_car(t, 1);
}

static void act_car_prev(struct tui *t)
{
	pick_car(t, -1);
}

static void act_pace(struct tui *t)
{
	static const char *const name[PACE_COUNT] = {"full speed", "real time",
	                                             "1/10 of real time"};
	int p = (atomic_load(&t->runner.pace) + 1) % PACE_COUNT;
	atomic_store(&t->runner.pace, p);
	tui_message(t, R_GOOD, "runs go at %s%s", name[p], p ? ": the run starts again" : "");
	if (runner_busy(&t->runner) || p != PACE_FULL)
		act_rerun(t);
}

static void act_channels(struct tui *t)
{
	t->mode = MODE_MENU;
	t->menu_sel = 0;
}

static void act_axis(struct tui *t)
{
	run_view_flip_axis(t);
	t->cursor = -1;
}

static void act_follow(struct tui *t)
{
	t->cursor = -1;
}

void tui_act_pin(struct tui *t)
{
	if (!t->run)
		return;
	if (runner_busy(&t->runner)) {
		t->pin_pending = true;
		tui_message(t, R_GOOD, "run %d will be pinned when it finishes", t->run->id);
		return;
	}
	if (t->pinned && t->pinned != t->run)
		run_destroy(t->pinned);
	t->pinned = t->run;
	tui_message(t, R_GOOD,
	            "run %d pinned: the next run draws over it, 2 lists the differences, C unpins",
	            t->run->id);
}

static void act_unpin(struct tui *t)
{
	t->pin_pending = false;
	if (!t->pinned)
		return;
	if (t->pinned != t->run)
		run_destroy(t->pinned);
	t->pinned = NULL;
	tui_message(t, R_GOOD, "unpinned");
}

static void act_tune(struct tui *t)
{
	if (t->tuning)
		return;
	if (tune_start(&t->tune, &t->scene) != 0) {
		tui_message(t, R_ERROR, "cannot start the tuning's thread");
		return;
	}
	t->tuning = true;
	tui_message(t, R_GOOD, "Ziegler-Nichols tuning: from the poles and by simulation ...");
}

static void act_range(struct tui *t)
{
	char text[320];
	const struct mg_param *key = t->sweep.key ? t->sweep.key : mg_param_sweep_key();
	int n = snprintf(text, sizeof text, "%s=%g:%g:%g", key->name, t->sweep.from, t->sweep.to,
	                 t->sweep.step);
	if (t->sweep.key2)
		n += snprintf(text + n, sizeof text - (size_t)n, " %s=%g:%g:%g",
		              t->sweep.key2->name, t->sweep.from2, t->sweep.to2, t->sweep.step2);
	if (t->sweep.hold)
		snprintf(text + n, sizeof text - (size_t)n, " hold");
	set_view(t, VIEW_SWEEP);
	tui_prompt_as(t, "sweep KEY=FROM:TO:STEP [KEY2=...] [hold] (shown unit): ", text, true,
	              range_done);
}

static void act_render(struct tui *t)
{
#if defined(MG_HAVE_RENDER) && !MG_HAVE_RENDER
	tui_message(t, R_ERROR, "render: this maglev was built without the renderer (-Drender)");
	return;
#endif
	if (render_job_busy(&t->render)) {
		render_job_stop(&t->render);
		tui_message(t, R_WARN, "render stopped");
		return;
	}
	char dir[1100];
	const char *base = strrchr(t->path, '/');
	base = base ? base + 1 : *t->path ? t->path : "explorer";
	snprintf(dir, sizeof dir, "render-%.*s", (int)strcspn(base, "."), base);
	strncat(dir, " side", sizeof dir - strlen(dir) - 1);
	tui_prompt(t, "render into FOLDER [side|follow|span|overview] (frames replaced): ", dir,
	           render_done);
}

static void act_zoom(struct tui *t)
{
	t->zoom = !t->zoom;
}

static void act_redraw(struct tui *t)
{
	(void)t;
	term_clear();
}

void tui_act_quit(struct tui *t)
{
	if (render_job_busy(&t->render) && !t->quit_armed) {
		t->quit_armed = true;
		tui_message(t, R_WARN, "a render is running: q again quits and stops it");
		return;
	}
	if (t->modified && !t->quit_armed) { /* edits are work: one more key to drop them */
		t->quit_armed = true;
		tui_message(t, R_WARN,
		            "the scene has unsaved edits: q again quits without them, s saves");
		return;
	}
	t->quit = true;
}

/* A quit by signal; Ctrl-C with unsaved edits asks once more, and a second keeps them. */
void tui_take_quit(struct tui *t)
{
	int sig = term_quit_signal();
	if (sig == SIGINT && t->modified && !t->interrupt_armed) {
		t->interrupt_armed = true;
		term_quit_dismiss();
		tui_message(t, R_WARN,
		            "unsaved edits: C-c again quits, keeping them in an autosave; "
		            "s saves, q q drops them");
		return;
	}
	t->quit = true;
	t->quit_sig = sig;
}

/* One table: what every key does, for dispatch and for the help screen. */
const struct binding tui_bindings[] = {
    {0, "Up Down j k", "move in the parameters", NULL, -1},
    {0, "PgUp PgDn", "move by a page", NULL, -1},
    {0, "Home End", "first, last parameter", NULL, -1},
    {0, "Enter e", "edit value, with unit", NULL, -1},
    {0, "Left Right h l", "step value, next choice", NULL, -1},
    {0, "d", "reset value to default", NULL, -1},
    {'/', "/", "go to a parameter", act_find, -1},
    {'u', "u", "undo", tui_act_undo, -1},
    {'U', "U C-r", "redo", tui_act_redo, -1},
    {TK_CTRL('r'), NULL, NULL, tui_act_redo, -1},
    {'s', "s", "save, comments kept", act_save, -1},
    {'o', "o", "open a scene file", act_open, -1},
    {' ', "Space", "pause / go on", act_pause, -1},
    {TK_ESC, "Esc", "cancel the run", act_cancel, -1},
    {'r', "r", "run again (3: sweep)", act_rerun, -1},
    {'P', "P", "pace: full, real, 1/10", act_pace, -1},
    {'p', "p", "channels to plot", act_channels, -1},
    {'a', "a", "axis: time / position", act_axis, -1},
    {']', "[ ]", "car shown (a train)", act_car_next, -1},
    {'[', NULL, NULL, act_car_prev, -1},
    {0, ", . < >", "cursor; < > heat map's", NULL, VIEW_RUN},
    {'f', "f", "cursor follows vehicle", act_follow, -1},
    {'c', "c C", "pin to compare; unpin", tui_act_pin, -1},
    {'C', NULL, NULL, act_unpin, -1},
    {'t', "t", "tune (Ziegler-Nichols)", act_tune, -1},
    {'w', "w", "sweep a key over a range", act_range, -1},
    {'R', "R", "render; again: stop", act_render, -1},
    {'1', "1-6", "views: run ... modes", act_view_run, -1},
    {'2', NULL, NULL, act_view_peaks, -1},
    {'3', NULL, NULL, act_view_sweep, -1},
    {'4', NULL, NULL, act_view_elev, -1},
    {'5', NULL, NULL, act_view_loop, -1},
    {'6', NULL, NULL, act_view_modes, -1},
    {'?', "? F1", "help; again: back", act_help, -1},
    {TK_F1, NULL, NULL, act_help, -1},
    {TK_TAB, "Tab BTab", "next, previous view", act_next_view, -1},
    {TK_BTAB, NULL, NULL, act_prev_view, -1},
    {'z', "z", "hide the parameters", act_zoom, -1},
    {TK_CTRL('l'), "C-l", "redraw", act_redraw, -1},
    {'q', "q C-c", "quit", tui_act_quit, -1},
};

const size_t tui_n_bindings = sizeof tui_bindings / sizeof tui_bindings[0];
