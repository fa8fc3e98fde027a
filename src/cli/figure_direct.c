/*
 * A figure a command builds itself (figure_module.h): bode's loop with its reference
 * lines and margins, modes' small multiples.  Written whole by its file's extension,
 * then said: what is in it, as maglev plot says it.
 */
#include "figure_module.h"
#include "output.h"

#include <stdio.h>
#include <string.h>

/* What went where, for the reader of the terminal and for tests. */
static void describe(const struct mg_fig *f, const struct mg_fig_layout *l)
{
	printf("  title: %s\n  x: %s\n", f->title ? f->title : "", f->xlabel ? f->xlabel : "");
	for (int p = 0; p < f->n_panels; p++) {
		printf("  panel %d: %s", p + 1, f->panels[p].ylabel ? f->panels[p].ylabel : "");
		if (f->panels[p].title)
			printf(", titled \"%s\"%s", f->panels[p].title,
			       l->panel_title[p][2] > 0 ? "" : " (not drawn)");
		putchar('\n');
	}
	for (int i = 0; i < f->n_hlines && i < MG_FIG_MAX_HLINES; i++)
		printf("  line across panel %d at %g%s%s%s\n", f->hlines[i].panel + 1,
		       f->hlines[i].y, f->hlines[i].label ? ": " : "",
		       f->hlines[i].label ? f->hlines[i].label : "",
		       l->hline_y[i] == l->hline_y[i] ? "" : " (not drawn)");
	for (int i = 0; i < f->n_vlines; i++)
		printf("  line at x = %.4g%s%s\n", f->vlines[i].x, f->vlines[i].label ? ": " : "",
		       f->vlines[i].label ? f->vlines[i].label : "");
	for (int i = 0; i < f->n_marks && i < MG_FIG_MAX_MARKS; i++)
		printf("  mark on panel %d at x = %.4g%s%s%s\n", f->marks[i].panel + 1,
		       f->marks[i].x, f->marks[i].label ? ": " : "",
		       f->marks[i].label ? f->marks[i].label : "",
		       l->mark_at[i][0] == l->mark_at[i][0] ? "" : " (not drawn)");
	if (f->note)
		printf("  note: %s\n", f->note);
}

int mg_figure_write_file(const struct mg_figure_request *rq)
{
	enum mg_fig_format fmt;
	if (!mg_fig_format_of(rq->out, &fmt)) {
		fprintf(stderr, "maglev %s: --out %s: name it .png, .svg or .pdf\n", rq->cmd,
		        rq->out);
		return MG_EXIT_USAGE;
	}
	/* inches: at 200 dpi for a PNG (maglev plot's), 72 pt to the inch for SVG and PDF */
	double dpi = 200.0, k = fmt == MG_FIG_PNG ? dpi : 72.0;
	int w = (int)(rq->width_in * k + 0.5), h = (int)(rq->height_in * k + 0.5);
	char err[1024];
	struct mg_file o;
	if (!mg_file_open(&o, rq->out, err, sizeof err)) {
		fprintf(stderr, "maglev %s: %s\n", rq->cmd, err);
		return MG_EXIT_IO;
	}
	struct mg_fig_layout l;
	if (!mg_fig_write(rq->fig,
	                  &(struct mg_fig_page){
	                      .format = fmt, .file = o.f, .width = w, .height = h, .dpi = dpi},
	                  &l, err, sizeof err)) {
		mg_file_abort(&o);
		fprintf(stderr, "maglev %s: %s: %s\n", rq->cmd, rq->out, err);
		return MG_EXIT_IO;
	}
	if (!mg_file_commit(&o, err, sizeof err)) {
		fprintf(stderr, "maglev %s: %s\n", rq->cmd, err);
		return MG_EXIT_IO;
	}
	printf("%s: %d series in %d panel%s, %dx%d %s\n", rq->out, rq->fig->n_series,
	       rq->fig->n_panels, rq->fig->n_panels == 1 ? "" : "s", w, h,
	       fmt == MG_FIG_PNG ? "px" : "pt");
	describe(rq->fig, &l);
	return MG_EXIT_OK;
}
