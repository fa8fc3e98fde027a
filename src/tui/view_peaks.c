/*
 * The peak table, as maglev run prints it, with the pinned run beside.
 */
#include "app.h"
#include "frame.h"
#include "scene_io.h"
#include "term.h"
#include "views.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The view's own state (tui_view_state). */
struct peaks_state {
	int scroll; /* rows of the span table scrolled away */
};

static struct peaks_state *state(struct tui *t)
{
	return tui_view_state(t, VIEW_PEAKS);
}

/* ---- the peak table ---- */

/* The car's ride comfort, from y: mid, front and rear for a body that pitches (WK_FRONT
 * present), the middle alone for one that does not (sprung); the next free row. */
static int ride_rows(int y, struct rect r, const struct mg_scene *sc,
                     const struct mg_comfort_result *c, int bottom)
{
	if (!mg_result_id_present(MG_RES_WK_FRONT, sc)) {
		term_putf(y++, r.x, r.w, R_NORMAL,
		          "ride comfort, mid: W_k rms %.4f m/s^2, "
		          "Sperling W_z %.3f",
		          c->wk_rms[0], c->sperling[0]);
		return y;
	}
	term_putf(y++, r.x, r.w, R_NORMAL,
	          "ride comfort, mid front rear: W_k rms %.4f %.4f %.4f m/s^2", c->wk_rms[0],
	          c->wk_rms[1], c->wk_rms[2]);
	if (y < bottom)
		term_putf(y++, r.x, r.w, R_NORMAL,
		          "                         Sperling W_z %.3f %.3f %.3f", c->sperling[0],
		          c->sperling[1], c->sperling[2]);
	return y;
}

/* The contact of mass and sprung (M-3.6f), as maglev run's contact line says it. */
static int contact_row(int y, struct rect r, const struct mg_contact *c)
{
	if (!c->modelled)
		return y;
	if (!c->lost)
		term_putf(y++, r.x, r.w, R_NORMAL, "contact kept: the force stayed %.4g to %.4g kN",
		          c->force_min / 1e3, c->force_max / 1e3);
	else
		term_putf(y++, r.x, r.w, R_WARN,
		          "contact LOST at %.4f s, x %.2f m, load %d: pulled %.4g s, to %.4g kN",
		          c->t, c->x, c->load, c->lost_time, c->force_min / 1e3);
	return y;
}

/* The peak table's rows a run of sc has (results.def: a car's, MG_RES_TABLE, present). */
static int car_rows(const struct mg_scene *sc)
{
	int n = 0;
	for (int k = 0; k < MG_RES_COUNT; k++)
		n += mg_results[k].where == MG_IN_CAR && (mg_results[k].flags & MG_RES_TABLE) &&
		     mg_result_present(&mg_results[k], sc);
	return n;
}

/* A row as `maglev run` prints it (name, magnet, value, t, x); with a pinned run, its value and
 * the difference instead of the magnet. */
static void peak_row(int y, int x, int w, const char *name, const struct mg_peak *p,
                     const struct mg_peak *q, double scale, const char *unit, const char *point)
{
	char v[40], line[240], where[16] = "";
	fmt_value(v, sizeof v, p->value * scale, unit);
	if (p->index)
		snprintf(where, sizeof where, "%s %d", point, p->index);
	if (q) {
		char pv[40];
		fmt_value(pv, sizeof pv, q->value * scale, unit);
		char d[24];
		fmt_diff(d, sizeof d, p->value, q->value);
		snprintf(line, sizeof line, "%-22s %13s %8.4f %8.2f %13s %s", name, v, p->at.t,
		         p->at.x_car, pv, d);
	} else {
		snprintf(line, sizeof line, "%-22s %-9s %14s %8.4f %8.2f", name, where, v, p->at.t,
		         p->at.x_car);
	}
	term_put(y, x, w, R_NORMAL, line);
}

static const char *run_outcome(const struct tui_run *r, char *buf, size_t len)
{
	int st = atomic_load(&((struct tui_run *)r)->state);
	const struct mg_event *e = &r->sum.event;
	switch (st) {
	case RUN_RUNNING: snprintf(buf, len, "running"); break;
	case RUN_PAUSED: snprintf(buf, len, "paused"); break;
	case RUN_CANCELLED: snprintf(buf, len, "cancelled"); break;
	case RUN_FAILED: snprintf(buf, len, "failed: %s", mg_status_str(r->status)); break;
	default:
		if (e->status == MG_OK) {
			char w[32];
			fmt_wall(w, sizeof w, r->wall);
			snprintf(buf, len, "completed: %d steps in %s", r->sum.steps, w);
		} else if (e->status == MG_ERR_CONTACT)
			snprintf(buf, len, "CONTACT: magnet %d at t = %.4f s, x = %.3f m, span %d",
			         e->magnet, e->t, e->x, e->span);
		else if (e->status == MG_ERR_LOST)
			snprintf(buf, len,
			         "LEVITATION LOST: magnet %d at t = %.4f s, x = %.3f m, span %d",
			         e->magnet, e->t, e->x, e->span);
		else
			snprintf(buf, len, "DIVERGED at t = %.4f s (unbalance %.3g)", e->t,
			         e->residual);
	}
	return buf;
}

static void peaks_draw(struct tui *t, struct rect r)
{
	if (!t->run)
		return;
	struct run_live live, pl;
	run_read_live(t->run, &live);
	const struct tui_run *pin = t->pinned && t->pinned != t->run ? t->pinned : NULL;
	if (pin)
		run_read_live((struct tui_run *)pin, &pl);
	/* a train: the peaks of the car shown ([ ]) */
	int car = t->run->car, cars = live.peaks.n_cars;
	bool q = pin && car < pl.peaks.n_cars;
	const struct mg_scene *sc = &t->run->scene;
	char out[200];
	int y = r.y, bottom = r.y + r.h;
	if (cars > 1)
		tui_put_linef(y++, r.x, r.w, R_HEADER,
		              "run %d, car %d of %d ([ ] another; x: its front): %s", t->run->id,
		              car + 1, cars, run_outcome(t->run, out, sizeof out));
	else
		tui_put_linef(y++, r.x, r.w, R_HEADER, "run %d: %s", t->run->id,
		              run_outcome(t->run, out, sizeof out));
	if (pin)
		term_putf(y++, r.x, r.w, R_PINNED, "pinned run %d: %s", pin->id,
		          run_outcome(pin, out, sizeof out));
	char head[200];
	int n;
	if (pin)
		snprintf(head, sizeof head, "%-22s %13s %8s %8s %13s %8s", "peak", "value", "t [s]",
		         "x [m]", "pinned", "diff");
	else
		snprintf(head, sizeof head, "%-22s %-9s %14s %8s %8s", "peak", "where", "value",
		         "t [s]", "x [m]");
	if (car_rows(sc) > 0)
		term_put(y++, r.x, r.w, R_HEADER, head);
	int n_rows = 0;
	for (int k = 0; k < MG_RES_COUNT; k++) { /* results.def: the peak table's rows */
		const struct mg_result *res = &mg_results[k];
		if (res->where != MG_IN_CAR || !(res->flags & MG_RES_TABLE) ||
		    !mg_result_present(res, sc))
			continue;
		n_rows++;
		/* a pinned run of a model without the result has no value to compare */
		const struct mg_peak *pq = q && mg_result_present(res, &pin->scene)
		                               ? mg_result_peak(res->id, sc, &pl.peaks, car)
		                               : NULL;
		peak_row(y++, r.x, r.w, res->label, mg_result_peak(res->id, sc, &live.peaks, car),
		         pq, res->scale, res->show_unit,
		         mg_model_has(sc) & MG_HAS_MAGNETS ? "magnet" : "load");
	}
	char model[32];
	mg_param_get_text(sc, mg_param_find("vehicle.model"), model, sizeof model);
	if (n_rows == 0 && y < bottom)
		term_putf(y++, r.x, r.w, R_DIM, "no vehicle peaks: vehicle.model = %s has none",
		          model);
	int st = atomic_load(&t->run->state);
	if (st == RUN_DONE && y < bottom && !mg_result_id_present(MG_RES_WK_MID, sc))
		term_putf(y++, r.x, r.w, R_DIM, "no ride comfort: vehicle.model = %s has none",
		          model);
	else if (st == RUN_DONE && y < bottom)
		y = ride_rows(y, r, sc, &t->run->sum.comfort[car], bottom);
	if (st == RUN_DONE && y < bottom)
		y = contact_row(y, r, &t->run->sum.contact);
	if (y + 2 > bottom)
		return;
	y++;
	n = snprintf(head, sizeof head, "%-4s %9s %9s %7s %15s %7s", "span", "u [mm]", "u_d [mm]",
	             "t [s]", "a_deck [m/s^2]", "t [s]");
	if (pin)
		snprintf(head + n, sizeof head - (size_t)n, " %10s %8s", "pinned a", "diff");
	else /* the largest mid-span moment (M-6.9), where no pinned run takes the room */
		snprintf(head + n, sizeof head - (size_t)n, " %13s", "M_max [kN*m]");
	term_put(y++, r.x, r.w, R_HEADER, head);
	const struct mg_peaks *sp = &live.peaks, *sq = pin ? &pl.peaks : NULL; /* the spans' */
	struct rect list = {y, r.x, bottom - y, r.w};
	struct tui_list l = tui_list_fit(list, sp->n_spans, &state(t)->scroll);
	tui_list_marks(list, l, sp->n_spans, "span", "spans");
	y = l.y;
	for (int j = l.first; j < l.first + l.shown; j++) {
		const struct mg_peak *u = &sp->span_deflection[j], *e = &sp->span_elastic[j];
		const struct mg_peak *a = &sp->span_deck_acc[j];
		char line[200];
		n = snprintf(line, sizeof line, "%-4d %9.4f %9.4f %7.3f %15.4f %7.3f", j + 1,
		             u->value * mg_results[MG_RES_MID_DEFLECTION].scale,
		             e->value * mg_results[MG_RES_MID_ELASTIC].scale, e->at.t,
		             a->value * mg_results[MG_RES_DECK_ACC].scale, a->at.t);
		if (sq && j < sq->n_spans) {
			double b = sq->span_deck_acc[j].value;
			char d[24];
			fmt_diff(d, sizeof d, a->value, b);
			snprintf(line + n, sizeof line - (size_t)n, " %10.4f %s", b, d);
		} else if (isnan(sp->span_moment_max[j].value)) { /* no load on it yet */
			snprintf(line + n, sizeof line - (size_t)n, " %13s", "-");
		} else {
			snprintf(line + n, sizeof line - (size_t)n, " %13.1f",
			         sp->span_moment_max[j].value * 1e-3);
		}
		term_put(y++, r.x, r.w, R_NORMAL, line);
	}
}

static bool peaks_key(struct tui *t, int key)
{
	return tui_scroll_key(&state(t)->scroll, key, 10);
}

const struct view_ops view_peaks = {
    .name = "peaks",
    .keys = "j k Up Down scroll; PgUp PgDn a page",
    .state_size = sizeof(struct peaks_state),
    .draw = peaks_draw,
    .key = peaks_key,
};
