#include "output.h"

#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

volatile sig_atomic_t mg_interrupted;

/* a helper process (render's ffmpeg) in a group of its own, and its temporary file */
static volatile sig_atomic_t helper_group = -1;
static char helper_temp[4300];

void mg_end_with_us(long group, const char *temp)
{
	helper_group = -1;
	snprintf(helper_temp, sizeof helper_temp, "%s", temp ? temp : "");
	helper_group = (sig_atomic_t)group;
}

/*
 * The first SIGINT/SIGTERM/SIGHUP asks the command to stop at its next step and
 * clean up; a second one, for a phase that has no steps to check at (the
 * synthesis of a large rail table), ends the process at once with the
 * default action, as a user pressing Ctrl-C twice expects, after removing
 * every temporary file (mg_file_signal_cleanup: a sweep's CSV, whose rows
 * are whole, is renamed into place instead) and ending a helper that would
 * outlive us (mg_end_with_us).  SIGKILL can still leave one.
 */
static void on_signal(int sig)
{
	if (mg_interrupted) {
		mg_file_signal_cleanup(); /* no temporary file left behind (a sweep's rows kept) */
		if (helper_group > 0) {
			kill(-(pid_t)helper_group, SIGKILL);
			if (helper_temp[0])
				unlink(helper_temp);
		}
		signal(sig, SIG_DFL);
		raise(sig);
		return;
	}
	mg_interrupted = sig;
}

void mg_catch_interrupts(void)
{
	struct sigaction sa = {0};
	sa.sa_handler = on_signal;
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGHUP, &sa, NULL); /* an ssh session that drops: the same clean stop */
}

bool mg_out_open(struct mg_out *o, const char *path, char *err, size_t errlen)
{
	bool ok = mg_file_open(&o->file, path, err, errlen);
	o->f = o->file.f;
	return ok;
}

bool mg_out_close(struct mg_out *o, bool commit, char *err, size_t errlen)
{
	o->f = NULL;
	if (!commit) {
		mg_file_abort(&o->file);
		return true;
	}
	return mg_file_commit(&o->file, err, errlen);
}

bool mg_refuse_input(const char *cmd, const char *option, const char *out,
                     const struct mg_input *in, int n, const char *hint)
{
	for (int k = 0; out && k < n; k++)
		if (in[k].path && mg_file_same(out, in[k].path)) {
			fprintf(stderr, "maglev %s: %s%s%s: that is %s being read; %s\n", cmd,
			        option ? option : "", option ? " " : "", out, in[k].what,
			        hint ? hint : "choose another file");
			return true;
		}
	return false;
}

int mg_scene_inputs(const char *scene_path, const struct mg_scene *sc, struct mg_input in[2])
{
	const struct mg_rail_samples *rail = sc ? sc->irregularity.samples : NULL;
	in[0] = (struct mg_input){scene_path, "the scene"};
	in[1] = (struct mg_input){rail ? rail->path : NULL, "the rail profile (irregularity.file)"};
	return 2;
}

bool mg_refuse_outputs(const char *cmd, const char *scene_path, const struct mg_scene *sc,
                       const char *option_a, const char *a, const char *option_b, const char *b)
{
	struct mg_input in[2];
	int n = mg_scene_inputs(scene_path, sc, in);
	if (mg_refuse_input(cmd, option_a, a, in, n, NULL) ||
	    mg_refuse_input(cmd, option_b, b, in, n, NULL))
		return true;
	if (a && b && (strcmp(a, b) == 0 || mg_file_same(a, b))) {
		fprintf(stderr, "maglev %s: %s and %s both name %s; give each its own file\n", cmd,
		        option_a, option_b, a);
		return true;
	}
	return false;
}

const char *mg_outcome_name(enum mg_status st)
{
	switch (st) {
	case MG_OK: return "completed";
	case MG_ERR_CONTACT: return "contact";
	case MG_ERR_LOST: return "lost";
	case MG_CANCELLED: return "interrupted";
	default: return "diverged";
	}
}

int mg_outcome_exit(enum mg_status st)
{
	switch (st) {
	case MG_OK: return MG_EXIT_OK;
	case MG_ERR_CONTACT: return MG_EXIT_CONTACT;
	case MG_ERR_LOST: return MG_EXIT_LOST;
	case MG_CANCELLED: return MG_EXIT_INTERRUPTED;
	default: return MG_EXIT_DIVERGED;
	}
}

const char *mg_magnet_name(const struct mg_event *ev, char *buf, size_t len)
{
	int K = ev->magnets_per_car > 0 ? ev->magnets_per_car : 1;
	if (ev->cars > 1)
		snprintf(buf, len, "magnet %d (car %d, its magnet %d)", ev->magnet, ev->car,
		         (ev->magnet - 1) % K + 1);
	else
		snprintf(buf, len, "magnet %d", ev->magnet);
	return buf;
}

void mg_print_outcome(FILE *f, const struct mg_event *ev)
{
	char who[64];
	mg_magnet_name(ev, who, sizeof who);
	switch (ev->status) {
	case MG_OK: fprintf(f, "completed\n"); break;
	case MG_ERR_CONTACT:
		fprintf(f, "CONTACT: %s touched the rail at t = %.4f s, x = %.3f m, span %d\n", who,
		        ev->t, ev->x, ev->span);
		break;
	case MG_ERR_LOST:
		fprintf(f,
		        "LEVITATION LOST: the gap of %s opened to %g h0 at t = %.4f s, x = %.3f m, "
		        "span %d: the car has dropped onto its skids\n",
		        who, MG_LOST_GAP, ev->t, ev->x, ev->span);
		break;
	case MG_CANCELLED: fprintf(f, "INTERRUPTED at t = %.4f s\n", ev->t); break;
	default:
		if (ev->nonfinite)
			fprintf(
			    f,
			    "DIVERGED at t = %.4f s, x = %.3f m, span %d: the state became NaN or "
			    "infinite (first in %s's coil equation) after %d iterations; a "
			    "smaller run.dt may resolve the controller's fast poles\n",
			    ev->t, ev->x, ev->span, who, ev->iterations);
		else
			fprintf(
			    f,
			    "DIVERGED at t = %.4f s, x = %.3f m, span %d: the equilibrium "
			    "iteration did "
			    "not converge in %d iterations (unbalance %.3g, largest in %s's "
			    "coil "
			    "equation); a smaller run.dt may resolve the controller's fast poles\n",
			    ev->t, ev->x, ev->span, ev->iterations, ev->residual, who);
		break;
	}
}

int mg_decimals(double resolution)
{
	double d = ceil(-log10(resolution / 100.0) - 1e-9);
	return !(d >= 3.0) ? 3 : d > 12.0 ? 12 : (int)d;
}

static bool bar_open; /* a bar drawn and its line not ended */

void mg_progress_clear(void)
{
	if (bar_open)
		fprintf(stderr, "\r%*s\r", 79, "");
	bar_open = false;
}

bool mg_out_probe(const char *cmd, const char *path)
{
	struct mg_out probe = {0};
	char err[512];
	struct stat st;
	if (!path || (stat(path, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)))
		return true; /* a device or FIFO is written in place: opening a FIFO would block */
	if (!mg_out_open(&probe, path, err, sizeof err)) {
		fprintf(stderr, "maglev %s: %s\n", cmd, err);
		return false;
	}
	mg_out_close(&probe, false, err, sizeof err);
	return true;
}

void mg_progress_bar(const struct mg_pool_progress *p)
{
	double eta = p->done ? p->elapsed / p->done * (p->total - p->done) : 0.0;
	int width = 30, fill = p->total ? p->done * width / p->total : width;
	fprintf(stderr, "\r[%.*s%*s] %d/%d runs, %.1f s, %.1f s left ", fill,
	        "##############################", width - fill, "", p->done, p->total, p->elapsed,
	        eta);
	if (p->last)
		fputc('\n', stderr);
	bar_open = !p->last;
}

void mg_note_stderr(const char *prefix, const char *text)
{
	if (!isatty(STDERR_FILENO)) {
		fprintf(stderr, "%s %s\n", prefix, text);
		return;
	}
	int at = fprintf(stderr, "%s", prefix);
	for (const char *p = text; *p;) {
		p += strspn(p, " ");
		int n = (int)strcspn(p, " ");
		if (n == 0)
			break;
		if (at + 1 + n > 79 && at > 2)
			at = fprintf(stderr, "\n ") - 1;
		at += fprintf(stderr, " %.*s", n, p);
		p += n;
	}
	fputc('\n', stderr);
}
