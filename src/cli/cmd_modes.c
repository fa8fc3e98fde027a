/*
 * maglev modes: every girder's natural frequencies, damping ratios and mode
 * shapes (docs/model.md sec. 6.5), and the reference speeds they give.
 * Girders alike (the same spans and supports) are listed once.
 */
#include "cli.h"
#include "output.h"
#include "scene_io.h"
#if MG_HAVE_FIGURES
#include "figure_module.h"
#endif

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* Samples of a shape per span in the CSV and the figure. */
enum { PER_SPAN = 40, FIGURE_MODES = 6 };

/* "girder 1, mode 2, symmetric" */
static void mode_name(const struct mg_girder *g, int gi, int n, char *buf, size_t len)
{
	int p = mg_girder_parity(g, n);
	snprintf(buf, len, "girder %d, mode %d%s", gi + 1, n + 1,
	         p > 0   ? ", symmetric"
	         : p < 0 ? ", antisymmetric"
	                 : "");
}

/* One support as printed: "rigid" or "100 MN/m", and its rotational restraint if it has one:
 * "rigid clamped", "rigid 50 MN*m/rad" (M-6.5b). */
static void support_text(const struct mg_scene *sc, int j, char *buf, size_t len)
{
	double k = mg_support_stiffness(sc, j), kr = mg_support_rotation(sc, j);
	char rot[32] = "";
	if (isinf(kr))
		snprintf(rot, sizeof rot, " clamped");
	else if (kr != 0.0)
		snprintf(rot, sizeof rot, " %.4g MN*m/rad", kr / 1e6);
	if (isinf(k))
		snprintf(buf, len, "rigid%s", rot);
	else
		snprintf(buf, len, "%.4g MN/m%s", k / 1e6, rot);
}

/* "supports rigid x201", "supports rigid, 100 MN/m x2, rigid": runs of one stiffness once. */
static void print_supports(const struct mg_scene *sc, int first, int count)
{
	printf("supports");
	for (int j = first - 1, end = first - 1 + count; j <= end;) {
		char a[64], b[64];
		support_text(sc, j, a, sizeof a);
		int run = 1;
		while (j + run <= end &&
		       (support_text(sc, j + run, b, sizeof b), strcmp(a, b) == 0))
			run++;
		printf("%s %s", j > first - 1 ? "," : "", a);
		if (run > 1)
			printf(" x%d", run);
		j += run;
	}
}

/* The girder's table: f_n, damping ratio c_n/(2 m omega_n) (M-2.3) and the shape's name. */
static void print_girder(const struct mg_scene *sc, const struct mg_girder *g, int gi,
                         int last_alike)
{
	double x0, len;
	int first, count;
	mg_girder_extent(g, &x0, &len, &first, &count);
	if (last_alike > gi)
		printf("girders %d-%d", gi + 1, last_alike + 1);
	else
		printf("girder %d", gi + 1);
	if (count > 1)
		printf(" (spans %d-%d%s", first, first + count - 1,
		       last_alike > gi ? " of each" : "");
	else
		printf(" (span %d", first);
	printf(", %g m from x = %g m; ", len, x0);
	print_supports(sc, first, count);
	printf("): %d modes\n", mg_girder_mode_count(g));
	printf("  %4s %12s %9s  %s\n", "mode", "f_n [Hz]", "zeta", "shape");
	for (int n = 0; n < mg_girder_mode_count(g); n++) {
		double f = mg_girder_frequency(g, n), w = 2.0 * MG_PI * f;
		char name[64];
		mode_name(g, gi, n, name, sizeof name);
		printf("  %4d %12.6g %9.4f  %s\n", n + 1, f,
		       mg_modal_damping(&sc->guideway, w) / (2.0 * w), name);
	}
	struct mg_girder_band b;
	if (mg_girder_band(sc, gi, g, &b) == MG_OK)
		printf("  deck acceleration band (EN 1990 A2.4.4.2.1): modes up to %.4g Hz, %d of "
		       "them\n\n",
		       b.deck_freq, b.deck_modes);
	else
		printf("  deck acceleration band: not computed\n\n");
}

/* Reference speeds v = f_n D / i, i = 1..3, for the first modes of girder 1 (M-9.2). */
static void print_speeds(const struct mg_scene *sc, const struct mg_girder *g)
{
	struct mg_derived d;
	mg_derive(sc, &d);
	const struct {
		const char *what;
		double length;
	} lengths[] = {{"magnet spacing d", d.spacing},
	               {"car length l", sc->vehicle.length},
	               {"car pitch l + gap", sc->vehicle.length + sc->train.car_gap},
	               {"span length L", mg_span_length_of(sc, 1)}};
	printf("reference speeds v = f_n D / i [km/h] (girder 1): a load pattern of period D meets "
	       "mode n\n");
	printf("  %-18s %8s %4s %9s %9s %9s %9s\n", "period D", "D [m]", "n", "f_n [Hz]", "i = 1",
	       "i = 2", "i = 3");
	for (int l = 0; l < 4; l++) {
		if (l == 2 && d.cars < 2)
			continue; /* the car pitch repeats only in a train */
		for (int n = 0; n < mg_girder_mode_count(g) && n < 3; n++) {
			double f = mg_girder_frequency(g, n), D = lengths[l].length;
			printf("  %-18s %8.4g %4d %9.4f %9.1f %9.1f %9.1f\n", lengths[l].what, D,
			       n + 1, f, 3.6 * f * D, 3.6 * f * D / 2, 3.6 * f * D / 3);
		}
	}
}

/*
 * Point i = 0 .. per_span * count of a girder whose first span is first:
 * per_span uniform points on each span from its left support, each support
 * once, so that spans of any lengths get the same resolution.
 */
static double sample_x(const struct mg_scene *sc, int first, int count, int per_span, int i)
{
	int s = i / per_span, k = i % per_span;
	if (s >= count) /* the girder's last support */
		return mg_support_x(sc, first - 1 + count);
	double a = mg_support_x(sc, first - 1 + s), b = mg_support_x(sc, first + s);
	return a + (b - a) * k / per_span;
}

/* The shapes as CSV: girder, mode, f_n, x, phi (mass-normalised) and phi / max |phi|. */
static bool write_shapes(FILE *f, const struct mg_scene *sc, struct mg_girder *const *girders,
                         int n_girders)
{
	fputs("girder,mode,f_n [Hz],x [m],phi [1/sqrt(kg)],shape [1]\n", f);
	for (int gi = 0; gi < n_girders; gi++) {
		const struct mg_girder *g = girders[gi];
		double x0, len;
		int first, count;
		mg_girder_extent(g, &x0, &len, &first, &count);
		int samples = PER_SPAN * count;
		for (int n = 0; n < mg_girder_mode_count(g); n++) {
			double big = 0.0, out[3];
			for (int i = 0; i <= samples; i++) {
				mg_girder_shape(g, n, sample_x(sc, first, count, PER_SPAN, i), out);
				big = fmax(big, fabs(out[0]));
			}
			for (int i = 0; i <= samples; i++) {
				double x = sample_x(sc, first, count, PER_SPAN, i);
				mg_girder_shape(g, n, x, out);
				fprintf(f, "%d,%d,%.9g,%.6f,%.9g,%.9g\n", gi + 1, n + 1,
				        mg_girder_frequency(g, n), x, out[0],
				        big > 0 ? out[0] / big : 0.0);
			}
		}
	}
	return !ferror(f);
}

#if MG_HAVE_FIGURES
/* Girder 1's first modes as small multiples: one panel a shape, scaled to 1, titled with its
 * number and f_n, its zero line and the girder's inner supports drawn in. */
static int draw_shapes(const char *out, const struct mg_scene *sc, const struct mg_girder *g)
{
	int nm = mg_girder_mode_count(g) < FIGURE_MODES ? mg_girder_mode_count(g) : FIGURE_MODES;
	double x0, len, out3[3];
	int first, count;
	mg_girder_extent(g, &x0, &len, &first, &count);
	int per_span = 4 * PER_SPAN, samples = per_span * count;
	double *buf = malloc(sizeof(double) * (size_t)(samples + 1) * (size_t)(1 + nm));
	if (!buf) {
		fprintf(stderr, "maglev modes: out of memory\n");
		return MG_EXIT_IO;
	}
	double *x = buf;
	for (int i = 0; i <= samples; i++)
		x[i] = sample_x(sc, first, count, per_span, i);
	struct mg_fig_series series[FIGURE_MODES];
	struct mg_fig_hline zero[FIGURE_MODES];
	struct mg_fig_vline inner[MG_MAX_SPANS];
	char titles[FIGURE_MODES][96];
	struct mg_fig fig = {.title = "girder 1: mode shapes, each scaled to 1",
	                     .xlabel = "x [m]",
	                     .n_panels = nm,
	                     .series = series,
	                     .n_series = nm,
	                     .hlines = zero,
	                     .n_hlines = nm,
	                     .vlines = inner};
	for (int n = 0; n < nm; n++) {
		double *y = buf + (size_t)(samples + 1) * (size_t)(1 + n), big = 0.0;
		for (int i = 0; i <= samples; i++) {
			mg_girder_shape(g, n, x[i], out3);
			y[i] = out3[0];
			big = fmax(big, fabs(y[i]));
		}
		for (int i = 0; i <= samples && big > 0; i++)
			y[i] /= big;
		char name[64];
		mode_name(g, 0, n, name, sizeof name);
		/* "mode 2: f_n = 25.92 Hz, antisymmetric" */
		const char *parity = strchr(name + strlen("girder 1, "), ',');
		snprintf(titles[n], sizeof titles[n], "mode %d: f_n = %.4g Hz%s", n + 1,
		         mg_girder_frequency(g, n), parity ? parity : "");
		fig.panels[n] = (struct mg_fig_panel){"shape [1]", titles[n]};
		series[n] = (struct mg_fig_series){titles[n], x, y, samples + 1, n, 0.0};
		zero[n] = (struct mg_fig_hline){n, 0.0, NULL};
	}
	for (int j = 1; j < count; j++) /* the girder's inner supports, where its spans meet */
		inner[fig.n_vlines++] =
		    (struct mg_fig_vline){mg_support_x(sc, first - 1 + j), NULL};
	int rc = mg_figure_write_lazy(&(struct mg_figure_request){
	    .cmd = "modes", .out = out, .fig = &fig, .width_in = 8.0, .height_in = 1.4 + 1.0 * nm});
	free(buf);
	return rc;
}
#endif

/*
 * The girders' modes take seconds on long girders (one of 200 spans: about
 * 4 s): once they have taken 1 s, and stderr is a terminal, a line there says
 * which girder is being solved and for how long, erased when they are done.
 */
struct ticker {
	pthread_t thread;
	atomic_int at;             /* the girder being solved, 0-based */
	atomic_bool done;          /* set by the solver's thread: the ticker ends */
	const struct mg_scene *sc; /* read only, by both threads */
	int n_girders;
	double t0;
	bool started, shown;
};

static void *tick(void *arg)
{
	struct ticker *t = arg;
	const struct timespec nap = {0, 100000000}; /* 0.1 s */
	double last = 0.0;
	while (!atomic_load(&t->done)) {
		nanosleep(&nap, NULL);
		double el = mg_now_s() - t->t0;
		if (el < 1.0 || el - last < 0.25 || atomic_load(&t->done))
			continue;
		last = el;
		t->shown = true;
		int at = atomic_load(&t->at), first, count;
		mg_girder_spans(t->sc, at, &first, &count);
		fprintf(stderr, "\rmaglev modes: girder %d of %d (%d spans, %d modes), %.1f s ",
		        at + 1, t->n_girders, count, count * t->sc->guideway.n_modes, el);
	}
	return NULL;
}

static void ticker_start(struct ticker *t, const struct mg_scene *sc, int n_girders)
{
	atomic_init(&t->at, 0);
	atomic_init(&t->done, false);
	t->n_girders = n_girders;
	t->sc = sc;
	t->t0 = mg_now_s();
	t->shown = false;
	t->started = isatty(STDERR_FILENO) && pthread_create(&t->thread, NULL, tick, t) == 0;
}

static void ticker_stop(struct ticker *t)
{
	if (!t->started)
		return;
	atomic_store(&t->done, true);
	pthread_join(t->thread, NULL);
	if (t->shown) /* the line erased: stdout's table follows clean */
		fprintf(stderr, "\r%*s\r", 60, "");
}

/* The girders' modes, found one after another (a ticker on a terminal); NULL if one fails. */
static struct mg_girder **find_girders(const struct mg_scene *sc, int ng)
{
	struct mg_girder **g = calloc((size_t)ng, sizeof *g);
	if (!g)
		return NULL;
	bool ok = true;
	struct ticker tk;
	ticker_start(&tk, sc, ng);
	for (int i = 0; i < ng && ok; i++) {
		enum mg_status st;
		atomic_store(&tk.at, i);
		g[i] = mg_girder_create(sc, i, &st);
		if (!g[i]) {
			fprintf(stderr, "maglev modes: girder %d: %s\n", i + 1, mg_status_str(st));
			ok = false;
		}
	}
	ticker_stop(&tk);
	if (!ok) {
		for (int i = 0; i < ng; i++)
			mg_girder_destroy(g[i]);
		free(g);
		return NULL;
	}
	return g;
}

/* Report: each run of alike girders once, then the reference speeds. */
static void report_girders(const struct mg_scene *sc, struct mg_girder *const *g, int ng)
{
	printf("natural modes of the girders (docs/model.md sec. 6.5): Bernoulli-Euler, EI %g "
	       "kN*m^2, m %g t/m, ",
	       sc->guideway.ei / 1e3, sc->guideway.mass / 1e3);
	if (sc->guideway.damping_model == MG_DAMP_RATIO) /* M-2.3r */
		printf("damping ratio %g %% of every mode\n\n", 100.0 * sc->guideway.damping_ratio);
	else /* M-2.3 */
		printf("damping ratio c/(2 m omega)\n\n");
	for (int i = 0; i < ng;) {
		int j = i;
		while (j + 1 < ng && mg_girders_alike(sc, i, j + 1))
			j++;
		print_girder(sc, g[i], i, j);
		i = j + 1;
	}
	print_speeds(sc, g[0]);
}

/* Write: the shapes' CSV. */
static int write_csv(const char *csv, const struct mg_scene *sc, struct mg_girder *const *g, int ng)
{
	char err[512];
	struct mg_out o = {0};
	if (!mg_out_open(&o, csv, err, sizeof err)) {
		fprintf(stderr, "maglev modes: %s\n", err);
		return MG_EXIT_IO;
	}
	write_shapes(o.f, sc, g, ng);
	if (!mg_out_close(&o, true, err, sizeof err)) {
		fprintf(stderr, "maglev modes: %s\n", err);
		return MG_EXIT_IO;
	}
	if (strcmp(csv, "-") != 0)
		printf("csv: %s (the mode shapes of %d girder%s)\n", csv, ng, ng == 1 ? "" : "s");
	return MG_EXIT_OK;
}

int mg_cmd_modes(int argc, char **argv)
{
	struct mg_scene_args args = {0};
	const char *csv = NULL, *out = NULL;
	const struct mg_opt opts[] = {{.name = "--csv", .what = "a file name", .value = &csv},
	                              {.name = "--out", .what = "a PNG file name", .value = &out},
	                              MG_OPT_END};
	if (mg_scan("modes", argc, argv, &args, opts, NULL, 0, NULL))
		return MG_EXIT_USAGE;
	if (!args.path) {
		fprintf(stderr,
		        "usage: maglev modes SCENE [--set k=v ...] [--csv F] [--out F.png]\n");
		return MG_EXIT_USAGE;
	}
#if !MG_HAVE_FIGURES
	if (out) {
		fprintf(stderr, "maglev modes: --out: this build has no figures (cairo: apt-get "
		                "install libcairo2-dev, then meson setup again); --csv writes the "
		                "shapes\n");
		return MG_EXIT_USAGE;
	}
#endif
	struct mg_scene sc;
	int rc = mg_load_scene(&args, &sc);
	if (rc)
		return rc;
	if (mg_refuse_outputs("modes", args.path, &sc, "--csv", csv, "--out", out))
		return MG_EXIT_USAGE;
	if (!mg_out_probe("modes", csv) || !mg_out_probe("modes", out))
		return MG_EXIT_IO; /* found now, not after the modes are printed */
	if (sc.guideway.n_modes == 0) {
		printf("guideway.modes = 0: a rigid guideway has no modes\n");
		return MG_EXIT_OK;
	}
	int ng = mg_girder_count(&sc);
	struct mg_girder **g = find_girders(&sc, ng);
	if (!g)
		return MG_EXIT_IO;
	report_girders(&sc, g, ng);
	if (csv)
		rc = write_csv(csv, &sc, g, ng);
#if MG_HAVE_FIGURES
	if (rc == MG_EXIT_OK && out)
		rc = draw_shapes(out, &sc, g[0]);
#endif
	for (int i = 0; i < ng; i++)
		mg_girder_destroy(g[i]);
	free(g);
	return rc;
}
