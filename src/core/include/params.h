/* The parameter table (params.def) as data, for the scene reader, writer and explorer. */
#ifndef MG_PARAMS_H
#define MG_PARAMS_H

#include "mg.h"

#include <math.h>
#include <stddef.h>

enum mg_kind { MG_KIND_REAL, MG_KIND_INT, MG_KIND_ENUM, MG_KIND_BOOL, MG_KIND_SEED, MG_KIND_LIST };

enum {
	MG_P_AUTO = 1 << 0,   /* accepts "auto", stored as NAN */
	MG_P_GT_MIN = 1 << 1, /* strictly greater than min */
	MG_P_RIGID = 1 << 2,  /* accepts "rigid", stored as INFINITY */
};

struct mg_param {
	const char *section;
	const char *key;
	const char *name; /* "section.key" */
	enum mg_kind kind;
	size_t offset;         /* into struct mg_scene */
	const char *si_unit;   /* unit of the stored value */
	const char *show_unit; /* unit shown to people */
	double def, min, max;  /* SI */
	unsigned flags;
	const char *choices; /* "a|b|c" for enums */
	const char *help;
};

/* The number of parameters, at compile time, from the same table. */
enum {
	MG_N_PARAMS = 0
#define MG_PARAM(...) +1
#include "params.def"
#undef MG_PARAM
};

extern const struct mg_param mg_params[];
extern const int mg_param_count;

/** The entry for "section.key", or NULL. */
const struct mg_param *mg_param_find(const char *name);
/** The value of a REAL or INT parameter p of *scene as a double, in p's SI unit. */
double mg_param_number(const struct mg_scene *scene, const struct mg_param *p);

#endif
