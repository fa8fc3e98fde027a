/* The layout of a sweep's CSV file (sweep_file.h). */
#include "sweep_file.h"

#include "sweep.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>

bool mg_sweep_ident_parse(const char *line, struct mg_sweep_ident *f)
{
	memset(f, 0, sizeof *f);
	int used = 0;
	if (sscanf(line, MG_SWEEP_IDENT "%ld shard=%d/%d id=%16" SCNx64 " params=%16" SCNx64 "%n",
	           &f->runs, &f->shard_k, &f->shard_n, &f->id, &f->params, &used) != 5 ||
	    used == 0)
		return false;
	f->rest = line + used;
	return f->runs >= 1 && f->runs <= MG_SWEEP_MAX_RUNS && f->shard_n >= 1 && f->shard_k >= 1 &&
	       f->shard_k <= f->shard_n;
}

uint64_t mg_sweep_row_check(uint64_t id, const char *text, size_t len)
{
	char hex[17];
	snprintf(hex, sizeof hex, "%016" PRIx64, id);
	return mg_fnv1a(mg_fnv1a(MG_FNV_START, hex, 16), text, len);
}

int mg_sweep_fields(const char *line)
{
	int n = 1;
	for (const char *p = line; *p; p++)
		n += *p == ',';
	return n;
}

const char *mg_sweep_row_verify(const char *line, uint64_t id, int fields, char *why, size_t len)
{
	int n = mg_sweep_fields(line);
	if (n != fields) {
		snprintf(why, len, "not a whole row of this sweep (%d fields, the header has %d)",
		         n, fields);
		return why;
	}
	const char *comma = strrchr(line, ',');
	char want[17];
	snprintf(want, sizeof want, "%016" PRIx64,
	         mg_sweep_row_check(id, line, comma ? (size_t)(comma - line) : 0));
	if (!comma || strcmp(comma + 1, want) != 0)
		return "its check is not that of its text (the row was edited, damaged, or written "
		       "by another sweep)";
	return NULL;
}
