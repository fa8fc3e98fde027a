/*
 * Fuzz target for the scene parser and the --set parser (src/scene).
 *
 * Input: scene text, optionally followed by a line "%%" and then one
 * "section.key=value" override per line, as `--set` would pass them.  The
 * target asserts what must hold for every input, not just "no crash":
 *
 *   - every diagnostic is terminated, says where it came from, and is
 *     printable text (no control bytes, no broken UTF-8 from the input);
 *   - every parameter ends inside its declared range (a bad value is never
 *     taken), every list inside its capacity;
 *   - a scene that passes mg_scene_check() derives finite, positive figures
 *     and a cost within the enforced limits, and its written text reads back
 *     to the same scene, bit for bit (the writer and reader agree);
 *   - each parameter's text form reads back to the same value.
 *
 * Built two ways (tests/fuzz/meson.build): with -fsanitize=fuzzer for
 * libFuzzer, and with replay.c's main() for the normal test suite, which
 * runs the seed corpus and every input that ever crashed it.
 */
#include "fuzz_util.h"
#include "harness.h"
#include "mg.h"
#include "params.h"
#include "scene_io.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Inputs longer than this are cut: the parser is line-based, and a bigger
 * input only makes each execution slower, not the search wider. */
enum { MAX_INPUT = 1 << 16 };

#define require(cond)                                                                              \
	do {                                                                                       \
		if (!(cond)) {                                                                     \
			fprintf(stderr, "fuzz_scene: %s:%d: failed: %s\n", __FILE__, __LINE__,     \
			        #cond);                                                            \
			abort();                                                                   \
		}                                                                                  \
	} while (0)

static bool in_range(const struct mg_param *p, double v)
{
	if (isnan(v))
		return (p->flags & (MG_P_AUTO | MG_P_NONE)) != 0;
	if (!isfinite(v))
		return false;
	if (p->flags & MG_P_GT_MIN)
		return v > p->min && v <= p->max;
	return v >= p->min && v <= p->max;
}

/* Every field is a value the parser may accept. */
static void check_ranges(const struct mg_scene *s)
{
	for (int i = 0; i < mg_param_count; i++) {
		const struct mg_param *p = &mg_params[i];
		const char *f = (const char *)s + p->offset;
		switch (p->kind) {
		case MG_KIND_REAL: require(in_range(p, *(const double *)f)); break;
		case MG_KIND_INT:
		case MG_KIND_ENUM: require(in_range(p, *(const int *)f)); break;
		case MG_KIND_BOOL:
		case MG_KIND_SEED: break;
		case MG_KIND_PATH: require(memchr(f, '\0', MG_PATH_LEN) != NULL); break;
		case MG_KIND_LIST: {
			const struct mg_list *l = (const void *)f;
			require(l->n >= 0 && l->n <= MG_MAX_SPANS + 1);
			for (int j = 0; j < l->n; j++)
				require(in_range(p, l->v[j]));
			break;
		}
		}
	}
}

/* Whether a message names the scene ("fuzz...") or an override ("--set"). */
static bool of_scene(const char *text)
{
	return strncmp(text, "fuzz", 4) == 0 || strncmp(text, "--set", 5) == 0;
}

/* Messages name the scene or an override; a profile file's own ("FILE:LINE: what", M-4.6)
 * come before the scene's irregularity.file line that says it was refused. */
static void check_diags(const struct mg_diags *d)
{
	require(d->n >= 0 && d->n <= MG_DIAGS_MAX && d->dropped >= 0);
	for (int i = 0; i < d->n; i++) {
		require(memchr(d->text[i], '\0', MG_DIAG_LEN) != NULL);
		require(printable_utf8(d->text[i]));
		if (of_scene(d->text[i]))
			continue;
		bool said = false;
		for (int j = i + 1; j < d->n && !said; j++)
			said = of_scene(d->text[j]) && strstr(d->text[j], "irregularity.file: ");
		require(said || d->n == MG_DIAGS_MAX);
	}
}

/* A scene without problems: derived figures are sane, and it writes and reads back whole. */
static void check_good_scene(const struct mg_scene *s)
{
	struct mg_derived d;
	mg_derive(s, &d);
	require(isfinite(d.t_end) && d.t_end > 0.0 && d.n_steps >= 1);
	require(isfinite(d.kp) && isfinite(d.ki) && isfinite(d.kappa0) && d.kappa0 > 0.0);
	struct mg_cost cost = mg_scene_cost(s);
	require(cost.bytes <= MG_LIMIT_BYTES && cost.seconds <= MG_LIMIT_SECONDS);

	char *text = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&text, &len);
	require(f != NULL);
	require(mg_scene_write_stream(f, s) == 0);
	fclose(f);
	struct mg_scene back = mg_scene_default();
	struct mg_diags diags;
	mg_diags_init(&diags);
	int errors = mg_scene_read_string(text, "fuzz-written", &back, &diags);
	if (errors) {
		for (int i = 0; i < diags.n; i++)
			fprintf(stderr, "%s\n", diags.text[i]);
		fprintf(stderr, "--- written text:\n%s", text);
	}
	require(errors == 0);
	for (int i = 0; i < mg_param_count; i++) {
		if (!mg_same_param(s, &back, &mg_params[i]))
			fprintf(stderr, "fuzz_scene: %s.%s differs after write + read\n",
			        mg_params[i].section, mg_params[i].key);
		require(mg_same_param(s, &back, &mg_params[i]));
	}
	free(text);
}

/* Each parameter's text reads back to the same value (as the explorer's edit rows use it). */
static void check_text_forms(const struct mg_scene *s)
{
	for (int i = 0; i < mg_param_count; i++) {
		const struct mg_param *p = &mg_params[i];
		char buf[4096], why[256];
		mg_param_get_text(s, p, buf, sizeof buf);
		struct mg_scene back = *s;
		int rc = mg_param_set_text(&back, p, buf, why, sizeof why);
		if (rc)
			fprintf(stderr, "fuzz_scene: %s.%s = '%s': %s\n", p->section, p->key, buf,
			        why);
		require(rc == 0);
		require(mg_same_param(s, &back, p));
	}
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size > MAX_INPUT)
		size = MAX_INPUT;
	char *text = malloc(size + 1);
	require(text != NULL);
	memcpy(text, data, size);
	text[size] = '\0';

	/* the scene part ends at a line "%%"; overrides follow, one per line */
	char *sets = NULL;
	if (strncmp(text, "%%\n", 3) == 0) {
		text[0] = '\0';
		sets = text + 3;
	} else {
		char *mark = strstr(text, "\n%%\n");
		if (mark) {
			mark[1] = '\0';
			sets = mark + 4;
		}
	}

	struct mg_scene scene = mg_scene_default();
	struct mg_diags diags;
	mg_diags_init(&diags);
	mg_scene_read_string(text, "fuzz", &scene, &diags);
	check_diags(&diags);
	check_ranges(&scene);

	for (char *line = sets; line && *line;) {
		char *end = strchr(line, '\n');
		if (end)
			*end = '\0';
		mg_diags_init(&diags);
		mg_scene_set(&scene, line, "--set", &diags);
		check_diags(&diags);
		check_ranges(&scene);
		line = end ? end + 1 : NULL;
	}

	struct mg_problem problems[8];
	if (mg_scene_check(&scene, problems, 8) == 0) {
		check_good_scene(&scene);
		check_text_forms(&scene);
	}
	free(text);
	return 0;
}
