/*
 * Saving into a scene file as a person edits it (mg_scene_edit_text,
 * mg_scene_save): the changed keys only, every other byte kept.  Each case
 * gives the whole expected text, compared byte for byte, and reads it back.
 */
#include "harness.h"
#include "params.h"
#include "scene_io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static bool same_scene(const struct mg_scene *a, const struct mg_scene *b)
{
	for (int i = 0; i < mg_param_count; i++)
		if (!mg_same_param(a, b, &mg_params[i])) {
			printf("#  differs: %s\n", mg_params[i].name);
			return false;
		}
	return true;
}

/* text read over the defaults, then the assignments made: the scene to save */
static struct mg_scene edited(const char *text, const char *const sets[], int n)
{
	struct mg_scene s = mg_scene_default();
	struct mg_diags d;
	mg_diags_init(&d);
	int errors = mg_scene_read_string(text, "case", &s, &d);
	for (int i = 0; i < n; i++)
		errors += mg_scene_set(&s, sets[i], "test", &d);
	for (int i = 0; i < d.n; i++)
		printf("#  %s\n", d.text[i]);
	mg_check(errors == 0, "the case reads and its edits are accepted");
	return s;
}

/* the text edited to say the scene is want, byte for byte, and reads back as the scene */
static void check_edit(const char *what, const char *text, const char *const sets[], int n,
                       const char *want, int want_changed)
{
	struct mg_scene s = edited(text, sets, n);
	char err[600] = "";
	int changed = -1;
	char *got = mg_scene_edit_text(text, "case", &s, &changed, err, sizeof err);
	if (!mg_check(got != NULL, "%s: edited (%s)", what, got ? "ok" : err))
		return;
	if (!mg_check(strcmp(got, want) == 0, "%s: the text is the expected one, byte for byte",
	              what))
		mg_note("--- got:\n%s--- want:\n%s---\n", got, want);
	mg_check(changed == want_changed, "%s: %d keys edited (got %d)", what, want_changed,
	         changed);
	struct mg_scene back = mg_scene_default();
	struct mg_diags d;
	mg_diags_init(&d);
	mg_check(mg_scene_read_string(got, "back", &back, &d) == 0 && same_scene(&back, &s),
	         "%s: reads back as the edited scene", what);
	free(got);
}

static const char user_text[] = "; a user's scene: comments stay\n"
                                "# and this one\n"
                                "\n"
                                "[guideway]\n"
                                "spans   =   12      ; twelve spans\n"
                                "span_length=25 m\n"
                                "  mass = 3.76 t/m\n"
                                "\n"
                                "[vehicle]\n"
                                "gap = 15 mm ; the paper's h0\n"
                                "current = 25 A\n"
                                "\n"
                                "; the run\n"
                                "[run]\n"
                                "speed = 400 km/h\n";

static const char user_want[] = "; a user's scene: comments stay\n"
                                "# and this one\n"
                                "\n"
                                "[guideway]\n"
                                "spans   =   10      ; twelve spans\n"
                                "span_length=25 m\n"
                                "  mass = 3.76 t/m\n"
                                "\n"
                                "[vehicle]\n"
                                "gap = 20 mm ; the paper's h0\n"
                                "current = 25 A\n"
                                "resistance = 2 Ohm\n"
                                "\n"
                                "; the run\n"
                                "[run]\n"
                                "speed = 400 km/h\n";

static const char *const user_sets[] = {"guideway.spans=10", "vehicle.gap=20 mm",
                                        "vehicle.resistance=2 Ohm"};

static void test_in_place(void)
{
	check_edit("comments, blank lines, odd spacing, a key added", user_text, user_sets, 3,
	           user_want, 3);
	check_edit("nothing changed: the same bytes", user_text, NULL, 0, user_text, 0);
	/* CRLF kept; a list over three lines becomes one, the comment among them kept; a
	 * key of a section the file lacks goes into a new section at the end; no final
	 * line end */
	static const char list_text[] = "[guideway]\r\n"
	                                "spans = 2\r\n"
	                                "[settlement]\r\n"
	                                "profile = list\r\n"
	                                "supports = 0 mm, ; three supports\r\n"
	                                "    ; the middle one\r\n"
	                                "    5 mm,\r\n"
	                                "    0 mm\r\n"
	                                "# end";
	static const char list_want[] = "[guideway]\r\n"
	                                "spans = 2\r\n"
	                                "[settlement]\r\n"
	                                "profile = list\r\n"
	                                "supports = 0 mm, 7 mm, 0 mm ; three supports\r\n"
	                                "    ; the middle one\r\n"
	                                "# end\r\n"
	                                "\r\n"
	                                "[run]\r\n"
	                                "speed = 450 km/h\r\n";
	static const char *const list_sets[] = {"settlement.supports=0 mm, 7 mm, 0 mm",
	                                        "run.speed=450 km/h"};
	check_edit("CRLF, a list, a new section", list_text, list_sets, 2, list_want, 2);
	/* a key right after its '=' with a comment and no value is not read as its value */
	static const char bare_text[] = "[vehicle]\ngap=15mm\ncurrent =\t25 A\t; amps\n";
	static const char bare_want[] = "[vehicle]\ngap=30 mm\ncurrent =\t30 A\t; amps\n";
	static const char *const bare_sets[] = {"vehicle.gap=30 mm", "vehicle.current=30 A"};
	check_edit("no blanks around '=', a tab before the comment", bare_text, bare_sets, 2,
	           bare_want, 2);
}

/* a list longer than any one value's text (201 supports): its last value alone changed */
static void test_long_list(void)
{
	static char text[4096], set[4096];
	int n = snprintf(text, sizeof text,
	                 "[guideway]\nspans = 200\n[settlement]\nprofile = list\n"
	                 "supports = 0 mm,");
	int m = snprintf(set, sizeof set, "settlement.supports=0 mm");
	for (int i = 1; i <= 200; i++) {
		n += snprintf(text + n, sizeof text - (size_t)n, "%s%d mm%s",
		              i % 10 ? " " : "\n    ", i, i < 200 ? "," : "\n");
		m += snprintf(set + m, sizeof set - (size_t)m, ", %d mm", i < 200 ? i : 250);
	}
	const char *const sets[] = {set};
	struct mg_scene s = edited(text, sets, 1);
	char err[600] = "";
	int changed = -1;
	char *got = mg_scene_edit_text(text, "long", &s, &changed, err, sizeof err);
	mg_check(got && changed == 1, "201 supports, the last changed: 1 key edited (got %d) %s",
	         changed, err);
	struct mg_scene back = mg_scene_default();
	struct mg_diags d;
	mg_diags_init(&d);
	mg_check(got && mg_scene_read_string(got, "back", &back, &d) == 0 && same_scene(&back, &s),
	         "201 supports: reads back as the edited scene");
	free(got);
}

/* mg_scene_save: the file replaced by its edited text, and nothing else left in its folder */
static void test_save_file(void)
{
	char dir[] = "/tmp/mg_scene_edit_XXXXXX";
	if (!mkdtemp(dir)) {
		mg_skip("no temporary folder");
		return;
	}
	char path[128], other[128];
	snprintf(path, sizeof path, "%s/user.scene", dir);
	snprintf(other, sizeof other, "%s/copy.scene", dir);
	FILE *f = fopen(path, "w");
	fputs(user_text, f);
	fclose(f);
	struct mg_scene s = edited(user_text, user_sets, 3);
	char err[600] = "";
	int changed = 0;
	mg_check(mg_scene_save(path, path, &s, &changed, err, sizeof err) == 0 && changed == 3,
	         "save over its own file (%s)", *err ? err : "ok");
	mg_check(mg_scene_save(path, other, &s, NULL, err, sizeof err) == 0,
	         "save to another name (%s)", *err ? err : "ok");
	const char *const files[] = {path, other};
	for (int k = 0; k < 2; k++) {
		char buf[4096] = "";
		f = fopen(files[k], "r");
		size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
		if (f)
			fclose(f);
		buf[n] = '\0';
		mg_check(strcmp(buf, user_want) == 0, "%s: the expected text, byte for byte",
		         files[k]);
		struct mg_scene back = mg_scene_default();
		struct mg_diags d;
		mg_diags_init(&d);
		mg_check(mg_scene_read(files[k], &back, &d) == 0 && same_scene(&back, &s),
		         "%s: reads back as the edited scene", files[k]);
		unlink(files[k]);
	}
	mg_check(rmdir(dir) == 0, "no temporary file left beside them");
}

int main(void)
{
	test_in_place();
	test_long_list();
	test_save_file();
	return mg_check_done();
}
