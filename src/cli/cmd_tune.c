/* maglev tune: Ziegler-Nichols gains from the poles and by simulation (docs/model.md sec. 5.6). */
#include "cli.h"
#include "output.h"
#include "params.h"
#include "scene_io.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Table 3 of the paper, for the vehicles it names. */
static const struct {
	double gap, k_cr, t_cr, kp, ki;
	const char *name;
} table3[] = {
	{0.015, 0.055, 0.12, 0.025, 0.25, "MG-1"},
	{0.030, 0.095, 0.15, 0.043, 0.34, "MG-2"},
};

static void print_result(const char *how, const struct mg_scene *s, const struct mg_tune *t)
{
	bool pi = s->controller.law == MG_LAW_FLUX_PI;
	printf("%-14s ", how);
	if (!t->found) {
		printf("%s\n", t->why);
		return;
	}
	printf("K_cr = %.4g %s, T_cr = %.4g s", t->k_cr, pi ? "V*m/A" : "1/m", t->t_cr);
	if (pi)
		printf("  ->  Kp = %.4g V*m/A, Ki = %.4g V*m/(A*s)\n", t->kp, t->ki);
	else
		printf("  ->  gap_gain = %.4g 1/m, rate_gain = %.4g s/m\n", t->gap_gain, t->rate_gain);
}

/*
 * Sets "key = value" in section [controller] of a scene file, keeping every
 * other line (comments included): replaces the key's line, or adds it after
 * the section header, or appends the section.  Written whole or not at all.
 */
static bool write_gains(const char *path, const char *const keys[], const char *const values[],
                        int n)
{
	FILE *in = fopen(path, "r");
	if (!in) {
		fprintf(stderr, "maglev tune: %s: cannot open: %s\n", path, strerror(errno));
		return false;
	}
	char err[512];
	struct mg_out out;
	mg_catch_interrupts(); /* a Ctrl-C now lets the file be finished, never half replaced */
	if (!mg_out_open(&out, path, err, sizeof err)) {
		fprintf(stderr, "maglev tune: %s\n", err);
		fclose(in);
		return false;
	}
	bool done[8] = {false}, in_section = false, seen_section = false;
	char *line = NULL;
	size_t cap = 0;
	while (getline(&line, &cap, in) > 0) {
		const char *p = line + strspn(line, " \t");
		if (*p == '[') {
			if (in_section) /* leaving [controller]: add what it lacked */
				for (int i = 0; i < n; i++)
					if (!done[i]) {
						fprintf(out.f, "%s = %s\n", keys[i], values[i]);
						done[i] = true;
					}
			in_section = strncmp(p, "[controller]", 12) == 0;
			seen_section = seen_section || in_section;
			fputs(line, out.f);
			continue;
		}
		bool replaced = false;
		for (int i = 0; i < n && in_section; i++) {
			size_t len = strlen(keys[i]);
			if (strncmp(p, keys[i], len) == 0 && strchr(" \t=", p[len])) {
				fprintf(out.f, "%s = %s ; maglev tune\n", keys[i], values[i]);
				done[i] = replaced = true;
			}
		}
		if (!replaced)
			fputs(line, out.f);
	}
	free(line);
	fclose(in);
	if (!seen_section)
		fputs("\n[controller]\n", out.f);
	for (int i = 0; i < n; i++)
		if (!done[i])
			fprintf(out.f, "%s = %s ; maglev tune\n", keys[i], values[i]);
	if (!mg_out_close(&out, true, err, sizeof err)) {
		fprintf(stderr, "maglev tune: %s\n", err);
		return false;
	}
	return true;
}

int mg_cmd_tune(int argc, char **argv)
{
	struct mg_scene_args args = {0};
	bool write = false;
	const char *method = "both";
	for (int i = 1; i < argc; i++) {
		int took = mg_take_set(&args, argc, argv, &i);
		if (took < 0)
			return MG_EXIT_USAGE;
		if (took)
			continue;
		if (strcmp(argv[i], "--write") == 0) {
			write = true;
		} else if (strcmp(argv[i], "--method") == 0 && i + 1 < argc) {
			method = argv[++i];
			if (strcmp(method, "poles") && strcmp(method, "sim") && strcmp(method, "both")) {
				fprintf(stderr, "maglev tune: --method: poles, sim or both (got %s)\n", method);
				return MG_EXIT_USAGE;
			}
		} else if (argv[i][0] == '-' || args.path) {
			fprintf(stderr, "usage: maglev tune SCENE [--set k=v ...] [--method poles|sim|both] "
			                "[--write]\n");
			return MG_EXIT_USAGE;
		} else {
			args.path = argv[i];
		}
	}
	if (!args.path) {
		fprintf(stderr, "usage: maglev tune SCENE [--set k=v ...] [--method poles|sim|both] "
		                "[--write]\n");
		return MG_EXIT_USAGE;
	}
	struct mg_scene s;
	int rc = mg_load_scene(&args, &s);
	if (rc)
		return rc;
	if (write && args.n_sets > 0) {
		/* the gains would be tuned for the scene with its overrides, but only
		 * the gains would be saved: a file whose other keys disagree with them */
		fprintf(stderr, "maglev tune: --write saves the gains into %s, not the --set overrides "
		                "they were tuned with: save the scene first (maglev check %s --set ... "
		                "--write my.scene), then tune my.scene --write\n",
		        args.path, args.path);
		return MG_EXIT_USAGE;
	}
	if (write && args.installed) { /* before the runs, not after */
		fprintf(stderr, "maglev tune: %s is an installed scene: tune a copy of it (cp %s "
		                "my.scene)\n",
		        args.path, args.path);
		return MG_EXIT_USAGE;
	}
	if (write) { /* an unwritable scene fails before the tuning runs, not after */
		char err[512];
		struct mg_out probe;
		if (!mg_out_open(&probe, args.path, err, sizeof err)) {
			fprintf(stderr, "maglev tune: %s\n", err);
			return MG_EXIT_IO;
		}
		mg_out_close(&probe, false, NULL, 0);
	}
	bool pi = s.controller.law == MG_LAW_FLUX_PI;
	printf("Ziegler-Nichols ultimate gain for %s: raise %s until the loop first oscillates "
	       "steadily\n",
	       pi ? "flux-pi" : "flux-gap",
	       pi ? "Kp with Ki = 0" : "the gap gain a_p with a_d = 0 (flux PI as set)");
	printf("rule: %s\n\n",
	       pi ? "Kp = 0.45 K_cr, Ki = 0.54 K_cr / T_cr (Z-N PI, as in the paper)"
	          : "a_p = 0.6 K_cr, a_d = a_p T_cr / 8 (Z-N PID without the integral)");
	struct mg_tune by_poles = {0}, by_sim = {0};
	bool use_poles = strcmp(method, "sim") != 0, use_sim = strcmp(method, "poles") != 0;
	if (use_poles) {
		enum mg_status st = mg_tune_by_poles(&s, &by_poles);
		if (st != MG_OK) {
			fprintf(stderr, "maglev tune: %s\n", mg_status_str(st));
			return MG_EXIT_IO;
		}
		print_result("from poles:", &s, &by_poles);
		if (!pi && by_poles.k_min > 0.0)
			printf("%-14s below a_p = %.4g 1/m the magnets cannot hold the vehicle at all "
			       "(docs/model.md sec. 5.2)\n",
			       "", by_poles.k_min);
	}
	if (use_sim) {
		enum mg_status st = mg_tune_by_simulation(&s, &by_sim);
		if (st != MG_OK) {
			fprintf(stderr, "maglev tune: %s\n", mg_status_str(st));
			return MG_EXIT_IO;
		}
		print_result("by simulation:", &s, &by_sim);
		printf("%-14s (one span at 600 km/h, smooth, %d runs; steady: successive peaks of the "
		       "control error of magnet 1 in ratio 1)\n",
		       "", by_sim.runs);
	}
	if (use_poles && use_sim && by_poles.found && by_sim.found)
		printf("\nagreement      K_cr %+.2f %%, T_cr %+.2f %% (simulation against poles; the "
		       "poles see a rigid guideway)\n",
		       100 * (by_sim.k_cr / by_poles.k_cr - 1), 100 * (by_sim.t_cr / by_poles.t_cr - 1));
	if (pi)
		for (size_t i = 0; i < sizeof table3 / sizeof table3[0]; i++)
			if (fabs(s.vehicle.gap - table3[i].gap) < 1e-9)
				printf("\npaper, Table 3 (%s): K_cr = %g, T_cr = %g s -> Kp = %g, Ki = %g.\n"
				       "  With the physical gap sign the flux-only loop has no crossing to "
				       "find: the paper's\n  values are shown beside, not reproduced "
				       "(docs/model.md sec. 5.2).\n",
				       table3[i].name, table3[i].k_cr, table3[i].t_cr, table3[i].kp, table3[i].ki);

	const struct mg_tune *t = use_poles && by_poles.found ? &by_poles : &by_sim;
	if (write) {
		if (!t->found) {
			fprintf(stderr, "maglev tune: nothing written: no Z-N gains were found\n");
			return MG_EXIT_USAGE;
		}
		char v0[64], v1[64];
		const char *keys[2], *values[2] = {v0, v1};
		if (pi) {
			keys[0] = "kp";
			keys[1] = "ki";
			snprintf(v0, sizeof v0, "%.6g V*m/A", t->kp);
			snprintf(v1, sizeof v1, "%.6g V*m/(A*s)", t->ki);
		} else {
			keys[0] = "gap_gain";
			keys[1] = "rate_gain";
			snprintf(v0, sizeof v0, "%.6g 1/m", t->gap_gain);
			snprintf(v1, sizeof v1, "%.6g s/m", t->rate_gain);
		}
		if (!write_gains(args.path, keys, values, 2))
			return MG_EXIT_IO;
		printf("\nwrote %s = %s, %s = %s into [controller] of %s (%s)\n", keys[0], v0, keys[1],
		       v1, args.path, t == &by_poles ? "from the poles" : "from simulation");
	}
	return MG_EXIT_OK;
}
