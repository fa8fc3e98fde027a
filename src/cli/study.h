/*
 * maglev study yau2009's shared state: the paper's cases (yau2009.h), the study's runs
 * and its files; cmd_study.c runs sec. 6.1-6.2 and writes the report, study_speed.c
 * sec. 6.3-6.4 and the conclusions, study_files.c keeps the names and the files (also those of
 * study vbi, study_vbi.c and study_vbi_accel.c).  Private to the command line.
 */
#ifndef MG_STUDY_H
#define MG_STUDY_H

#include "cli.h"
#include "output.h"
#include "pool.h"
#include "yau2009.h"

#include <stdio.h>

/* the paper's cases, defined once in the core (yau2009.h) */
enum {
	V_MIN = MG_Y09_KMH_MIN,
	V_MAX = MG_Y09_KMH_MAX,
	V_STEP = MG_Y09_KMH_STEP,
	N_SPEEDS = MG_Y09_SPEEDS
};
enum { MG1, MG2, N_VEH };
enum { PAPER = MG_Y09_PAPER, PRINTED = MG_Y09_PRINTED, GAP = MG_Y09_GAP, N_LAW = MG_Y09_LAWS };
enum { FLAT = MG_Y09_FLAT, SETTLED = MG_Y09_SETTLED, N_SET = MG_Y09_SETS };

extern const char *const mg_study_veh_name[N_VEH]; /* "MG-1", "MG-2" */
/* The controllers a study compares: the paper's law with the physical gap
 * sign, the same with the sign as printed in Eq. 6, and flux-gap (sec. 5). */
struct law {
	const char *name; /* in report.md */
	const char *tag;  /* in CSV column names */
	const char *file; /* in CSV file names */
};
extern const struct law mg_study_laws[N_LAW];

enum { MAX_FILES = 12 };

struct study {
	const char *dir;
	struct mg_scene veh[N_VEH];
	struct mg_job *jobs; /* [veh][law][set][speed] */
	struct mg_job *held; /* [set][speed]: MG-1 with MG-2's gap, its auto gains held */
	double wall;
	int threads;
	struct mg_out files[MAX_FILES]; /* the CSV files, committed together (commit_files) */
	int n_files;
	char input[N_VEH + 1][4096]; /* the scenes read, as found (no output may be one) */
};

static inline struct mg_job *job(struct study *st, int v, int l, int s, int i)
{
	return &st->jobs[((v * N_LAW + l) * N_SET + s) * N_SPEEDS + i];
}

/** A CSV file name in the study's folder, open under a temporary name (committed with
 * the others); NULL if it could not be (said). */
FILE *mg_study_open_csv(struct study *st, const char *name);
/** Whether f, one of the study's CSV files, has been written whole so far (said if not). */
bool mg_study_written(struct study *st, FILE *f);
/** Whether path, an output of the study, is one of the scenes it reads (said: true). */
bool mg_study_is_input(const struct study *st, const char *path);
/** Commits every CSV (commit) or removes them; false with the reason printed if one failed. */
bool mg_study_close_files(struct study *st, bool commit);

/** Sec. 6.3 or 6.4's CSV (set FLAT or SETTLED): each speed, every vehicle and law. */
bool mg_study_speed_csv(struct study *st, int set, const char *name);
/** Figs. 12 and 16 (av_max) or 13 and 15 (amax_departure) as one table each. */
bool mg_study_compare_csv(struct study *st, const char *name, bool departure);
/** Sec. 6.3 or 6.4's table in the report. */
void mg_study_speed_section(struct study *st, FILE *rep, int set);
/** The allowed speed of each vehicle and law of set (study_allowed.c, M-9.9) in report.md. */
void mg_study_allowed(struct study *st, FILE *rep, int set);
/** The paper's conclusions (1)-(5), each beside what the two controllers' runs give. */
void mg_study_conclusions(struct study *st, FILE *rep);

/* MG-1 against MG-2 with flux-gap's auto gains and with MG-1's held (study_gains.c, M-5.3). */
/** Runs MG-1's scene with MG-2's gap and MG-1's auto gains held, each set and speed, into
 * st->held (allocated; freed by the caller) on jobs threads; false if stopped or no memory. */
bool mg_study_gains_run(struct study *st, int jobs);
/** Its CSV: per speed, MG-1, MG-2 auto, MG-2 held: |a_v|, |a_b|, h_min, h_min / h0. */
bool mg_study_gains_csv(struct study *st, const char *name);
/** The report's section: the table at 100, 200, ... km/h and the means; csv its file. */
void mg_study_gains_section(struct study *st, FILE *rep, const char *csv);

/** maglev study vbi --out DIR (study_vbi.c): the textbook ladder against alpha, its CSV files,
 * figures and report.md in dir, on jobs threads (0: every core); an exit status. Its files go
 * through a struct study's (study_files.c), its one scene read in input[0]. */
int mg_study_vbi(const char *dir, int jobs);

/* study vbi's accelerating train (study_vbi_accel.c, docs/model.md M-9.6e): the force model
 * through v1 = f1 d at run.acceleration, beside constant-speed runs at each span's speed. */
enum { MG_VBI_ACCEL_SPANS = 64 };
struct vbi_accel {
	struct mg_scene route; /* the base scene's route, level, smooth, vehicle.model = force */
	int spans;             /* N, equal simple spans */
	double f1, d, v1;      /* the span's f1 (Hz), the load spacing (m), v1 = f1 d (m/s) */
	double v0, a, dist;    /* start speed m/s, acceleration m/s^2, D of M-1.2 (m) */
	double t_over[MG_VBI_ACCEL_SPANS]; /* s: the car's middle over span i's middle */
	double v_over[MG_VBI_ACCEL_SPANS]; /* m/s: the speed then, v0 + a t_over */
	struct mg_job *jobs; /* n_jobs of the study's: accelerating, each span's speed, v1 */
	int n_jobs;
};
/** Reads base's route and sets the speeds and n_jobs; false if it cannot (said). */
bool mg_vbi_accel_setup(struct vbi_accel *acc, const struct mg_scene *base);
/** Sets the n_jobs scenes from jobs (the study's array, kept in acc); false if one failed. */
bool mg_vbi_accel_jobs(struct vbi_accel *acc, struct mg_job *jobs);
/** vbi_accel.csv among the study's files: per span the speed, both peaks; false if not. */
bool mg_vbi_accel_csv(const struct vbi_accel *acc, struct study *st);
/** The report's section: the table per span and what the numbers say. */
void mg_vbi_accel_report(const struct vbi_accel *acc, FILE *rep);

#endif
