/*
 * maglev study yau2009: MG-1 against MG-2 both ways (docs/model.md M-5.3, sec. 9.2c).
 *
 * With the flux-gap law's auto gains the controller is retuned for each vehicle's gap:
 * a_p, a_d follow from f_h and zeta, not h0, so MG-1 (h0 = 15 mm) and MG-2 (30 mm) move
 * alike and only the share of the gap they use differs.  Held, MG-1's auto gains are
 * resolved once (mg_hold_gains, what `maglev sweep --hold-gains` does) and MG-1's scene is
 * run with MG-2's gap: the same controller on the larger gap.  Each with and without the
 * settlement, at every speed of the study, beside the study's own auto runs.
 */
#include "study.h"

#include "params.h"
#include "results.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The three columns compared: MG-1 (its auto gains, which held are the same), MG-2 with
 * its own auto gains, MG-2 with MG-1's held. */
enum { C_MG1, C_MG2_AUTO, C_MG2_HELD, N_CASES };
static const char *const case_tag[N_CASES] = {"MG-1", "MG-2_auto", "MG-2_held"};
static const char *const set_tag[N_SET] = {"flat", "settled"};

/* MG-1's scene with the flux-gap law and its auto gains resolved once (M-5.3). */
static struct mg_scene held_base(const struct study *st)
{
	struct mg_scene s = st->veh[MG1];
	mg_y09_law(&s, MG_Y09_GAP);
	mg_hold_gains(&s);
	return s;
}

bool mg_study_gains_run(struct study *st, int jobs)
{
	st->held = calloc(N_SET * N_SPEEDS, sizeof *st->held);
	if (!st->held) {
		fprintf(stderr, "maglev study: out of memory\n");
		return false;
	}
	struct mg_scene base = held_base(st);
	for (int s = 0; s < N_SET; s++)
		for (int i = 0; i < N_SPEEDS; i++) {
			struct mg_scene *sc = &st->held[s * N_SPEEDS + i].scene;
			*sc = base;
			sc->vehicle.gap =
			    st->veh[MG2].vehicle.gap; /* the swept key, as a sweep sets it */
			mg_y09_case(sc, (enum mg_y09_set)s, i);
		}
	mg_pool_run(st->held, NULL, N_SET * N_SPEEDS, jobs, &mg_interrupted, NULL, NULL);
	return !mg_interrupted;
}

/* The run of case c at set s, speed i: the study's flux-gap runs, or the held ones. */
static const struct mg_job *case_job(struct study *st, int c, int s, int i)
{
	if (c == C_MG2_HELD)
		return &st->held[s * N_SPEEDS + i];
	return job(st, c == C_MG1 ? MG1 : MG2, GAP, s, i);
}

/* Result id of the train (results.def), SI; the accelerations by magnitude. */
static double value(const struct mg_job *j, enum mg_result_id id)
{
	double v = mg_result_value(id, &j->scene, &j->sum, -1, NULL);
	return id == MG_RES_GAP_MIN ? v : fabs(v);
}

/* h_min / h0: the smallest gap as a share of the nominal one. */
static double gap_share(const struct mg_job *j)
{
	return value(j, MG_RES_GAP_MIN) / j->scene.vehicle.gap;
}

/* The CSV's columns of each case: |a_v|, |a_b| (as the study's av_max), h_min. */
static const enum mg_result_id shown[] = {MG_RES_BODY_ACC, MG_RES_FRAME_ACC, MG_RES_GAP_MIN};
static const char *const shown_name[] = {"av_max", "ab_max", "gap_min"};

bool mg_study_gains_csv(struct study *st, const char *name)
{
	FILE *f = mg_study_open_csv(st, name);
	if (!f)
		return false;
	const struct mg_param *k = mg_param_sweep_key();
	fprintf(f, "%s [%s]", k->name, k->si_unit);
	for (int s = 0; s < N_SET; s++)
		for (int c = 0; c < N_CASES; c++) {
			for (size_t r = 0; r < sizeof shown / sizeof shown[0]; r++)
				fprintf(f, ",%s_%s_%s [%s]", case_tag[c], set_tag[s], shown_name[r],
				        mg_results[shown[r]].si_unit);
			fprintf(f, ",%s_%s_gap_share [1]", case_tag[c], set_tag[s]);
		}
	fputc('\n', f);
	for (int i = 0; i < N_SPEEDS; i++) {
		fprintf(f, "%.15g", case_job(st, C_MG1, FLAT, i)->scene.run.speed);
		for (int s = 0; s < N_SET; s++)
			for (int c = 0; c < N_CASES; c++) {
				const struct mg_job *j = case_job(st, c, s, i);
				for (size_t r = 0; r < sizeof shown / sizeof shown[0]; r++)
					fprintf(f, ",%.9g", value(j, shown[r]));
				fprintf(f, ",%.9g", gap_share(j));
			}
		fputc('\n', f);
	}
	const struct mg_controller *g = &st->held[0].scene.controller;
	fprintf(f,
	        "# held: MG-1's auto gains (M-5.3) controller.kp=%.17g controller.ki=%.17g "
	        "controller.gap_gain=%.17g controller.rate_gain=%.17g (SI), run with vehicle.gap = "
	        "%.17g m\n",
	        g->kp, g->ki, g->gap_gain, g->rate_gain, st->held[0].scene.vehicle.gap);
	return mg_study_written(st, f);
}

/* Mean over the study's speeds of result id's |value| of case c over case C_MG1's. */
static double mean_ratio(struct study *st, int c, int s, enum mg_result_id id)
{
	double sum = 0.0;
	for (int i = 0; i < N_SPEEDS; i++)
		sum += value(case_job(st, c, s, i), id) / value(case_job(st, C_MG1, s, i), id);
	return sum / N_SPEEDS;
}

/* The smallest h_min / h0 of case c over every speed. */
static double least_share(struct study *st, int c, int s)
{
	double m = INFINITY;
	for (int i = 0; i < N_SPEEDS; i++)
		m = fmin(m, gap_share(case_job(st, c, s, i)));
	return m;
}

static void table_row(struct study *st, FILE *rep, int s, int i)
{
	fprintf(rep, "| %s | %.0f |", set_tag[s], case_job(st, C_MG1, s, i)->scene.run.speed * 3.6);
	for (size_t r = 0; r < 2; r++) /* the accelerations */
		for (int c = 0; c < N_CASES; c++)
			fprintf(rep, " %.4f |", value(case_job(st, c, s, i), shown[r]));
	for (int c = 0; c < N_CASES; c++)
		fprintf(rep, " %.1f |", 100.0 * gap_share(case_job(st, c, s, i)));
	fputc('\n', rep);
}

void mg_study_gains_section(struct study *st, FILE *rep, const char *csv)
{
	const struct mg_controller *g = &st->held[0].scene.controller;
	double h1 = st->veh[MG1].vehicle.gap * 1e3, h2 = st->veh[MG2].vehicle.gap * 1e3; /* mm */
	fprintf(rep, "## MG-1 against MG-2, auto gains and held gains\n\n");
	fprintf(
	    rep,
	    "With flux-gap's auto gains (docs/model.md M-5.3) each vehicle's controller is "
	    "tuned for its own gap, so MG-1 (h0 = %.0f mm) and MG-2 (h0 = %.0f mm) move "
	    "alike and differ only in the share of the gap they use. *Held*: MG-1's auto "
	    "gains resolved once (kp = %.6g V*m/A, ki = %.6g V*m/(A*s), gap_gain = %.6g 1/m, "
	    "rate_gain = %.6g s/m) and MG-1's scene run with MG-2's gap, as `maglev sweep "
	    "scenes/yau2009-mg1.scene --set controller.law=flux-gap --set controller.kp=auto "
	    "--set controller.ki=auto --over vehicle.gap=%.0f:%.0f:%.0fmm --hold-gains` does: the "
	    "same controller on the larger gap. MG-1 held is MG-1 auto (the same gains). "
	    "|a_v|, |a_b|: the car body's and the levitation frame's peak accelerations "
	    "(m/s^2); h_min / h0: the smallest gap as a share of the vehicle's own "
	    "(%%); every speed in [%s](%s) (%d runs beside the study's).\n\n",
	    h1, h2, g->kp, g->ki, g->gap_gain, g->rate_gain, h1, h2, h2 - h1, csv, csv,
	    N_SET * N_SPEEDS);
	fprintf(rep, "| set | v [km/h] | a_v MG-1 | a_v MG-2 auto | a_v MG-2 held | a_b MG-1 | "
	             "a_b MG-2 auto | a_b MG-2 held | h_min/h0 MG-1 | MG-2 auto | MG-2 held |\n");
	fprintf(rep, "|---|---|---|---|---|---|---|---|---|---|---|\n");
	for (int s = 0; s < N_SET; s++)
		for (int i = 0; i < N_SPEEDS; i += 10) /* 100, 200, ... 700 km/h */
			table_row(st, rep, s, i);
	fputc('\n', rep);
	for (int s = 0; s < N_SET; s++)
		fprintf(rep,
		        "- %s: mean a_v MG-2 / MG-1 over the %d speeds %.4f with auto gains, %.4f "
		        "held (a_b: %.4f, %.4f); the smallest h_min / h0 %.1f %% (MG-1), %.1f %% "
		        "(MG-2 auto), %.1f %% (MG-2 held)\n",
		        s == FLAT ? "no settlement" : "the 0.1 m settlement bowl", N_SPEEDS,
		        mean_ratio(st, C_MG2_AUTO, s, MG_RES_BODY_ACC),
		        mean_ratio(st, C_MG2_HELD, s, MG_RES_BODY_ACC),
		        mean_ratio(st, C_MG2_AUTO, s, MG_RES_FRAME_ACC),
		        mean_ratio(st, C_MG2_HELD, s, MG_RES_FRAME_ACC),
		        100.0 * least_share(st, C_MG1, s), 100.0 * least_share(st, C_MG2_AUTO, s),
		        100.0 * least_share(st, C_MG2_HELD, s));
	fputc('\n', rep);
}
