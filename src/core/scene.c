/* Scene defaults, cross-checks and derived quantities (docs/model.md sec. 2, 3, 5). */
#include "lapack.h"
#include "mg.h"
#include "params.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *mg_status_str(enum mg_status status)
{
	switch (status) {
	case MG_OK: return "ok";
	case MG_ERR_INPUT: return "invalid input";
	case MG_ERR_NOMEM: return "out of memory";
	case MG_ERR_CONTACT: return "a magnet touched the rail";
	case MG_ERR_DIVERGED: return "the solver diverged";
	case MG_ERR_LOST: return "levitation lost";
	case MG_ERR_LAPACK: return "the eigenvalue solver failed";
	case MG_DONE: return "run complete";
	case MG_CANCELLED: return "cancelled";
	case MG_ERR_NO_LAPACK: return mg_lapack_why();
	}
	return "unknown status";
}

static void set_default(struct mg_scene *s, const struct mg_param *p)
{
	void *field = (char *)s + p->offset;
	switch (p->kind) {
	case MG_KIND_REAL: *(double *)field = p->def; break;
	case MG_KIND_INT: *(int *)field = (int)p->def; break;
	case MG_KIND_ENUM: *(int *)field = (int)p->def; break;
	case MG_KIND_BOOL: *(bool *)field = p->def != 0.0; break;
	case MG_KIND_SEED: *(uint64_t *)field = (uint64_t)p->def; break;
	case MG_KIND_LIST: ((struct mg_list *)field)->n = 0; break;
	case MG_KIND_PATH: ((char *)field)[0] = '\0'; break;
	}
}

struct mg_scene mg_scene_default(void)
{
	struct mg_scene s;
	memset(&s, 0, sizeof s);
	for (int i = 0; i < mg_param_count; i++)
		set_default(&s, &mg_params[i]);
	return s;
}

static int add_problem(struct mg_problem *out, int n, int max, const char *key, const char *fmt,
                       ...) __attribute__((format(printf, 5, 6)));

static int add_problem(struct mg_problem *out, int n, int max, const char *key, const char *fmt,
                       ...)
{
	if (n < max) {
		va_list ap;
		va_start(ap, fmt);
		out[n].key = key;
		vsnprintf(out[n].message, sizeof out[n].message, fmt, ap);
		va_end(ap);
	}
	return n + 1;
}

/* The guideway beyond the paper (M-6.5): lists of the right length, girders that stand. */
static int check_route(const struct mg_scene *s, struct mg_problem *out, int n, int max)
{
	const struct mg_guideway *g = &s->guideway;
	int N = g->n_spans;
	if (g->span_lengths.n != 0 && g->span_lengths.n != N)
		n = add_problem(out, n, max, "guideway.span_lengths",
		                "needs N = %d values, one per span, or none (got %d)", N,
		                g->span_lengths.n);
	int nk = g->support_stiffness.n, nr = g->support_rotation.n;
	if (nk != 0 && nk != 1 && nk != N + 1)
		n = add_problem(out, n, max, "guideway.support_stiffness",
		                "needs one value for every support or N+1 = %d values (got %d)",
		                N + 1, nk);
	if (nr != 0 && nr != 1 && nr != N + 1)
		n = add_problem(out, n, max, "guideway.support_rotation",
		                "needs one value for every support or N+1 = %d values (got %d)",
		                N + 1, nr);
	if (g->continuous > N) {
		n = add_problem(out, n, max, "guideway.continuous",
		                "a girder cannot have more spans than the route's N = %d (got %d)",
		                N, g->continuous);
		return n;
	}
	if (g->n_modes * g->continuous > MG_MAX_GIRDER_MODES)
		n = add_problem(out, n, max, "guideway.modes",
		                "%d modes per span on girders of %d spans are %d modes a girder, "
		                "more than %d: choose fewer modes or shorter girders",
		                g->n_modes, g->continuous, g->n_modes * g->continuous,
		                MG_MAX_GIRDER_MODES);
	if ((nk != 0 && nk != 1 && nk != N + 1) || (nr != 0 && nr != 1 && nr != N + 1))
		return n;
	for (int gi = 0; gi < mg_girder_count(s); gi++) {
		int first, count, holding = 0, turning = 0;
		mg_girder_spans(s, gi, &first, &count);
		for (int j = first - 1; j <= first - 1 + count; j++) {
			holding += mg_support_stiffness(s, j) > 0.0;
			turning += mg_support_rotation(s, j) > 0.0;
		}
		/* two supports hold it, or one and a rotational restraint (a cantilever) */
		if (holding < 2 && !(holding == 1 && turning > 0)) {
			char spans[48];
			if (count == 1)
				snprintf(spans, sizeof spans, "span %d", first);
			else
				snprintf(spans, sizeof spans, "spans %d-%d", first,
				         first + count - 1);
			n = add_problem(
			    out, n, max, "guideway.support_stiffness",
			    "girder %d (%s) rests on %d support%s of nonzero stiffness: "
			    "it is a mechanism, it needs two (or one with support_rotation)",
			    gi + 1, spans, holding, holding == 1 ? "" : "s");
			break;
		}
	}
	return n;
}

static int check_train(const struct mg_scene *s, struct mg_problem *out, int n, int max)
{
	int C = s->train.cars, K = s->vehicle.n_magnets;
	if (C * K > MG_MAX_LOADS)
		n = add_problem(out, n, max, "train.cars",
		                "%d cars of %d magnets are %d magnets, more than %d: choose fewer "
		                "cars or magnets",
		                C, K, C * K, MG_MAX_LOADS);
	return n;
}

/* x rounded down to 3 significant digits, so that the dt a message asks for is enough. */
static double floor3(double x)
{
	double unit = pow(10.0, floor(log10(x)) - 2.0);
	return floor(x / unit * (1.0 + 1e-12)) * unit;
}

/*
 * M-4.5: the rail is read where the magnets are at each step, v dt apart; a
 * disturbance shorter than a few steps falls between them (aliased, or missed
 * whole), so it is refused with the dt that resolves it.
 */
/* The largest speed of the run (M-1.2): run.speed unless the train speeds up. */
static double run_top_speed(const struct mg_scene *s)
{
	double dist = s->run.approach + mg_route_length(s) + mg_train_length(s);
	return mg_run_top_speed(&s->run, mg_run_end_time(&s->run, dist, NULL));
}

/*
 * M-1.2: a braking train must reach the route (its front passes x = 0), and one that speeds up
 * must stay within run.speed's bound.
 */
static int check_motion(const struct mg_scene *s, struct mg_problem *out, int n, int max)
{
	const struct mg_run *r = &s->run;
	const struct mg_param *speed = mg_param_find("run.speed");
	double stop = mg_run_travel(r, INFINITY);
	if (r->accel < 0.0 && r->approach > 0.0 && stop <= r->approach)
		n = add_problem(
		    out, n, max, "run.acceleration",
		    "the train stops after %g m (v^2 / (2 |a|)), before its front reaches "
		    "the route at run.approach = %g m: brake less than %g m/s^2 (got %g)",
		    stop, r->approach, -r->speed * r->speed / (2.0 * r->approach), r->accel);
	double v_top = run_top_speed(s);
	if (speed && v_top > speed->max)
		n = add_problem(out, n, max, "run.acceleration",
		                "the train would reach %g km/h by the run's end, above run.speed's "
		                "bound of %g km/h: accelerate less, or start slower (got %g m/s^2)",
		                v_top * 3.6, speed->max * 3.6, r->accel);
	return n;
}

static int check_resolution(const struct mg_scene *s, struct mg_problem *out, int n, int max)
{
	const struct mg_irregularity *ir = &s->irregularity;
	double v = run_top_speed(s), dt = s->run.dt, travel = v * dt;
	if (!ir->enabled || !(travel > 0.0))
		return n;
	const char *key, *what;
	double feature, need;
	if (ir->profile == MG_IRR_PSD || ir->profile == MG_IRR_FILE) {
		if (ir->profile == MG_IRR_PSD && ir->roughness == 0.0)
			return n;
		key = "irregularity.wavelength_min";
		what = ir->profile == MG_IRR_PSD ? "the PSD's shortest wave"
		                                 : "the file's shortest wave";
		feature = ir->wavelength_min, need = MG_STEPS_PER_WAVELENGTH;
	} else {
		if (ir->height == 0.0)
			return n;
		bool bump = ir->profile == MG_IRR_BUMP;
		key = "irregularity.length", what = bump ? "the bump" : "the step's rise";
		feature = ir->length, need = bump ? MG_STEPS_PER_BUMP : MG_STEPS_PER_RISE;
	}
	double steps = feature / travel;
	if (steps >= need * (1.0 - 1e-9))
		return n;
	return add_problem(out, n, max, key,
	                   "%s (%g m) is %.3g steps long, fewer than %g: needs run.dt <= %g ms at "
	                   "this speed (v dt = %.3g m at %s %g km/h, run.dt %g ms: the "
	                   "step aliases it)",
	                   what, feature, steps, need, floor3(feature / (need * v)) * 1e3, travel,
	                   s->run.accel == 0.0 ? "run.speed" : "the top speed", v * 3.6, dt * 1e3);
}

/*
 * A run over the time limit: the key of the share of M-12's cost that
 * dominates, and every key that share grows with, so that a train of 16 cars
 * of 64 magnets is blamed on its cars and magnets, not on the step.
 */
static int too_slow(const struct mg_scene *s, const struct mg_cost *c, struct mg_problem *out,
                    int n, int max)
{
	const struct mg_guideway *g = &s->guideway;
	int C = mg_train_cars(s), K = s->vehicle.n_magnets;
	int nm = g->n_modes * (g->continuous < 1 ? 1 : g->continuous);
	double each = c->step_seconds / c->steps;
	char why[320];
	const char *key = C > 1 ? "train.cars" : "vehicle.magnets";
	if (c->rail_seconds > c->step_seconds && c->rail_seconds > c->comfort_seconds) {
		key = "irregularity.waves";
		snprintf(why, sizeof why,
		         "the rail's synthesis takes most: choose fewer waves or a "
		         "longer wavelength_min");
	} else if (c->comfort_seconds > c->step_seconds) {
		key = "run.t_end";
		snprintf(why, sizeof why,
		         "the ride-comfort spectra take most: choose a shorter t_end");
	} else if (c->per_solve >= c->per_loads && c->per_solve >= c->per_modes &&
	           c->per_solve >= c->per_step) {
		snprintf(
		    why, sizeof why,
		    "%d magnets (train.cars %d x vehicle.magnets %d) solved together, %d unknowns, "
		    "take most: choose fewer cars or magnets, or a larger run.dt",
		    C * K, C, K, C * K + 4 * C);
	} else if (c->per_loads >= c->per_modes && c->per_loads >= c->per_step) {
		snprintf(
		    why, sizeof why,
		    "%d magnets (train.cars %d x vehicle.magnets %d) on girders of %d modes "
		    "(guideway.modes %d x guideway.continuous %d) take most: choose fewer cars, "
		    "magnets or modes, or a larger run.dt",
		    C * K, C, K, nm, g->n_modes, g->continuous);
	} else if (c->per_modes >= c->per_step) {
		key = "guideway.modes";
		snprintf(
		    why, sizeof why,
		    "guideway.spans %d x guideway.modes %d modal coordinates take most: choose "
		    "fewer spans or modes, or a larger run.dt",
		    g->n_spans, g->n_modes);
	} else {
		key = isnan(s->run.t_end) ? "run.dt" : "run.t_end";
		snprintf(why, sizeof why,
		         "the steps themselves take most: choose a larger run.dt%s",
		         isnan(s->run.t_end) ? " or a shorter route" : " or a shorter run.t_end");
	}
	return add_problem(out, n, max, key,
	                   "the run would take about %.0f min (%.3g steps of %.3g ms), more than "
	                   "the %g min limit: %s",
	                   c->seconds / 60.0, c->steps, each * 1e3, MG_LIMIT_SECONDS / 60.0, why);
}

/* M-12: a run over the limits of steps, memory or time (each said with the key that makes it). */
static int check_cost(const struct mg_scene *s, struct mg_problem *out, int n, int max)
{
	const struct mg_run *r = &s->run;
	double t_end = mg_run_end_time(r, mg_route_length(s) + mg_train_length(s), NULL);
	double steps = ceil(t_end / r->dt - 1e-9);
	struct mg_cost cost = mg_scene_cost(s);
	if (steps > MG_LIMIT_STEPS) {
		bool set_end = !isnan(r->t_end);
		n = add_problem(out, n, max, set_end ? "run.t_end" : "run.dt",
		                "gives %.3g steps (t_end %g s / dt %g s): more than 5e7, choose a "
		                "larger dt%s",
		                steps, t_end, r->dt,
		                set_end ? " or a shorter t_end" : ", or a higher run.speed");
	} else if (cost.bytes > MG_LIMIT_BYTES) {
		bool rail = cost.rail_bytes >= cost.record_bytes;
		/* the rail runs as far as the car goes: an explicit t_end far past the
		 * route is what makes it long, not the wavelength */
		double route = mg_route_length(s) + 2.5 * mg_train_length(s);
		bool long_end = !isnan(r->t_end) && mg_run_travel(r, r->t_end) > 2.0 * route;
		const char *key = !rail      ? "run.dt"
		                  : long_end ? "run.t_end"
		                             : "irregularity.wavelength_min";
		n = add_problem(out, n, max, key,
		                "the run would need %.3g GiB (%s), more than the 1 GiB limit: %s",
		                cost.bytes / MG_LIMIT_BYTES,
		                rail ? "the rail table, 16 B per wavelength_min/16 of route"
		                     : "the ride-comfort record",
		                !rail ? "choose a shorter t_end"
		                : long_end
		                    ? "t_end takes the car far past the route (the rail runs on "
		                      "under it): choose a shorter t_end"
		                    : "choose a longer wavelength_min or a shorter route");
	} else if (cost.seconds > MG_LIMIT_SECONDS) {
		n = too_slow(s, &cost, out, n, max);
	}
	return n;
}

/*
 * A file profile (M-4.6): samples read, spacing <= wavelength_min / 8, and
 * covering [0, the rail's end] (mg_rail_range) -- a shorter file is refused,
 * not extended.
 */
static int check_file(const struct mg_scene *s, struct mg_problem *out, int n, int max)
{
	const struct mg_irregularity *ir = &s->irregularity;
	const char *key = "irregularity.file";
	if (!ir->enabled || ir->profile != MG_IRR_FILE)
		return n;
	const struct mg_rail_samples *smp = ir->samples;
	if (!ir->file[0])
		return add_problem(out, n, max, key,
		                   "profile = file needs irregularity.file = PATH");
	if (!smp)
		return add_problem(out, n, max, key, "%s: not read", ir->file);
	double need = ir->wavelength_min / MG_SAMPLES_PER_WAVELENGTH;
	for (int i = 1; i < smp->n; i++) {
		double h = smp->x[i] - smp->x[i - 1];
		if (h > need * (1.0 + 1e-12)) {
			n = add_problem(out, n, max, key,
			                "%s:%d: spacing %g m (x = %g to %g m) is coarser than "
			                "irregularity.wavelength_min / %g = %g m (M-4.6)",
			                smp->path, smp->first_line + i, h, smp->x[i - 1], smp->x[i],
			                MG_SAMPLES_PER_WAVELENGTH, need);
			break;
		}
	}
	double from, to;
	mg_rail_range(s, &from, &to);
	(void)from; /* the taper holds the rail at zero for x <= 0 */
	if (smp->n < 2 || smp->x[0] > 0.0 || smp->x[smp->n - 1] < to)
		n = add_problem(out, n, max, key,
		                "%s: covers x = %g to %g m; the run reads the rail from 0 to %g m "
		                "(the train's front past the last span, M-4.6): a shorter file is "
		                "refused",
		                smp->path, smp->n ? smp->x[0] : 0.0,
		                smp->n ? smp->x[smp->n - 1] : 0.0, to);
	return n;
}

int mg_scene_check(const struct mg_scene *s, struct mg_problem *out, int max)
{
	int n = 0;
	const struct mg_settlement *st = &s->settlement;
	if (st->profile == MG_SETTLE_LIST && st->supports.n != s->guideway.n_spans + 1)
		n = add_problem(out, n, max, "settlement.supports",
		                "needs N+1 = %g values for profile = list (got %g)",
		                s->guideway.n_spans + 1.0, (double)st->supports.n);
	const struct mg_irregularity *ir = &s->irregularity;
	bool psd = ir->enabled && ir->profile == MG_IRR_PSD;
	if (psd && !(ir->wavelength_min < ir->wavelength_max))
		n = add_problem(out, n, max, "irregularity.wavelength_max",
		                "must be longer than wavelength_min = %g m (got %g m)",
		                ir->wavelength_min, ir->wavelength_max);
	n = check_file(s, out, n, max);
	if (psd && !(ir->omega_r < ir->omega_c))
		n = add_problem(out, n, max, "irregularity.omega_c",
		                "must exceed omega_r = %g rad/m (got %g rad/m)", ir->omega_r,
		                ir->omega_c);
	if (s->vehicle.model == MG_MODEL_EMS && s->vehicle.n_magnets < 2)
		n = add_problem(
		    out, n, max, "vehicle.magnets",
		    "must be >= 2 for vehicle.model = ems, which needs a pitch (got %d; "
		    "force, mass and sprung take 1)",
		    s->vehicle.n_magnets);
	double rest_voltage = s->vehicle.resistance * s->vehicle.current;
	if (s->controller.voltage_limit > 0.0 && s->controller.voltage_limit <= rest_voltage)
		n = add_problem(
		    out, n, max, "controller.voltage_limit",
		    "must exceed the rest voltage R0 i0 = %g V, or nothing holds the car "
		    "(0 = no limit; got %g V)",
		    rest_voltage, s->controller.voltage_limit);
	const struct mg_run *r = &s->run;
	double shortest = mg_shortest_span(s), v_top = run_top_speed(s);
	n = check_motion(s, out, n, max);
	if (v_top * r->dt > 0.5 * shortest)
		n = add_problem(
		    out, n, max, "run.dt",
		    "the vehicle would move %g m per step, more than half a span: choose "
		    "dt < %g s",
		    v_top * r->dt, 0.5 * shortest / v_top);
	n = check_resolution(s, out, n, max);
	int sized = n;
	n = check_route(s, out, n, max);
	n = check_train(s, out, n, max);
	if (n == sized) /* a route or train that is not valid: its cost is not estimated */
		n = check_cost(s, out, n, max);
	if (s->controller.law == MG_LAW_FLUX_GAP && s->controller.heave_damping <= 0.0 &&
	    isnan(s->controller.rate_gain))
		n = add_problem(out, n, max, "controller.heave_damping",
		                "must be > 0 for the auto gap-rate gain (got %g)",
		                s->controller.heave_damping);
	return n;
}

/*
 * M-12: the cost model.  Memory counts the tables that grow with the input;
 * everything else is a few kB.  Time per step was fitted to runs on the
 * reference machine (sec. 12) over K = 2..64, n = 0..200, N = 12..200:
 * t_step = 0.8 us + 0.8 ns N n + 10 ns K n + 0.17 ns K^2 n + 0.3 ns (K+4)^3,
 * within 22 % (10 % for 7 of the 9 fitted cases).
 */
struct mg_cost mg_scene_cost(const struct mg_scene *s)
{
	struct mg_cost c = {0};
	const struct mg_guideway *g = &s->guideway;
	const struct mg_irregularity *ir = &s->irregularity;
	double cars = mg_train_cars(s);
	double K = s->vehicle.n_magnets * cars, N = g->n_spans, l = mg_train_length(s);
	double nm = g->n_modes * (double)(g->continuous < 1 ? 1 : g->continuous);
	double route_x = mg_route_length(s), span = route_x / N;
	double a = s->run.approach;
	double t_end = mg_run_end_time(&s->run, a + route_x + l, NULL);
	c.steps = fmax(1.0, ceil(t_end / s->run.dt - 1e-9));

	/* the rail: -a - l - 1 to N L + l + L/2 + 1 (rail.c), one node per lambda_min/16 */
	double route = a + route_x + 2.0 * l + 0.5 * span + 2.0;
	if (!isnan(s->run.t_end))
		route = fmax(route, mg_run_travel(&s->run, s->run.t_end + s->run.dt) + l + 2.0);
	bool lab = ir->profile != MG_IRR_PSD;
	double nodes =
	    route / ((lab ? fmin(ir->wavelength_min, ir->length) : ir->wavelength_min) / 16.0) +
	    2.0;
	c.rail_bytes = 16.0 * nodes;
	c.rail_seconds = ir->enabled ? 1e-9 * nodes * (lab ? 1.0 : ir->n_waves) : 0.0;

	/* ride comfort: 24 B per record sample, one per 1 ms block (comfort.c) */
	double every = fmax(1.0, floor(1e-3 / s->run.dt * (1.0 + 1e-9)));
	double records = c.steps / every + 2.0;
	c.record_bytes = 24.0 * cars * records;
	/* Sperling: one FFT of the record a point, 3 points a car (~3 ns n log2 n each) */
	c.comfort_seconds = 3e-9 * 3.0 * cars * records * log2(fmax(records, 2.0));

	/* beam: 8 arrays of N n modal values and 26 of n; sim: 5 K n shapes, K^2 flexibilities */
	double tables =
	    8.0 * (8.0 * N * fmax(g->n_modes, 1.0) + 26.0 * nm + 5.0 * K * nm + 2.0 * K * K);
	c.bytes = c.rail_bytes + c.record_bytes + tables;

	double unknowns = K + 4.0 * cars; /* the Jacobian inverted every few steps */
	c.per_step = 0.8e-6;
	c.per_modes = 0.8e-9 * N * g->n_modes;
	/* M-6.2b: an accelerating train's step recomputes every mode's load responses at the
	 * step's mean speed: 0.2 us a sine mode, 0.8 us a girder's (default scene, 20 and 100
	 * modes, one girder type) */
	if (s->run.accel != 0.0)
		c.per_modes += (mg_guideway_is_paper(s) ? 0.2e-6 : 0.8e-6) * nm;
	c.per_loads = 10e-9 * K * nm + 0.17e-9 * K * K * nm;
	c.per_solve = 0.3e-9 * unknowns * unknowns * unknowns;
	switch (s->vehicle.model) {
	case MG_MODEL_FORCE: /* M-3.6a: one trial deflection a step, nothing solved */
		c.per_loads = 10e-9 * K * nm;
		c.per_solve = 0.0;
		break;
	case MG_MODEL_MASS:
	case MG_MODEL_SPRUNG: { /* M-3.6d: two flexibilities and K/c inverses of 2c every step */
		double girder = span * fmax(1.0, (double)g->continuous);
		double c_loads =
		    fmin(K, fmax(1.0, s->vehicle.n_magnets * girder / s->vehicle.length));
		c.per_loads = 2.0 * c.per_loads;
		c.per_solve = 0.3e-9 * (K / c_loads) * pow(2.0 * c_loads, 3.0);
		break;
	}
	case MG_MODEL_EMS: break;
	}
	c.step_seconds = c.steps * (c.per_step + c.per_modes + c.per_loads + c.per_solve);
	c.seconds = c.rail_seconds + c.step_seconds + c.comfort_seconds;
	return c;
}

double mg_support_settlement(const struct mg_scene *s, int j)
{
	const struct mg_settlement *st = &s->settlement;
	double xi = mg_support_fraction(s, j); /* M-2.2: by position, on unequal spans too */
	switch (st->profile) {
	case MG_SETTLE_NONE: return 0.0;
	case MG_SETTLE_BOWL: return st->max * 0.5 * (1.0 - cos(2.0 * MG_PI * xi));
	case MG_SETTLE_PARABOLA: return st->max * 4.0 * xi * (1.0 - xi);
	case MG_SETTLE_LIST: return j < st->supports.n ? st->supports.v[j] : 0.0;
	}
	return 0.0;
}

double mg_deck_band_freq(double f1, double f3)
{
	return fmax(30.0, fmax(1.5 * f1, f3));
}

unsigned mg_model_has(const struct mg_scene *s)
{
	switch (s->vehicle.model) {
	case MG_MODEL_EMS: return MG_HAS_MASK & ~(unsigned)(MG_HAS_CONTACT | MG_HAS_SPRUNG);
	case MG_MODEL_FORCE: return 0;
	case MG_MODEL_MASS: return MG_HAS_FRAME | MG_HAS_CONTACT;
	case MG_MODEL_SPRUNG: return MG_HAS_BODY | MG_HAS_FRAME | MG_HAS_CONTACT | MG_HAS_SPRUNG;
	}
	return 0;
}

int mg_train_cars(const struct mg_scene *s)
{
	return s->train.cars < 1 ? 1 : s->train.cars;
}

void mg_derive(const struct mg_scene *s, struct mg_derived *d)
{
	const struct mg_vehicle *v = &s->vehicle;
	const struct mg_guideway *g = &s->guideway;
	const struct mg_controller *c = &s->controller;
	memset(d, 0, sizeof *d);
	int K = v->n_magnets;
	double l = v->length;
	bool ends = v->layout == MG_LAYOUT_ENDS;
	/* one load point (the textbook models): at the car's middle */
	d->spacing = K == 1 ? l : ends ? l / (K - 1) : l / K;
	double sum_chi2 = 0.0;
	for (int k = 0; k < K; k++) {
		/* magnet 1 leads; ends: at the front end, uniform: half a spacing behind it */
		d->offset[k] = ends && K > 1 ? k * d->spacing : (k + 0.5) * d->spacing;
		d->chi[k] = 0.5 * l - d->offset[k];
		sum_chi2 += d->chi[k] * d->chi[k];
	}
	d->cars = mg_train_cars(s);
	d->loads = d->cars * K;
	d->route = mg_route_length(s);
	d->train_length = mg_train_length(s);
	d->frame_mass = v->frame_mass * l + K * v->magnet_mass;
	d->frame_inertia = v->frame_mass * l * l * l / 12.0 + v->magnet_mass * sum_chi2;
	d->body_mass = v->body_mass * l;
	d->body_inertia = v->body_mass * l * l * l / 12.0;
	d->weight = (d->frame_mass + d->body_mass) * s->run.gravity;
	d->magnet_load = d->weight / K;
	/* M-3.6: the ladder's per load point, like for like with the EMS car at rest */
	d->point_mass = d->magnet_load / s->run.gravity;
	d->sprung_mass = isnan(v->sprung_mass) ? d->body_mass / K : v->sprung_mass;
	d->unsprung_mass = isnan(v->unsprung_mass) ? d->frame_mass / K : v->unsprung_mass;
	d->sprung_stiffness =
	    isnan(v->sprung_stiffness) ? v->susp_stiffness * l / K : v->sprung_stiffness;
	d->sprung_damping = isnan(v->sprung_damping) ? v->susp_damping * l / K : v->sprung_damping;
	/* M-3.6e: the series damper's time c_c/k_c at 1/(sqrt(2) omega_c) of the contact mode
	 * (the contact mass on k_c), where it damps that mode most */
	double contact_mass = v->model == MG_MODEL_SPRUNG ? d->unsprung_mass : d->point_mass;
	d->contact_damping = isnan(v->contact_damping)
	                         ? sqrt(0.5 * v->contact_stiffness * contact_mass)
	                         : v->contact_damping;
	d->gamma0 = v->current / v->gap;
	d->kappa0 = d->magnet_load / (d->gamma0 * d->gamma0); /* Eq. 10 */
	d->inductance = 2.0 * d->kappa0;
	double L1 = mg_span_length_of(s, 1);
	d->f1 = MG_PI / (2.0 * L1 * L1) * sqrt(g->ei / g->mass);
	/* M-9.4: the deck acceleration takes the modes up to the greater of 30 Hz,
	 * 1.5 f1 and f3 = 9 f1 (EN 1990 A2.4.4.2.1(4)); f_n = n^2 f1 */
	d->deck_freq = mg_deck_band_freq(d->f1, 9.0 * d->f1);
	d->deck_modes = 0;
	while (d->deck_modes < g->n_modes &&
	       (double)(d->deck_modes + 1) * (d->deck_modes + 1) * d->f1 <=
	           d->deck_freq * (1.0 + 1e-12))
		d->deck_modes++;

	/* M-5.3: the gap loop acts on the frame as a spring 2 W a_p and a damper
	 * 2 W a_d; the flux PI cancels the coil pole and is inner_ratio faster. */
	double w = 2.0 * MG_PI * c->heave_freq;
	double wi = c->inner_ratio * w;
	d->kp = isnan(c->kp) ? d->inductance * wi : c->kp;
	d->ki = isnan(c->ki) ? d->kp * v->resistance * v->gap / d->inductance : c->ki;
	if (c->law == MG_LAW_FLUX_GAP) {
		d->gap_gain =
		    isnan(c->gap_gain) ? d->frame_mass * w * w / (2.0 * d->weight) : c->gap_gain;
		d->rate_gain = isnan(c->rate_gain)
		                   ? 2.0 * c->heave_damping * d->frame_mass * w / (2.0 * d->weight)
		                   : c->rate_gain;
	}
	/* the last magnet leaves the last span; for one car on identical spans (a + N L + l)/v */
	d->t_end = mg_run_end_time(&s->run, s->run.approach + d->route + d->train_length, &d->end);
	d->t_stop = mg_run_stop_time(&s->run);
	d->n_steps = (int)fmax(1.0, ceil(d->t_end / s->run.dt - 1e-9)); /* a step at least */
}

/* M-5.3: the auto gains of *scene, resolved once, become its own */
int mg_hold_gains(struct mg_scene *scene)
{
	struct mg_derived d;
	mg_derive(scene, &d);
	struct mg_controller *c = &scene->controller;
	int n = 0;
	if (isnan(c->kp))
		c->kp = d.kp, n++;
	if (isnan(c->ki))
		c->ki = d.ki, n++;
	if (c->law == MG_LAW_FLUX_GAP && isnan(c->gap_gain))
		c->gap_gain = d.gap_gain, n++;
	if (c->law == MG_LAW_FLUX_GAP && isnan(c->rate_gain))
		c->rate_gain = d.rate_gain, n++;
	return n;
}

static bool differ(double x, double y)
{
	return fabs(x - y) > 1e-12 * fmax(fabs(x), fabs(y));
}

bool mg_gains_retune(const struct mg_scene *a, const struct mg_scene *b)
{
	const struct mg_controller *c = &a->controller;
	bool gap = c->law == MG_LAW_FLUX_GAP;
	if (!isnan(c->kp) && !isnan(c->ki) &&
	    (!gap || (!isnan(c->gap_gain) && !isnan(c->rate_gain))))
		return false; /* no auto gain */
	struct mg_derived da, db;
	mg_derive(a, &da);
	mg_derive(b, &db);
	return differ(da.kp, db.kp) || differ(da.ki, db.ki) ||
	       (gap && (differ(da.gap_gain, db.gap_gain) || differ(da.rate_gain, db.rate_gain)));
}
