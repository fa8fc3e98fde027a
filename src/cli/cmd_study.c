/*
 * maglev study yau2009 --out DIR: the paper's numerical section, rerun.
 * Sec. 6.1 (TR06 check), 6.2 (Z-N tuning), 6.3 (peaks against speed), 6.4
 * (the same with settlement), each as CSV, and report.md that sets each of
 * the paper's conclusions (1)-(5) beside what this program finds with the
 * published controller and with flux-gap.
 */
#include "cli.h"
#include "control.h"
#include "output.h"
#include "params.h"
#include "pool.h"
#include "results.h"
#include "scene_io.h"
#include "study.h"
#include "yau2009.h"
#if MG_HAVE_FIGURES
#include "figure_module.h"
#endif

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *const veh_scene[N_VEH] = {"scenes/yau2009-mg1.scene",
                                             "scenes/yau2009-mg2.scene"};
/* Scene s with controller l of mg_study_laws[] in place of the scene's own (the paper's). */
static void apply_law(struct mg_scene *s, int l)
{
	mg_y09_law(s, (enum mg_y09_law)l);
}

/* Result id's scale to what the report shows (results.def: m to mm for a deflection). */
static double mm_of(enum mg_result_id id)
{
	return mg_results[id].scale;
}

/* Result id of a run of sc, instance i, in the unit people are shown (results.def). */
static double shown(const struct mg_scene *sc, const struct mg_summary *sum, enum mg_result_id id,
                    int i)
{
	return mg_result_value(id, sc, sum, i, NULL) * mg_results[id].scale;
}

static const char *unit_of(enum mg_result_id id)
{
	return mg_results[id].show_unit;
}

/* A shipped scene, or false with its errors printed; the file read goes to used (if not NULL). */
static bool load(const char *path, struct mg_scene *s, char *used, size_t n)
{
	/* outside the source tree, its bare name: mg_load_scene finds the installed one */
	const char *base = strrchr(path, '/');
	struct mg_scene_args args = {.path = base && access(path, F_OK) != 0 ? base + 1 : path};
	bool ok = mg_load_scene(&args, s) == MG_EXIT_OK;
	if (used)
		snprintf(used, n, "%s", args.path);
	/* the paper's study is of the levitated car: its gaps, currents and controller */
	if (ok && !(mg_model_has(s) & MG_HAS_MAGNETS)) {
		char model[32];
		mg_param_get_text(s, mg_param_find("vehicle.model"), model, sizeof model);
		fprintf(stderr,
		        "%s: vehicle.model: the study yau2009 is of the EMS car (ems), not %s "
		        "(docs/model.md sec. 3.6)\n",
		        args.path, model);
		return false;
	}
	return ok;
}

/* Before any run: whether a file the study writes in DIR is one of its scenes (said, true). */
static bool outputs_refused(const struct study *st)
{
	static const char *const fixed[] = {"report.md",
	                                    "sec62_tuning.csv",
	                                    "sec63_speed.csv",
	                                    "sec64_settlement.csv",
	                                    "fig12_16_av_max.csv",
	                                    "fig13_15_a_max.csv",
	                                    "fig12_16_av_max.png",
	                                    "fig13_15_a_max.png",
	                                    "fig06_tr06_deflection.png",
	                                    "fig07_tr06_body_acc.png",
	                                    "mg1_mg2_gains.csv",
	                                    "mg1_mg2_gains.png"};
	char path[4096];
	for (size_t k = 0; k < sizeof fixed / sizeof fixed[0] + N_LAW; k++) {
		if (k < sizeof fixed / sizeof fixed[0])
			snprintf(path, sizeof path, "%s/%s", st->dir, fixed[k]);
		else
			snprintf(path, sizeof path, "%s/sec61_tr06_%s.csv", st->dir,
			         mg_study_laws[k - sizeof fixed / sizeof fixed[0]].file);
		if (mg_study_is_input(st, path))
			return true;
	}
	return false;
}

/* ---- 6.1: TR06 histories ---- */

struct history {
	FILE *f;
};

static bool interrupted(void *user, double done)
{
	(void)user;
	(void)done;
	return mg_interrupted != 0;
}

static bool history_row(const struct mg_sim *sim, void *user)
{
	struct history *h = user;
	double u, deck, point;
	mg_sim_midspan(sim, 1, &u, &deck, &point);
	const struct mg_frame *fr = mg_sim_frame(sim);
	fprintf(h->f, "%.4f,%.9g,%.9g,%.9g,%.9g\n", fr->t, u, deck, point, fr->car[0].body[2]);
	return !mg_interrupted && !ferror(h->f);
}

static bool sec61(struct study *st, FILE *rep)
{
	struct mg_scene tr06;
	if (!load("scenes/tr06.scene", &tr06, NULL, 0))
		return false;
	fprintf(rep, "## 6.1 Numerical verification: TR06 on one span at 400 km/h\n\n");
	for (int l = 0; l < N_LAW; l++) {
		struct mg_scene s = tr06;
		apply_law(&s, l);
		char name[64];
		snprintf(name, sizeof name, "sec61_tr06_%s.csv", mg_study_laws[l].file);
		FILE *f = mg_study_open_csv(st, name);
		if (!f)
			return false;
		fputs("t [s],mid_deflection [m],deck_acc [m/s^2],point_acc [m/s^2],body_acc "
		      "[m/s^2]\n",
		      f);
		struct history h = {f};
		struct mg_summary sum;
		struct mg_cancel on_interrupt = {interrupted,
		                                 NULL}; /* the set-up stops on Ctrl-C too */
		mg_run_cancellable(&s, NULL, history_row, &h, &on_interrupt, &sum);
		if (mg_interrupted || !mg_study_written(st, f))
			return false;
		if (sum.event.status == MG_ERR_CONTACT)
			fprintf(
			    rep,
			    "- %s (Kp = %.3g V*m/A, Ki = %.3g V*m/(A*s) as published): magnet %d "
			    "touches the rail at t = %.3f s, x = %.2f m. History: `%s`.\n",
			    mg_study_laws[l].name, s.controller.kp, s.controller.ki,
			    sum.event.magnet, sum.event.t, sum.event.x, name);
		else
			fprintf(rep,
			        "- %s: completes; peak mid-span deflection %.2f %s (elastic %.2f "
			        "%s), peak car-body acceleration %.3f %s. History: `%s`.\n",
			        l == GAP ? "flux-gap (auto gains)" : mg_study_laws[l].name,
			        shown(&s, &sum, MG_RES_MID_DEFLECTION, 0),
			        unit_of(MG_RES_MID_DEFLECTION),
			        shown(&s, &sum, MG_RES_MID_ELASTIC, 0), unit_of(MG_RES_MID_ELASTIC),
			        fabs(shown(&s, &sum, MG_RES_BODY_ACC, -1)),
			        unit_of(MG_RES_BODY_ACC), name);
	}
	struct mg_derived d;
	mg_derive(&tr06, &d);
	double L = tr06.guideway.span_length,
	       point = d.weight * L * L * L / (48.0 * tr06.guideway.ei);
	fprintf(rep,
	        "\nThe paper compares with Ref. [6] (Figs. 6, 7), whose curves the text does "
	        "not give. For scale: the TR06's weight W = %.1f kN at mid-span as a point load "
	        "would deflect the span by W L^3/(48 EI) = %.2f mm, spread evenly over it by 5/8 "
	        "of that, %.2f mm.\n\n",
	        d.weight / 1e3, point * mm_of(MG_RES_MID_DEFLECTION),
	        point * mm_of(MG_RES_MID_DEFLECTION) * 5.0 / 8.0);
	return true;
}

/* ---- 6.2: tuning ---- */

/*
 * docs/model.md sec. 5.2: with the gap sign as printed, the frame alone in
 * heave has M Gamma0 s^3 + M (Kp + R0 h0) s^2 + M Ki s + K Gamma0 R0 gamma0^2,
 * stable (Routh-Hurwitz) iff (Kp + R0 h0) Ki > K Gamma0^2 R0 gamma0^2 / M.
 * The report sets Table 3 beside that bound, and gives the full model's
 * leading poles with that sign.
 */
static void printed_stability(struct study *st, FILE *rep)
{
	fprintf(rep,
	        "**The paper's law with the gap sign as printed** (Eq. 6, `controller.gap_sign "
	        "= as-printed`) can be stable, unlike the physical one, but not with Table 3's "
	        "gains. For the frame alone in heave it is stable if and only if (Kp + R0 h0) "
	        "Ki > K Gamma0^2 R0 gamma0^2 / M_b (docs/model.md sec. 5.2):\n\n");
	fprintf(rep,
	        "| vehicle | (Kp + R0 h0) Ki, Table 3 [V^2 m^2/(A^2 s)] | needed: K Gamma0^2 R0 "
	        "gamma0^2 / M_b | leading poles of the full model, as printed [1/s] |\n"
	        "|---|---|---|---|\n");
	double short_by[N_VEH];
	for (int v = 0; v < N_VEH; v++) {
		struct mg_scene s = st->veh[v];
		apply_law(&s, PRINTED);
		struct mg_derived d;
		mg_derive(&s, &d);
		double have = (d.kp + s.vehicle.resistance * s.vehicle.gap) * d.ki;
		double need = s.vehicle.n_magnets * d.inductance * d.inductance *
		              s.vehicle.resistance * d.gamma0 * d.gamma0 / d.frame_mass;
		char poles[160] = "-";
		struct mg_pole p[MG_MAX_POLES];
		if (mg_poles(&s, p) == MG_OK) {
			int n = 0, len = 0;
			for (int i = 0; i < mg_linear_size(&s) && n < 2; i++)
				if (p[i].im >= 0.0) {
					len += snprintf(poles + len, sizeof poles - (size_t)len,
					                "%s%.3g%s%.3gi", n ? ", " : "", p[i].re,
					                p[i].im > 0 ? " +- " : " + ", p[i].im);
					n++;
				}
		}
		fprintf(rep, "| %s | %.3g | %.3g | %s |\n", mg_study_veh_name[v], have, need,
		        poles);
		short_by[v] = need / have;
	}
	fprintf(rep,
	        "\nTable 3's gains are short of the bound by a factor of %.0f (MG-1) and %.0f "
	        "(MG-2); the full model's leading poles are unstable oscillations. Sec. 6.3 "
	        "runs them.\n\n",
	        short_by[MG1], short_by[MG2]);
}

static bool sec62(struct study *st, FILE *rep)
{
	static const double t3[N_VEH][4] = {{0.055, 0.12, 0.025, 0.25}, {0.095, 0.15, 0.043, 0.34}};
	FILE *f = mg_study_open_csv(st, "sec62_tuning.csv");
	if (!f)
		return false;
	fputs("vehicle,law,method,found,k_cr,t_cr [s],kp [V*m/A],ki [V*m/(A*s)],gap_gain [1/m],"
	      "rate_gain [s/m],paper_k_cr,paper_t_cr [s],paper_kp,paper_ki\n",
	      f);
	fprintf(rep, "## 6.2 Ziegler-Nichols tuning (one span, 600 km/h)\n\n");
	fprintf(rep, "| vehicle | law | method | K_cr | T_cr [s] | gains | paper (Table 3) |\n");
	fprintf(rep, "|---|---|---|---|---|---|---|\n");
	for (int v = 0; v < N_VEH; v++)
		for (int l = 0; l < N_LAW; l++) {
			struct mg_scene s = st->veh[v];
			apply_law(&s, l);
			bool pi = l != GAP;
			for (int m = 0; m < 2; m++) {
				struct mg_tune t;
				(m == 0 ? mg_tune_by_poles : mg_tune_by_simulation)(&s, &t);
				/* cells that do not apply (no crossing, the other law's gains) stay
				 * empty */
				char c[6][32] = {"", "", "", "", "", ""};
				if (t.found) {
					snprintf(c[0], 32, "%.6g", t.k_cr);
					snprintf(c[1], 32, "%.6g", t.t_cr);
					snprintf(c[pi ? 2 : 4], 32, "%.6g", pi ? t.kp : t.gap_gain);
					snprintf(c[pi ? 3 : 5], 32, "%.6g",
					         pi ? t.ki : t.rate_gain);
				}
				fprintf(f, "%s,%s,%s,%d,%s,%s,%s,%s,%s,%s,%g,%g,%g,%g\n",
				        mg_study_veh_name[v], mg_study_laws[l].file,
				        m == 0 ? "poles" : "simulation", t.found, c[0], c[1], c[2],
				        c[3], c[4], c[5], t3[v][0], t3[v][1], t3[v][2], t3[v][3]);
				char gains[128] = "-";
				if (t.found && pi)
					snprintf(gains, sizeof gains,
					         "Kp %.3g V*m/A, Ki %.3g V*m/(A*s)", t.kp, t.ki);
				else if (t.found)
					snprintf(gains, sizeof gains, "a_p %.3g 1/m, a_d %.3g s/m",
					         t.gap_gain, t.rate_gain);
				char kcr[64] = "none", tcr[32] = "-";
				if (t.found) {
					snprintf(kcr, sizeof kcr, "%.4g %s", t.k_cr,
					         pi ? "V*m/A" : "1/m");
					snprintf(tcr, sizeof tcr, "%.4g", t.t_cr);
				}
				fprintf(rep, "| %s | %s | %s | %s | %s | %s | %s |\n",
				        mg_study_veh_name[v],
				        l == GAP ? "flux-gap (a_p)" : mg_study_laws[l].name,
				        m == 0 ? "poles" : "simulation", kcr, tcr, gains,
				        pi ? (v == MG1 ? "K_cr 0.055 V*m/A, T_cr 0.12 s, Kp 0.025 "
				                         "V*m/A, Ki 0.25 "
				                         "V*m/(A*s)"
				                       : "K_cr 0.095 V*m/A, T_cr 0.15 s, Kp 0.043 "
				                         "V*m/A, Ki 0.34 "
				                         "V*m/(A*s)")
				           : "-");
				if (!t.found && m == 0 && pi)
					fprintf(rep, "|  |  | why | %s |  |  |  |\n", t.why);
			}
		}
	fprintf(rep,
	        "\nWith the physical gap sign the flux-only law has no ultimate gain: it is "
	        "unstable for every Kp (a real positive pole, docs/model.md sec. 5.2), so Table "
	        "3 is shown beside, not reproduced. With the sign as printed the loop holds "
	        "from the smallest Kp given in its row and never oscillates steadily: no K_cr "
	        "either. For flux-gap the gain raised is the outer loop's a_p with "
	        "a_d = 0; the scenes keep their auto gains (sec. 5.3).\n\n");
	printed_stability(st, rep);
	return !mg_interrupted && mg_study_written(st, f);
}

/* The paper's figures as PNG (when the figures are built): false if one could not be drawn. */
static bool figures(const struct study *st, FILE *rep)
{
#if MG_HAVE_FIGURES
	static const char *const compared =
	    "MG-1, flux-gap, no settlement;MG-2, flux-gap, no settlement;"
	    "MG-1, flux-gap, 0.1 m settlement bowl;MG-2, flux-gap, 0.1 m settlement bowl";
	static const struct {
		const char *png, *csv, *x, *y, *labels, *ylabel, *title; /* x NULL: the sweep key */
	} fig[] = {
	    {"fig06_tr06_deflection.png", "sec61_tr06_flux-gap.csv", "t", "mid_deflection",
	     "mid-span deflection, down", NULL, "Fig. 6: TR06 mid-span deflection (flux-gap)"},
	    {"fig07_tr06_body_acc.png", "sec61_tr06_flux-gap.csv", "t", "body_acc",
	     "car body acceleration", NULL, "Fig. 7: TR06 car-body acceleration (flux-gap)"},
	    {"fig12_16_av_max.png", "fig12_16_av_max.csv", NULL,
	     "MG-1_flat_av_max,MG-2_flat_av_max,MG-1_settled_av_max,MG-2_settled_av_max", compared,
	     "car body peak acceleration a_v,max [m/s^2]",
	     "Figs. 12 and 16: car-body peak acceleration a_v,max, with and without settlement"},
	    {"fig13_15_a_max.png", "fig13_15_a_max.csv", NULL,
	     "MG-1_flat_amax_departure,MG-2_flat_amax_departure,MG-1_settled_amax_departure,"
	     "MG-2_settled_amax_departure",
	     compared, "departure span peak deck acceleration a_max [m/s^2]",
	     "Figs. 13 and 15: departure-span peak deck acceleration a_max (EN band), with and "
	     "without settlement"},
	    {"mg1_mg2_gains.png", "mg1_mg2_gains.csv", NULL,
	     "MG-1_flat_av_max,MG-2_auto_flat_av_max,MG-2_held_flat_av_max,MG-1_settled_av_max,"
	     "MG-2_auto_settled_av_max,MG-2_held_settled_av_max",
	     "MG-1, no settlement;MG-2 auto gains, no settlement;MG-2 MG-1's gains held, no "
	     "settlement;MG-1, 0.1 m bowl;MG-2 auto gains, 0.1 m bowl;MG-2 MG-1's gains held, "
	     "0.1 m bowl",
	     "car body peak acceleration a_v,max [m/s^2]",
	     "MG-1 against MG-2 (flux-gap): auto gains and MG-1's gains held"},
	};
	fprintf(rep, "## Figures\n\n");
	for (size_t i = 0; i < sizeof fig / sizeof fig[0] && !mg_interrupted; i++) {
		char csv[4096], png[4096];
		snprintf(csv, sizeof csv, "%s/%s", st->dir, fig[i].csv);
		snprintf(png, sizeof png, "%s/%s", st->dir, fig[i].png);
		struct mg_plot_request req = {.csv = csv,
		                              .out = png,
		                              .title = fig[i].title,
		                              .x = fig[i].x ? fig[i].x : mg_param_sweep_key()->name,
		                              .y = fig[i].y,
		                              .labels = fig[i].labels,
		                              .ylabel = fig[i].ylabel}; /* 8 x 5 in, 200 dpi */
		if (mg_study_is_input(st, png) || mg_plot_csv_lazy(&req) != 0) /* it said why */
			return false;
		fprintf(rep, "![%s](%s)\n\n*%s; its data: [%s](%s).*\n\n", fig[i].title, fig[i].png,
		        fig[i].title, fig[i].csv, fig[i].csv);
	}
	return !mg_interrupted;
#else
	(void)st;
	fprintf(rep, "(Figures: this maglev was built without the figures (cairo); plot the CSV "
	             "files.)\n\n");
	return true;
#endif
}

static void bar_tick(const struct mg_pool_progress *progress, void *user)
{
	(void)user;
	mg_progress_bar(progress);
}

static int usage(void)
{
	fprintf(stderr, "usage: maglev study yau2009|vbi --out DIR [--jobs N]\n");
	return MG_EXIT_USAGE;
}

struct study_opts {
	const char *name, *dir;
	int jobs;
};

/* Parse: the options into o; -1 to go on, else the exit status (--grid printed, a usage
 * error said). */
static int study_parse(int argc, char **argv, struct study_opts *o)
{
	const char *jobs_text = NULL;
	int n_names = 0;
	bool grid = false;
	const struct mg_opt opts[] = {{.name = "--out", .what = "a folder", .value = &o->dir},
	                              {.name = "--jobs", .what = "a number", .value = &jobs_text},
	                              {.name = "--grid", .flag = &grid},
	                              MG_OPT_END};
	if (mg_scan("study", argc, argv, NULL, opts, &o->name, 1, &n_names))
		return MG_EXIT_USAGE;
	if (grid && o->name && strcmp(o->name, "yau2009") == 0) { /* as --speed takes them */
		printf("%d:%d:%d\n", MG_Y09_KMH_MIN, MG_Y09_KMH_MAX, MG_Y09_KMH_STEP);
		return MG_EXIT_OK;
	}
	if (grid && o->name && strcmp(o->name, "vbi") == 0) {
		fprintf(stderr,
		        "maglev study: --grid: vbi has no sweep grid (its speeds are alpha = "
		        "v/(2 f1 L) = 0.025 .. 0.9, in its CSV files)\n");
		return MG_EXIT_USAGE;
	}
	if (jobs_text && !mg_parse_jobs("study", jobs_text, &o->jobs))
		return MG_EXIT_USAGE;
	if (!o->name || !o->dir)
		return usage();
	if (strcmp(o->name, "yau2009") != 0 && strcmp(o->name, "vbi") != 0) {
		fprintf(stderr, "maglev study: unknown study '%s' (there are: yau2009, vbi)\n",
		        o->name);
		return MG_EXIT_USAGE;
	}
	return -1;
}

/* Check: the scenes read, no output one of them, report.md open; MG_EXIT_OK or the
 * status (said). */
static int study_check(struct study *st, struct mg_out *rep)
{
	for (int v = 0; v < N_VEH; v++)
		if (!load(veh_scene[v], &st->veh[v], st->input[v], sizeof st->input[v]))
			return MG_EXIT_USAGE;
	struct mg_scene *tr06 = malloc(sizeof *tr06); /* sec. 6.1's scene: where it is read */
	bool found = tr06 && load("scenes/tr06.scene", tr06, st->input[N_VEH], sizeof st->input[0]);
	free(tr06);
	if (!found)
		return MG_EXIT_IO;
	if (outputs_refused(st))
		return MG_EXIT_USAGE;
	char path[4096], err[512];
	snprintf(path, sizeof path, "%s/report.md", st->dir);
	if (!mg_out_open(rep, path, err, sizeof err)) { /* an unwritable folder fails here */
		fprintf(stderr, "maglev study: %s\n", err);
		return MG_EXIT_IO;
	}
	fprintf(rep->f, "# Yau (2009) rerun\n\n");
	fprintf(rep->f,
	        "J.D. Yau, *Response of a maglev vehicle moving on a series of guideways with "
	        "differential settlement*, J. Sound Vib. 324 (2009) 816-831, Sec. 6, rerun by "
	        "`maglev study yau2009` with the model of docs/model.md. \"Published controller\" "
	        "is the paper's flux-only PI law with Table 3's gains, run with the physical gap "
	        "sign and with the sign as printed in Eq. 6 (`controller.gap_sign = as-printed`); "
	        "\"flux-gap\" adds the gap loop of docs/model.md sec. 5.3 with its auto gains. "
	        "Vehicles: `%s`, `%s`; rail irregularity as in those scenes.\n\n",
	        veh_scene[0], veh_scene[1]);
	return MG_EXIT_OK;
}

/* Compute: sec. 6.1 and 6.2, then the 732 runs, their CSV files and sections; false if
 * a step failed (it said why) or Ctrl-C stopped it. */
static bool study_compute(struct study *st, FILE *r, int jobs, int n)
{
	/* 6.1 and 6.2 first: a full disk shows before the 732 runs, not after */
	bool ok = sec61(st, r) && sec62(st, r);
	st->jobs = ok ? calloc((size_t)n, sizeof *st->jobs) : NULL;
	if (ok && !st->jobs) {
		fprintf(stderr, "maglev study: out of memory\n");
		ok = false;
	}
	for (int v = 0; v < N_VEH && ok; v++)
		for (int l = 0; l < N_LAW; l++)
			for (int s = 0; s < N_SET; s++)
				for (int i = 0; i < N_SPEEDS; i++) {
					struct mg_scene *sc = &job(st, v, l, s, i)->scene;
					*sc = st->veh[v];
					apply_law(sc, l);
					mg_y09_case(sc, (enum mg_y09_set)s, i);
				}
	if (ok)
		st->threads = mg_pool_run(st->jobs, NULL, n, jobs, &mg_interrupted,
		                          isatty(STDERR_FILENO) ? bar_tick : NULL, NULL);
	ok = ok && !mg_interrupted && mg_study_speed_csv(st, FLAT, "sec63_speed.csv") &&
	     mg_study_speed_csv(st, SETTLED, "sec64_settlement.csv") &&
	     mg_study_compare_csv(st, "fig12_16_av_max.csv", false) &&
	     mg_study_compare_csv(st, "fig13_15_a_max.csv", true);
	ok = ok && mg_study_gains_run(st, jobs) && mg_study_gains_csv(st, "mg1_mg2_gains.csv");
	if (ok) {
		mg_study_speed_section(st, r, FLAT);
		mg_study_speed_section(st, r, SETTLED);
		mg_study_conclusions(st, r);
		mg_study_gains_section(st, r, "mg1_mg2_gains.csv");
	}
	return ok;
}

/* Report: the CSV files committed, the figures drawn from them, report.md's last line and
 * the file committed; MG_EXIT_OK or the status (said); *kept: the folder is not empty. */
static int study_report(struct study *st, struct mg_out *rep, int n, double wall, bool *kept)
{
	char err[512];
	/* the figures are drawn from the CSV files, under their names */
	double t_figs = mg_now_s();
	if (!mg_study_close_files(st, true) || !figures(st, rep->f)) {
		fprintf(stderr,
		        "maglev study: %s: %s/report.md not written (the files written before "
		        "are whole)\n",
		        mg_interrupted ? "interrupted" : "failed", st->dir);
		*kept = true;
		return mg_interrupted ? MG_EXIT_INTERRUPTED : MG_EXIT_IO;
	}
	double figs = mg_now_s() - t_figs;
	fprintf(rep->f,
	        "---\n%d runs of 12 spans plus the tuning and TR06 runs in %.2f s on %d thread%s; "
	        "figures in %.2f s.\n",
	        n, wall, st->threads, st->threads == 1 ? "" : "s", figs);
	if (!mg_out_close(rep, true, err, sizeof err)) {
		fprintf(stderr, "maglev study: %s\n", err);
		*kept = true;
		return MG_EXIT_IO;
	}
	printf("maglev study: wrote %s/report.md and its CSV files (%d runs, %.2f s)\n", st->dir, n,
	       wall);
	return MG_EXIT_OK;
}

int mg_cmd_study(int argc, char **argv)
{
	struct study_opts o = {0};
	int code = study_parse(argc, argv, &o);
	if (code >= 0)
		return code;
	if (strcmp(o.name, "vbi") == 0)
		return mg_study_vbi(o.dir, o.jobs);
	mg_catch_interrupts(); /* before any file exists: Ctrl-C stops the runs, leaves no file */
	bool created = mkdir(o.dir, 0777) == 0;
	if (!created && errno != EEXIST) {
		fprintf(stderr, "maglev study: %s: cannot create: %s\n", o.dir, strerror(errno));
		return MG_EXIT_IO;
	}
	struct study st = {.dir = o.dir};
	struct mg_out rep = {0};
	int n = N_VEH * N_LAW * N_SET * N_SPEEDS;
	code = study_check(&st, &rep);
	if (code == MG_EXIT_OK) {
		double t0 = mg_now_s();
		bool ok = study_compute(&st, rep.f, o.jobs, n);
		double wall = mg_now_s() - t0;
		if (mg_interrupted || !ok) { /* nothing written: whatever failed said why */
			fprintf(stderr, "maglev study: %s: nothing written to %s\n",
			        mg_interrupted ? "interrupted" : "failed", o.dir);
			code = mg_interrupted ? MG_EXIT_INTERRUPTED : MG_EXIT_IO;
		} else {
			bool kept = false;
			code = study_report(&st, &rep, n, wall, &kept);
			created = created && !kept;
		}
	}
	mg_study_close_files(&st, false);
	mg_out_close(&rep, false, NULL, 0);
	if (created && code != MG_EXIT_OK)
		rmdir(o.dir); /* ours, and empty */
	free(st.jobs);
	free(st.held);
	return code;
}
