/*
 * maglev plot: figures from the CSV files of `maglev run` (time histories)
 * and `maglev sweep` (peaks against the swept value, the analytic
 * reference speeds of its `#` lines as marked vertical lines).
 */
#include "channels.h"
#include "cli.h"
#include "csv_in.h"
#include "output.h"
#include "params.h"
#include "plot.h"
#include "png_ring.h"
#include "render_cli.h"
#include "units.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_COLS 4096
#define MAX_SERIES 16
#define MAX_REFS 64

struct table {
	int n_cols, n_rows;
	char *names[MAX_COLS]; /* header cells, "t [s]" */
	double *cells;         /* n_rows x n_cols, NAN where not a number */
	bool sweep;
	int n_swept;     /* sweep: swept columns after "run" */
	bool *completed; /* sweep: per row, the run reached its end (outcome) */
	int n_early;     /* sweep: rows whose run ended early (contact, lost, ...) */
	struct mg_plot_vline refs[MAX_REFS];
	char ref_text[MAX_REFS][96];
	double ref_ms[MAX_REFS], ref_kmh[MAX_REFS];
	int n_refs;
};

static void table_free(struct table *t)
{
	for (int i = 0; i < t->n_cols; i++)
		free(t->names[i]);
	free(t->cells);
	free(t->completed);
}

/* Splits line at commas in place; returns the number of fields. */
static int split(char *line, char **field, int max)
{
	int n = 0;
	char *p = line;
	for (;;) {
		if (n < max)
			field[n] = p;
		n++;
		char *c = strchr(p, ',');
		if (!c)
			break;
		*c = '\0';
		p = c + 1;
	}
	return n;
}

static void reference_line(struct table *t, char *line)
{
	/* "# reference,KIND,i,freq [Hz],speed [m/s],speed [km/h][,layout leaves]" */
	char *f[8];
	int nf = t->n_refs < MAX_REFS ? split(line, f, 8) : 0;
	if (nf != 6 && nf != 7)
		return;
	char kind[64];
	const char *k = strstr(f[1], "= ");
	k = k ? k + 2 : f[1];
	size_t n = strcspn(k, "(");
	while (n > 0 && k[n - 1] == ' ')
		n--;
	snprintf(kind, sizeof kind, "%.*s", (int)n, k);
	int r = t->n_refs++;
	snprintf(t->ref_text[r], sizeof t->ref_text[r], "%s, i = %s", kind, f[2]);
	t->ref_ms[r] = strtod(f[4], NULL);
	t->ref_kmh[r] = strtod(f[5], NULL);
}

static bool table_read(const char *path, struct table *t)
{
	memset(t, 0, sizeof *t);
	struct mg_csv_in in;
	if (!mg_csv_open(&in, "plot", path)) /* a folder, a missing file: said */
		return false;
	long len;
	int cap_rows = 0;
	bool ok = true;
	char *field[MAX_COLS];
	while ((len = mg_csv_next(&in)) >= 0) {
		char *line = in.line;
		long lineno = in.lineno;
		if (line[0] == '#') { /* a sweep's are after its rows */
			if (strncmp(line, "# reference,", 12) == 0)
				reference_line(t, line + 2);
			continue;
		}
		if (!len)
			continue;
		int n = split(line, field, MAX_COLS);
		if (!t->n_cols) {
			if (n > MAX_COLS) {
				fprintf(stderr, "maglev plot: %s:%ld: more than %d columns\n", path,
				        lineno, MAX_COLS);
				ok = false;
				break;
			}
			t->n_cols = n;
			for (int i = 0; i < n; i++) {
				t->names[i] = strdup(field[i]);
				/* a sweep's header: run, the swept keys, outcome, ... */
				t->sweep |= i > 0 && strcmp(field[0], "run") == 0 &&
				            strcmp(field[i], "outcome") == 0;
			}
			if (t->sweep)
				for (int i = 1; i < n && strcmp(field[i], "outcome") != 0; i++)
					t->n_swept++;
			continue;
		}
		if (n != t->n_cols) {
			fprintf(stderr, "maglev plot: %s:%ld: %d fields, the header has %d\n", path,
			        lineno, n, t->n_cols);
			ok = false;
			break;
		}
		if (t->n_rows == cap_rows) {
			cap_rows = cap_rows ? 2 * cap_rows : 1024;
			double *c =
			    realloc(t->cells, (size_t)cap_rows * (size_t)t->n_cols * sizeof *c);
			if (!c) {
				fprintf(stderr, "maglev plot: %s: out of memory\n", path);
				ok = false;
				break;
			}
			t->cells = c;
			bool *done = realloc(t->completed, (size_t)cap_rows * sizeof *done);
			if (!done) {
				fprintf(stderr, "maglev plot: %s: out of memory\n", path);
				ok = false;
				break;
			}
			t->completed = done;
		}
		/* a sweep's peaks of a run that ended in contact or diverged are not
		 * the response over the route: such rows are left out of the curves */
		bool complete = !t->sweep || strcmp(field[t->n_swept + 1], "completed") == 0;
		t->completed[t->n_rows] = complete;
		t->n_early += !complete;
		double *row = t->cells + (size_t)t->n_rows * (size_t)t->n_cols;
		for (int i = 0; i < n; i++) {
			const char *end;
			double v;
			row[i] = mg_number_parse(field[i], &end, &v) == 0 && *end == '\0' ? v : NAN;
		}
		t->n_rows++;
	}
	if (len == -2)
		ok = false; /* said why */
	mg_csv_close(&in);
	if (ok && (!t->n_cols || !t->n_rows)) {
		fprintf(stderr,
		        "maglev plot: %s: no data rows (is it a CSV of maglev run or sweep?)\n",
		        path);
		ok = false;
	}
	if (!ok)
		table_free(t);
	return ok;
}

/* A value an axis can hold: finite and not absurd (a range over +-1e308 overflows). */
static bool drawable(double v)
{
	return isfinite(v) && fabs(v) <= 1e300;
}

/* Column index by name: the whole header cell, or its name before " [unit]". */
static int column(const struct table *t, const char *name)
{
	size_t n = strlen(name);
	for (int i = 0; i < t->n_cols; i++) {
		const char *h = t->names[i];
		if (strcmp(h, name) == 0 ||
		    (strncmp(h, name, n) == 0 && strncmp(h + n, " [", 2) == 0))
			return i;
	}
	return -1;
}

/*
 * Columns are SI; a swept key is shown in the unit the explorer and the
 * scene files show it in ("run.speed [m/s]" as km/h): *scale converts, and
 * label gets "run.speed [km/h]".  Other columns: scale 1, the header.
 */
static void display_unit(const char *header, char *label, size_t len, double *scale)
{
	*scale = 1.0;
	snprintf(label, len, "%s", header);
	const char *b = strstr(header, " [");
	if (!b)
		return;
	char name[96];
	snprintf(name, sizeof name, "%.*s", (int)(b - header), header);
	const struct mg_param *p = mg_param_find(name);
	struct mg_unit u;
	if (!p || strncmp(b + 2, p->si_unit, strlen(p->si_unit)) != 0 ||
	    b[2 + strlen(p->si_unit)] != ']' || strcmp(p->show_unit, p->si_unit) == 0 ||
	    mg_unit_parse(p->show_unit, &u, NULL, 0) != 0)
		return;
	*scale = u.den / u.num;
	snprintf(label, len, "%s [%s]", name, p->show_unit);
}

static const char *unit_of(const char *header, char *buf, size_t n)
{
	const char *b = strstr(header, " [");
	if (!b) {
		buf[0] = '\0';
		return buf;
	}
	snprintf(buf, n, "%s", b + 2);
	char *e = strchr(buf, ']');
	if (e)
		*e = '\0';
	return buf;
}

int mg_plot_csv(const struct mg_plot_request *rq)
{
	struct table t;
	if (!table_read(rq->csv, &t))
		return MG_EXIT_USAGE;
	int rc = MG_EXIT_USAGE;
	double *xs = NULL, *ys = NULL;
	struct mg_gfx *g = NULL;
	unsigned char *px = NULL;
	char out_path[4096];
	if (rq->out) {
		snprintf(out_path, sizeof out_path, "%s", rq->out);
	} else {
		size_t n = strlen(rq->csv);
		const char *dot = strrchr(rq->csv, '.');
		if (dot && strcmp(dot, ".csv") == 0)
			n = (size_t)(dot - rq->csv);
		snprintf(out_path, sizeof out_path, "%.*s.png", (int)n, rq->csv);
	}
	if (mg_file_same(out_path, rq->csv)) { /* the figure would replace its own data */
		fprintf(stderr,
		        "maglev plot: --out %s: that is the CSV being read; choose another file\n",
		        out_path);
		goto done;
	}
	int xc = rq->x ? column(&t, rq->x) : t.sweep ? (t.n_swept ? 1 : -1) : column(&t, "t");
	if (xc < 0) {
		fprintf(stderr, "maglev plot: %s: no column '%s' for x\n", rq->csv,
		        rq->x ? rq->x : "t");
		goto done;
	}
	int yc[MAX_SERIES], n_y = 0;
	char ylist[1024];
	if (rq->y) {
		snprintf(ylist, sizeof ylist, "%s", rq->y);
	} else { /* the channels the table plots by default (channels.def: MG_CH_PLOT) */
		ylist[0] = '\0';
		for (int c = 0; c < MG_CH_COUNT; c++)
			if (mg_channels[c].flags & MG_CH_PLOT)
				snprintf(ylist + strlen(ylist), sizeof ylist - strlen(ylist),
				         "%s%s", ylist[0] ? "," : "", mg_channels[c].name);
	}
	for (char *tok = strtok(ylist, ","); tok; tok = strtok(NULL, ",")) {
		int c = column(&t, tok);
		if (c < 0) {
			fprintf(stderr,
			        "maglev plot: %s: no column '%s' (the header has e.g. %s, %s)\n",
			        rq->csv, tok, t.names[0], t.n_cols > 1 ? t.names[1] : "");
			goto done;
		}
		if (n_y == MAX_SERIES) {
			fprintf(stderr, "maglev plot: at most %d columns in --y\n", MAX_SERIES);
			goto done;
		}
		yc[n_y++] = c;
	}
	/* a sweep over two keys: one series per value of the second */
	double groups[64];
	int n_groups = 1;
	int gc = t.sweep && t.n_swept >= 2 ? 2 : -1;
	if (gc >= 0) {
		n_groups = 0;
		for (int r = 0; r < t.n_rows && n_groups < 64; r++) {
			double v = t.cells[(size_t)r * t.n_cols + gc];
			bool seen = false;
			for (int k = 0; k < n_groups; k++)
				seen |= groups[k] == v;
			if (!seen)
				groups[n_groups++] = v;
		}
	}
	int n_series = n_y * n_groups;
	if (n_series > MAX_SERIES) {
		fprintf(stderr, "maglev plot: %d series are too many for one figure (at most %d)\n",
		        n_series, MAX_SERIES);
		goto done;
	}
	xs = malloc((size_t)t.n_rows * (size_t)n_series * sizeof *xs);
	ys = malloc((size_t)t.n_rows * (size_t)n_series * sizeof *ys);
	if (!xs || !ys) {
		fprintf(stderr, "maglev plot: out of memory\n");
		rc = MG_EXIT_IO;
		goto done;
	}
	if (t.sweep && t.n_early == t.n_rows) {
		fprintf(stderr,
		        "maglev plot: %s: no run completed (all %d ended in contact, lost "
		        "levitation or diverged): no peaks over the route to draw\n",
		        rq->csv, t.n_rows);
		rc = MG_EXIT_USAGE;
		goto done;
	}
	struct mg_plot_series series[MAX_SERIES];
	char names[MAX_SERIES][160];
	bool mag = t.sweep && !rq->signed_peaks;
	char xlabel[160];
	double xscale;
	display_unit(t.names[xc], xlabel, sizeof xlabel, &xscale);
	for (int yi = 0; yi < n_y; yi++)
		for (int gi = 0; gi < n_groups; gi++) {
			int s = yi * n_groups + gi, n = 0;
			double *sx = xs + (size_t)s * t.n_rows, *sy = ys + (size_t)s * t.n_rows;
			int skipped = 0;
			for (int r = 0; r < t.n_rows; r++) {
				const double *row = t.cells + (size_t)r * t.n_cols;
				if ((gc >= 0 && row[gc] != groups[gi]) || !t.completed[r])
					continue;
				if (!drawable(row[xc]) || !drawable(row[yc[yi]])) {
					skipped++; /* a cell that is not a number, or beyond any
					              axis */
					continue;
				}
				sx[n] = row[xc] * xscale;
				sy[n] = mag ? fabs(row[yc[yi]]) : row[yc[yi]];
				n++;
			}
			const char *h = t.names[yc[yi]];
			if (n == 0) {
				fprintf(
				    stderr,
				    "maglev plot: %s: column '%s' has no number to draw (%d cells "
				    "are empty, not numbers, or beyond 1e300)\n",
				    rq->csv, h, skipped);
				goto done;
			}
			if (skipped)
				fprintf(
				    stderr,
				    "maglev plot: %s: %d of %d cells of '%s' are not numbers (or "
				    "beyond 1e300): left out\n",
				    rq->csv, skipped, n + skipped, h);
			if (gc >= 0)
				snprintf(names[s], sizeof names[s], "%s%s, %s = %g", mag ? "|" : "",
				         h, t.names[gc], groups[gi]);
			else
				snprintf(names[s], sizeof names[s], "%s%s%s", mag ? "|" : "", h,
				         mag ? "|" : "");
			series[s] = (struct mg_plot_series){names[s], sx, sy, n};
		}
	/* the y label: the unit when every series shares it */
	char unit[64], u2[64], ylabel[128];
	unit_of(t.names[yc[0]], unit, sizeof unit);
	bool same = true;
	for (int i = 1; i < n_y; i++)
		same &= strcmp(unit_of(t.names[yc[i]], u2, sizeof u2), unit) == 0;
	if (n_y == 1)
		snprintf(ylabel, sizeof ylabel, "%s%s", t.names[yc[0]],
		         mag ? " (peak magnitude)" : "");
	else if (same && unit[0])
		snprintf(ylabel, sizeof ylabel, "%s [%s]", mag ? "peak magnitude" : "value", unit);
	else
		snprintf(ylabel, sizeof ylabel, "%s", mag ? "peak magnitude" : "value");
	/* reference speeds (m/s), in the x axis's unit */
	bool x_is_speed = strncmp(t.names[xc], "run.speed [", 11) == 0;
	for (int i = 0; i < t.n_refs; i++) {
		t.refs[i].x = x_is_speed ? t.ref_ms[i] * xscale : NAN;
		t.refs[i].label = t.ref_text[i];
	}
	char title[256];
	const char *base = strrchr(rq->csv, '/');
	base = base ? base + 1 : rq->csv;
	if (rq->title)
		snprintf(title, sizeof title, "%s", rq->title);
	else if (t.n_early)
		snprintf(title, sizeof title, "%s: peaks of the %d of %d runs that completed", base,
		         t.n_rows - t.n_early, t.n_rows);
	else
		snprintf(title, sizeof title, "%s: %s", base,
		         t.sweep ? "peaks against the swept value" : "time history");
	if (t.n_early)
		fprintf(stderr,
		        "maglev plot: %d of %d runs ended early (contact, lost or diverged) and "
		        "are left out: their peaks are not the response over the route\n",
		        t.n_early, t.n_rows);
	struct mg_plot plot = {
	    title, xlabel, ylabel, series, n_series, t.refs, t.sweep ? t.n_refs : 0};

	int w = rq->width, h = rq->height;
	if (rq->dpi > 0) {
		w = (int)lround(8.0 * rq->dpi);
		h = (int)lround(5.0 * rq->dpi);
	}
	if (w <= 0 || h <= 0)
		w = 1600, h = 1000;
	if (w < MG_GFX_MIN_SIZE || h < MG_GFX_MIN_SIZE || w > MG_GFX_MAX_SIZE ||
	    h > MG_GFX_MAX_SIZE) {
		fprintf(stderr, "maglev plot: size %dx%d: each side must be %d to %d px\n", w, h,
		        MG_GFX_MIN_SIZE, MG_GFX_MAX_SIZE);
		goto done;
	}
	char err[1024];
	struct mg_gfx_config cfg = {(enum mg_backend)rq->backend, w, h, 4, NULL};
	g = mg_gfx_create(&cfg, err, sizeof err);
	if (!g) {
		fprintf(stderr, "maglev plot: %s\n", err);
		rc = MG_EXIT_IO;
		goto done;
	}
	px = malloc((size_t)w * (size_t)h * 3);
	if (!px) {
		fprintf(stderr, "maglev plot: out of memory\n");
		rc = MG_EXIT_IO;
		goto done;
	}
	static const float white[3] = {1, 1, 1};
	mg_gfx_begin(g, white);
	mg_plot_draw(g, &plot, NULL);
	if (!mg_gfx_read(g, px, err, sizeof err) ||
	    !mg_png_write(out_path, px, w, h, true, err, sizeof err)) {
		fprintf(stderr, "maglev plot: %s\n", err);
		rc = MG_EXIT_IO;
		goto done;
	}
	printf("%s: %d series, %dx%d\n", out_path, n_series, w, h);
	rc = MG_EXIT_OK;
done:
	free(px);
	mg_gfx_destroy(g);
	free(xs);
	free(ys);
	table_free(&t);
	return rc;
}

static const char usage_text[] =
    "usage: maglev plot CSV [--out FILE.png] [--y COL,COL...] [--x COL] [--title TEXT]\n"
    "       [--size WxH | --dpi N] [--signed] [--backend osmesa|egl]\n"
    "  CSV of maglev run (time histories; x = t) or maglev sweep (peaks against the\n"
    "  swept value, reference speeds marked); columns by name, e.g. --y body_acc,frame_acc\n";

int mg_cmd_plot(int argc, char **argv)
{
	struct mg_plot_request rq = {0};
	rq.backend = mg_backend_default();
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
		if (a[0] != '-') {
			if (rq.csv) {
				fprintf(stderr, "maglev plot: one CSV at a time (got '%s')\n%s", a,
				        usage_text);
				return MG_EXIT_USAGE;
			}
			rq.csv = a;
			continue;
		}
		if (strcmp(a, "--signed") == 0) {
			rq.signed_peaks = true;
			continue;
		}
		if (!v) {
			fprintf(stderr, "maglev plot: %s needs a value\n%s", a, usage_text);
			return MG_EXIT_USAGE;
		}
		i++;
		if (strcmp(a, "--out") == 0 || strcmp(a, "-o") == 0) {
			rq.out = v;
		} else if (strcmp(a, "--y") == 0) {
			rq.y = v;
		} else if (strcmp(a, "--x") == 0) {
			rq.x = v;
		} else if (strcmp(a, "--title") == 0) {
			rq.title = v;
		} else if (strcmp(a, "--size") == 0) {
			if (!mg_parse_size(v, &rq.width, &rq.height) ||
			    rq.width < MG_GFX_MIN_SIZE || rq.height < MG_GFX_MIN_SIZE ||
			    rq.width > MG_GFX_MAX_SIZE || rq.height > MG_GFX_MAX_SIZE) {
				fprintf(stderr,
				        "maglev plot: --size: must be WIDTHxHEIGHT, %d to %d px a "
				        "side (got %s)\n",
				        MG_GFX_MIN_SIZE, MG_GFX_MAX_SIZE, v);
				return MG_EXIT_USAGE;
			}
		} else if (strcmp(a, "--dpi") == 0) {
			if (!mg_parse_real(v, &rq.dpi) || !(rq.dpi >= 10 && rq.dpi <= 1000)) {
				fprintf(stderr,
				        "maglev plot: --dpi: must be 10 to 1000 (an 8 x 5 in "
				        "figure; got %s)\n",
				        v);
				return MG_EXIT_USAGE;
			}
		} else if (strcmp(a, "--backend") == 0) {
			enum mg_backend b;
			if (!mg_backend_parse(v, &b)) {
				fprintf(stderr,
				        "maglev plot: --backend: unknown back end '%s' (osmesa or "
				        "egl)\n",
				        v);
				return MG_EXIT_USAGE;
			}
			rq.backend = (int)b;
		} else {
			fprintf(stderr, "maglev plot: unexpected argument '%s'\n%s", a, usage_text);
			return MG_EXIT_USAGE;
		}
	}
	if (!rq.csv) {
		fprintf(stderr, "maglev plot: which CSV?\n%s", usage_text);
		return MG_EXIT_USAGE;
	}
	if (rq.width && rq.dpi > 0) {
		fprintf(stderr,
		        "maglev plot: --size and --dpi both set the figure's size: give one\n");
		return MG_EXIT_USAGE;
	}
	if (rq.y && !*rq.y) {
		fprintf(stderr, "maglev plot: --y needs the columns to draw, e.g. --y body_acc\n");
		return MG_EXIT_USAGE;
	}
	return mg_plot_csv(&rq);
}
