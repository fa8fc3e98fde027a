/*
 * The sweep's answer in the explorer (docs/model.md sec. 9.9): along the first key, at one
 * value of the second, the allowed value where the first criterion first fails and which
 * points fail, by the core (allowed.c) from each run's verdict (mg_criteria_judge).
 */
#ifndef MG_TUI_SWEEP_ANSWER_H
#define MG_TUI_SWEEP_ANSWER_H

#include "allowed.h"
#include "jobs.h"

#include <stdbool.h>
#include <stddef.h>

#define SWEEP_ANSWER_MAX 2000 /* the explorer's largest grid */

struct sweep_answer {
	struct mg_allowed a; /* x in the key's shown unit (km/h for the speed) */
	int n;
	bool fails[SWEEP_ANSWER_MAX]; /* by point along the key: a criterion fails or the run
	                                 did not complete */
};

/** The answer of line i2 (0 for one key) of sw into *out: false until every run of the line
 * is done, or when no criterion has a limit and no run failed (nothing to say). */
bool sweep_answer_find(const struct sweep *sw, int i2, struct sweep_answer *out);
/** Who governs: a criterion's short name ("deck_acc"), an outcome's, or "none". */
const char *sweep_answer_who(const struct mg_allowed *a);
/** "allowed v 370.7 km/h: deck_acc reaches 100 %" and the like, in buf. */
void sweep_answer_text(const struct mg_allowed *a, const char *key, const char *unit, char *buf,
                       size_t len);

#endif
