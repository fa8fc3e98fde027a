/*
 * maglev study vbi --out DIR: the textbook ladder of vehicle-bridge interaction
 * (docs/model.md sec. 3.6 and 9.6) as one command, for a handout.  The four
 * vehicle models (force, mass, sprung, ems) cross the default span and a 2-span
 * continuous girder of it over a range of alpha = v/(2 f1 L); beside them Fryba's
 * single force on the undamped span, run by the program and summed from his series.
 * CSV files per guideway, committed together (study_files.c), the figures when the
 * figure module is built, and report.md.
 */
#include "cli.h"
#include "output.h"
#include "pool.h"
#include "results.h"
#include "scene_io.h"
#include "study.h"
#if MG_HAVE_FIGURES
#include "figure_module.h"
#endif

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *const base_scene = "scenes/default.scene";

/* the ladder's rungs, in order: what each adds to the one below */
enum { R_FORCE, R_MASS, R_SPRUNG, R_EMS, N_RUNG };
static const struct {
	enum mg_vehicle_model model;
	const char *name;
} rungs[N_RUNG] = {{MG_MODEL_FORCE, "force"},
                   {MG_MODEL_MASS, "mass"},
                   {MG_MODEL_SPRUNG, "sprung"},
                   {MG_MODEL_EMS, "ems"}};

enum { G_SPAN, G_GIRDER2, N_GUIDE };
static const struct {
	const char *tag, *csv, *what;
	int spans;
} guides[N_GUIDE] = {
    {"span", "vbi_span.csv", "the default span, simply supported", 1},
    {"girder2", "vbi_girder2.csv", "a 2-span continuous girder of two default spans", 2},
};

/* alpha = 0.025 (k + 1), k < N_ALPHA: 0.025 .. 0.9 (v <= 291.6 m/s, under run.speed's
 * 300 m/s); 0.1, 0.3 and 0.5 are k = 3, 11, 19 */
enum { N_ALPHA = 36, N_LADDER = N_GUIDE * N_RUNG * N_ALPHA, N_JOBS = N_LADDER + N_ALPHA + 1 };
#define ALPHA_STEP 0.025
static const int fryba_k[3] = {3, 11, 19};
/* Fryba (1972), Table 1.1 / the converged values, alpha 0.1, 0.3, 0.5, and the largest */
static const double fryba_ref[3] = {1.096454, 1.410493, 1.705445};
#define FRYBA_REF_MAX 1.73168
#define SERIES_TERMS 201 /* the tail beyond is < 4e-8 (docs/model.md M-9.6b) */
/* Fryba's case's step: a peak sampled every dt is short by up to (omega1 dt)^2/8 of it
 * (3.5e-6 at 0.1 ms; 2e-4 at the scene's 1 ms), under the 20-mode tail (M-9.6b) */
#define FRYBA_DT 1e-4
#define REACH 1.2 /* the factor whose alpha the report compares (the curve's shift) */

struct vbi {
	struct study st; /* the files (study_files.c); st.input[0]: the scene read */
	struct mg_scene base;
	double f1[N_GUIDE]; /* the girder's first frequency, Hz */
	double L;           /* span length, m */
	struct mg_job *jobs;
	double series[N_ALPHA + 1]; /* Fryba's series at each alpha (the last: alpha_max) */
	double series_modes[3];     /* ... with the program's modes only, at fryba_k */
	double alpha_max;           /* where the series is largest */
	struct vbi_accel acc;       /* the accelerating train (study_vbi_accel.c) */
	int threads;
};

static double alpha_of(const struct vbi *w, int k)
{
	return k < N_ALPHA ? ALPHA_STEP * (k + 1) : w->alpha_max;
}

static struct mg_job *ladder(struct vbi *w, int g, int r, int k)
{
	return &w->jobs[(g * N_RUNG + r) * N_ALPHA + k];
}

static struct mg_job *fryba_job(struct vbi *w, int k)
{
	return &w->jobs[N_LADDER + k];
}

/* ---- Fryba's series (Fryba 1972, eq. 1.30; docs/model.md M-9.6b) ---- */

/* u(L/2, t) / (F L^3/48 EI) of one force F crossing an undamped simple span at
 * tau = v t / L, modes j = 1..n (the even ones give nothing at mid-span) */
static double fryba_u(double alpha, double tau, int n)
{
	double sum = 0.0;
	for (int j = 1; j <= n; j += 2) {
		double jj = (double)j * j, sign = ((j - 1) / 2) % 2 ? -1.0 : 1.0;
		sum += sign / (jj * (jj - alpha * alpha)) *
		       (sin(j * MG_PI * tau) - alpha / j * sin(jj * MG_PI * tau / alpha));
	}
	return 96.0 / pow(MG_PI, 4) * sum;
}

/* Its largest over the crossing 0 <= tau <= 1: a grid, then golden sections about the best. */
static double fryba_max(double alpha, int n)
{
	const int grid = 1000;
	double best = -1.0, at = 0.0;
	for (int i = 0; i <= grid; i++) {
		double u = fryba_u(alpha, (double)i / grid, n);
		if (u > best) {
			best = u;
			at = (double)i / grid;
		}
	}
	double a = fmax(0.0, at - 1.0 / grid), b = fmin(1.0, at + 1.0 / grid);
	const double r = 0.5 * (sqrt(5.0) - 1.0);
	for (int it = 0; it < 60; it++) {
		double c = b - r * (b - a), d = a + r * (b - a);
		if (fryba_u(alpha, c, n) > fryba_u(alpha, d, n))
			b = d;
		else
			a = c;
	}
	return fmax(best, fryba_u(alpha, 0.5 * (a + b), n));
}

/* The alpha of the series' largest factor: golden sections on [0.55, 0.70]. */
static double fryba_alpha_max(void)
{
	double a = 0.55, b = 0.70;
	const double r = 0.5 * (sqrt(5.0) - 1.0);
	for (int it = 0; it < 30 && !mg_interrupted; it++) {
		double c = b - r * (b - a), d = a + r * (b - a);
		if (fryba_max(c, 101) > fryba_max(d, 101))
			b = d;
		else
			a = c;
	}
	return 0.5 * (a + b);
}

/* ---- the cases ---- */

/* A shipped scene, or false with its errors printed (the file read into w->st.input[0]). */
static bool load_base(struct vbi *w)
{
	const char *bare = strrchr(base_scene, '/') + 1; /* outside the tree: the installed one */
	struct mg_scene_args args = {.path = access(base_scene, F_OK) != 0 ? bare : base_scene};
	bool ok = mg_load_scene(&args, &w->base) == MG_EXIT_OK;
	snprintf(w->st.input[0], sizeof w->st.input[0], "%s", args.path);
	return ok;
}

/* The ladder's scene: the default span (or two as one girder), level and smooth, rung r. */
static struct mg_scene guide_scene(const struct vbi *w, int g, int r)
{
	struct mg_scene s = w->base;
	s.guideway.n_spans = guides[g].spans;
	s.guideway.continuous = guides[g].spans;
	s.settlement.profile = MG_SETTLE_NONE;
	s.irregularity.enabled = false;
	s.vehicle.model = rungs[r].model;
	return s;
}

/* Fryba's case: one force (K = 1, at the middle of a 2 m car) on the undamped span. */
static struct mg_scene fryba_scene(const struct vbi *w)
{
	struct mg_scene s = guide_scene(w, G_SPAN, R_FORCE);
	s.vehicle.n_magnets = 1;
	s.vehicle.length = 2.0;
	s.vehicle.layout = MG_LAYOUT_UNIFORM;
	s.guideway.damping_model = MG_DAMP_PER_LENGTH;
	s.guideway.damping = 0.0;
	s.run.dt = FRYBA_DT;
	return s;
}

/* Scene s at alpha into job j, checked; false with the first problem said. */
static bool set_job(struct mg_job *j, struct mg_scene s, double f1, double alpha)
{
	s.run.speed = alpha * 2.0 * f1 * s.guideway.span_length;
	struct mg_problem p[1];
	if (mg_scene_check(&s, p, 1) > 0) {
		fprintf(stderr, "maglev study vbi: %s: %s (alpha %.3f)\n", p[0].key, p[0].message,
		        alpha);
		return false;
	}
	j->scene = s;
	return true;
}

/* The girders' f1, the series, and every job's scene; false if one failed (said). */
static bool vbi_setup(struct vbi *w)
{
	w->L = w->base.guideway.span_length;
	for (int g = 0; g < N_GUIDE; g++) {
		struct mg_scene s = guide_scene(w, g, R_FORCE);
		struct mg_girder_band b;
		enum mg_status status = mg_girder_band(&s, 0, NULL, &b);
		if (status != MG_OK) {
			fprintf(stderr, "maglev study vbi: %s: modes: %s\n", guides[g].tag,
			        mg_status_str(status));
			return false;
		}
		w->f1[g] = b.f1;
	}
	w->alpha_max = fryba_alpha_max();
	for (int k = 0; k <= N_ALPHA && !mg_interrupted; k++)
		w->series[k] = fryba_max(alpha_of(w, k), SERIES_TERMS);
	for (int i = 0; i < 3; i++)
		w->series_modes[i] = fryba_max(alpha_of(w, fryba_k[i]), w->base.guideway.n_modes);
	if (!mg_vbi_accel_setup(&w->acc, &w->base))
		return false;
	w->jobs = calloc(N_JOBS + w->acc.n_jobs, sizeof *w->jobs);
	if (!w->jobs) {
		fprintf(stderr, "maglev study vbi: out of memory\n");
		return false;
	}
	for (int g = 0; g < N_GUIDE; g++)
		for (int r = 0; r < N_RUNG; r++)
			for (int k = 0; k < N_ALPHA; k++)
				if (!set_job(ladder(w, g, r, k), guide_scene(w, g, r), w->f1[g],
				             alpha_of(w, k)))
					return false;
	for (int k = 0; k <= N_ALPHA; k++)
		if (!set_job(fryba_job(w, k), fryba_scene(w), w->f1[G_SPAN], alpha_of(w, k)))
			return false;
	return mg_vbi_accel_jobs(&w->acc, w->jobs + N_JOBS) && !mg_interrupted;
}

/* ---- values ---- */

static bool completed(const struct mg_job *j)
{
	return j->status == MG_OK && j->sum.event.status == MG_OK;
}

/* Result id of job j (the worst span's, the train's), NaN if the run did not complete or the
 * model has no such result. */
static double value(const struct mg_job *j, enum mg_result_id id)
{
	if (!completed(j) || !mg_result_id_present(id, &j->scene))
		return NAN;
	double x = mg_result_value(id, &j->scene, &j->sum, -1, NULL);
	return mg_results[id].take == MG_TAKE_ABS ? fabs(x) : x;
}

/* How job j ended: completed, or the status's text. */
static const char *outcome(const struct mg_job *j)
{
	return completed(j) ? "completed"
	                    : mg_status_str(j->status != MG_OK ? j->status : j->sum.event.status);
}

static void cell(FILE *f, double x)
{
	if (isfinite(x))
		fprintf(f, ",%.9g", x);
	else
		fputc(',', f);
}

/* ---- CSV files ---- */

static void unit_column(FILE *f, const char *prefix, enum mg_result_id id)
{
	fprintf(f, ",%s_%s [%s]", prefix, mg_results[id].name, mg_results[id].si_unit);
}

/* Guideway g's CSV: alpha, speed, each rung's factors and outcome, the accelerations, the
 * contact, Fryba's series (and on the span, his case as the program runs it). */
static bool guide_csv(struct vbi *w, int g)
{
	FILE *f = mg_study_open_csv(&w->st, guides[g].csv);
	if (!f)
		return false;
	fputs("alpha [1],run.speed [m/s]", f);
	for (int r = 0; r < N_RUNG; r++) {
		unit_column(f, rungs[r].name, MG_RES_DAF_DEFLECTION);
		unit_column(f, rungs[r].name, MG_RES_DAF_MOMENT);
		fprintf(f, ",%s_outcome", rungs[r].name);
	}
	unit_column(f, "mass", MG_RES_FRAME_ACC);
	unit_column(f, "sprung", MG_RES_BODY_ACC);
	unit_column(f, "sprung", MG_RES_SPRUNG_ACC);
	unit_column(f, "ems", MG_RES_BODY_ACC);
	fputs(",mass_contact,sprung_contact,fryba_series [1]", f);
	if (g == G_SPAN)
		fputs(",fryba_force_daf_deflection [1],fryba_force_daf_moment [1]", f);
	fputc('\n', f);
	for (int k = 0; k < N_ALPHA; k++) {
		fprintf(f, "%.3f,%.9g", alpha_of(w, k), ladder(w, g, 0, k)->scene.run.speed);
		for (int r = 0; r < N_RUNG; r++) {
			cell(f, value(ladder(w, g, r, k), MG_RES_DAF_DEFLECTION));
			cell(f, value(ladder(w, g, r, k), MG_RES_DAF_MOMENT));
			fprintf(f, ",%s", outcome(ladder(w, g, r, k)));
		}
		cell(f, value(ladder(w, g, R_MASS, k), MG_RES_FRAME_ACC));
		cell(f, value(ladder(w, g, R_SPRUNG, k), MG_RES_BODY_ACC));
		cell(f, value(ladder(w, g, R_SPRUNG, k), MG_RES_SPRUNG_ACC));
		cell(f, value(ladder(w, g, R_EMS, k), MG_RES_BODY_ACC));
		for (int r = R_MASS; r <= R_SPRUNG; r++)
			fprintf(f, ",%s", ladder(w, g, r, k)->sum.contact.lost ? "lost" : "kept");
		cell(f, w->series[k]);
		if (g == G_SPAN) {
			cell(f, value(fryba_job(w, k), MG_RES_DAF_DEFLECTION));
			cell(f, value(fryba_job(w, k), MG_RES_DAF_MOMENT));
		}
		fputc('\n', f);
	}
	return mg_study_written(&w->st, f);
}

/* The car-body accelerations of sprung and EMS against speed, on both guideways. */
static bool body_csv(struct vbi *w)
{
	FILE *f = mg_study_open_csv(&w->st, "vbi_body_acc.csv");
	if (!f)
		return false;
	fputs("run.speed [m/s],alpha [1]", f);
	for (int g = 0; g < N_GUIDE; g++) {
		char prefix[32];
		snprintf(prefix, sizeof prefix, "%s_sprung", guides[g].tag);
		unit_column(f, prefix, MG_RES_BODY_ACC);
		snprintf(prefix, sizeof prefix, "%s_ems", guides[g].tag);
		unit_column(f, prefix, MG_RES_BODY_ACC);
	}
	fputc('\n', f);
	for (int k = 0; k < N_ALPHA; k++) {
		fprintf(f, "%.9g,%.3f", ladder(w, G_SPAN, 0, k)->scene.run.speed, alpha_of(w, k));
		for (int g = 0; g < N_GUIDE; g++) {
			cell(f, value(ladder(w, g, R_SPRUNG, k), MG_RES_BODY_ACC));
			cell(f, value(ladder(w, g, R_EMS, k), MG_RES_BODY_ACC));
		}
		fputc('\n', f);
	}
	return mg_study_written(&w->st, f);
}

/* ---- report.md ---- */

/* Rung r's largest result id over alpha on guideway g, its alpha into *at (NaN if none). */
static double largest(struct vbi *w, int g, int r, enum mg_result_id id, double *at)
{
	double best = NAN;
	*at = NAN;
	for (int k = 0; k < N_ALPHA; k++) {
		double x = value(ladder(w, g, r, k), id);
		if (isfinite(x) && !(x <= best)) {
			best = x;
			*at = alpha_of(w, k);
		}
	}
	return best;
}

/* r = sum_k M sin^2(pi x_k/L) / (m L/2): the masses M at the load points of a car centred on
 * a span, over the span's first modal mass (M-9.6c); f1/sqrt(1 + r) is the loaded f1. */
static double modal_mass_ratio(const struct vbi *w, double M)
{
	struct mg_derived d;
	mg_derive(&w->base, &d);
	double sum = 0.0;
	for (int k = 0; k < w->base.vehicle.n_magnets; k++) {
		double s = sin(MG_PI * (0.5 * w->L + d.chi[k]) / w->L);
		sum += M * s * s;
	}
	return sum / (0.5 * w->base.guideway.mass * w->L);
}

static void report_setup(struct vbi *w, FILE *rep)
{
	const struct mg_scene *s = &w->base;
	struct mg_derived d;
	mg_derive(s, &d);
	double omega1 = 2.0 * MG_PI * w->f1[G_SPAN];
	fprintf(rep, "# The vehicle-bridge ladder: force, mass, sprung, EMS\n\n");
	fprintf(rep,
	        "`maglev study vbi`: the four vehicle models of docs/model.md sec. 3.6 "
	        "(`vehicle.model = force | mass | sprung | ems`) cross %s and %s, level "
	        "(`settlement.profile = none`) and smooth (`irregularity.enabled = no`), at "
	        "alpha = v/(2 f1 L) = %.3f to %.3f in steps of %.3f (M-9.6a), everything else "
	        "from `%s`.\n\n",
	        guides[0].what, guides[1].what, alpha_of(w, 0), alpha_of(w, N_ALPHA - 1),
	        ALPHA_STEP, w->st.input[0]);
	fprintf(rep,
	        "- span: L = %g m, EI = %.4g N*m^2, m = %g kg/m, c = %g N*s/m^2 (zeta1 = c/(2 m "
	        "omega1) = %.4f), %d modes a span, dt = %g s; f1 = %.4f Hz (the 2-span girder: "
	        "%.4f Hz, its first mode antisymmetric), so alpha = 1 is v = %.2f m/s.\n",
	        w->L, s->guideway.ei, s->guideway.mass, s->guideway.damping,
	        s->guideway.damping / (2.0 * s->guideway.mass * omega1), s->guideway.n_modes,
	        s->run.dt, w->f1[G_SPAN], w->f1[G_GIRDER2], 2.0 * w->f1[G_SPAN] * w->L);
	fprintf(rep,
	        "- car: l = %g m, K = %d load points (magnet_layout as the scene's), W = %.1f kN, "
	        "W/K = %.2f kN each: force W/K; mass M = W/(K g) = %.0f kg; sprung M_s = %.0f "
	        "kg on k_s = %.4g N/m, c_s = %.4g N*s/m over M_u = %.0f kg; mass and sprung on "
	        "the contact spring k_c = %.3g N/m; ems the car of secs. 3-5 (%s).\n",
	        s->vehicle.length, s->vehicle.n_magnets, d.weight / 1e3, d.magnet_load / 1e3,
	        d.point_mass, d.sprung_mass, d.sprung_stiffness, d.sprung_damping, d.unsprung_mass,
	        s->vehicle.contact_stiffness,
	        s->controller.law == MG_LAW_FLUX_GAP ? "flux-gap, auto gains" : "flux-pi");
	fprintf(rep,
	        "- the dynamic factors are the results daf_deflection and daf_moment (M-6.9b): "
	        "the largest elastic mid-span deflection and the largest mid-span moment over "
	        "the same loads' static crossing; on the girder, of the span whose deflection "
	        "peak is larger.\n\n");
}

static void report_fryba(struct vbi *w, FILE *rep)
{
	fprintf(rep, "## Fryba's moving force\n\n");
	fprintf(rep,
	        "One constant force W/K (`vehicle.magnets = 1`, at the middle of a 2 m car) on "
	        "the default span made undamped (`guideway.damping = 0`), the program's force "
	        "model with the scene's %d modes and dt = %g s (a peak sampled every dt is short "
	        "by up to (omega1 dt)^2/8 of it, %.1e), against Fryba's series (Fryba "
	        "1972, *Vibration of Solids and Structures under Moving Loads*, eq. 1.30; "
	        "docs/model.md M-9.6b), summed here with %d terms and with the program's %d "
	        "modes:\n\n",
	        w->base.guideway.n_modes, FRYBA_DT,
	        pow(2.0 * MG_PI * w->f1[G_SPAN] * FRYBA_DT, 2) / 8.0, SERIES_TERMS,
	        w->base.guideway.n_modes);
	fprintf(rep,
	        "| alpha | Fryba (converged) | series, %d terms | series, %d modes | program "
	        "| program - Fryba | program's moment factor |\n|---|---|---|---|---|---|---|\n",
	        SERIES_TERMS, w->base.guideway.n_modes);
	for (int i = 0; i < 3; i++) {
		int k = fryba_k[i];
		double got = value(fryba_job(w, k), MG_RES_DAF_DEFLECTION);
		fprintf(rep, "| %.1f | %.6f | %.6f | %.6f | %.6f | %+.1e | %.4f |\n",
		        alpha_of(w, k), fryba_ref[i], w->series[k], w->series_modes[i], got,
		        got - fryba_ref[i], value(fryba_job(w, k), MG_RES_DAF_MOMENT));
	}
	double got = value(fryba_job(w, N_ALPHA), MG_RES_DAF_DEFLECTION);
	fprintf(rep, "| %.4f (largest) | %.5f | %.6f | | %.6f | %+.1e | %.4f |\n\n", w->alpha_max,
	        FRYBA_REF_MAX, w->series[N_ALPHA], got, got - FRYBA_REF_MAX,
	        value(fryba_job(w, N_ALPHA), MG_RES_DAF_MOMENT));
	fprintf(rep,
	        "The force model steps a constant force exactly (M-3.6a), so what is left is the "
	        "modes kept, the %d-mode series' tail (M-9.6b), and the sampling of the peak. "
	        "The often-quoted 1.743 at alpha 0.5 is the one-mode value. The moment's factor is "
	        "smaller "
	        "than the deflection's: the moment under a moving point load carries the static "
	        "part of every mode (mode acceleration, M-6.9), the dynamic part mostly the "
	        "first mode's.\n\n",
	        w->base.guideway.n_modes);
}

/* Guideway g's table at alpha 0.1, 0.2, ... 0.9 and each rung's largest factors. */
static void report_guide(struct vbi *w, FILE *rep, int g)
{
	fprintf(rep, "## %s (`%s`)\n\n", g == G_SPAN ? "The default span" : "The 2-span girder",
	        guides[g].csv);
	fprintf(rep, "| alpha | v [km/h] | phi_u force | mass | sprung | ems | phi_M force | mass "
	             "| sprung | ems | a_v sprung [m/s^2] | a_v ems [m/s^2] |\n"
	             "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
	for (int k = 3; k < N_ALPHA; k += 4) {
		fprintf(rep, "| %.1f | %.0f |", alpha_of(w, k),
		        ladder(w, g, 0, k)->scene.run.speed * 3.6);
		for (int id = 0; id < 2; id++)
			for (int r = 0; r < N_RUNG; r++) {
				double x = value(ladder(w, g, r, k),
				                 id ? MG_RES_DAF_MOMENT : MG_RES_DAF_DEFLECTION);
				if (isfinite(x))
					fprintf(rep, " %.4f |", x);
				else
					fprintf(rep, " %s |", outcome(ladder(w, g, r, k)));
			}
		fprintf(rep, " %.4f | %.4f |\n", value(ladder(w, g, R_SPRUNG, k), MG_RES_BODY_ACC),
		        value(ladder(w, g, R_EMS, k), MG_RES_BODY_ACC));
	}
	fprintf(rep, "\nThe largest factors over alpha %.3f to %.3f:\n\n", alpha_of(w, 0),
	        alpha_of(w, N_ALPHA - 1));
	fprintf(rep, "| model | largest phi_u | at alpha | largest phi_M | at alpha |\n"
	             "|---|---|---|---|---|\n");
	for (int r = 0; r < N_RUNG; r++) {
		double au, am, u = largest(w, g, r, MG_RES_DAF_DEFLECTION, &au),
		               m = largest(w, g, r, MG_RES_DAF_MOMENT, &am);
		fprintf(rep, "| %s | %.4f | %.3f | %.4f | %.3f |\n", rungs[r].name, u, au, m, am);
	}
	fputc('\n', rep);
}

/* How many of the alphas where both rungs a and b completed rung a's id exceeds b's; *both. */
static int above(struct vbi *w, int g, int a, int b, enum mg_result_id id, int *both)
{
	int n = 0;
	*both = 0;
	for (int k = 0; k < N_ALPHA; k++) {
		double x = value(ladder(w, g, a, k), id), y = value(ladder(w, g, b, k), id);
		if (isfinite(x) && isfinite(y)) {
			(*both)++;
			n += x > y;
		}
	}
	return n;
}

/* Rung r's largest acceleration id over alpha on guideway g. */
static double acc_max(struct vbi *w, int g, int r, enum mg_result_id id)
{
	double at;
	return largest(w, g, r, id, &at);
}

/* The alpha at which rung r's phi_u on guideway g first reaches level (linear between the
 * grid's points), NaN if it does not in the range. */
static double reach(struct vbi *w, int g, int r, double level)
{
	double a0 = 0.0, u0 = 1.0; /* phi_u -> 1 as v -> 0 */
	for (int k = 0; k < N_ALPHA; k++) {
		double u = value(ladder(w, g, r, k), MG_RES_DAF_DEFLECTION);
		if (!isfinite(u))
			return NAN;
		if (u >= level)
			return a0 + (alpha_of(w, k) - a0) * (level - u0) / (u - u0);
		a0 = alpha_of(w, k);
		u0 = u;
	}
	return NAN;
}

/* The alphas where rung lo's phi_u < mid's < hi's, of those where all three completed. */
static int between(struct vbi *w, int g, int lo, int mid, int hi, int *all)
{
	int n = 0;
	*all = 0;
	for (int k = 0; k < N_ALPHA; k++) {
		double x = value(ladder(w, g, lo, k), MG_RES_DAF_DEFLECTION),
		       y = value(ladder(w, g, mid, k), MG_RES_DAF_DEFLECTION),
		       z = value(ladder(w, g, hi, k), MG_RES_DAF_DEFLECTION);
		if (isfinite(x) && isfinite(y) && isfinite(z)) {
			(*all)++;
			n += x < y && y < z;
		}
	}
	return n;
}

static void rung_force(struct vbi *w, FILE *rep, const double *reached)
{
	double at, u = largest(w, G_SPAN, R_FORCE, MG_RES_DAF_DEFLECTION, &at);
	fprintf(rep,
	        "- **force**: the car's weight as %d constant forces spread over its %g m, on the "
	        "span with its damping: phi_u reaches %.1f at alpha %.3f and %.4f at alpha %.3f%s, "
	        "where Fryba's single undamped force peaks at %.4f (alpha %.3f): spreading the "
	        "load over the span and damping it lower the factor and push its rise to higher "
	        "speeds. No vehicle, so no vehicle accelerations.\n",
	        w->base.vehicle.n_magnets, w->base.vehicle.length, REACH, reached[R_FORCE], u, at,
	        at >= alpha_of(w, N_ALPHA - 1) ? " (the range's end: it still grows)" : "",
	        w->series[N_ALPHA], w->alpha_max);
}

static void rung_mass(struct vbi *w, FILE *rep, const struct mg_derived *d, const double *reached)
{
	int both, n = above(w, G_SPAN, R_MASS, R_FORCE, MG_RES_DAF_DEFLECTION, &both);
	double r_mass = modal_mass_ratio(w, d->point_mass), f = w->f1[G_SPAN] / sqrt(1.0 + r_mass);
	fprintf(rep,
	        "- **mass** adds the vehicle's inertia: M = %.0f kg at each load point moves "
	        "with the girder. Centred on the span the masses add r = sum M sin^2(pi x_k/L) / "
	        "(m L/2) = %.3f to the first mode's mass, so the loaded span's f1 is f1/sqrt(1 + "
	        "r) = %.3f Hz, %.1f %% below %.3f Hz (M-9.6c): the same response comes at a "
	        "lower speed, alpha (by the bare f1) times %.3f. phi_u reaches %.1f at alpha %.3f "
	        "against force's %.3f, a ratio of %.3f: the frequency lowering and more, the "
	        "masses' inertia forces where the loads meet the span's end slope (see the "
	        "contact below). phi_u of mass exceeds force's at %d of %d speeds (%.4f against "
	        "%.4f at alpha %.1f). The masses' largest acceleration (following the girder) is "
	        "%.2f m/s^2.\n",
	        d->point_mass, r_mass, f, 100.0 * (1.0 - f / w->f1[G_SPAN]), w->f1[G_SPAN],
	        f / w->f1[G_SPAN], REACH, reached[R_MASS], reached[R_FORCE],
	        reached[R_MASS] / reached[R_FORCE], n, both,
	        value(ladder(w, G_SPAN, R_MASS, 19), MG_RES_DAF_DEFLECTION),
	        value(ladder(w, G_SPAN, R_FORCE, 19), MG_RES_DAF_DEFLECTION), alpha_of(w, 19),
	        acc_max(w, G_SPAN, R_MASS, MG_RES_FRAME_ACC));
}

static void rung_sprung(struct vbi *w, FILE *rep, const struct mg_derived *d, const double *reached)
{
	int all, n = between(w, G_SPAN, R_FORCE, R_SPRUNG, R_MASS, &all);
	double r_u = modal_mass_ratio(w, d->unsprung_mass), f = w->f1[G_SPAN] / sqrt(1.0 + r_u);
	double f_s = sqrt(d->sprung_stiffness / d->sprung_mass) / (2.0 * MG_PI);
	fprintf(rep,
	        "- **sprung** adds the suspension: M_s = %.0f kg on k_s = %.4g N/m over M_u = %.0f "
	        "kg. Its frequency sqrt(k_s/M_s)/(2 pi) = %.3f Hz (M-9.6d) is far below f1, so "
	        "the sprung mass hardly follows the span: the girder carries M_s g almost as a "
	        "constant force and the inertia of M_u only (r = %.3f, f1/sqrt(1 + r) = %.3f Hz, "
	        "alpha times %.3f). phi_u reaches %.1f at alpha %.3f, between force (%.3f) and "
	        "mass (%.3f); phi_u lies between force's and mass's at %d of %d speeds. The body "
	        "is isolated: its largest acceleration over the range is %.4f m/s^2 (the worst "
	        "sprung mass %.4f m/s^2) against the masses' %.2f m/s^2 in the mass model.\n",
	        d->sprung_mass, d->sprung_stiffness, d->unsprung_mass, f_s, r_u, f,
	        f / w->f1[G_SPAN], REACH, reached[R_SPRUNG], reached[R_FORCE], reached[R_MASS], n,
	        all, acc_max(w, G_SPAN, R_SPRUNG, MG_RES_BODY_ACC),
	        acc_max(w, G_SPAN, R_SPRUNG, MG_RES_SPRUNG_ACC),
	        acc_max(w, G_SPAN, R_MASS, MG_RES_FRAME_ACC));
}

static void rung_ems(struct vbi *w, FILE *rep, const struct mg_derived *d)
{
	int both, n = above(w, G_SPAN, R_EMS, R_SPRUNG, MG_RES_DAF_DEFLECTION, &both);
	int both_acc, n_acc = above(w, G_SPAN, R_EMS, R_SPRUNG, MG_RES_BODY_ACC, &both_acc);
	double last_above = NAN; /* the highest alpha where the EMS body shakes more */
	for (int k = 0; k < N_ALPHA; k++)
		if (value(ladder(w, G_SPAN, R_EMS, k), MG_RES_BODY_ACC) >
		    value(ladder(w, G_SPAN, R_SPRUNG, k), MG_RES_BODY_ACC))
			last_above = alpha_of(w, k);
	const int top = N_ALPHA - 1;
	fprintf(rep,
	        "- **ems** adds the controller and the magnets' soft support: no contact, the "
	        "frame (%.0f kg) held by %d magnets whose gap loop aims at a heave of %g Hz "
	        "(`controller.heave_freq`, damping %g), near f1, with the body on the secondary "
	        "suspension above. Where the span sags the gap closes and the gap loop lowers "
	        "the magnet's force (M-5.3), so a rigid frame shifts its weight towards the "
	        "span's ends: phi_u is %.4f at the lowest speed (alpha %.3f), below 1, and "
	        "exceeds sprung's at %d of %d speeds (%.4f against %.4f at alpha %.1f). Its body "
	        "shakes more than sprung's at %d of %d speeds, none above alpha %.3f; at alpha "
	        "%.3f %.4f against %.4f m/s^2.\n\n",
	        d->frame_mass, w->base.vehicle.n_magnets, w->base.controller.heave_freq,
	        w->base.controller.heave_damping,
	        value(ladder(w, G_SPAN, R_EMS, 0), MG_RES_DAF_DEFLECTION), alpha_of(w, 0), n, both,
	        value(ladder(w, G_SPAN, R_EMS, 19), MG_RES_DAF_DEFLECTION),
	        value(ladder(w, G_SPAN, R_SPRUNG, 19), MG_RES_DAF_DEFLECTION), alpha_of(w, 19),
	        n_acc, both_acc, last_above, alpha_of(w, top),
	        value(ladder(w, G_SPAN, R_EMS, top), MG_RES_BODY_ACC),
	        value(ladder(w, G_SPAN, R_SPRUNG, top), MG_RES_BODY_ACC));
}

static void report_rungs(struct vbi *w, FILE *rep)
{
	struct mg_derived d;
	mg_derive(&w->base, &d);
	double reached[N_RUNG];
	for (int r = 0; r < N_RUNG; r++)
		reached[r] = reach(w, G_SPAN, r, REACH);
	fprintf(rep, "## What each rung adds (the default span)\n\n");
	rung_force(w, rep, reached);
	rung_mass(w, rep, &d, reached);
	rung_sprung(w, rep, &d, reached);
	rung_ems(w, rep, &d);
	fprintf(rep, "On the 2-span girder phi_u reaches %.1f at alpha", REACH);
	for (int r = 0; r < N_RUNG; r++)
		fprintf(rep, " %.3f (%s)%s", reach(w, G_GIRDER2, r, REACH), rungs[r].name,
		        r + 1 < N_RUNG ? "," : ": the same order of the rungs.\n\n");
}

/* Where mass and sprung lost contact (M-3.6f), or that they kept it. */
static void report_contact(struct vbi *w, FILE *rep)
{
	fprintf(rep, "## Contact of mass and sprung (M-3.6f)\n\n");
	for (int g = 0; g < N_GUIDE; g++)
		for (int r = R_MASS; r <= R_SPRUNG; r++) {
			int lost = 0, first = -1;
			for (int k = 0; k < N_ALPHA; k++)
				if (ladder(w, g, r, k)->sum.contact.lost && lost++ == 0)
					first = k;
			if (!lost) {
				fprintf(rep, "- %s on %s: contact kept at every speed.\n",
				        rungs[r].name, guides[g].tag);
				continue;
			}
			const struct mg_contact *c = &ladder(w, g, r, first)->sum.contact;
			fprintf(
			    rep,
			    "- %s on %s: contact lost at %d of %d speeds, first at alpha %.3f "
			    "(%.0f km/h): load %d at x = %.2f m (span %d), t = %.3f s, pulling "
			    "for %.4f s (the spring's force down to %.1f kN): entering a span "
			    "the load meets its end slope, turned by the loads ahead, a kink of "
			    "the route. The runs go on through it (the contact spring pulls): "
			    "read their factors as the model's, not a wheel's that would lift "
			    "off.\n",
			    rungs[r].name, guides[g].tag, lost, N_ALPHA, alpha_of(w, first),
			    ladder(w, g, r, first)->scene.run.speed * 3.6, c->load, c->x, c->span,
			    c->t, c->lost_time, c->force_min / 1e3);
		}
	fputc('\n', rep);
}

/* ---- figures, files, the command ---- */

static const struct {
	const char *png, *csv, *x, *y, *labels, *ylabel, *title;
} figs[] = {
    {"vbi_daf_deflection.png", "vbi_span.csv", "alpha",
     "force_daf_deflection,mass_daf_deflection,sprung_daf_deflection,ems_daf_deflection,"
     "fryba_force_daf_deflection,fryba_series",
     "force;mass;sprung;ems;one force, undamped (program);Fryba's series (one force, undamped)",
     "dynamic factor of mid-span deflection phi_u [1]",
     "The ladder on the default span: phi_u against alpha = v/(2 f1 L)"},
    {"vbi_daf_moment.png", "vbi_span.csv", "alpha",
     "force_daf_moment,mass_daf_moment,sprung_daf_moment,ems_daf_moment,"
     "fryba_force_daf_moment",
     "force;mass;sprung;ems;one force, undamped (program)",
     "dynamic factor of mid-span moment phi_M [1]",
     "The ladder on the default span: phi_M against alpha = v/(2 f1 L)"},
    {"vbi_girder2_daf.png", "vbi_girder2.csv", "alpha",
     "force_daf_deflection,mass_daf_deflection,sprung_daf_deflection,ems_daf_deflection,"
     "fryba_series",
     "force;mass;sprung;ems;Fryba's series (one force, simple span, undamped)",
     "dynamic factor of mid-span deflection phi_u [1]",
     "The ladder on a 2-span continuous girder: phi_u against alpha = v/(2 f1 L)"},
    {"vbi_body_acc.png", "vbi_body_acc.csv", "run.speed",
     "span_sprung_body_acc,span_ems_body_acc,girder2_sprung_body_acc,girder2_ems_body_acc",
     "sprung, span;ems, span;sprung, 2-span girder;ems, 2-span girder",
     "car-body peak acceleration |a_v| [m/s^2]",
     "Car-body acceleration of sprung and EMS against speed"},
    {"vbi_accel.png", "vbi_accel.csv", "speed_over", "accel_mid_elastic,const_mid_elastic",
     "accelerating through v1 = f1 d;at constant speed", "peak mid-span elastic deflection u_d [m]",
     "Span peaks against the speed over the span: accelerating vs constant"},
};

/* The figures as PNG (when the figures are built): false if one could not be drawn. */
static bool vbi_figures(struct vbi *w, FILE *rep)
{
	fprintf(rep, "## Figures\n\n");
#if MG_HAVE_FIGURES
	for (size_t i = 0; i < sizeof figs / sizeof figs[0] && !mg_interrupted; i++) {
		char csv[4096], png[4096];
		snprintf(csv, sizeof csv, "%s/%s", w->st.dir, figs[i].csv);
		snprintf(png, sizeof png, "%s/%s", w->st.dir, figs[i].png);
		struct mg_plot_request req = {.csv = csv,
		                              .out = png,
		                              .title = figs[i].title,
		                              .x = figs[i].x,
		                              .y = figs[i].y,
		                              .labels = figs[i].labels,
		                              .ylabel = figs[i].ylabel,
		                              .signed_peaks = true};
		if (mg_study_is_input(&w->st, png) || mg_plot_csv_lazy(&req) != 0) /* it said why */
			return false;
		fprintf(rep, "![%s](%s)\n\n*%s; its data: [%s](%s).*\n\n", figs[i].title,
		        figs[i].png, figs[i].title, figs[i].csv, figs[i].csv);
	}
	return !mg_interrupted;
#else
	(void)w;
	fprintf(rep, "(Figures: this maglev was built without the figures (cairo); plot the CSV "
	             "files.)\n\n");
	return true;
#endif
}

/* Before any run: whether a file the study writes in DIR is its scene (said, true). */
static bool vbi_outputs_refused(struct vbi *w)
{
	static const char *const fixed[] = {"report.md", "vbi_span.csv", "vbi_girder2.csv",
	                                    "vbi_body_acc.csv", "vbi_accel.csv"};
	char path[4096];
	for (size_t k = 0; k < sizeof fixed / sizeof fixed[0] + sizeof figs / sizeof figs[0]; k++) {
		snprintf(path, sizeof path, "%s/%s", w->st.dir,
		         k < sizeof fixed / sizeof fixed[0]
		             ? fixed[k]
		             : figs[k - sizeof fixed / sizeof fixed[0]].png);
		if (mg_study_is_input(&w->st, path))
			return true;
	}
	return false;
}

static void vbi_tick(const struct mg_pool_progress *progress, void *user)
{
	(void)user;
	mg_progress_bar(progress);
}

/* The runs, the CSV files committed, the report's sections into rep; false if a step failed
 * (said) or Ctrl-C stopped it. */
static bool vbi_compute(struct vbi *w, FILE *rep, int jobs)
{
	if (!vbi_setup(w))
		return false;
	w->threads = mg_pool_run(w->jobs, NULL, N_JOBS + w->acc.n_jobs, jobs, &mg_interrupted,
	                         isatty(STDERR_FILENO) ? vbi_tick : NULL, NULL);
	if (mg_interrupted || !guide_csv(w, G_SPAN) || !guide_csv(w, G_GIRDER2) || !body_csv(w) ||
	    !mg_vbi_accel_csv(&w->acc, &w->st))
		return false;
	report_setup(w, rep);
	report_fryba(w, rep);
	for (int g = 0; g < N_GUIDE; g++)
		report_guide(w, rep, g);
	report_rungs(w, rep);
	report_contact(w, rep);
	mg_vbi_accel_report(&w->acc, rep);
	return !mg_interrupted && mg_study_close_files(&w->st, true);
}

/* report.md open, the study run, its files committed; MG_EXIT_OK or the status (said). */
static int vbi_run(struct vbi *w, int jobs, bool *kept)
{
	char path[4096], err[512];
	if (!load_base(w))
		return MG_EXIT_IO;
	if (vbi_outputs_refused(w))
		return MG_EXIT_USAGE;
	struct mg_out rep = {0};
	snprintf(path, sizeof path, "%s/report.md", w->st.dir);
	if (!mg_out_open(&rep, path, err, sizeof err)) {
		fprintf(stderr, "maglev study: %s\n", err);
		return MG_EXIT_IO;
	}
	double t0 = mg_now_s();
	if (!vbi_compute(w, rep.f, jobs)) {
		*kept = false; /* rmdir leaves a folder with a file in it alone */
		fprintf(stderr, "maglev study: %s: nothing written to %s\n",
		        mg_interrupted ? "interrupted" : "failed", w->st.dir);
		mg_out_close(&rep, false, NULL, 0);
		return mg_interrupted ? MG_EXIT_INTERRUPTED : MG_EXIT_IO;
	}
	double wall = mg_now_s() - t0;
	*kept = true; /* the CSV files are committed */
	double t_figs = mg_now_s();
	if (!vbi_figures(w, rep.f)) {
		fprintf(stderr,
		        "maglev study: %s: %s/report.md not written (the CSV files are whole)\n",
		        mg_interrupted ? "interrupted" : "failed", w->st.dir);
		mg_out_close(&rep, false, NULL, 0);
		return mg_interrupted ? MG_EXIT_INTERRUPTED : MG_EXIT_IO;
	}
	fprintf(rep.f,
	        "---\n%d runs (%d of the ladder, %d of Fryba's force, %d of the accelerating "
	        "train) and the series in %.2f s on %d thread%s; the figures in %.2f s.\n",
	        N_JOBS + w->acc.n_jobs, N_LADDER, N_ALPHA + 1, w->acc.n_jobs, wall, w->threads,
	        w->threads == 1 ? "" : "s", mg_now_s() - t_figs);
	if (!mg_out_close(&rep, true, err, sizeof err)) {
		fprintf(stderr, "maglev study: %s\n", err);
		return MG_EXIT_IO;
	}
	printf("maglev study: wrote %s/report.md and its CSV files (%d runs, %.2f s)\n", w->st.dir,
	       N_JOBS + w->acc.n_jobs, wall);
	return MG_EXIT_OK;
}

int mg_study_vbi(const char *dir, int jobs)
{
	mg_catch_interrupts(); /* before any file exists: Ctrl-C stops the runs, leaves no file */
	bool created = mkdir(dir, 0777) == 0;
	if (!created && errno != EEXIST) {
		fprintf(stderr, "maglev study: %s: cannot create: %s\n", dir, strerror(errno));
		return MG_EXIT_IO;
	}
	struct vbi *w = calloc(1, sizeof *w);
	if (!w) {
		fprintf(stderr, "maglev study: out of memory\n");
		return MG_EXIT_IO;
	}
	w->st.dir = dir;
	bool kept = false;
	int code = vbi_run(w, jobs, &kept);
	mg_study_close_files(&w->st, false);
	if (created && code != MG_EXIT_OK && !kept)
		rmdir(dir); /* ours, and empty */
	free(w->jobs);
	free(w);
	return code;
}
