/* maglev run's summary as text (docs/model.md sec. 9): its tables are the rows of
 * results.def, its parameters shown in params.def's units. */
#include "run_text.h"

#include "cli.h"
#include "girders_out.h"
#include "output.h"
#include "params.h"
#include "results.h"
#include "scene_io.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* An enum key's value as the scene file writes it ("flux-gap"), from params.def. */
static const char *choice(const struct mg_scene *sc, const char *key, char *buf, size_t len)
{
	mg_param_get_text(sc, mg_param_find(key), buf, len);
	return buf;
}

/*
 * A table's header: each column's symbol with its unit in brackets ("u [mm]") when both
 * fit its width, else the unit on a second line; no unit for a number ("1").
 */
struct header {
	char line[2][512];
	size_t n[2];
};

static void head_add(struct header *h, int width, const char *symbol, const char *unit)
{
	char both[96] = "";
	bool has_unit = unit && strcmp(unit, "1") != 0;
	if (has_unit)
		snprintf(both, sizeof both, "%s [%s]", symbol, unit);
	bool fits = has_unit && (int)strlen(both) <= abs(width);
	char below[64] = "";
	if (has_unit && !fits)
		snprintf(below, sizeof below, "[%s]", unit);
	const char *text[2] = {fits ? both : symbol, below};
	for (int l = 0; l < 2; l++) {
		size_t room = sizeof h->line[l] - h->n[l];
		int n = snprintf(h->line[l] + h->n[l], room, "%s%*s", h->n[l] ? " " : "  ", width,
		                 text[l]);
		h->n[l] += n > 0 && (size_t)n < room ? (size_t)n : 0;
	}
}

/* The header's lines, without trailing blanks (a second line only as long as its units). */
static void head_print(struct header *h)
{
	for (int l = 0; l < 2; l++) {
		while (h->n[l] > 0 && h->line[l][h->n[l] - 1] == ' ')
			h->n[l]--;
		printf("%.*s\n", (int)h->n[l], h->line[l]);
	}
}

/* Result r's value (SI) in its column: its show_unit, %width.digitsf. */
static void print_cell(const struct mg_result *r, double si)
{
	printf(" %*.*f", r->width, r->digits, si * r->scale);
}

/* A column of the values at a peak's instant (MG_RES_SNAP) that a run of sc has. */
static bool snap_column(const struct mg_result *r, const struct mg_scene *sc)
{
	return (r->flags & MG_RES_SNAP) && mg_result_present(r, sc);
}

/* The peak table's header: the peak, where, its value, when, then the values at that
 * instant (MG_RES_SNAP). */
static void peak_header(const struct mg_scene *sc)
{
	struct header h = {0};
	head_add(&h, -22, "peak", NULL);
	head_add(&h, -9, "where", NULL);
	head_add(&h, 14, "value", NULL);
	head_add(&h, 8, "t", "s");
	head_add(&h, 8, "x", "m");
	for (int r = 0; r < MG_RES_COUNT; r++)
		if (snap_column(&mg_results[r], sc))
			head_add(&h, mg_results[r].width, mg_results[r].symbol,
			         mg_results[r].show_unit);
	printf("\n");
	for (int l = 0; l < 2; l++) /* the peak table's lines keep their blanks */
		printf("%s\n", h.line[l]);
}

/* A line of the peak table: result r of the worst car (peak p), and the values at its instant. */
static void print_peak(const struct mg_result *r, const struct mg_peak *p,
                       const struct mg_scene *sc)
{
	char value[40];
	snprintf(value, sizeof value, "%.4g %s", p->value * r->scale, r->show_unit);
	char where[24] = ""; /* the ladder's load points are where the magnets would be */
	if (p->index)
		snprintf(where, sizeof where, "%s %d",
		         mg_model_has(sc) & MG_HAS_MAGNETS ? "magnet" : "load", p->index);
	printf("  %-22s %-9s %14s %8.4f %8.2f", r->label, where, value, p->at.t, p->at.x_car);
	for (int k = 0; k < MG_RES_COUNT; k++)
		if (snap_column(&mg_results[k], sc))
			print_cell(&mg_results[k], mg_result_at(mg_results[k].id, &p->at));
	printf("\n");
}

static double longest_span(const struct mg_scene *sc)
{
	double m = 0.0;
	for (int j = 1; j <= sc->guideway.n_spans; j++)
		m = fmax(m, mg_span_length_of(sc, j));
	return m;
}

/* The guideway's line of the summary: the paper's spans, or girders and their supports. */
/* The supports' rotational restraint (M-6.5b), appended: nothing when every one is pinned. */
static void rotation_text(const struct mg_scene *sc, char *buf, size_t len)
{
	bool pinned = true, clamped = true, same = true;
	double k0 = mg_support_rotation(sc, 0);
	for (int j = 0; j <= sc->guideway.n_spans; j++) {
		double k = mg_support_rotation(sc, j);
		pinned = pinned && k == 0.0;
		clamped = clamped && isinf(k);
		same = same && k == k0;
	}
	const struct mg_param *kr = mg_param_find("guideway.support_rotation");
	if (pinned)
		return;
	if (clamped)
		snprintf(buf, len, ", clamped");
	else if (same)
		snprintf(buf, len, ", restrained %.4g %s", mg_param_shown(kr, k0), kr->show_unit);
	else
		snprintf(buf, len, ", restrained (listed)");
}

static void print_guideway(const struct mg_scene *sc, const struct mg_run_bands *bd)
{
	const struct mg_guideway *g = &sc->guideway;
	char lengths[48], girders[64] = "", supports[96] = "";
	if (g->span_lengths.n > 0)
		snprintf(lengths, sizeof lengths, "%g-%g m", mg_shortest_span(sc),
		         longest_span(sc));
	else
		snprintf(lengths, sizeof lengths, "%g m", g->span_length);
	if (g->continuous > 1)
		snprintf(girders, sizeof girders, " in %d girder%s of %d", mg_girder_count(sc),
		         mg_girder_count(sc) > 1 ? "s" : "", g->continuous);
	bool rigid = true, same = true;
	for (int j = 0; j <= g->n_spans; j++) {
		rigid = rigid && isinf(mg_support_stiffness(sc, j));
		same = same && mg_support_stiffness(sc, j) == mg_support_stiffness(sc, 0);
	}
	const struct mg_param *ks = mg_param_find("guideway.support_stiffness");
	if (!rigid && same)
		snprintf(supports, sizeof supports, ", supports %.4g %s",
		         mg_param_shown(ks, mg_support_stiffness(sc, 0)), ks->show_unit);
	else if (!rigid)
		snprintf(supports, sizeof supports, ", supports elastic (listed)");
	rotation_text(sc, supports + strlen(supports), sizeof supports - strlen(supports));
	bool paper = mg_guideway_is_paper(sc);
	bool one = mg_bands_same(bd->b, bd->n) && bd->b[0].f1 == bd->b[bd->lowest].f1;
	char which[48] = "";
	if (!one)
		snprintf(which, sizeof which, " (girder %d, the lowest)", bd->lowest + 1);
	char modes[64];
	if (g->n_modes == 0) /* the girders' f1 still says where they would resonate */
		snprintf(modes, sizeof modes, "rigid guideway, no modes (guideway.modes = 0)");
	else
		snprintf(modes, sizeof modes, "%d modes%s", g->n_modes, paper ? "" : " a span");
	const struct mg_param *ei = mg_param_find("guideway.ei"),
	                      *m = mg_param_find("guideway.mass"),
	                      *c = mg_param_find(g->damping_model == MG_DAMP_RATIO
	                                             ? "guideway.damping_ratio"
	                                             : "guideway.damping");
	double damping = g->damping_model == MG_DAMP_RATIO ? g->damping_ratio : g->damping;
	printf("guideway   %d spans x %s%s%s, EI %g %s, m %g %s, %s %g %s, f1 %.4g Hz%s, %s\n",
	       g->n_spans, lengths, girders, supports, mg_param_shown(ei, g->ei), ei->show_unit,
	       mg_param_shown(m, g->mass), m->show_unit,
	       g->damping_model == MG_DAMP_RATIO ? "zeta" : "c", mg_param_shown(c, damping),
	       c->show_unit, bd->b[bd->lowest].f1, which, modes);
	mg_print_bands(stdout, "", sc, bd->b, bd->n);
}

/* A ride's point ("mid" of "Sperling W_z, mid"); a ride's line: the label before it. */
static const char *point_of(const struct mg_result *r, int *prefix)
{
	const char *comma = strrchr(r->label, ',');
	*prefix = comma ? (int)(comma - r->label) : (int)strlen(r->label);
	return comma ? comma + 2 : "";
}

/* One line per car: its peaks (MG_RES_CARS; a peak's value as the snapshot holds it, |V|
 * for the voltage) and its ride. */
static void print_cars(const struct mg_scene *sc, const struct mg_summary *sum)
{
	struct header h = {0};
	head_add(&h, -4, "car", NULL);
	for (int r = 0; r < MG_RES_COUNT; r++) {
		const struct mg_result *x = &mg_results[r];
		char sym[48];
		int n;
		const char *point = point_of(x, &n);
		snprintf(sym, sizeof sym, "%s%s%s", x->symbol, x->flags & MG_RES_AT ? "" : " ",
		         x->flags & MG_RES_AT ? "" : point);
		if ((x->flags & MG_RES_CARS) && mg_result_present(x, sc))
			head_add(&h, x->width, sym, x->show_unit);
	}
	printf("\n");
	head_print(&h);
	for (int c = 0; c < sum->peaks.n_cars; c++) {
		printf("  %-4d", c + 1);
		for (int r = 0; r < MG_RES_COUNT; r++) {
			const struct mg_result *x = &mg_results[r];
			const struct mg_peak *p = NULL;
			if (!(x->flags & MG_RES_CARS) || !mg_result_present(x, sc))
				continue;
			double v = mg_result_value(x->id, sc, sum, c, &p);
			print_cell(x,
			           p && (x->flags & MG_RES_SNAP) ? mg_result_at(x->id, &p->at) : v);
		}
		printf("\n");
	}
}

/* The scene's lines of the summary: the guideway, settlement, vehicle and train. */
/* A rung of the ladder (M-3.6): its K load points and what each is; no magnets, no controller. */
static void print_rung(const struct mg_scene *sc, const struct mg_derived *d)
{
	const struct mg_vehicle *v = &sc->vehicle;
	char name[32];
	printf("vehicle    l %g m, K %d load point%s d %.4g m, W %.4g kN, W/K %.4g kN each%s\n",
	       v->length, v->n_magnets, v->n_magnets > 1 ? "s" : "", d->spacing, d->weight / 1e3,
	       d->magnet_load / 1e3, v->layout == MG_LAYOUT_UNIFORM ? ", uniform" : "");
	printf("model      %s (docs/model.md sec. 3.6), no magnets, no controller\n           ",
	       choice(sc, "vehicle.model", name, sizeof name));
	switch (v->model) {
	case MG_MODEL_FORCE: printf("a constant force at each load point\n"); return;
	case MG_MODEL_MASS: printf("a mass M %.4g t at each", d->point_mass / 1e3); break;
	default:
		printf("M_s %.4g t on k_s %.4g kN/m, c_s %.4g kN*s/m over M_u %.4g t at each",
		       d->sprung_mass / 1e3, d->sprung_stiffness / 1e3, d->sprung_damping / 1e3,
		       d->unsprung_mass / 1e3);
		break;
	}
	printf(" load point,\n           on a contact k_c %.4g MN/m, c_c %.4g kN*s/m\n",
	       v->contact_stiffness / 1e6, d->contact_damping / 1e3);
}

static void print_setup(const char *scene_path, const struct mg_scene *sc,
                        const struct mg_derived *d, const struct mg_run_bands *bd)
{
	const struct mg_guideway *g = &sc->guideway;
	const struct mg_vehicle *v = &sc->vehicle;
	char name[32];
	printf("scene      %s\n", scene_path ? scene_path : "(defaults)");
	print_guideway(sc, bd);
	if (sc->settlement.profile == MG_SETTLE_NONE)
		printf("settlement none\n");
	else {
		double most = 0.0;
		int at = 0;
		for (int j = 0; j <= g->n_spans; j++)
			if (fabs(mg_support_settlement(sc, j)) > fabs(most)) {
				most = mg_support_settlement(sc, j);
				at = j;
			}
		const struct mg_param *max = mg_param_find("settlement.max");
		printf("settlement %s, largest support settlement %.4g %s (support %d of 0..%d)\n",
		       choice(sc, "settlement.profile", name, sizeof name),
		       mg_param_shown(max, most), max->show_unit, at, g->n_spans);
	}
	if (mg_model_has(sc) & MG_HAS_MAGNETS)
		printf(
		    "vehicle    l %g m, K %d magnets d %.4g m, frame %.4g t, body %.4g t, W %.4g "
		    "kN%s\n",
		    v->length, v->n_magnets, d->spacing, d->frame_mass / 1e3, d->body_mass / 1e3,
		    d->weight / 1e3, v->layout == MG_LAYOUT_UNIFORM ? ", magnets uniform" : "");
	else
		print_rung(sc, d);
	const struct mg_param *ks = mg_param_find("train.coupler_stiffness"),
	                      *cs = mg_param_find("train.coupler_damping");
	if (d->cars > 1)
		printf("train      %d cars %g m apart (%.4g m long), coupler %.4g %s, %.4g %s\n",
		       d->cars, sc->train.car_gap, d->train_length,
		       mg_param_shown(ks, sc->train.coupler_stiffness), ks->show_unit,
		       mg_param_shown(cs, sc->train.coupler_damping), cs->show_unit);
}

/* The magnets' and controller's lines of the summary (a model with magnets). */
static void print_magnets(const struct mg_scene *sc, const struct mg_derived *d)
{
	const struct mg_vehicle *v = &sc->vehicle;
	char name[32];
	const struct mg_param *h0 = mg_param_find("vehicle.gap");
	printf("magnets    h0 %g %s, i0 %g A, R0 %g Ohm, kappa0 %.4g N*m^2/A^2, Gamma0 %.4g H*m\n",
	       mg_param_shown(h0, v->gap), h0->show_unit, v->current, v->resistance, d->kappa0,
	       d->inductance);
	printf("controller %s%s: Kp %.4g V*m/A, Ki %.4g V*m/(A*s)",
	       choice(sc, "controller.law", name, sizeof name),
	       sc->controller.gap_sign == MG_GAP_AS_PRINTED ? " (gap sign as printed)" : "", d->kp,
	       d->ki);
	if (sc->controller.law == MG_LAW_FLUX_GAP)
		printf(", a_p %.4g 1/m, a_d %.4g s/m", d->gap_gain, d->rate_gain);
	if (sc->controller.voltage_limit > 0)
		printf(", |V| <= %g V", sc->controller.voltage_limit);
	printf("\n");
}

/* A measured rail's line (M-4.6): the file, its checksum, what the run reads of it. */
static void print_rail_file(const struct mg_scene *sc)
{
	const struct mg_rail_samples *smp = sc->irregularity.samples;
	if (!sc->irregularity.enabled || sc->irregularity.profile != MG_IRR_FILE || !smp ||
	    smp->n < 2)
		return;
	double from, to;
	mg_rail_range(sc, &from, &to);
	printf("rail       file %s: %d samples, x = %g to %g m, fnv1a64 %016" PRIx64
	       "; read from 0 to %g m by cubic Hermite, tapered over %g m\n",
	       smp->path, smp->n, smp->x[0], smp->x[smp->n - 1], smp->checksum, to,
	       sc->irregularity.taper);
}

/* The magnets', controller's (a model with them) and run's lines of the summary. */
static void print_control(const struct mg_scene *sc, const struct mg_derived *d)
{
	if (mg_model_has(sc) & MG_HAS_MAGNETS)
		print_magnets(sc, d);
	const struct mg_param *speed = mg_param_sweep_key(), *dt = mg_param_find("run.dt");
	printf("run        %.4g %s, dt %g %s, t_end %.4f s, %d steps, irregularity %s\n",
	       mg_param_shown(speed, mg_param_number(sc, speed)), speed->show_unit,
	       mg_param_shown(dt, sc->run.dt), dt->show_unit, d->t_end, d->n_steps,
	       sc->irregularity.enabled ? "on" : "off");
	print_rail_file(sc);
	printf("\n");
}

/* How the run ended, and how fast it ran. */
static void print_outcome(const struct mg_summary *sum, const struct mg_derived *d, double wall)
{
	const struct mg_event *ev = &sum->event;
	int steps = sum->steps;
	switch (ev->status) {
	case MG_OK:
		printf(
		    "result     completed: %d steps in %.3g ms (%.3g us/step, %.0fx real time)\n",
		    steps, wall * 1e3, wall / steps * 1e6, d->t_end / wall);
		break;
	case MG_ERR_CONTACT: {
		char who[64];
		printf("result     CONTACT: %s touched the rail at t = %.4f s, x = %.3f m, "
		       "span %d (after %d steps)\n",
		       mg_magnet_name(ev, who, sizeof who), ev->t, ev->x, ev->span, steps);
		break;
	}
	case MG_CANCELLED: printf("result     INTERRUPTED at t = %.4f s\n", ev->t); break;
	default:
		printf("result     ");
		mg_print_outcome(stdout, ev);
		break;
	}
}

/* The contact of mass and sprung (M-3.6f): kept, or where it first pulled and for how long. */
static void print_contact(const struct mg_contact *c)
{
	if (!c->modelled)
		return;
	if (!c->lost)
		printf("contact    kept: the contact force stayed %.4g to %.4g kN (M-3.6f)\n",
		       c->force_min / 1e3, c->force_max / 1e3);
	else
		printf(
		    "contact    LOST: the contact spring first pulled at t = %.4f s, x = %.3f m, "
		    "span %d, load %d of car %d; it pulled for %.4g s of the run, down to %.4g "
		    "kN (a wheel would have left the rail; M-3.6f)\n",
		    c->t, c->x, c->span, c->load, c->car, c->lost_time, c->force_min / 1e3);
}

/* Whether a run of sc has any car result with one of flags (MG_RES_TABLE: a peak table; 0:
 * a ride, a result without a peak). */
static bool car_results(const struct mg_scene *sc, unsigned flags)
{
	for (int r = 0; r < MG_RES_COUNT; r++) {
		const struct mg_result *x = &mg_results[r];
		bool kind = flags ? (x->flags & flags) != 0 : !(x->flags & MG_RES_AT);
		if (x->where == MG_IN_CAR && kind && mg_result_present(x, sc))
			return true;
	}
	return false;
}

/* What a model has not, said once in place of its table. */
static void print_none(const struct mg_scene *sc, const char *what)
{
	char model[32];
	printf("\n  no %s: vehicle.model = %s has none (docs/model.md sec. 3.6)\n", what,
	       choice(sc, "vehicle.model", model, sizeof model));
}

/* An accelerating run that completed: what ended it, when and where (M-1.2). */
static void print_end(const struct mg_scene *sc, const struct mg_derived *d,
                      const struct mg_summary *sum)
{
	if (sc->run.accel == 0.0 || sum->event.status != MG_OK)
		return;
	printf("ended      %s at t = %.4f s, the front at x = %.3f m, at %.4g km/h\n",
	       mg_run_end_str(d->end), d->t_end,
	       mg_run_travel(&sc->run, d->t_end) - sc->run.approach,
	       mg_run_speed_at(&sc->run, d->t_end) * 3.6);
}

/* The peak table of the worst car (MG_IN_CAR, MG_RES_TABLE), and a train's per-car table. */
/* What the peak table's columns at each peak's instant are (their symbols), wrapped. */
static void print_snap_legend(const struct mg_scene *sc)
{
	int at = printf("  at each peak's instant:");
	for (int r = 0, n = 0; r < MG_RES_COUNT; r++) {
		if (!snap_column(&mg_results[r], sc))
			continue;
		char item[128];
		int w = snprintf(item, sizeof item, " %s %s", mg_results[r].symbol,
		                 mg_results[r].label);
		if (n++) {
			putchar(';');
			at++;
		}
		if (at + w > 90)
			at = printf("\n   ") - 1;
		at += printf("%s", item);
	}
	printf("\n");
}

static void print_peaks(const struct mg_scene *sc, const struct mg_summary *sum)
{
	const struct mg_peaks *pk = &sum->peaks;
	if (!car_results(sc, MG_RES_TABLE)) {
		print_none(sc, "vehicle peaks");
		return;
	}
	peak_header(sc);
	int worst = mg_peaks_worst_car(pk);
	if (pk->n_cars > 1)
		printf(
		    "  (car %d, the worst ride of the %d: the largest car body acceleration; x is "
		    "car %d's front)\n",
		    worst + 1, pk->n_cars, worst + 1);
	for (int r = 0; r < MG_RES_COUNT; r++) {
		const struct mg_peak *p = NULL;
		if (mg_results[r].where != MG_IN_CAR || !(mg_results[r].flags & MG_RES_TABLE) ||
		    !mg_result_present(&mg_results[r], sc))
			continue;
		mg_result_value(mg_results[r].id, sc, sum, worst, &p);
		print_peak(&mg_results[r], p, sc);
	}
	print_snap_legend(sc);
	if (pk->n_cars > 1)
		print_cars(sc, sum);
}

/* The worst car's ride: a line per kind (a car's results without a peak), its points. */
static void print_ride(const struct mg_scene *sc, const struct mg_summary *sum)
{
	int worst = mg_peaks_worst_car(&sum->peaks);
	if (!car_results(sc, 0)) {
		print_none(sc, "ride comfort");
		return;
	}
	/* a body that does not pitch (sprung) has one point, its middle */
	const char *points =
	    mg_result_id_present(MG_RES_WK_FRONT, sc) ? "    mid     front      rear" : "    mid";
	if (sum->peaks.n_cars > 1)
		printf("\n  ride comfort of car %d's body%s\n", worst + 1, points);
	else
		printf("\n  ride comfort of the car body  %s\n", points);
	const char *line = NULL;
	int len = 0;
	for (int r = 0; r < MG_RES_COUNT; r++) {
		const struct mg_result *x = &mg_results[r];
		int n;
		if (x->where != MG_IN_CAR || (x->flags & MG_RES_AT) || !mg_result_present(x, sc))
			continue;
		point_of(x, &n);
		if (line && (n != len || strncmp(line, x->label, (size_t)n) != 0))
			printf("\n");
		if (!line || n != len || strncmp(line, x->label, (size_t)n) != 0) {
			char head[96];
			bool unit = strcmp(x->show_unit, "1") != 0;
			snprintf(head, sizeof head, "%.*s%s%s%s", n, x->label, unit ? " [" : "",
			         unit ? x->show_unit : "", unit ? "]" : "");
			printf("  %-28s", head);
			line = x->label;
			len = n;
			printf("%*.*f", x->width, x->digits,
			       mg_result_value(x->id, sc, sum, worst, NULL) * x->scale);
			continue;
		}
		print_cell(x, mg_result_value(x->id, sc, sum, worst, NULL));
	}
	printf(line ? "\n" : "");
}

/* The span table's columns (MG_IN_SPAN, MG_RES_TABLE): a result's, then the time and
 * the train's front at its peak for one with MG_RES_WHEN. */
static bool span_column(const struct mg_result *r)
{
	return r->where == MG_IN_SPAN && (r->flags & MG_RES_TABLE);
}

static void span_header(const struct mg_scene *sc, const struct mg_run_bands *bd)
{
	char band[96];
	const struct mg_girder_band *b0 = &bd->b[0];
	if (!mg_bands_same(bd->b, bd->n))
		snprintf(band, sizeof band, "each girder's modes up to its band above");
	else
		snprintf(band, sizeof band, "modes up to %.4g Hz, %d of %d%s", b0->deck_freq,
		         b0->deck_modes, b0->modes,
		         mg_guideway_is_paper(sc) ? ""
		         : bd->n > 1              ? " of each girder"
		                                  : " of the girder");
	printf("\n  mid-span peaks: total deflection u = U + u_d (Eq. 16), its elastic part u_d, "
	       "deck\n  acceleration a_deck (%s: EN 1990 A2.4.4.2.1), and a_point\n  (every mode: "
	       "a point-load value that grows with the modes, M-6.4)\n",
	       band);
	struct header h = {0};
	head_add(&h, -5, "span", NULL);
	for (int r = 0; r < MG_RES_COUNT; r++) {
		const struct mg_result *x = &mg_results[r];
		if (!span_column(x))
			continue;
		head_add(&h, x->width, x->symbol, x->show_unit);
		if (x->flags & MG_RES_WHEN) {
			head_add(&h, 8, "t", "s");
			head_add(&h, 8, "x", "m");
		}
	}
	head_print(&h);
}

/*
 * Span j's line.  A span the train did not reach has its first column (the total
 * deflection, which the settlement gives before the train comes) and '-' up to the
 * last column with a time; "(not reached)" in place of the rest.
 */
static void print_span(const struct mg_scene *sc, const struct mg_summary *sum, int j)
{
	bool reached = sum->peaks.span_reached[j], first = true;
	int last_when = -1;
	for (int r = 0; r < MG_RES_COUNT; r++)
		last_when = span_column(&mg_results[r]) && (mg_results[r].flags & MG_RES_WHEN)
		                ? r
		                : last_when;
	printf("  %-5d", j + 1);
	for (int r = 0; r < MG_RES_COUNT; r++) {
		const struct mg_result *x = &mg_results[r];
		const struct mg_peak *p = NULL;
		if (!span_column(x))
			continue;
		double v = mg_result_value(x->id, sc, sum, j, &p);
		if (reached || first)
			print_cell(x, v);
		else
			printf(" %*s", x->width, "-");
		first = false;
		if (!reached && r == last_when)
			break;
		if (!(x->flags & MG_RES_WHEN))
			continue;
		if (reached)
			printf(" %8.4f %8.2f", p->at.t, p->at.x_front);
		else
			printf(" %8s %8s", "-", "-");
	}
	printf(reached ? "\n" : "   (not reached)\n");
}

/* What the signs and positions of the tables mean. */
static void print_signs(const struct mg_scene *sc, const struct mg_peaks *pk)
{
	const char *m1 = sc->vehicle.layout == MG_LAYOUT_ENDS ? " (magnet 1)" : "";
	if (pk->n_cars > 1)
		printf(
		    "\n  signs: vehicle up +, guideway down +; x is the car's own front%s in the "
		    "peak\n  table, the train's front (car 1's) in the span table; times and "
		    "positions of\n  u_d and a_deck are those of their peaks\n",
		    m1);
	else
		printf(
		    "\n  signs: vehicle up +, guideway down +; x is the car front%s; times and\n  "
		    "positions of u_d and a_deck are those of their peaks\n",
		    m1);
}

void mg_run_print_summary(const char *scene_path, const struct mg_scene *sc,
                          const struct mg_derived *d, const struct mg_summary *sum, double wall,
                          const struct mg_run_bands *bd)
{
	print_setup(scene_path, sc, d, bd);
	print_control(sc, d);
	print_outcome(sum, d, wall);
	print_end(sc, d, sum);
	print_contact(&sum->contact);
	print_peaks(sc, sum);
	print_ride(sc, sum);
	span_header(sc, bd);
	for (int j = 0; j < sum->peaks.n_spans; j++)
		print_span(sc, sum, j);
	print_signs(sc, &sum->peaks);
}
