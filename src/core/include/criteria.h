/*
 * The criteria a run is judged by (criteria.def) and the verdict on a run's summary:
 * per criterion its governing value over its instances (the worst car or span), the
 * limit, the use and pass or fail, where and when (docs/model.md sec. 9.7).  SI always.
 */
#ifndef MG_CRITERIA_H
#define MG_CRITERIA_H

#include "mg.h"
#include "results.h"

enum mg_crit_sense {
	MG_CRIT_ABS_BELOW, /* |value| <= limit; use = |value| / limit */
	MG_CRIT_BELOW,     /* value <= limit; use = value / limit */
	MG_CRIT_ABOVE,     /* value >= limit, a lower bound; use = limit / value */
};

enum mg_criterion_id {
#define MG_CRITERION(id, ...) MG_CRIT_##id,
#include "criteria.def"
#undef MG_CRITERION
	MG_CRIT_COUNT
};

struct mg_criterion {
	enum mg_criterion_id id;
	const char *key; /* "criteria.deck_acc": its limit in params.def */
	enum mg_result_id result;
	enum mg_crit_sense sense;
	const char *source;
};

extern const struct mg_criterion mg_criteria[MG_CRIT_COUNT];

/* One criterion's verdict on a run. */
struct mg_verdict {
	const struct mg_criterion *c;
	bool present;   /* the vehicle model has its result (mg_result_present); else absent */
	double value;   /* the governing instance's value, SI (NaN: no instance had one) */
	double limit;   /* SI (the key's value times its per); NaN: no limit set */
	double use;     /* value / limit, or limit / value for a lower bound (1 = 100 %); NaN:
	                   no limit; > 1 fails */
	bool pass;      /* use <= 1, or no limit */
	int where;      /* 0-based car or span of the governing value (-1: none) */
	bool has_when;  /* the value is a peak's: t and x_front are its instant */
	double t;       /* s */
	double x_front; /* the train's front at t, m */
};

/* The verdict on a whole run. */
struct mg_judgement {
	struct mg_verdict v[MG_CRIT_COUNT];
	bool judged;       /* the run completed (MG_OK): a run that did not has no verdict, its
	                      outcome is the result; each v[] then says only whether it is present */
	int governing;     /* the criterion of the largest use (-1: no limit set, not judged) */
	bool failed;       /* some criterion failed */
	const char *basis; /* NULL: one run's peaks; else what the values are ("the
	                      characteristic values of 20 rails", mg_criteria_judge_values) */
};

/** The SI limit of criterion id in scene sc (its key's value times its per: h0 for
 * gap_min); NaN if none is set. */
double mg_criterion_limit(enum mg_criterion_id id, const struct mg_scene *sc);

/** Judges the summary sum of a run of scene sc by sc's [criteria] into *out; a run that
 * did not complete is not judged (out->judged false). */
void mg_criteria_judge(const struct mg_scene *sc, const struct mg_summary *sum,
                       struct mg_judgement *out);

/** Judges given governing values value[k] (SI, one per criterion, in criteria.def order:
 * an ensemble's characteristic values, M-9.8) by sc's [criteria] into *out, as
 * mg_criteria_judge does one run's; they are of no one instant or instance (where -1, no
 * when).  basis (kept, not copied) says what the values are. */
void mg_criteria_judge_values(const struct mg_scene *sc, const double *value, const char *basis,
                              struct mg_judgement *out);

/** Each criterion's governing value in the summary sum of one run of sc, in its sense
 * (the magnitude of an |.| criterion), into out; NaN where it has none (a run not judged,
 * a result the model has not). */
void mg_criteria_values(const struct mg_scene *sc, const struct mg_summary *sum,
                        double out[MG_CRIT_COUNT]);

/** The use (M-9.7) of value (SI) against criterion id's limit in sc: > 1 fails; NaN with no
 * limit or no value; infinite for a lower bound against a value <= 0. */
double mg_criterion_use(enum mg_criterion_id id, const struct mg_scene *sc, double value);

/**
 * The rails of an ensemble (values as mg_criteria_judge_ensemble's, n rails) that fail
 * criterion k on their own, each rail's value against sc's limit (use > 1; k < 0: any
 * criterion): how many; the first max of their 0-based indices, ascending, into idx (may be
 * NULL).  A rail with no value (NaN: cut, absent) fails none (M-9.8).
 */
int mg_criteria_rails_failing(const struct mg_scene *sc, const double *values, int n, int k,
                              int *idx, int max);

struct mg_stat;
/**
 * The verdict on an ensemble (M-9.8): values[r MG_CRIT_COUNT + k] is criterion k's value
 * on rail r of n (mg_criteria_values, in seed order; NaN ones passed over).  Each
 * criterion's statistics go to stat (may be NULL), what is judged to basis (len bytes, kept
 * by out: "the characteristic values X_k of 20 rails (k_n = 1.7718)"), and the verdict on
 * the characteristic values (the worst below MG_STATS_MIN_N rails) to *out.
 */
void mg_criteria_judge_ensemble(const struct mg_scene *sc, const double *values, int n,
                                struct mg_stat *stat, char *basis, size_t len,
                                struct mg_judgement *out);

/** The comfort level or band a value of criterion id's result reaches (EN 1990
 * A2.4.4.3's levels for the car-body acceleration, ISO 2631-1 Annex C's overlapping
 * bands for W_k r.m.s.) into buf; "" for the others. */
void mg_criteria_band(enum mg_criterion_id id, double value, char *buf, size_t len);

#endif
