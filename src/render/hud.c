/* The heads-up display (hud.h). */
#include "hud.h"

#include "params.h"
#include "results.h"
#include "scene_io.h"
#include "world.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const struct mg_rgba ink = {0.08f, 0.09f, 0.11f, 1}, panel_bg = {1, 1, 1, 0.78f};
static const struct mg_rgba dim = {0.33f, 0.35f, 0.39f, 1}, grid = {0.55f, 0.58f, 0.62f, 0.6f};
/* The charts' panel is opaque: curves and labels read the same over any
 * scene, and the scale labels are the same pixels in every frame. */
static const struct mg_rgba chart_bg = {0.985f, 0.985f, 0.98f, 1};
static const struct mg_rgba acc_col = {0.12f, 0.35f, 0.75f, 1}, gap_col = {0.80f, 0.30f, 0.10f, 1};
static const struct mg_rgba alarm = {0.80f, 0.05f, 0.05f, 1};

/* DejaVu Sans's ascent and descent (hhea, per em): a text's box, whatever its letters. */
#define ASCENT 0.93f
#define DESCENT 0.24f

float mg_hud_text_size(int width, int height)
{
	/* 17 px at 1280x720 as before; 11 px at 640x360, the smallest that reads easily;
	 * 8 px at 320x180, where the layout still holds every text */
	float by_h = 5.5f + 0.016f * (float)height, by_w = 5.5f + 0.009f * (float)width;
	return fmaxf(7.0f, roundf(fminf(by_h, by_w)));
}

double mg_hud_acc_range(double peak)
{
	static const double steps[] = {1, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10};
	double want = 1.05 * fabs(peak);
	if (!(want > 1e-6) || !isfinite(want))
		return 0.1; /* a run without motion: any scale shows a flat line */
	double decade = pow(10.0, floor(log10(want)));
	for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++)
		if (steps[i] * decade >= want * (1.0 - 1e-12))
			return steps[i] * decade;
	return 10.0 * decade;
}

/* One pass over the display: it places, draws and records each part. */
struct pass {
	struct mg_gfx *g;
	struct mg_hud_layout *lo;
	float W, H, fs, pad;
};

static struct mg_hud_box box_of(float x, float y, float w, float h)
{
	return (struct mg_hud_box){x, y, w, h};
}

static void panel(struct pass *p, enum mg_hud_panel which, struct mg_hud_box b, struct mg_rgba bg)
{
	mg_ui_rect(p->g, b.x, b.y, b.w, b.h, bg);
	p->lo->panel[which] = b;
}

static float text_w(const struct pass *p, float px, const char *s)
{
	return mg_ui_text_width(p->g, px, s);
}

/* Text with its baseline at y, recorded with the panel it belongs to. */
static void text(struct pass *p, enum mg_hud_panel on, float x, float y, float px,
                 enum mg_align align, struct mg_rgba c, const char *s)
{
	float w = mg_ui_text(p->g, x, y, px, align, false, c, s);
	float x0 = roundf(x) - (align == MG_ALIGN_LEFT     ? 0.0f
	                        : align == MG_ALIGN_CENTER ? w / 2
	                                                   : w);
	struct mg_hud_layout *lo = p->lo;
	if (lo->n_text < MG_HUD_MAX_TEXTS) {
		lo->text[lo->n_text] =
		    box_of(x0, roundf(y) - ASCENT * px, w, (ASCENT + DESCENT) * px);
		lo->text_panel[lo->n_text++] = on;
	}
}

/* The first of n variants (longest first) whose template is at most max_w wide. */
static int fit(const struct pass *p, float px, float max_w, int n, char tmpl[][128])
{
	for (int i = 0; i < n; i++)
		if (text_w(p, px, tmpl[i]) <= max_w)
			return i;
	return n - 1;
}

/* A unit as the HUD's font sets it: "m/s^2" as "m/s\u00b2". */
static void pretty_unit(const char *unit, char *buf, size_t len)
{
	const char *sq = strstr(unit, "^2");
	if (sq)
		snprintf(buf, len, "%.*s\u00b2%s", (int)(sq - unit), unit, sq + 2);
	else
		snprintf(buf, len, "%s", unit);
}

/* Top left: when, where, how fast, how magnified.  Each line has a shorter form for
 * narrow frames, chosen from a template of the run's widest values, so that neither
 * the choice nor the panel's width changes from frame to frame. */
static struct mg_hud_box info_panel(struct pass *p, const struct mg_hud *d, float max_w)
{
	float fs = p->fs, pad = p->pad, small = roundf(fs * 0.8f), line = roundf(fs * 1.35f);
	char now[3][3][128], widest[3][3][128];
	for (int k = 0; k < 2; k++) {
		char(*s)[3][128] = k ? widest : now;
		double t = k ? fmax(d->t_end, d->t) : d->t,
		       x = k ? fmax(d->x_last, d->x_front) : d->x_front;
		char a[32], b[32]; /* the widest x: the furthest, or the start on a long approach */
		if (k && snprintf(a, sizeof a, "%.1f", fmin(d->x_first, d->x_front)) >
		             snprintf(b, sizeof b, "%.1f", x))
			x = fmin(d->x_first, d->x_front);
		const char *where = k ? "departure" : d->where;
		const struct mg_param *speed = mg_param_sweep_key(); /* run.speed, in km/h */
		double v = mg_param_shown(speed, d->speed);
		snprintf(s[0][0], 128, "t = %.3f s   %s = %.0f %s", t,
		         mg_param_symbol(speed, speed->key), v, speed->show_unit);
		snprintf(s[0][1], 128, "t = %.3f s  %.0f %s", t, v, speed->show_unit);
		snprintf(s[0][2], 128, "%.3f s", t);
		snprintf(s[1][0], 128, "front x = %.1f m (%s)", x, where);
		snprintf(s[1][1], 128, "x = %.1f m, %s", x, where);
		snprintf(s[1][2], 128, "%s", where);
		if (d->exag_for > 0) /* chosen: for what */
			snprintf(s[2][0], 128, "vertical \u00d7%g, chosen for the run's %.0f mm",
			         d->exag, 1e3 * d->exag_for);
		else
			snprintf(s[2][0], 128,
			         "vertical \u00d7%g (settlement, deflection, pitch, gap)", d->exag);
		snprintf(s[2][1], 128, "vertical \u00d7%g", d->exag);
		snprintf(s[2][2], 128, "\u00d7%g", d->exag);
	}
	const float size[3] = {fs, fs, small};
	int pick[3];
	float w = 0;
	for (int i = 0; i < 3; i++) {
		pick[i] = fit(p, size[i], max_w - 2 * pad, 3, widest[i]);
		w = fmaxf(w, fmaxf(text_w(p, size[i], widest[i][pick[i]]),
		                   text_w(p, size[i], now[i][pick[i]])));
	}
	/* the panel at (pad, pad), its text a pad inside it; b1..b3 are the baselines */
	float top = pad, b1 = top + pad + ASCENT * fs, b2 = b1 + line,
	      b3 = b2 + roundf(0.92f * line);
	float bottom = b3 + DESCENT * small + pad;
	struct mg_hud_box b = box_of(pad, top, roundf(w + 2 * pad), roundf(bottom - top));
	panel(p, MG_HUD_INFO, b, panel_bg);
	const float base[3] = {b1, b2, b3};
	for (int i = 0; i < 3; i++)
		text(p, MG_HUD_INFO, b.x + pad, base[i], size[i], MG_ALIGN_LEFT, ink,
		     now[i][pick[i]]);
	return b;
}

/* The bar's colours and labels: by the gap criterion's use h_lim / h from 0 to 100 %
 * (M-9.7), or by the gap from 0 to 2 h0 without a limit; titles and middle labels in
 * three widths, longest first. */
struct gap_scale {
	double lo, hi;                           /* the bar's ends, in what it colours by */
	char title[3][128], left[32], right[32]; /* the end labels */
	char mid[3][128];
	double mid_at; /* where the middle label goes, 0 to 1 along the bar */
	bool use;      /* by the criterion's use (else by h / h0) */
};

static void gap_scale_of(const struct mg_hud *d, struct gap_scale *gs)
{
	const struct mg_param *gap = mg_param_find("vehicle.gap"); /* h0, in mm */
	double h0 = mg_param_shown(gap, d->h0);
	gs->use = d->gap_limit > 0;
	if (!gs->use) {
		gs->lo = 0.0, gs->hi = 2.0, gs->mid_at = 0.5;
		snprintf(gs->title[0], 128, "magnet gap");
		snprintf(gs->title[1], 128, "magnet gap");
		snprintf(gs->title[2], 128, "gap");
		snprintf(gs->left, sizeof gs->left, "0");
		snprintf(gs->right, sizeof gs->right, "%.0f", 2 * h0);
		snprintf(gs->mid[0], 128, "h0 %.0f %s", h0, gap->show_unit);
		snprintf(gs->mid[1], 128, "%.0f %s", h0, gap->show_unit);
		snprintf(gs->mid[2], 128, "%.0f", h0);
		return;
	}
	double lim = mg_param_shown(gap, d->gap_limit), use_h0 = d->gap_limit / d->h0;
	gs->lo = 0.0, gs->hi = 1.0, gs->mid_at = use_h0;
	snprintf(gs->title[0], 128, "gap use = %g %s limit / gap", lim, gap->show_unit);
	snprintf(gs->title[1], 128, "gap use (%g %s / gap)", lim, gap->show_unit);
	snprintf(gs->title[2], 128, "gap use");
	snprintf(gs->left, sizeof gs->left, "0");
	snprintf(gs->right, sizeof gs->right, "100 %%");
	snprintf(gs->mid[0], 128, "h0 %.0f %%", 100 * use_h0);
	snprintf(gs->mid[1], 128, "%.0f %%", 100 * use_h0);
	snprintf(gs->mid[2], 128, "h0");
}

static struct mg_rgba gap_scale_color(const struct gap_scale *gs, double v)
{
	return gs->use ? mg_gap_use_color(v) : mg_gap_color(v);
}

/* Top right: the colours of the magnets' gaps, a bar with its values. */
static struct mg_hud_box gap_bar_panel(struct pass *p, const struct mg_hud *d)
{
	float fs = p->fs, pad = p->pad, tfs = roundf(fs * 0.85f), lfs = roundf(fs * 0.75f);
	if (d->lacks & MG_HAS_MAGNETS) /* no magnets, no gaps to colour: no legend */
		return box_of(p->W - pad, pad, 0, 0);
	struct gap_scale gs;
	gap_scale_of(d, &gs);
	float bw = roundf(fminf(fmaxf(fs * 11.0f, 40.0f), p->W * 0.25f));
	float bh = fmaxf(4.0f, roundf(fs * 0.8f));
	struct mg_hud_box b;
	b.w = bw + 2 * pad;
	b.x = p->W - pad - b.w;
	b.y = pad;
	float title = b.y + pad + ASCENT * tfs, by = roundf(title + DESCENT * tfs + 0.5f * pad);
	float labels = by + bh + roundf(0.4f * pad) + ASCENT * lfs;
	b.h = roundf(labels + DESCENT * lfs + pad - b.y);
	panel(p, MG_HUD_GAP_BAR, b, panel_bg);
	float bx = b.x + pad;
	text(p, MG_HUD_GAP_BAR, bx, title, tfs, MG_ALIGN_LEFT, ink,
	     gs.title[fit(p, tfs, bw, 3, gs.title)]);
	int nseg = 24;
	for (int i = 0; i < nseg; i++) {
		double v0 = gs.lo + (gs.hi - gs.lo) * i / nseg,
		       v1 = gs.lo + (gs.hi - gs.lo) * (i + 1) / nseg;
		mg_ui_gradient(p->g, bx + bw * i / nseg, by, bw / nseg + 0.5f, bh,
		               gap_scale_color(&gs, v0), gap_scale_color(&gs, v1), true);
	}
	p->lo->gap_bar = box_of(bx, by, bw, bh);
	p->lo->gap_bar_lo = gs.lo;
	p->lo->gap_bar_hi = gs.hi;
	text(p, MG_HUD_GAP_BAR, bx, labels, lfs, MG_ALIGN_LEFT, ink, gs.left);
	text(p, MG_HUD_GAP_BAR, bx + bw, labels, lfs, MG_ALIGN_RIGHT, ink, gs.right);
	/* the middle label at its place, if it clears the end labels by a space */
	float xm = bx + bw * (float)gs.mid_at, gap_px = 0.5f * lfs;
	float room = 2.0f * fminf(xm - bx - text_w(p, lfs, gs.left) - gap_px,
	                          bx + bw - xm - text_w(p, lfs, gs.right) - gap_px);
	int k = fit(p, lfs, room, 3, gs.mid);
	if (text_w(p, lfs, gs.mid[k]) <= room)
		text(p, MG_HUD_GAP_BAR, xm, labels, lfs, MG_ALIGN_CENTER, ink, gs.mid[k]);
	return b;
}

/* The samples v(t) scaled by scale over [0, t_end] in the plot box, min/max per pixel
 * column, clamped to [lo, hi] and so to the box. */
static void curve(struct mg_gfx *g, struct mg_hud_box pl, const struct mg_hud *d, const double *v,
                  double scale, double lo, double hi, struct mg_rgba col)
{
	int cols = (int)pl.w;
	if (cols < 2 || d->n_hist < 1 || d->t_end <= 0)
		return;
	float top_y = pl.y, bot_y = pl.y + pl.h;
	int i = 0;
	float prev_mid = 0;
	bool have_prev = false;
	for (int c = 0; c < cols && i < d->n_hist; c++) {
		double tb = d->t_end * (c + 1) / cols;
		double mn = INFINITY, mx = -INFINITY;
		for (; i < d->n_hist && d->hist_t[i] <= tb; i++) {
			double s = v[i] * scale;
			mn = fmin(mn, s);
			mx = fmax(mx, s);
		}
		if (!(mn <= mx))
			continue;
		float ylo = pl.y + pl.h * (float)((hi - fmax(fmin(mn, hi), lo)) / (hi - lo));
		float yhi = pl.y + pl.h * (float)((hi - fmax(fmin(mx, hi), lo)) / (hi - lo));
		float top = yhi, bot = ylo, mid = 0.5f * (ylo + yhi);
		if (have_prev) { /* reach the previous column, so the trace is unbroken */
			top = fminf(top, prev_mid);
			bot = fmaxf(bot, prev_mid);
		}
		top = fmaxf(top - 0.75f, top_y);
		bot = fminf(bot + 0.75f, bot_y);
		mg_ui_rect(g, pl.x + c, top, 1.0f, fmaxf(bot - top, 0.5f), col);
		prev_mid = mid;
		have_prev = true;
	}
}

/* One strip chart: the title above the plot, the scale's labels left of it. */
struct chart {
	const char *title;
	const char *lo_label, *hi_label;
	const double *v;
	double scale, lo, hi, ref; /* ref: a dashed line there, NAN none */
	struct mg_rgba col;
};

static void chart_draw(struct pass *p, const struct mg_hud *d, const struct chart *c,
                       struct mg_hud_box pl, float title_x, float tfs, float lfs)
{
	if (!c->v) { /* a quantity the model has not: said, no plot (never a line at 0) */
		text(p, MG_HUD_CHARTS, title_x, pl.y - roundf(0.45f * tfs) - DESCENT * tfs, tfs,
		     MG_ALIGN_LEFT, dim, c->title);
		return;
	}
	mg_ui_rect(p->g, pl.x, pl.y, pl.w, pl.h, (struct mg_rgba){1, 1, 1, 1});
	mg_ui_line(p->g, pl.x, pl.y + pl.h, pl.x + pl.w, pl.y + pl.h, 1.0f, grid);
	mg_ui_line(p->g, pl.x, pl.y, pl.x, pl.y + pl.h, 1.0f, grid);
	if (isfinite(c->ref)) {
		float yr = pl.y + pl.h * (float)((c->hi - c->ref) / (c->hi - c->lo));
		mg_ui_dashed(p->g, &(struct mg_ui_dash){.x0 = pl.x,
		                                        .y0 = yr,
		                                        .x1 = pl.x + pl.w,
		                                        .y1 = yr,
		                                        .width = 1.0f,
		                                        .dash = 4.0f,
		                                        .gap = 3.0f,
		                                        .color = grid});
	}
	text(p, MG_HUD_CHARTS, title_x, pl.y - roundf(0.45f * tfs) + 0.0f - DESCENT * tfs, tfs,
	     MG_ALIGN_LEFT, ink, c->title);
	float lx = pl.x - roundf(0.35f * lfs);
	text(p, MG_HUD_CHARTS, lx, pl.y + roundf(0.73f * lfs), lfs, MG_ALIGN_RIGHT, dim,
	     c->hi_label);
	text(p, MG_HUD_CHARTS, lx, pl.y + pl.h, lfs, MG_ALIGN_RIGHT, dim, c->lo_label);
	curve(p->g, pl, d, c->v, c->scale, c->lo, c->hi, c->col);
}

/* The charts' titles now (at, gt) and the widest each could be (aw, gw: the template
 * fit() chooses a width by), each in three widths; in results.def's shown units. */
struct titles {
	char at[3][128], aw[3][128], gt[3][128], gw[3][128];
};

static void chart_titles(const struct mg_hud *d, struct titles *t)
{
	const struct mg_result *ra = &mg_results[MG_RES_BODY_ACC],
	                       *rg = &mg_results[MG_RES_GAP_MIN];
	char ua[32], ug[32];
	pretty_unit(ra->show_unit, ua, sizeof ua);
	pretty_unit(rg->show_unit, ug, sizeof ug);
	double a_now = d->n_hist ? d->hist_body_acc[d->n_hist - 1] : 0.0;
	double g_now = d->n_hist ? d->hist_gap_min[d->n_hist - 1] : d->h0, g_min = INFINITY;
	for (int i = 0; i < d->n_hist; i++)
		g_min = fmin(g_min, d->hist_gap_min[i]);
	if (!isfinite(g_min))
		g_min = d->h0;
	/* a train: the chart is car 1's body, the gap the train's least */
	const char *car = d->cars > 1 ? "car 1 " : "car ", *whose = d->cars > 1 ? "train's " : "";
	a_now *= ra->scale;
	g_now *= rg->scale;
	g_min *= rg->scale;
	/* each title in three widths, and the widest each could be (the template of fit) */
	snprintf(t->at[0], 128, "%sbody acc %+.3f %s", car, a_now, ua);
	snprintf(t->at[1], 128, "body acc %+.3f", a_now);
	snprintf(t->at[2], 128, "acc %+.2f", a_now);
	snprintf(t->aw[0], 128, "%sbody acc %+.3f %s", car, -8.888, ua);
	snprintf(t->aw[1], 128, "body acc %+.3f", -8.888);
	snprintf(t->aw[2], 128, "acc %+.2f", -8.88);
	snprintf(t->gt[0], 128, "%smin gap %.2f %s (lowest %.2f)", whose, g_now, ug, g_min);
	snprintf(t->gt[1], 128, "min gap %.2f %s", g_now, ug);
	snprintf(t->gt[2], 128, "gap %.1f %s", g_now, ug);
	snprintf(t->gw[0], 128, "%smin gap %.2f %s (lowest %.2f)", whose, 88.88, ug, 88.88);
	snprintf(t->gw[1], 128, "min gap %.2f %s", 88.88, ug);
	snprintf(t->gw[2], 128, "gap %.1f %s", 88.8, ug);
}

/* Bottom right: the car body's acceleration and the train's smallest gap up to now. */
static struct mg_hud_box charts_panel(struct pass *p, const struct mg_hud *d)
{
	float fs = p->fs, pad = p->pad, tfs = roundf(fs * 0.8f), lfs = roundf(fs * 0.7f);
	double a = d->acc_range > 0 ? d->acc_range : 1.0;
	char acc_hi[32], acc_lo[32], gap_hi[32];
	snprintf(acc_hi, sizeof acc_hi, "+%.3g", a);
	snprintf(acc_lo, sizeof acc_lo, "-%.3g", a);
	/* the charts' quantities in their shown units (results.def: a_v in m/s^2, h_min in mm) */
	const struct mg_result *ra = &mg_results[MG_RES_BODY_ACC],
	                       *rg = &mg_results[MG_RES_GAP_MIN];
	snprintf(gap_hi, sizeof gap_hi, "%.0f", 2 * (d->h0 * rg->scale));
	/* the labels' column: as wide as the widest label, at least "-0.88" */
	float lw =
	    fmaxf(text_w(p, lfs, "-0.88"), fmaxf(text_w(p, lfs, acc_lo), text_w(p, lfs, gap_hi)));
	lw = roundf(lw + 0.7f * lfs);
	struct mg_hud_box b;
	b.w = roundf(fminf(fmaxf(fs * 20.0f, 60.0f), p->W * 0.36f));
	float title_h = roundf(tfs * (ASCENT + DESCENT) + 0.45f * tfs);
	float plot_h = roundf(fmaxf(2.6f * lfs, p->H * 0.085f));
	float inner = roundf(0.5f * pad);
	b.h = inner + 2 * (title_h + plot_h) + roundf(0.6f * lfs) + inner + roundf(DESCENT * lfs);
	b.x = p->W - pad - b.w;
	b.y = p->H - pad - b.h;
	panel(p, MG_HUD_CHARTS, b, chart_bg);
	float px0 = b.x + inner + lw, pw = b.x + b.w - inner - px0;
	struct mg_hud_box acc = box_of(px0, b.y + inner + title_h, pw, plot_h);
	struct mg_hud_box gap =
	    box_of(px0, acc.y + plot_h + roundf(0.6f * lfs) + title_h, pw, plot_h);
	p->lo->acc_plot = acc;
	p->lo->gap_plot = gap;
	/* the label box, from the panel's inner edge to the plot, top label to bottom one */
	float ly0 = floorf(acc.y + roundf(0.73f * lfs) - ASCENT * lfs) - 1;
	float ly1 = ceilf(acc.y + acc.h + DESCENT * lfs) + 1;
	p->lo->acc_labels = box_of(b.x + inner, ly0, acc.x - 1 - (b.x + inner), ly1 - ly0);

	struct titles t;
	chart_titles(d, &t);
	float room = b.w - 2 * inner;
	int ka = fit(p, tfs, room, 3, t.aw), kg = fit(p, tfs, room, 3, t.gw);
	double h0 = d->h0 * rg->scale;
	bool body = !(d->lacks & MG_HAS_BODY), gaps = !(d->lacks & MG_HAS_MAGNETS);
	char no_body[64], no_gap[64];
	snprintf(no_body, sizeof no_body, "no car body acceleration (%s)",
	         d->model ? d->model : "model");
	snprintf(no_gap, sizeof no_gap, "no magnet gap (%s)", d->model ? d->model : "model");
	struct chart ca = {body ? t.at[ka] : no_body,
	                   acc_lo,
	                   acc_hi,
	                   body ? d->hist_body_acc : NULL,
	                   ra->scale,
	                   -a,
	                   a,
	                   0.0,
	                   acc_col};
	struct chart cg = {gaps ? t.gt[kg] : no_gap,
	                   "0",
	                   gap_hi,
	                   gaps ? d->hist_gap_min : NULL,
	                   rg->scale,
	                   0.0,
	                   2 * h0,
	                   h0,
	                   gap_col};
	chart_draw(p, d, &ca, acc, b.x + inner, tfs, lfs);
	chart_draw(p, d, &cg, gap, b.x + inner, tfs, lfs);
	return b;
}

/* A length of 1, 2 or 5 times a power of ten, at most max_m. */
static double nice_floor(double max_m)
{
	double decade = pow(10.0, floor(log10(max_m)));
	return max_m >= 5 * decade ? 5 * decade : max_m >= 2 * decade ? 2 * decade : decade;
}

/* Bottom left: a bar of a round length at the scene's scale, left of the charts. */
static void scale_panel(struct pass *p, const struct mg_hud *d, float right)
{
	float fs = p->fs, pad = p->pad, lfs = roundf(fs * 0.8f);
	float avail = right - pad - 3 * pad; /* the bar's room: panel margins and a gap */
	if (!(d->px_per_m > 0) || avail < 2 * lfs)
		return;
	double m = nice_floor(fmin(0.2 * p->W, avail) / d->px_per_m);
	float len = roundf((float)(m * d->px_per_m));
	char lab[2][128];
	snprintf(lab[0], 128, "%g m%s%s", m, d->scale_at ? " " : "",
	         d->scale_at ? d->scale_at : "");
	snprintf(lab[1], 128, "%g m", m);
	int k = fit(p, lfs, avail, 2, lab);
	float tw = text_w(p, lfs, lab[k]);
	if (len < 4 || fmaxf(tw, len) > avail)
		return;
	float bh = fmaxf(2.0f, roundf(fs * 0.2f)), tick = roundf(fs * 0.5f);
	struct mg_hud_box b;
	b.w = roundf(fmaxf(tw, len) + 2 * pad);
	b.h = roundf(pad + (ASCENT + DESCENT) * lfs + 0.3f * pad + tick + pad);
	b.x = pad;
	b.y = p->H - pad - b.h;
	panel(p, MG_HUD_SCALE, b, panel_bg);
	float base = b.y + pad + ASCENT * lfs;
	text(p, MG_HUD_SCALE, b.x + pad, base, lfs, MG_ALIGN_LEFT, ink, lab[k]);
	float x0 = b.x + pad, y1 = roundf(b.y + b.h - pad); /* the bar's bottom edge */
	float tw_px = fmaxf(1.0f, roundf(bh * 0.6f));
	mg_ui_rect(p->g, x0, y1 - bh, len, bh, ink);
	mg_ui_rect(p->g, x0, y1 - tick, tw_px, tick, ink);
	mg_ui_rect(p->g, x0 + len - tw_px, y1 - tick, tw_px, tick, ink);
	p->lo->bar = box_of(x0, y1 - tick, len, tick);
	p->lo->bar_m = m;
}

/* Bottom left, over the scale bar: what the supports' collars mean, for the kinds the route
 * has (a pinned support is a plain pad, named by none). */
static void bearings_panel(struct pass *p, const struct mg_hud *d, float bottom, float right)
{
	if (!(d->bearings & (MG_HUD_RESTRAINED | MG_HUD_CLAMPED)))
		return;
	float fs = p->fs, pad = p->pad, lfs = roundf(fs * 0.8f), sw = roundf(lfs * 0.9f);
	const char *names[2][2] = {{"clamped support", "clamped"},
	                           {"rotationally restrained support", "restrained"}};
	const unsigned bit[2] = {MG_HUD_CLAMPED, MG_HUD_RESTRAINED};
	float avail = right - 4 * pad - sw - 0.4f * lfs, w = 0;
	int form = 0, lines = 0;
	for (int k = 0; k < 2; k++)
		if ((d->bearings & bit[k]) && text_w(p, lfs, names[k][0]) > avail)
			form = 1;
	for (int k = 0; k < 2; k++)
		if (d->bearings & bit[k]) {
			w = fmaxf(w, text_w(p, lfs, names[k][form]));
			lines++;
		}
	float line = roundf(lfs * 1.3f);
	struct mg_hud_box b =
	    box_of(pad, 0, roundf(sw + 0.4f * lfs + w + 2 * pad),
	           roundf(2 * pad + (lines - 1) * line + (ASCENT + DESCENT) * lfs));
	b.y = bottom - b.h;
	if (b.y < p->H * 0.5f || b.x + b.w > right - pad)
		return; /* no room beside the charts: the frame is too small */
	panel(p, MG_HUD_BEARINGS, b, panel_bg);
	float base = b.y + pad + ASCENT * lfs;
	for (int k = 0; k < 2; k++) {
		if (!(d->bearings & bit[k]))
			continue;
		mg_ui_rect(p->g, b.x + pad, base - ASCENT * lfs + 0.5f * (ASCENT * lfs - sw) + 1,
		           sw, sw, mg_collar_color(bit[k] == MG_HUD_CLAMPED));
		text(p, MG_HUD_BEARINGS, b.x + pad + sw + 0.4f * lfs, base, lfs, MG_ALIGN_LEFT, ink,
		     names[k][form]);
		base += line;
	}
}

/* Under the top panels: how the run ended, in red, in the longest form that fits. */
static void status_panel(struct pass *p, const struct mg_hud *d, float y)
{
	if (!d->status)
		return;
	float sfs = roundf(p->fs * 1.05f), pad = p->pad, max_w = p->W - 4 * pad;
	char v[2][128];
	snprintf(v[0], 128, "%s", d->status);
	snprintf(v[1], 128, "%s", d->status_short ? d->status_short : d->status);
	int k = fit(p, sfs, max_w, 2, v);
	float w = text_w(p, sfs, v[k]);
	struct mg_hud_box b =
	    box_of(pad, y, roundf(w + 2 * pad), roundf((ASCENT + DESCENT) * sfs + pad));
	panel(p, MG_HUD_STATUS, b, panel_bg);
	text(p, MG_HUD_STATUS, b.x + pad, b.y + roundf(0.5f * pad) + ASCENT * sfs, sfs,
	     MG_ALIGN_LEFT, alarm, v[k]);
}

void mg_hud_draw(struct mg_gfx *g, const struct mg_hud *d, struct mg_hud_layout *layout)
{
	struct mg_hud_layout scratch;
	struct mg_hud_layout *lo = layout ? layout : &scratch;
	memset(lo, 0, sizeof *lo);
	struct pass p = {g, lo, (float)mg_gfx_width(g), (float)mg_gfx_height(g), 0, 0};
	p.fs = mg_hud_text_size(mg_gfx_width(g), mg_gfx_height(g));
	p.pad = roundf(p.fs * 0.6f);
	lo->fs = p.fs;
	struct mg_hud_box gb = gap_bar_panel(&p, d);
	struct mg_hud_box ib = info_panel(&p, d, gb.x - 2 * p.pad);
	status_panel(&p, d, fmaxf(ib.y + ib.h, gb.y + gb.h) + p.pad);
	struct mg_hud_box cb = charts_panel(&p, d);
	scale_panel(&p, d, cb.x);
	struct mg_hud_box sb = lo->panel[MG_HUD_SCALE];
	bearings_panel(&p, d, (sb.w > 0 ? sb.y : p.H) - p.pad, cb.x);
}
