/* maglev study yau2009, sec. 6.3 and 6.4 (peaks against speed, with and without
 * settlement) and the paper's conclusions (1)-(5) beside what the runs give. */
#include "study.h"

#include "params.h"
#include "results.h"
#include "sweep.h"

#include <math.h>
#include <string.h>

/* The first column of a speed table: the default sweep key (params.def, MG_P_SWEEP), SI. */
static void key_column(FILE *f)
{
	const struct mg_param *k = mg_param_sweep_key();
	fprintf(f, "%s [%s]", k->name, k->si_unit);
}

/* ---- 6.3 and 6.4: peaks against speed ---- */

/* Result id of a run (results.def), car or span i (-1: the train's). */
static double result_of(const struct mg_job *j, enum mg_result_id id, int i)
{
	return mg_result_value(id, &j->scene, &j->sum, i, NULL);
}

/* a_max: the departure span's (the last) peak deck acceleration, |.| */
static double departure(const struct mg_job *j)
{
	return fabs(result_of(j, MG_RES_DECK_ACC, j->sum.peaks.n_spans - 1));
}

/* a_v,max: the car body's peak acceleration, |.| */
static double body(const struct mg_job *j)
{
	return fabs(result_of(j, MG_RES_BODY_ACC, -1));
}

/* A column of the speed tables: a result's name and SI unit (results.def). */
static void result_column(FILE *f, const char *veh, const char *law, enum mg_result_id id)
{
	fprintf(f, ",%s_%s_%s [%s]", veh, law, mg_results[id].name, mg_results[id].si_unit);
}

bool mg_study_speed_csv(struct study *st, int set, const char *name)
{
	FILE *f = mg_study_open_csv(st, name);
	if (!f)
		return false;
	key_column(f); /* SI, as every column of every CSV */
	for (int v = 0; v < N_VEH; v++)
		for (int l = 0; l < N_LAW; l++) {
			const char *ln = mg_study_laws[l].tag;
			fprintf(f, ",%s_%s_outcome,%s_%s_contact_t [s],%s_%s_av_max [%s]",
			        mg_study_veh_name[v], ln, mg_study_veh_name[v], ln,
			        mg_study_veh_name[v], ln, mg_results[MG_RES_BODY_ACC].si_unit);
			fprintf(f, ",%s_%s_amax_departure [%s]", mg_study_veh_name[v], ln,
			        mg_results[MG_RES_DECK_ACC].si_unit);
			result_column(f, mg_study_veh_name[v], ln, MG_RES_GAP_MIN);
			result_column(f, mg_study_veh_name[v], ln, MG_RES_WK_MID);
		}
	fputc('\n', f);
	for (int i = 0; i < N_SPEEDS; i++) {
		fprintf(f, "%.15g", job(st, 0, 0, set, i)->scene.run.speed);
		for (int v = 0; v < N_VEH; v++)
			for (int l = 0; l < N_LAW; l++) {
				const struct mg_job *j = job(st, v, l, set, i);
				const struct mg_summary *s = &j->sum;
				bool c = s->event.status == MG_ERR_CONTACT;
				fprintf(f, ",%s,%.4f,%.6g,%.6g,%.6g,%.6g",
				        c                          ? "contact"
				        : s->event.status == MG_OK ? "completed"
				                                   : "diverged",
				        c ? s->event.t : 0.0, body(j), departure(j),
				        result_of(j, MG_RES_GAP_MIN, -1),
				        result_of(j, MG_RES_WK_MID, 0));
			}
		fputc('\n', f);
	}
	return mg_study_written(st, f);
}

/*
 * The paper's comparisons with and without settlement (Figs. 12 and 16, 13
 * and 15) as one table each: flux-gap, both vehicles, both sets, the
 * measure of the completed runs (empty where a run did not complete).
 */
static bool compare(struct study *st, const char *name, const char *what,
                    double (*measure)(const struct mg_job *))
{
	FILE *f = mg_study_open_csv(st, name);
	if (!f)
		return false;
	key_column(f);
	for (int set = 0; set < N_SET; set++)
		for (int v = 0; v < N_VEH; v++)
			fprintf(f, ",%s_%s_%s [m/s^2]", mg_study_veh_name[v],
			        set == FLAT ? "flat" : "settled", what);
	fputc('\n', f);
	for (int i = 0; i < N_SPEEDS; i++) {
		fprintf(f, "%.15g", job(st, 0, GAP, FLAT, i)->scene.run.speed);
		for (int set = 0; set < N_SET; set++)
			for (int v = 0; v < N_VEH; v++) {
				const struct mg_job *j = job(st, v, GAP, set, i);
				if (j->sum.event.status == MG_OK)
					fprintf(f, ",%.6g", measure(j));
				else
					fputc(',', f);
			}
		fputc('\n', f);
	}
	/* the reference speeds of MG-1's scene, which plot draws as in a sweep's figure */
	mg_sweep_reference_lines(f, &job(st, 0, GAP, FLAT, 0)->scene,
	                         job(st, 0, GAP, FLAT, 0)->scene.run.speed,
	                         job(st, 0, GAP, FLAT, N_SPEEDS - 1)->scene.run.speed);
	return mg_study_written(st, f);
}

/* Mean over speeds of a measure, for one configuration; NAN if any run did not complete. */
static double mean_of(struct study *st, int v, int l, int set,
                      double (*measure)(const struct mg_job *), int from, int to)
{
	double sum = 0.0;
	int n = 0;
	for (int i = 0; i < N_SPEEDS; i++) {
		int kmh = mg_y09_kmh(i);
		if (kmh < from || kmh > to)
			continue;
		const struct mg_job *j = job(st, v, l, set, i);
		if (j->sum.event.status != MG_OK)
			return NAN;
		sum += measure(j);
		n++;
	}
	return n ? sum / n : NAN;
}

/* Smallest gap over every speed of a flux-gap configuration, m. */
static double min_gap(struct study *st, int v, int set)
{
	double h = INFINITY;
	for (int i = 0; i < N_SPEEDS; i++)
		h = fmin(h, result_of(job(st, v, GAP, set, i), MG_RES_GAP_MIN, -1));
	return h;
}

static int contacts(struct study *st, int v, int l, int set, double *t_min, double *t_max)
{
	int n = 0;
	*t_min = INFINITY;
	*t_max = 0.0;
	for (int i = 0; i < N_SPEEDS; i++) {
		const struct mg_summary *s = &job(st, v, l, set, i)->sum;
		if (s->event.status == MG_ERR_CONTACT) {
			n++;
			*t_min = fmin(*t_min, s->event.t);
			*t_max = fmax(*t_max, s->event.t);
		}
	}
	return n;
}

/* How the runs of one configuration ended: "all 61 complete", "contact in 50 of 61 runs, t =
 * 0.21..0.98 s, diverged in 11". */
static void outcomes(struct study *st, int v, int l, int set, char *buf, size_t len)
{
	double t0, t1;
	int c = contacts(st, v, l, set, &t0, &t1), done = 0, other = 0;
	for (int i = 0; i < N_SPEEDS; i++) {
		enum mg_status e = job(st, v, l, set, i)->sum.event.status;
		done += e == MG_OK;
		other += e != MG_OK && e != MG_ERR_CONTACT;
	}
	int n = 0;
	if (done == N_SPEEDS)
		n = snprintf(buf, len, "all %d complete", N_SPEEDS);
	else if (c)
		n = snprintf(buf, len, "contact in %d of %d runs, t = %.2f..%.2f s", c, N_SPEEDS,
		             t0, t1);
	if (other && n >= 0 && (size_t)n < len)
		snprintf(buf + n, len - (size_t)n, "%sdiverged or lost levitation in %d",
		         n ? ", " : "", other);
	if (done && done < N_SPEEDS && n >= 0 && (size_t)n < len)
		snprintf(buf + strlen(buf), len - strlen(buf), ", %d complete", done);
}

void mg_study_speed_section(struct study *st, FILE *rep, int set)
{
	fprintf(rep, "## 6.%d %s, 12 spans, %d to %d km/h\n\n", set == FLAT ? 3 : 4,
	        set == FLAT ? "Peak responses against speed"
	                    : "Effect of ground settlement (bowl, 0.1 m)",
	        V_MIN, V_MAX);
	fprintf(rep,
	        "| vehicle | law | outcome | a_v,max mean [m/s^2] | a_v,max at 700 km/h | a_max "
	        "departure span mean [m/s^2] |\n|---|---|---|---|---|---|\n");
	for (int v = 0; v < N_VEH; v++)
		for (int l = 0; l < N_LAW; l++) {
			char outcome[160];
			outcomes(st, v, l, set, outcome, sizeof outcome);
			double av = mean_of(st, v, l, set, body, V_MIN, V_MAX);
			double am = mean_of(st, v, l, set, departure, V_MIN, V_MAX);
			const struct mg_job *s700 = job(st, v, l, set, N_SPEEDS - 1);
			if (isnan(av))
				fprintf(rep, "| %s | %s | %s | - | - | - |\n", mg_study_veh_name[v],
				        mg_study_laws[l].name, outcome);
			else
				fprintf(rep, "| %s | %s | %s | %.4f | %.4f | %.4f |\n",
				        mg_study_veh_name[v], mg_study_laws[l].name, outcome, av,
				        body(s700), am);
		}
	fprintf(rep, "\nCSV: `%s` (one row per speed).\n\n",
	        set == FLAT ? "sec63_speed.csv" : "sec64_settlement.csv");
	mg_study_allowed(st, rep, set);
}

/* Spearman-free trend: the share of speed steps over which a_v,max rises. */
static double rising_share(struct study *st, int v, int set)
{
	int up = 0, n = 0;
	for (int i = 1; i < N_SPEEDS; i++) {
		const struct mg_job *a = job(st, v, GAP, set, i - 1), *b = job(st, v, GAP, set, i);
		if (a->sum.event.status != MG_OK || b->sum.event.status != MG_OK)
			continue;
		up += body(b) > body(a);
		n++;
	}
	return n ? (double)up / n : NAN;
}

/* What the published controller's runs allow: why its column cannot test a conclusion. */
static void paper_verdict(struct study *st, char *paper_line, size_t len)
{
	double t0, t1;
	int c[N_LAW] = {0}, done[N_LAW] = {0};
	for (int l = PAPER; l <= PRINTED; l++)
		for (int v = 0; v < N_VEH; v++)
			for (int s = 0; s < N_SET; s++) {
				c[l] += contacts(st, v, l, s, &t0, &t1);
				for (int i = 0; i < N_SPEEDS; i++)
					done[l] += job(st, v, l, s, i)->sum.event.status == MG_OK;
			}
	const int all = N_VEH * N_SET * N_SPEEDS;
	snprintf(
	    paper_line, len,
	    "cannot be tested: of its %d runs, %d complete with the physical gap sign (%d end in "
	    "contact) and %d with the sign as printed (%d contact, %d diverged or lost "
	    "levitation; sec. 5.2)",
	    all, done[PAPER], c[PAPER], done[PRINTED], c[PRINTED],
	    all - done[PRINTED] - c[PRINTED]);
}

/* Conclusions (1) and (2): a_v,max against speed, and against the gap. */
static void conclusions_speed(struct study *st, FILE *rep, const char *paper_line)
{
	double lo1 = mean_of(st, MG1, GAP, FLAT, body, 100, 300),
	       hi1 = mean_of(st, MG1, GAP, FLAT, body, 500, 700);
	double lo2 = mean_of(st, MG2, GAP, FLAT, body, 100, 300),
	       hi2 = mean_of(st, MG2, GAP, FLAT, body, 500, 700);
	fprintf(
	    rep,
	    "| (1) | a_v,max grows with speed | %s | MG-1: mean %.3f m/s^2 at 100-300 km/h, %.3f "
	    "at 500-700 (rises over %.0f %% of the 10 km/h steps); MG-2: %.3f, %.3f (%.0f %%) |\n",
	    paper_line, lo1, hi1, 100 * rising_share(st, MG1, FLAT), lo2, hi2,
	    100 * rising_share(st, MG2, FLAT));

	double m1 = mean_of(st, MG1, GAP, FLAT, body, V_MIN, V_MAX),
	       m2 = mean_of(st, MG2, GAP, FLAT, body, V_MIN, V_MAX);
	fprintf(rep,
	        "| (2) | the larger gap (MG-2) responds more | %s | mean a_v,max MG-2 / MG-1 = "
	        "%.3f: %s |\n",
	        paper_line, m2 / m1,
	        fabs(m2 / m1 - 1.0) < 0.05
	            ? "no difference; the gap loop gives both gaps the same "
	              "frame dynamics (a_p, a_d follow from f_h and zeta, not "
	              "h0: docs/model.md sec. 5.3), so the response does not "
	              "depend on the gap while it stays open"
	        : m2 > m1 ? "MG-2 larger, as the paper says"
	                  : "MG-1 larger, the opposite");
}

/* Conclusion (3): the guideway against vehicle inertia and settlement. */
static void conclusions_guideway(struct study *st, FILE *rep, const char *paper_line)
{
	double g1f = mean_of(st, MG1, GAP, FLAT, departure, V_MIN, V_MAX),
	       g1s = mean_of(st, MG1, GAP, SETTLED, departure, V_MIN, V_MAX);
	double d_low = mean_of(st, MG2, GAP, FLAT, departure, V_MIN, 590) /
	               mean_of(st, MG1, GAP, FLAT, departure, V_MIN, 590);
	double d_high = mean_of(st, MG2, GAP, FLAT, departure, 600, V_MAX) /
	                mean_of(st, MG1, GAP, FLAT, departure, 600, V_MAX);
	char ratio[200];
	if (fabs(d_low - 1.0) < 5e-4 && fabs(d_high - 1.0) < 5e-4)
		snprintf(
		    ratio, sizeof ratio,
		    "MG-2 / MG-1 = %.3f at every speed, below 600 km/h and from it (the gap loop "
		    "gives both vehicles the same dynamics, sec. 5.3)",
		    0.5 * (d_low + d_high));
	else
		snprintf(ratio, sizeof ratio,
		         "MG-2 / MG-1: %.3f at 100-590 km/h, %.3f at 600-700 km/h", d_low, d_high);
	fprintf(
	    rep,
	    "| (3) | vehicle inertia and settlement matter little to the guideway, except at very "
	    "high speed | %s | departure-span a_max with / without settlement (MG-1): %.3f; %s |\n",
	    paper_line, g1s / g1f, ratio);
}

/* Conclusions (4) and (5): settlement against the two gaps. */
static void conclusions_settlement(struct study *st, FILE *rep, const char *paper_line)
{
	double a2 = mean_of(st, MG2, GAP, SETTLED, body, 450, V_MAX) /
	            mean_of(st, MG2, GAP, FLAT, body, 450, V_MAX);
	double a1 = mean_of(st, MG1, GAP, SETTLED, body, 450, V_MAX) /
	            mean_of(st, MG1, GAP, FLAT, body, 450, V_MAX);
	double h1 = min_gap(st, MG1, SETTLED), h2 = min_gap(st, MG2, SETTLED);
	fprintf(
	    rep,
	    "| (4) | settlement hardly amplifies MG-2 (30 mm gap) | %s | a_v,max with / without "
	    "settlement at 450-700 km/h, MG-2: %.3f; the gap it leaves: at least %.1f mm of 30 |\n",
	    paper_line, a2, h2 * mg_results[MG_RES_GAP_MIN].scale);
	fprintf(rep,
	        "| (5) | settlement amplifies MG-1 (15 mm gap) markedly | %s | the same ratio for "
	        "MG-1: %.3f (%s MG-2's); but its smallest gap is %.1f mm of 15: the same motion "
	        "uses %.0f %% of MG-1's gap and %.0f %% of MG-2's |\n\n",
	        paper_line, a1,
	        fabs(a1 / a2 - 1.0) < 0.05 ? "the same as"
	        : a1 > a2                  ? "above"
	                                   : "below",
	        h1 * mg_results[MG_RES_GAP_MIN].scale, 100 * (1 - h1 / 0.015),
	        100 * (1 - h2 / 0.030));
}

/* What the means and a_max are: the departure span's band, as maglev run gives it. */
static void conclusions_note(struct study *st, FILE *rep)
{
	struct mg_girder_band b; /* the departure span's, as maglev run reports it (M-9.4) */
	const struct mg_scene *v1 = &st->veh[MG1];
	char band[160] = "";
	if (mg_girder_band(v1, mg_girder_of_span(v1, v1->guideway.n_spans), NULL, &b) == MG_OK)
		snprintf(band, sizeof band,
		         " = %.4g Hz, modes 1-%d of %d (f1 = %.4g Hz, f3 = %.4g Hz)", b.deck_freq,
		         b.deck_modes, b.modes, b.f1, b.f3);
	fprintf(rep,
	        "Means are over the 10 km/h speed steps of each range; a_v,max is the car body's "
	        "peak vertical acceleration at its midpoint, a_max the departure span's (span 12) "
	        "peak mid-span deck acceleration, the modes up to max(30 Hz, 1.5 f1, f3)%s of EN "
	        "1990 A2.4.4.2.1 (docs/model.md sec. 9.4: every mode's value does not converge "
	        "under point loads).\n\n",
	        band);
}

/* The paper's conclusions (1)-(5), each beside what the two controllers' runs give. */
void mg_study_conclusions(struct study *st, FILE *rep)
{
	char paper_line[240];
	paper_verdict(st, paper_line, sizeof paper_line);
	fprintf(rep, "## The paper's conclusions\n\n");
	fprintf(rep, "| | the paper says | published controller | flux-gap |\n|---|---|---|---|\n");
	conclusions_speed(st, rep, paper_line);
	conclusions_guideway(st, rep, paper_line);
	conclusions_settlement(st, rep, paper_line);
	conclusions_note(st, rep);
}

bool mg_study_compare_csv(struct study *st, const char *name, bool by_departure)
{
	return by_departure ? compare(st, name, "amax_departure", departure)
	                    : compare(st, name, "av_max", body);
}
