/*
 * The result columns of a sweep's CSV file (sweep_file.h), from the results
 * table (results.def): between the run's outcome and its check, written by
 * `maglev sweep` and described for its readers (`maglev plot`).  A new column
 * is a row of columns[], per_car[], per_span[] or per_support[].
 */
#include "output.h"
#include "results.h"
#include "sweep_file.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* What a column gives of its result, in this order. */
enum {
	PART_MAGNET = 1 << 0, /* the peak's magnet: name_magnet */
	PART_T = 1 << 1,      /* its time: name_t [s] */
	PART_X = 1 << 2,      /* the train's front then: name_x [m] */
	PART_AT = 1 << 3, /* the gap and current at that instant: name_gap_min, name_current_max */
	PART_SPAN = 1 << 4,   /* the span it is of: name_span */
	PART_ABS = 1 << 5,    /* the value's magnitude (its cells are not signed) */
	PART_SIGNED = 1 << 6, /* a signed peak by magnitude: readers draw it by magnitude (plot) */
};
#define PEAK (PART_T | PART_X | PART_AT | PART_SIGNED)

/* Which instance: the train's (-1 of mg_result_value), the last span's (the departure). */
enum pick { PICK_TRAIN, PICK_LAST_SPAN };

static const struct column {
	enum mg_result_id id;
	enum pick pick;
	const char *prefix;
	unsigned parts;
	int digits;           /* significant digits of the value */
	const char *quantity; /* what a reader says it is */
} columns[] = {
    {MG_RES_BODY_ACC, PICK_TRAIN, "", PEAK, 9, "car body acceleration, peak"},
    {MG_RES_FRAME_ACC, PICK_TRAIN, "", PEAK, 9, "frame acceleration, peak"},
    {MG_RES_DECK_ACC, PICK_TRAIN, "", PEAK | PART_SPAN, 9,
     "deck acceleration, largest span (EN 1990 band)"},
    {MG_RES_DECK_ACC, PICK_LAST_SPAN, "departure_", PEAK, 9,
     "deck acceleration, departure span (EN 1990 band)"},
    {MG_RES_POINT_ACC, PICK_TRAIN, "", PART_SPAN | PART_SIGNED, 9,
     "deck acceleration under the load, every mode"},
    {MG_RES_MID_MOMENT_MAX, PICK_TRAIN, "", PART_T | PART_X | PART_SPAN, 9,
     "mid-span bending moment, largest span"},
    {MG_RES_MOMENT_MIN, PICK_TRAIN, "", PART_T | PART_X, 9,
     "moment over a support, the most hogging (or least sagging)"},
    {MG_RES_REACTION_MAX, PICK_TRAIN, "", PART_T | PART_X, 9, "support reaction, largest"},
    {MG_RES_GAP_MIN, PICK_TRAIN, "", PART_MAGNET | PART_T | PART_X, 9, "smallest gap"},
    {MG_RES_CURRENT_MAX, PICK_TRAIN, "", PART_T, 9, "largest current"},
    {MG_RES_VOLTAGE_MAX, PICK_TRAIN, "", PART_T | PART_ABS, 9, "largest coil voltage"},
    {MG_RES_SPRUNG_ACC, PICK_TRAIN, "", PART_MAGNET | PART_T | PART_X | PART_SIGNED, 9,
     "sprung mass acceleration, peak"},
    {MG_RES_CONTACT_MAX, PICK_TRAIN, "", PART_MAGNET | PART_T | PART_X, 9, "largest contact force"},
    {MG_RES_WK_MID, PICK_TRAIN, "", 0, 6, "W_k rms, car middle"},
    {MG_RES_WK_FRONT, PICK_TRAIN, "", 0, 6, "W_k rms, car front"},
    {MG_RES_WK_REAR, PICK_TRAIN, "", 0, 6, "W_k rms, car rear"},
    {MG_RES_SPERLING_MID, PICK_TRAIN, "", 0, 5, "Sperling W_z, car middle"},
    {MG_RES_SPERLING_FRONT, PICK_TRAIN, "", 0, 5, "Sperling W_z, car front"},
    {MG_RES_SPERLING_REAR, PICK_TRAIN, "", 0, 5, "Sperling W_z, car rear"},
};

/* Each car's (a train's), each span's: the result, its column's name and what it is. */
static const struct {
	enum mg_result_id id;
	const char *name;
	int digits;
	unsigned parts;
	const char *quantity; /* "%d": the span */
} per_car[] = {{MG_RES_BODY_ACC, "body_acc", 9, 0, NULL},
               {MG_RES_SPERLING_MID, "sperling_mid", 5, 0, NULL}},
  per_span[] = {{MG_RES_DECK_ACC, "deck_acc", 9, PART_SIGNED,
                 "deck acceleration, span %d (EN 1990 band)"},
                {MG_RES_MID_ELASTIC, "elastic", 9, 0, "elastic deflection, span %d"},
                {MG_RES_MID_MOMENT_MAX, "mid_moment_max", 9, 0,
                 "mid-span bending moment, span %d, largest"},
                {MG_RES_MID_MOMENT_MIN, "mid_moment_min", 9, 0,
                 "mid-span bending moment, span %d, smallest"}},
  per_support[] = {{MG_RES_MOMENT_MAX, "moment_max", 9, 0, "moment over support %d, largest"},
                   {MG_RES_MOMENT_MIN, "moment_min", 9, 0, "moment over support %d, smallest"},
                   {MG_RES_REACTION_MAX, "reaction_max", 9, 0, "reaction of support %d, largest"},
                   {MG_RES_REACTION_MIN, "reaction_min", 9, 0, "reaction of support %d, smallest"}};

#define N_OF(a) ((int)(sizeof(a) / sizeof(a)[0]))

/* ",name [unit]"; a unit of 1 (a ratio, an index) is not written */
static void value_header(FILE *f, const char *name, const char *unit)
{
	fprintf(f, strcmp(unit, "1") ? ",%s [%s]" : ",%s", name, unit);
}

/* A column's parts in a run of sc (whose result it has, mg_result_present): the gap and
 * current at its instant only where there are magnets. */
static unsigned parts_in(const struct column *k, const struct mg_scene *sc)
{
	bool at = mg_result_id_present(MG_RES_GAP_MIN, sc) &&
	          mg_result_id_present(MG_RES_CURRENT_MAX, sc);
	return at ? k->parts : k->parts & ~(unsigned)PART_AT;
}

void mg_sweep_result_header(FILE *f, const struct mg_scene *sc, int cars)
{
	const struct mg_result *gap = &mg_results[MG_RES_GAP_MIN];
	const struct mg_result *cur = &mg_results[MG_RES_CURRENT_MAX];
	int n_spans = sc->guideway.n_spans;
	for (int c = 0; c < N_OF(columns); c++) {
		const struct column *k = &columns[c];
		const struct mg_result *r = &mg_results[k->id];
		unsigned in = parts_in(k, sc);
		if (!mg_result_present(r, sc))
			continue;
		char name[64];
		snprintf(name, sizeof name, "%s%s", k->prefix, r->name);
		value_header(f, name, r->si_unit);
		if (in & PART_MAGNET)
			fprintf(f, ",%s_magnet", name);
		if (in & PART_T)
			fprintf(f, ",%s_t [s]", name);
		if (in & PART_X)
			fprintf(f, ",%s_x [m]", name);
		if (in & PART_AT)
			fprintf(f, ",%s_%s [%s],%s_%s [%s]", name, gap->name, gap->si_unit, name,
			        cur->name, cur->si_unit);
		if (in & PART_SPAN)
			fprintf(f, ",%s_span", name);
	}
	if (cars > 1) {
		fputs(",worst_car", f);
		for (int c = 1; c <= cars; c++)
			for (int k = 0; k < N_OF(per_car); k++) {
				if (!mg_result_id_present(per_car[k].id, sc))
					continue;
				char name[64];
				snprintf(name, sizeof name, "car%d_%s", c, per_car[k].name);
				value_header(f, name, mg_results[per_car[k].id].si_unit);
			}
	}
	for (int j = 1; j <= n_spans; j++)
		for (int k = 0; k < N_OF(per_span); k++) {
			char name[64];
			snprintf(name, sizeof name, "%s_%d", per_span[k].name, j);
			value_header(f, name, mg_results[per_span[k].id].si_unit);
		}
	for (int j = 0; j <= n_spans; j++)
		for (int k = 0; k < N_OF(per_support); k++) {
			char name[64];
			snprintf(name, sizeof name, "%s_%d", per_support[k].name, j);
			value_header(f, name, mg_results[per_support[k].id].si_unit);
		}
}

/* How many cells a column has: its value, and two for PART_AT */
static int parts(unsigned p)
{
	int n = 1;
	for (unsigned b = PART_MAGNET; b < PART_ABS; b <<= 1)
		n += p & b ? (b == PART_AT ? 2 : 1) : 0;
	return n;
}

/* One column's cells; a span the train never reached has none: its cells stay empty. */
static void column_cells(FILE *f, const struct column *k, const struct mg_scene *sc,
                         const struct mg_summary *s, int dt, int dx)
{
	const struct mg_peaks *pk = &s->peaks;
	const struct mg_peak *p = NULL;
	unsigned in = parts_in(k, sc);
	if (!mg_result_id_present(k->id, sc))
		return; /* a result the model has not: no column */
	int i = k->pick == PICK_LAST_SPAN ? pk->n_spans - 1 : -1;
	double v = mg_result_value(k->id, sc, s, i, &p);
	bool none = (p == NULL && (mg_results[k->id].flags & MG_RES_AT)) ||
	            (i >= 0 && !pk->span_reached[i]) || isnan(v); /* NaN: never observed */
	if (none) {
		for (int n = parts(in); n > 0; n--)
			fputc(',', f);
		return;
	}
	fprintf(f, ",%.*g", k->digits, (in & PART_ABS ? fabs(v) : v) + 0.0);
	if (in & PART_MAGNET)
		fprintf(f, ",%d", p->index);
	if (in & PART_T)
		fprintf(f, ",%.*f", dt, p->at.t);
	if (in & PART_X)
		fprintf(f, ",%.*f", dx, p->at.x_front + 0.0);
	if (in & PART_AT)
		fprintf(f, ",%.9g,%.9g", p->at.gap_min, p->at.current_max);
	if (in & PART_SPAN) { /* the span the worst one is: its place after span 1's */
		const struct mg_peak *first = NULL;
		mg_result_value(k->id, sc, s, 0, &first);
		fprintf(f, ",%d", (int)(p - first) + 1);
	}
}

void mg_sweep_result_cells(FILE *f, const struct mg_scene *sc, const struct mg_summary *s, int cars)
{
	const struct mg_peaks *pk = &s->peaks;
	int dt = mg_decimals(sc->run.dt), dx = mg_decimals(sc->run.speed * sc->run.dt);
	for (int c = 0; c < N_OF(columns); c++)
		column_cells(f, &columns[c], sc, s, dt, dx);
	if (cars > 1) {
		fprintf(f, ",%d", mg_peaks_worst_car(pk) + 1);
		for (int c = 0; c < cars; c++)
			for (int k = 0; k < N_OF(per_car); k++)
				if (!mg_result_id_present(per_car[k].id, sc))
					continue;
				else if (c < pk->n_cars)
					fprintf(f, ",%.*g", per_car[k].digits,
					        mg_result_value(per_car[k].id, sc, s, c, NULL) +
					            0.0);
				else
					fputc(',', f);
	}
	for (int j = 0; j < pk->n_spans; j++)
		for (int k = 0; k < N_OF(per_span); k++)
			if (pk->span_reached[j] &&
			    !isnan(mg_result_value(per_span[k].id, sc, s, j, NULL)))
				fprintf(f, ",%.*g", per_span[k].digits,
				        mg_result_value(per_span[k].id, sc, s, j, NULL) + 0.0);
			else
				fputc(',', f);
	for (int j = 0; j <= pk->n_spans; j++) /* a support no load came near has none */
		for (int k = 0; k < N_OF(per_support); k++) {
			double v = mg_result_value(per_support[k].id, sc, s, j, NULL);
			if (isnan(v))
				fputc(',', f);
			else
				fprintf(f, ",%.*g", per_support[k].digits, v + 0.0);
		}
}

static void describe(struct mg_sweep_column_info *out, enum mg_result_id id, unsigned parts)
{
	out->result = &mg_results[id];
	out->by_magnitude = (parts & PART_SIGNED) != 0;
}

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
bool mg_sweep_result_column(const char *name, struct mg_sweep_column_info *out)
{
	memset(out, 0, sizeof *out);
	for (int c = 0; c < N_OF(columns); c++) {
		const struct column *k = &columns[c];
		size_t np = strlen(k->prefix);
		if (strncmp(name, k->prefix, np) == 0 &&
		    strcmp(name + np, mg_results[k->id].name) == 0) {
			describe(out, k->id, k->parts);
			snprintf(out->quantity, sizeof out->quantity, "%s", k->quantity);
			return true;
		}
	}
	for (int k = 0; k < N_OF(per_span) + N_OF(per_support); k++) {
		bool sp = k < N_OF(per_span);
		int i = sp ? k : k - N_OF(per_span);
		const char *base = sp ? per_span[i].name : per_support[i].name;
		size_t n = strlen(base);
		int j, used = 0;
		if (strncmp(name, base, n) == 0 && sscanf(name + n, "_%d%n", &j, &used) == 1 &&
		    name[n + (size_t)used] == '\0') {
			describe(out, sp ? per_span[i].id : per_support[i].id,
			         sp ? per_span[i].parts : per_support[i].parts);
			snprintf(out->quantity, sizeof out->quantity,
			         sp ? per_span[i].quantity : per_support[i].quantity, j);
			return true;
		}
	}
	return false;
}
#pragma GCC diagnostic pop

int mg_sweep_value_columns(const struct mg_scene *sc, int cars, struct mg_sweep_value *out)
{
	int n = 0, n_spans = sc->guideway.n_spans;
#define PUT(ID, I, DIGITS, FMT, ...)                                                               \
	do {                                                                                       \
		if (out) {                                                                         \
			out[n].id = (ID);                                                          \
			out[n].i = (I);                                                            \
			out[n].digits = (DIGITS);                                                  \
			snprintf(out[n].name, sizeof out[n].name, FMT, __VA_ARGS__);               \
		}                                                                                  \
		n++;                                                                               \
	} while (0)
	for (int c = 0; c < N_OF(columns); c++)
		if (mg_result_id_present(columns[c].id, sc))
			PUT(columns[c].id, columns[c].pick == PICK_LAST_SPAN ? n_spans - 1 : -1,
			    columns[c].digits, "%s%s", columns[c].prefix,
			    mg_results[columns[c].id].name);
	for (int c = 1; cars > 1 && c <= cars; c++)
		for (int k = 0; k < N_OF(per_car); k++)
			if (mg_result_id_present(per_car[k].id, sc))
				PUT(per_car[k].id, c - 1, per_car[k].digits, "car%d_%s", c,
				    per_car[k].name);
	for (int j = 1; j <= n_spans; j++)
		for (int k = 0; k < N_OF(per_span); k++)
			PUT(per_span[k].id, j - 1, per_span[k].digits, "%s_%d", per_span[k].name,
			    j);
	for (int j = 0; j <= n_spans; j++)
		for (int k = 0; k < N_OF(per_support); k++)
			PUT(per_support[k].id, j, per_support[k].digits, "%s_%d",
			    per_support[k].name, j);
#undef PUT
	return n;
}
