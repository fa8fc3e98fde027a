/* Expands params.def into the table of struct mg_param. */
#include "params.h"

#include <string.h>

const struct mg_param mg_params[] = {
#define MG_PARAM(sect, key, kind, field, si, show, def, min, max, flags, choices, help)            \
	{#sect, #key,  #sect "." #key, kind, offsetof(struct mg_scene, field), si, show, def, min, \
	 max,   flags, choices,        help},
#include "params.def"
#undef MG_PARAM
};

const int mg_param_count = (int)(sizeof mg_params / sizeof mg_params[0]);

double mg_param_number(const struct mg_scene *scene, const struct mg_param *p)
{
	const char *field = (const char *)scene + p->offset;
	if (p->kind == MG_KIND_INT) {
		int v;
		memcpy(&v, field, sizeof v);
		return v;
	}
	double v;
	memcpy(&v, field, sizeof v);
	return v;
}

/* Names of earlier versions, still read: old name, its key now. */
static const char *const aliases[][2] = {
    {"irregularity.a_v", "irregularity.roughness"}, /* a_v is the car body's acceleration */
};

const struct mg_param *mg_param_sweep_key(void)
{
	for (int i = 0; i < mg_param_count; i++)
		if (mg_params[i].flags & MG_P_SWEEP)
			return &mg_params[i];
	return NULL;
}

const char *mg_param_symbol(const struct mg_param *p, const char *fallback)
{
	if (!p || !(p->flags & MG_P_SWEEP))
		return fallback;
	const char *sp = strrchr(p->help, ' ');
	return sp ? sp + 1 : p->help;
}

const struct mg_param *mg_param_find(const char *name)
{
	for (size_t a = 0; a < sizeof aliases / sizeof aliases[0]; a++)
		if (strcmp(name, aliases[a][0]) == 0)
			name = aliases[a][1];
	for (int i = 0; i < mg_param_count; i++)
		if (strcmp(mg_params[i].name, name) == 0)
			return &mg_params[i];
	return NULL;
}
