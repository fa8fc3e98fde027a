/*
 * maglev bode: the open loop of the levitation control broken at one magnet
 * (docs/model.md sec. 8.3), its frequency response and stability margins,
 * and the margins of every magnet's loop raised together.
 */
#include "cli.h"
#include "control.h"
#include "output.h"
#if MG_HAVE_FIGURES
#include "figure_module.h"
#endif

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

/*
 * The frequencies the response is given at: a decade beyond each end of the
 * margins' search (0.001 to 10^4 Hz).  Below 10^-4 Hz the loop is its static
 * value (its phase under 0.001 deg); above 10^5 Hz it is more than 150 dB
 * down, where the coil, sensor and rigid-magnet model of docs/model.md sec. 8.3
 * describe nothing, and far enough out (10^300 Hz) the sums overflow.
 */
#define F_MIN 1e-4
#define F_MAX 1e5

/* The frequency grid: log-spaced from..to Hz. */
struct grid {
	double from, to;
	int points;
};

static double grid_f(const struct grid *g, int i)
{
	return g->from * pow(g->to / g->from, g->points > 1 ? (double)i / (g->points - 1) : 0.0);
}

static void say_gain(const char *label, double g, double f, bool upper, bool all)
{
	if (upper ? isinf(g) : g == 0.0) {
		printf("  %-13s none: %s\n", label,
		       all     ? (upper ? "stable up to x1000" : "stable down to x0.001")
		       : upper ? "the phase never reaches -180 deg where |L| < 1 (0.001 to 10^4 Hz)"
		               : "no crossing of -180 deg where |L| > 1: any smaller gain holds");
		return;
	}
	printf("  %-13s x%.4g (%+.2f dB) at %.4g Hz: with the loop's gain %s that much a "
	       "closed-loop pole %s\n",
	       label, g, 20.0 * log10(g), f, upper ? "raised" : "lowered",
	       f > 0.0 ? "pair oscillates there" : "crosses the origin");
}

static void print_margins(const struct mg_scene *sc, const struct mg_loop *lp,
                          const struct mg_margins *m)
{
	bool pi = sc->controller.law == MG_LAW_FLUX_PI;
	int K = sc->vehicle.n_magnets, C = sc->train.cars;
	const char *where = pi ? "at its coil voltage (flux-pi: where Kp and Ki act)"
	                       : "at the outer loop's flux reference (flux-gap: where a_p and a_d "
	                         "act)";
	if (lp->magnet == MG_LOOP_ALL && C > 1)
		printf(
		    "every magnet's loop together (%s of all %d magnets of the %d cars raised or "
		    "lowered at once, as maglev tune does), from the closed-loop poles:\n",
		    pi ? "Kp and Ki" : "a_p and a_d", C * K, C);
	else if (lp->magnet == MG_LOOP_ALL)
		printf("every magnet's loop together (%s of all %d raised or lowered at once, as "
		       "maglev tune does), from the closed-loop poles:\n",
		       pi ? "Kp and Ki" : "a_p and a_d", K);
	else if (C > 1)
		printf("open loop L(s) of magnet %d of %d of car %d of %d, broken %s, the train's "
		       "other %d closed:\n",
		       lp->magnet, K, lp->car, C, where, C * K - 1);
	else
		printf("open loop L(s) of magnet %d of %d, broken %s, the other %d closed:\n",
		       lp->magnet, K, where, K - 1);
	bool all = lp->magnet == MG_LOOP_ALL;
	say_gain("gain margin", m->gain_up, m->f_up, true, all);
	say_gain("lower margin", m->gain_down, m->f_down, false, all);
	if (lp->magnet != MG_LOOP_ALL) {
		if (isinf(m->phase))
			printf("  %-13s none: |L| never crosses 1\n", "phase margin");
		else
			printf("  %-13s %.2f deg at %.4g Hz (where |L| = 1)\n", "phase margin",
			       m->phase, m->f_phase);
	}
	printf("  %-13s %s\n", "closed loop",
	       m->stable ? "stable at the nominal gains" : "UNSTABLE at the nominal gains");
}

/* f [Hz], |L| [1], |L| [dB], phase [deg] (unwrapped from the lowest f), Re L, Im L. */
static bool write_csv(FILE *f, const struct grid *g, const double *re, const double *im,
                      double *phase)
{
	fputs("f [Hz],log10_f [1],magnitude [1],gain_db [dB],phase [deg],re [1],im [1]\n", f);
	mg_unwrap_phase(re, im, g->points, phase);
	for (int i = 0; i < g->points; i++) {
		double mag = hypot(re[i], im[i]);
		fprintf(f, "%.8g,%.8g,%.8g,%.6f,%.6f,%.8g,%.8g\n", grid_f(g, i),
		        log10(grid_f(g, i)), mag, 20.0 * log10(mag), phase[i], re[i], im[i]);
	}
	return !ferror(f);
}

#if MG_HAVE_FIGURES
/* The response on the grid, what the figure draws: f [Hz], |L| [dB], phase [deg] unwrapped. */
struct response {
	const double *f, *gain_db, *phase;
	int n;
};

/* v at frequency x, linear in log f between the grid's points; NAN off the grid. */
static double at_f(const struct response *r, const double *v, double x)
{
	for (int i = 0; i + 1 < r->n; i++)
		if (x >= r->f[i] && x <= r->f[i + 1]) {
			double t = log(x / r->f[i]) / log(r->f[i + 1] / r->f[i]);
			return v[i] + t * (v[i + 1] - v[i]);
		}
	return NAN;
}

/* The odd multiple of 180 deg the phase crosses at the margins (the one nearest the phase at
 * the gain margin's frequency, or at the grid's end): the -180 deg line, unwrapped. */
static double minus_180(const struct response *r, const struct mg_margins *m)
{
	double ph = isfinite(m->gain_up) ? at_f(r, r->phase, m->f_up) : NAN;
	if (!isfinite(ph) && m->gain_down > 0)
		ph = at_f(r, r->phase, m->f_down);
	if (!isfinite(ph))
		ph = r->phase[r->n - 1];
	return -180.0 + 360.0 * round((ph + 180.0) / 360.0);
}

/* What the figure shows beyond the curves: its lines, its marks and their words. */
struct bode_marks {
	struct mg_fig_hline hl[2];
	struct mg_fig_vline vl[3];
	struct mg_fig_mark mk[MG_FIG_MAX_MARKS];
	int n_vl, n_mk;
	char text[8][96], note[320];
};

static void add_mark(struct bode_marks *b, int panel, double x, double y, double y2,
                     const char *label)
{
	if (b->n_mk < MG_FIG_MAX_MARKS && isfinite(x) && isfinite(y))
		b->mk[b->n_mk++] = (struct mg_fig_mark){panel, x, y, y2, label};
}

/* Every other crossing of v through level on the grid, unlabelled (the margins' own are
 * labelled), kept 1 % in f from those. */
static void add_crossings(struct bode_marks *b, const struct response *r, const double *v,
                          int panel, double level, const double *skip, int n_skip)
{
	for (int i = 0; i + 1 < r->n; i++) {
		double a = v[i] - level, c = v[i + 1] - level;
		if (!(a * c < 0.0))
			continue;
		double x = r->f[i] * pow(r->f[i + 1] / r->f[i], a / (a - c));
		bool near = false;
		for (int k = 0; k < n_skip; k++)
			near |= isfinite(skip[k]) && fabs(x / skip[k] - 1.0) < 0.01;
		if (!near)
			add_mark(b, panel, x, level, NAN, NULL);
	}
}

/* The 0 dB and -180 deg lines, the crossovers and the margins with their values (the
 * numbers print_margins says, docs/model.md sec. 8.3). */
static void bode_marks_of(const struct response *r, const struct mg_margins *m,
                          struct bode_marks *b)
{
	memset(b, 0, sizeof *b);
	double l180 = minus_180(r, m);
	snprintf(b->text[0], 96, "%.0f deg", l180);
	b->hl[0] = (struct mg_fig_hline){0, 0.0, "0 dB"};
	b->hl[1] = (struct mg_fig_hline){1, l180, b->text[0]};
	char gm[96], lm[96], pm[96];
	if (isfinite(m->phase)) {
		snprintf(b->text[1], 96, "|L| = 1 at %.4g Hz", m->f_phase);
		snprintf(b->text[2], 96, "phase margin %.2f deg", m->phase);
		b->vl[b->n_vl++] = (struct mg_fig_vline){m->f_phase, b->text[1]};
		add_mark(b, 0, m->f_phase, 0.0, NAN, NULL);
		add_mark(b, 1, m->f_phase, l180 + m->phase, l180, b->text[2]);
		snprintf(pm, sizeof pm, "phase margin %.2f deg at %.4g Hz", m->phase, m->f_phase);
	} else {
		snprintf(pm, sizeof pm, "phase margin none (|L| never crosses 1)");
	}
	if (isfinite(m->gain_up)) {
		snprintf(b->text[3], 96, "%.0f deg at %.4g Hz", l180, m->f_up);
		snprintf(b->text[4], 96, "gain margin x%.4g (%+.2f dB)", m->gain_up,
		         20.0 * log10(m->gain_up));
		b->vl[b->n_vl++] = (struct mg_fig_vline){m->f_up, b->text[3]};
		add_mark(b, 1, m->f_up, l180, NAN, NULL);
		add_mark(b, 0, m->f_up, -20.0 * log10(m->gain_up), 0.0, b->text[4]);
		snprintf(gm, sizeof gm, "gain margin x%.4g at %.4g Hz", m->gain_up, m->f_up);
	} else {
		snprintf(gm, sizeof gm, "gain margin none");
	}
	if (m->gain_down > 0.0) {
		snprintf(b->text[5], 96, "%.0f deg at %.4g Hz", l180, m->f_down);
		snprintf(b->text[6], 96, "lower margin x%.4g (%+.2f dB)", m->gain_down,
		         20.0 * log10(m->gain_down));
		b->vl[b->n_vl++] = (struct mg_fig_vline){m->f_down, b->text[5]};
		add_mark(b, 1, m->f_down, l180, NAN, NULL);
		add_mark(b, 0, m->f_down, -20.0 * log10(m->gain_down), 0.0, b->text[6]);
		snprintf(lm, sizeof lm, "lower margin x%.4g at %.4g Hz", m->gain_down, m->f_down);
	} else {
		snprintf(lm, sizeof lm, "lower margin none");
	}
	const double at_db[1] = {m->f_phase}, at_deg[2] = {m->f_up, m->f_down};
	add_crossings(b, r, r->gain_db, 0, 0.0, at_db, 1);
	add_crossings(b, r, r->phase, 1, l180, at_deg, 2);
	snprintf(b->note, sizeof b->note, "%s; %s; %s", pm, gm, lm);
}

/* The gain over the phase against log10 f, with the 0 dB and -180 deg lines, the crossovers
 * and the margins marked and labelled. */
static int draw(const struct response *r, const char *out, const struct mg_loop *lp, bool train,
                const struct mg_margins *m)
{
	char title[160];
	if (lp->car > 1 || train)
		snprintf(title, sizeof title,
		         "open loop of magnet %d of car %d, broken where its gain acts", lp->magnet,
		         lp->car);
	else
		snprintf(title, sizeof title, "open loop of magnet %d, broken where its gain acts",
		         lp->magnet);
	struct bode_marks b;
	bode_marks_of(r, m, &b);
	struct mg_fig_series series[2] = {{"gain", r->f, r->gain_db, r->n, 0, 0.0},
	                                  {"phase", r->f, r->phase, r->n, 1, 0.0}};
	struct mg_fig fig = {.title = title,
	                     .xlabel = "frequency [Hz]",
	                     .panels = {{"gain [dB]", NULL}, {"phase [deg]", NULL}},
	                     .n_panels = 2,
	                     .series = series,
	                     .n_series = 2,
	                     .vlines = b.vl,
	                     .n_vlines = b.n_vl,
	                     .xlog = true,
	                     .hlines = b.hl,
	                     .n_hlines = 2,
	                     .marks = b.mk,
	                     .n_marks = b.n_mk,
	                     .note = b.note};
	int rc = mg_figure_write_lazy(&(struct mg_figure_request){
	    .cmd = "bode", .out = out, .fig = &fig, .width_in = 8.0, .height_in = 5.0});
	if (rc == MG_EXIT_OK)
		printf("figure: %s (gain over phase, 0 dB and %s lines, the margins marked)\n", out,
		       b.text[0]);
	return rc;
}
#endif

static int parse(int argc, char **argv, struct mg_scene_args *args, struct mg_loop *lp,
                 struct grid *g, const char **csv, const char **out)
{
	const char *magnet = NULL, *car = NULL, *from = NULL, *to = NULL, *points = NULL;
	bool rigid = false;
	const struct mg_opt opts[] = {
	    {.name = "--magnet", .what = "1..K", .value = &magnet},
	    {.name = "--car", .what = "1..C", .value = &car},
	    {.name = "--rigid", .flag = &rigid},
	    {.name = "--from", .what = "a frequency in Hz", .value = &from},
	    {.name = "--to", .what = "a frequency in Hz", .value = &to},
	    {.name = "--points", .what = "a number", .value = &points},
	    {.name = "--csv", .what = "a file name", .value = csv},
	    {.name = "--out", .what = "a figure's file name (.png, .svg, .pdf)", .value = out},
	    MG_OPT_END};
	if (mg_scan("bode", argc, argv, args, opts, NULL, 0, NULL))
		return MG_EXIT_USAGE;
	if (!args->path) {
		fprintf(stderr, "usage: maglev bode SCENE [--set k=v ...] [--car C] [--magnet K] "
		                "[--rigid] [--from F --to F --points N] [--csv F] [--out F.png]\n");
		return MG_EXIT_USAGE;
	}
	*lp = (struct mg_loop){1, !rigid, 1};
	*g = (struct grid){0.01, 1000.0, 400};
	char *end;
	if (magnet && ((lp->magnet = (int)strtol(magnet, &end, 10)) < 1 || *end)) {
		fprintf(stderr, "maglev bode: --magnet: a magnet number 1..K (got %s)\n", magnet);
		return MG_EXIT_USAGE;
	}
	if (car && ((lp->car = (int)strtol(car, &end, 10)) < 1 || *end)) {
		fprintf(stderr, "maglev bode: --car: a car number 1..C of the train (got %s)\n",
		        car);
		return MG_EXIT_USAGE;
	}
	double v;
	if (from &&
	    (!mg_parse_real(from, &v) || !(v >= F_MIN && v < F_MAX) || (g->from = v, false))) {
		fprintf(stderr,
		        "maglev bode: --from: a frequency in Hz from %g to below %g, the range "
		        "bode answers (got %s)\n",
		        F_MIN, F_MAX, from);
		return MG_EXIT_USAGE;
	}
	if (to && (!mg_parse_real(to, &v) || !(v > g->from && v <= F_MAX) || (g->to = v, false))) {
		fprintf(
		    stderr,
		    "maglev bode: --to: a frequency in Hz above --from (%g) and at most %g, the "
		    "highest bode answers (got %s)\n",
		    g->from, F_MAX, to);
		return MG_EXIT_USAGE;
	}
	if (points &&
	    ((g->points = (int)strtol(points, &end, 10)) < 2 || g->points > 100000 || *end)) {
		fprintf(stderr, "maglev bode: --points: 2 to 100000 (got %s)\n", points);
		return MG_EXIT_USAGE;
	}
	return MG_EXIT_OK;
}

/* Check: the figure's format, before the scene is read. */
static int bode_check_format(const char *out)
{
#if !MG_HAVE_FIGURES
	if (out) {
		fprintf(stderr, "maglev bode: --out: this build has no figures (cairo: apt-get "
		                "install libcairo2-dev, then meson setup again); --csv writes the "
		                "response\n");
		return MG_EXIT_USAGE;
	}
#endif
	const char *ext = out ? strrchr(out, '.') : NULL;
	if (out &&
	    (!ext || strchr(ext, '/') ||
	     (strcasecmp(ext, ".png") && strcasecmp(ext, ".svg") && strcasecmp(ext, ".pdf")))) {
		fprintf(stderr,
		        "maglev bode: --out %s: name it .png, .svg or .pdf (the format "
		        "follows the extension)\n",
		        out);
		return MG_EXIT_USAGE;
	}
	return MG_EXIT_OK;
}

/* Check: the magnet and car asked for exist in the scene. */
static int bode_check_loop(const struct mg_scene *sc, const struct mg_loop *lp)
{
	if (lp->magnet > sc->vehicle.n_magnets) {
		fprintf(stderr, "maglev bode: --magnet: the car has %d magnets (got %d)\n",
		        sc->vehicle.n_magnets, lp->magnet);
		return MG_EXIT_USAGE;
	}
	if (lp->car > sc->train.cars) {
		fprintf(stderr, "maglev bode: --car: the train has %d car%s (train.cars; got %d)\n",
		        sc->train.cars, sc->train.cars > 1 ? "s" : "", lp->car);
		return MG_EXIT_USAGE;
	}
	return MG_EXIT_OK;
}

/* Report: what the linear model is (the car's place, the girder or a rigid guideway). */
static void bode_report_model(const struct mg_scene *sc, const struct mg_loop *lp)
{
	bool flexible = lp->flexible && sc->guideway.n_modes > 0;
	int j = (sc->guideway.n_spans + 1) / 2;
	int gi = mg_girder_of_span(sc, j), first, count;
	mg_girder_spans(sc, gi, &first, &count);
	if (sc->train.cars > 1)
		printf(
		    "linear model about hovering rest (docs/model.md sec. 8.3), the whole train of "
		    "%d cars and its couplers (k_c = %g kN/m, c_c = %g kN*s/m), car %d's middle "
		    "over span %d's middle",
		    sc->train.cars, sc->train.coupler_stiffness / 1e3,
		    sc->train.coupler_damping / 1e3, lp->car, j);
	else
		printf(
		    "linear model about hovering rest (docs/model.md sec. 8.3), the car's middle "
		    "over span %d's middle",
		    j);
	if (flexible)
		printf(", on girder %d (%d span%s) with its %d modes", gi + 1, count,
		       count > 1 ? "s" : "", count * sc->guideway.n_modes);
	else
		printf(", on a rigid guideway%s",
		       lp->flexible ? " (guideway.modes = 0)" : " (--rigid)");
	printf("%s\n\n",
	       flexible && sc->train.cars > 1 ? " (the magnets off it on rigid ground)" : "");
}

/* Compute: the margins of the loop asked for and of every loop together, and L on f (n). */
static int bode_compute(const struct mg_scene *sc, const struct mg_loop *lp, const double *f, int n,
                        double *re, double *im, struct mg_margins *m, struct mg_margins *all)
{
	enum mg_status st = mg_loop_bode(sc, lp, f, n, re, im, m, all);
	if (st != MG_OK) {
		fprintf(stderr, "maglev bode: %s\n", mg_status_str(st));
		return MG_EXIT_IO;
	}
	return MG_EXIT_OK;
}

/* Write: the response on the grid (re, im at f) into csv, and the figure from it. */
static int bode_response(const struct mg_scene *sc, const struct mg_loop *lp, const struct grid *g,
                         const char *csv, const char *out, const struct mg_margins *m, double *f)
{
	double *re = f + g->points, *im = re + g->points, *phase = im + g->points,
	       *gain_db = phase + g->points;
	char err[512];
	struct mg_out o = {0};
	int rc = MG_EXIT_OK;
	if (csv && !mg_out_open(&o, csv, err, sizeof err)) {
		fprintf(stderr, "maglev bode: %s\n", err);
		rc = MG_EXIT_IO;
	} else if (csv) {
		write_csv(o.f, g, re, im, phase);
		if (!mg_out_close(&o, true, err, sizeof err)) {
			fprintf(stderr, "maglev bode: %s\n", err);
			rc = MG_EXIT_IO;
		} else if (strcmp(csv, "-") != 0) {
			printf("csv: %s (%d frequencies: f, gain, phase, re and im of L)\n", csv,
			       g->points);
		}
	}
	mg_unwrap_phase(re, im, g->points, phase);
	for (int i = 0; i < g->points; i++)
		gain_db[i] = 20.0 * log10(hypot(re[i], im[i]));
#if MG_HAVE_FIGURES
	if (rc == MG_EXIT_OK && out)
		rc = draw(&(struct response){f, gain_db, phase, g->points}, out, lp,
		          sc->train.cars > 1, m);
#else
	(void)sc;
	(void)lp;
	(void)out;
	(void)m;
#endif
	return rc;
}

int mg_cmd_bode(int argc, char **argv)
{
	struct mg_scene_args args = {0};
	struct mg_loop lp;
	struct grid g;
	const char *csv = NULL, *out = NULL;
	int rc = parse(argc, argv, &args, &lp, &g, &csv, &out);
	if (rc == MG_EXIT_OK)
		rc = bode_check_format(out);
	struct mg_scene sc;
	if (rc == MG_EXIT_OK)
		rc = mg_load_scene(&args, &sc);
	if (rc == MG_EXIT_OK &&
	    mg_refuse_outputs("bode", args.path, &sc, "--csv", csv, "--out", out))
		rc = MG_EXIT_USAGE;
	/* the outputs opened now, not after the response is computed and printed */
	if (rc == MG_EXIT_OK && (!mg_out_probe("bode", csv) || !mg_out_probe("bode", out)))
		rc = MG_EXIT_IO;
	if (rc == MG_EXIT_OK)
		rc = bode_check_loop(&sc, &lp);
	if (rc != MG_EXIT_OK)
		return rc;
	bode_report_model(&sc, &lp);
	bool response = csv || out;
	int n = response ? g.points : 0;
	double *f = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1) * 5);
	if (!f)
		return MG_EXIT_IO;
	for (int i = 0; i < n; i++)
		f[i] = grid_f(&g, i);
	struct mg_margins m, all;
	struct mg_loop every = {MG_LOOP_ALL, lp.flexible, lp.car};
	rc = bode_compute(&sc, &lp, f, n, f + n, f + 2 * n, &m, &all);
	if (rc == MG_EXIT_OK) {
		print_margins(&sc, &lp, &m);
		putchar('\n');
		print_margins(&sc, &every, &all);
		if (response)
			rc = bode_response(&sc, &lp, &g, csv, out, &m, f);
	}
	free(f);
	return rc;
}
