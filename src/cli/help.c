/* maglev help: the one table every command's help, the usage and `COMMAND --help` come from. */
#include "help.h"
#include "cli.h"
#include "output.h"

#include <stdbool.h>
#include <string.h>

#ifndef MG_HAVE_RENDER
#define MG_HAVE_RENDER 0
#endif
#ifndef MG_HAVE_FIGURES
#define MG_HAVE_FIGURES 0
#endif
#ifndef MG_HAVE_TUI
#define MG_HAVE_TUI 0
#endif

enum { WIDTH = 79, OPT_COLUMN = 24 };

/* The exit codes (output.h); a command's help lists those it can give. */
enum {
	EX_OK = 1 << 0,
	EX_IO = 1 << 1,
	EX_USAGE = 1 << 2,
	EX_CONTACT = 1 << 3,
	EX_DIVERGED = 1 << 4,
	EX_LOST = 1 << 5,
	EX_INTERRUPTED = 1 << 6,
	EX_SIGNAL = 1 << 7, /* the explorer: 128 + the signal that ended it */
	EX_CRITERIA = 1 << 8,
};

static const struct {
	unsigned bit;
	int code;
	const char *brief; /* for the usage's one line */
	const char *meaning;
} exits[] = {
    {EX_OK, MG_EXIT_OK, "run completed",
     "completed: the run reached its end, or the command succeeded"},
    {EX_IO, MG_EXIT_IO, "output or internal failure",
     "an output file could not be written, or an internal failure"},
    {EX_USAGE, MG_EXIT_USAGE, "usage or input error",
     "bad command line or scene (every error is reported, compiler-style)"},
    {EX_CONTACT, MG_EXIT_CONTACT, "a magnet touched the rail",
     "the run ended because a magnet touched the rail (a result: reported with magnet, time, "
     "position and span)"},
    {EX_DIVERGED, MG_EXIT_DIVERGED, "the solver diverged",
     "the solver diverged (reported with the time and the unbalance)"},
    {EX_LOST, MG_EXIT_LOST, "levitation lost",
     "levitation lost: a gap opened to 4 h0 and the car dropped onto its skids"},
    {EX_CRITERIA, MG_EXIT_CRITERIA, "a criterion failed (run --strict)",
     "--strict: the run completed and a criterion of [criteria] failed (the verdict says "
     "which)"},
    {EX_INTERRUPTED, MG_EXIT_INTERRUPTED, "interrupted",
     "interrupted by Ctrl-C, SIGTERM or SIGHUP"},
    {EX_SIGNAL, 128, "ended by signal N (128+N)",
     "ended by signal N, as 128 + N: 129 SIGHUP, 130 Ctrl-C, 131 SIGQUIT, 143 SIGTERM (unsaved "
     "edits are autosaved first)"},
};

struct mg_help_option {
	const char *flag; /* as typed, with its value: "--every N"; a bare word is an argument */
	const char *text; /* meaning, unit, range, default */
};

struct mg_help {
	const char *name;
	const char *synopsis;    /* the arguments after "maglev NAME"; '\n' continues it */
	const char *summary;     /* one line, for the usage */
	const char *description; /* one paragraph */
	struct mg_help_option options[16];
	const char *examples[6];
	unsigned exits;    /* EX_* */
	const char *needs; /* NULL, or the part of the build the command needs */
	bool built;
};

/* the argument and the option of every command that reads a scene */
#define ARG_SCENE                                                                                  \
	{                                                                                          \
		"SCENE", "a scene file, or the name of an installed scene with or without .scene " \
		         "(maglev scenes lists them)"                                              \
	}
#define OPT_SET                                                                                    \
	{                                                                                          \
		"-s, --set section.key=value",                                                     \
		    "override one key of the scene, after the file (repeatable; also "             \
		    "--set=section.key=value); the value takes any unit of the key's dimension, "  \
		    "e.g. "                                                                        \
		    "run.speed=600km/h, and a bare number is SI; maglev params lists the keys"     \
	}

static const struct mg_help commands[] = {
    {"run",
     "SCENE [--set section.key=value ...] [--csv FILE]\n"
     "[--json FILE] [--every N] [--seeds N [--jobs N]] [--quiet] [--strict]",
     "run a scene: print the peak responses, write time histories (CSV) and the summary (JSON)",
     "Runs the vehicle of SCENE over its guideway and prints what the run was (guideway, each "
     "girder's f1, f3 and deck band from its own modes, vehicle, magnets, resolved controller "
     "gains), how it ended, and the peaks: car-body and frame acceleration, minimum gap, "
     "largest coil current and voltage, each with its time, the car's own front position and "
     "the other headline values at that instant; then ride comfort (ISO 2631-1 W_k rms and "
     "Sperling's W_z at the car body's middle and ends) and every span's peak mid-span "
     "deflection and deck acceleration (its girder's modes up to max(30 Hz, 1.5 f1, f3), EN "
     "1990 A2.4.4.2.1; the every-mode point-load value beside it), with the train's front "
     "position; last the verdict: each criterion of [criteria] (docs/model.md sec. 9.7) with its "
     "governing value over the cars or spans, limit, use in %, pass or FAIL, where and when, "
     "and the governing criterion. Bending moments (mode acceleration, docs/model.md M-6.9) "
     "and reactions are "
     "in the JSON: every span's mid-span moment, every support's moment and reaction. Files are "
     "written to a temporary name and renamed: an interrupted run writes "
     "nothing. An output that is the scene or its rail profile (irregularity.file), or "
     "that would replace a scene or a sweep's rows, is refused (exit 2) before the run; an "
     "earlier run's CSV or JSON is replaced.",
     {ARG_SCENE,
      OPT_SET,
      {"--csv FILE",
       "write the time history of every channel, a row per step, units in the header: t [s], "
       "x_front [m], car body and frame heave [m], pitch [rad] and their accelerations [m/s^2, "
       "rad/s^2], each magnet's gap [m], current [A], control error [A/m], voltage [V] and "
       "force [N], each span's mid-span deflection [m], deck acceleration [m/s^2], "
       "every-mode point-load acceleration [m/s^2] and bending moment [N*m]; after the rows, '#' "
       "lines: the scene, the "
       "outcome, each girder's f1, f3 and deck band, the scene as run"},
      {"--json FILE",
       "write the summary as JSON: derived values (f1 and the deck band of the girder with "
       "the lowest f1), each girder's (girders), the outcome, the peaks with their instants "
       "(x_train_front and the car's own x_car_front), ride comfort, every span's peaks "
       "(spans: mid-span moments, their static crossing and dynamic factors too), every "
       "support's moments, shears and reactions (supports) and each girder's largest moment "
       "along it (girder_moments); with run.acceleration, result.ended: how the run ended "
       "(left_route, stopped, t_end), when and where"},
      {"--every N", "keep every Nth step in the CSV, and always the last (a whole number >= 1; "
                    "default 1)"},
      {"--seeds N",
       "statistics over N random rails, irregularity.seed s to s + N - 1 (s the scene's; "
       "N 2 to 100000; irregularity.profile psd only): of each result's governing value "
       "(the worst car, span or support) the mean, sample sd (n - 1), the largest (the "
       "smallest for a lower bound such as gap_min) and the characteristic X_k = m + k_n s "
       "(m - k_n s for a lower bound), k_n = t_0.95,n-1 sqrt(1 + 1/n) of EN 1990 Annex D "
       "Table D1 (V_X unknown; none below 3 rails); the verdict judges X_k (the largest "
       "below 3), and per criterion how many rails fail it on their own and their seeds (JSON "
       "rails_failing); --json gives a statistics object, --csv per step each channel's ensemble "
       "NAME_mean and NAME_sd (docs/model.md sec. 9.8). The same numbers whatever --jobs"},
      {"--jobs N", "threads for --seeds, 1 to 1024 (default: every online core)"},
      {"-q, --quiet", "print nothing but the outcome of a run that did not complete"},
      {"--strict", "exit 6 when the run completed but a criterion of [criteria] failed, each "
                   "failed one named on stderr (the "
                   "verdict table ends every run's summary; without --strict a failed "
                   "criterion is a result, exit 0)"}},
     {"maglev run default",
      "maglev run default --set run.speed=600km/h --csv out.csv --json out.json",
      "maglev run yau2009-mg1      # the paper's own controller: contact, exit 3",
      "maglev run default --set run.acceleration=-20   # brakes: 'ended' says where it stopped",
      "maglev run default --set criteria.deck_acc=3.5m/s^2 --strict   # ballasted: exit 6",
      "maglev run default --seeds 20 --csv ens.csv   # 20 rails: mean, sd, largest, X_k"},
     EX_OK | EX_IO | EX_USAGE | EX_CONTACT | EX_DIVERGED | EX_LOST | EX_CRITERIA | EX_INTERRUPTED,
     NULL,
     true},

    {"check",
     "SCENE [--set section.key=value ...] [--write FILE]",
     "read and validate a scene; --write saves it complete, with every key",
     "Reads SCENE and the overrides, checks every key and how they fit together, and reports "
     "every error at once (FILE:LINE: section.key: reason); a good scene gives one line, the "
     "file's name and \"ok\". With irregularity.profile = file it reads the profile too "
     "(a bad one is refused at its line, then at the scene's irregularity.file line) and "
     "prints its samples, widest spacing, FNV-1a 64 checksum and the stretch the run reads "
     "(docs/model.md sec. 4.6).",
     {ARG_SCENE,
      OPT_SET,
      {"--write FILE", "write the scene with every key, by section, each after a comment with "
                       "its meaning and SI unit: maglev run of it gives the same run"}},
     {"maglev check my.scene", "maglev check default --set vehicle.gap=30mm --write full.scene"},
     EX_OK | EX_IO | EX_USAGE,
     NULL,
     true},

    {"sweep",
     "SCENE [--set ...]\n(--speed FROM:TO:STEP | --over section.key=FROM:TO:STEP[UNIT])\n"
     "[--over ...] [--seeds N] [--jobs N] [--shard K/N]\n"
     "[--csv FILE [--resume | --overwrite]] [--json FILE] [--hold-gains] [--quiet]",
     "peak responses and ride comfort over a range, one CSV row per run",
     "Runs SCENE at every point of a range of one numeric key, or of two crossed, on all "
     "cores, with a progress bar when stderr is a terminal. It writes one CSV row per run: the "
     "swept values, how the run ended, every peak with its time, position, and the gap and "
     "current at that instant, the minimum gap, ride comfort (W_k rms and W_z at the car "
     "body's middle and ends), the largest mid-span moment, the most hogging support moment "
     "and the largest reaction, every span's peak deck acceleration, elastic deflection and "
     "mid-span moments, every support's moments and reactions, each criterion's use in % "
     "(use_KEY [%], use_governing [%]: docs/model.md M-9.7), and last a check. Line 2, before "
     "the rows, names the sweep ('# maglev "
     "sweep runs=N shard=K/N id=H params=H over=... scene=...': params a hash of the resolved "
     "scene, id of that and the grid); each row's check is FNV-1a 64 of the id's 16 hex "
     "digits and the row's text before its last comma; '#' lines after the rows give their "
     "number, the analytic reference speeds inside the range, the gains --hold-gains held "
     "the limits ('# criteria:', SI, with the column each judges), the allowed speed (or "
     "swept key) where the first criterion first fails, interpolated on its use between the "
     "last passing and the first failing point, a contact or divergence failing at its point, "
     "or where it passes from when the range fails at its first point and passes later ('# "
     "allowed:', one per value of the other key of two; M-9.9), the passing windows ('# "
     "passes:', the key's unit first, SI in brackets), every band where each criterion fails "
     "('# fails:'), a line naming the reference speeds between two points farther apart "
     "than their resonance's half-power width 2 zeta v, to refine the step there (said on "
     "stderr too), "
     "and a note for a swept key that changes none of the accelerations, comfort and deck "
     "results by more than 0.1 % (said on stderr too, with why: the auto gains retune with "
     "it, docs/model.md M-5.3). A run that ends in contact "
     "is a row, not a failure. Ctrl-C or SIGTERM writes every finished row (exit 130); a "
     "write that fails (a full disk) stops the sweep and keeps its whole rows (exit 1); "
     "--resume continues either (without --csv nothing is kept: the rows were only shown). "
     "An output that is the scene or its rail profile (irregularity.file), or that would "
     "replace a scene, or a sweep's rows without --resume or --overwrite, is refused "
     "(exit 2) before any run; --json FILE is opened before the runs too. Its memory does not "
     "grow with the number of runs.",
     {ARG_SCENE,
      OPT_SET,
      {"--speed FROM:TO:STEP", "speeds in km/h: the same as --over run.speed=FROM:TO:STEPkm/h"},
      {"--over section.key=FROM:TO:STEP[UNIT]",
       "sweep a numeric key from FROM to TO (both included) in steps of STEP, in the key's "
       "display unit (maglev params) unless UNIT follows, e.g. vehicle.gap=0.01:0.03:0.005m; a "
       "second --over (or --speed) crosses the first, the first varying slowest; at most two"},
      {"--jobs N", "threads, 1 to 1024 (default: every online core)"},
      {"--seeds N",
       "each point on N random rails, irregularity.seed s to s + N - 1 (2 to 100000; "
       "irregularity.profile psd only), the point's runs spread over the pool: its row has "
       "rails_completed, rails_failing (the rails failing a criterion on their own) and per "
       "result column NAME its NAME_mean, NAME_sd (n - 1), NAME_max "
       "(the smallest for a lower bound) and NAME_char, the characteristic value of EN 1990 "
       "Annex D (docs/model.md sec. 9.8); seeds=N in the identity line (--resume and merge "
       "keep N); the same bytes whatever --jobs"},
      {"--shard K/N", "run only every Nth run from the Kth (1 <= K <= N), e.g. for a cluster's "
                      "job array; maglev merge joins the shards"},
      {"--csv FILE", "write the rows to FILE; - is standard output. Without --csv the CSV goes "
                     "to standard output when it is a pipe or a file; on a terminal a table "
                     "is printed instead, a line per run as it finishes, in 80 columns: the "
                     "swept values in their units, the outcome, the train's deck and car-body "
                     "accelerations [m/s^2], smallest gap [mm] and Sperling W_z (those the "
                     "model has) and the governing criterion's use in % (docs/model.md "
                     "M-9.7; over 100 fails)"},
      {"--resume", "continue the sweep whose CSV is --csv FILE (interrupted, killed, a full "
                   "disk, or a task run again): keep its finished rows, run only the missing "
                   "ones, and write the file an uninterrupted sweep writes. Every kept row is "
                   "verified (header, identity line, field count, check, shard, swept values) "
                   "or the file is refused with the reason; only a regular file is read, "
                   "bounded; FILE.tmp.PID.N left by a killed sweep is read too"},
      {"--overwrite", "replace --csv FILE (or --json FILE) though it holds an earlier "
                      "sweep's rows, which is otherwise refused ('FILE holds N rows of a "
                      "sweep: --resume continues it, --overwrite replaces it'); never a scene"},
      {"--json FILE", "write the sweep's answer as JSON: the axes, the limits, the allowed "
                      "value(s), the governing criterion, the failing bands and each point's "
                      "uses (a whole sweep: not with --shard)"},
      {"--hold-gains", "resolve the base scene's auto controller gains (Kp, Ki, a_p, a_d of "
                       "M-5.3) once and give them to every point, so that a gap, current or "
                       "mass sweep shows a fixed controller instead of one retuned at each "
                       "point; part of params=, so --resume never mixes the two"},
      {"-q, --quiet", "no progress bar and no closing summary on stderr (the note stays)"}},
     {"maglev sweep default --speed 100:700:10 --csv sweep.csv",
      "maglev sweep default --set run.speed=300km/h --over vehicle.gap=10:20:5 --hold-gains",
      "maglev sweep default --over vehicle.gap=10:30:5 --speed 300:600:50",
      "maglev sweep default --speed 100:700:10 --shard 3/8 --csv shard3.csv",
      "maglev sweep default --speed 100:700:10 --csv sweep.csv --resume",
      "maglev sweep default --speed 300:600:50 --seeds 20 --csv seeds.csv   # statistics"},
     EX_OK | EX_IO | EX_USAGE | EX_INTERRUPTED,
     NULL,
     true},

    {"merge",
     "OUT.csv SHARD.csv [SHARD.csv ...]",
     "join the shards of a sweep into the file one machine writes",
     "Joins the CSV files of maglev sweep --shard K/N, given in any order, into OUT.csv: byte "
     "for byte the file the whole sweep writes on one machine. Shards of another sweep or with "
     "other settings, and a set with runs missing, are refused.",
     {{"OUT.csv", "the file to write"},
      {"SHARD.csv", "the shards, each written by maglev sweep --shard K/N --csv"}},
     {"maglev merge sweep.csv shard*.csv"},
     EX_OK | EX_IO | EX_USAGE,
     NULL,
     true},

    {"poles",
     "SCENE [--set section.key=value ...]",
     "closed-loop poles about hovering rest on a rigid guideway",
     "Linearises the vehicle, its magnets and their controllers about hovering rest on a "
     "rigid, smooth guideway and prints every closed-loop pole: real part [1/s], imaginary "
     "part [rad/s], frequency [Hz], damping ratio and the motion it moves most; then whether "
     "the loop is stable (docs/model.md sec. 8). A train (train.cars > 1) is linearised whole, "
     "every car's states and the couplers between the bodies: C times as many poles as one car, "
     "each "
     "named by its car or cars (\"car 2 body heave\", \"cars 1-3 frame heave\") or, where the "
     "bodies move against each other, by the coupler it stretches (\"coupler 1 (cars 1-2)\").",
     {ARG_SCENE, OPT_SET},
     {"maglev poles default", "maglev poles yau2009-mg1    # the paper's law: unstable",
      "maglev poles transrapid-train    # 3 coupled cars: 72 poles, two coupler modes"},
     EX_OK | EX_IO | EX_USAGE,
     NULL,
     true},

    {"modes",
     "SCENE [--set ...] [--csv F.csv] [--out F.png]",
     "natural frequencies and mode shapes of every girder",
     "Prints each girder's natural frequencies f_n [Hz] (exact for a Bernoulli-Euler girder on "
     "rigid or elastic point supports, pinned, rotationally restrained or clamped "
     "(guideway.support_rotation), docs/model.md sec. 6.5), damping ratios (per-length or one "
     "ratio, guideway.damping_model, M-2.3) and a name for "
     "each shape (symmetric or antisymmetric where the girder is), girders alike listed once; "
     "the deck acceleration's EN 1990 band; and the reference speeds v = f_n D / i at which the "
     "magnet spacing, the car length and the span length meet the first modes. Supports are "
     "listed by runs of one stiffness (\"rigid x201\", \"rigid clamped\"). Long girders take "
     "seconds: once it "
     "has taken 1 s, a line on stderr, if it is a terminal, says which girder is being solved.",
     {ARG_SCENE,
      OPT_SET,
      {"--csv F.csv",
       "the shapes: girder, mode, f_n [Hz], x [m], phi [1/sqrt(kg)] (mass-normalised) and "
       "phi scaled to 1, at 40 uniform points on each span (its own length / 40 apart), "
       "each support once"},
      {"--out F.png", "a figure of girder 1's first six shapes (needs the figures, cairo)"}},
     {"maglev modes scenes/transrapid-train.scene",
      "maglev modes default --set guideway.continuous=2 --csv shapes.csv"},
     EX_OK | EX_IO | EX_USAGE,
     NULL,
     true},

    {"bode",
     "SCENE [--set ...] [--car C] [--magnet K] [--rigid] [--from F --to F --points N] "
     "[--csv F.csv] [--out F.png]",
     "the control loop's open-loop frequency response and stability margins",
     "Breaks the levitation loop of one magnet where the tuned gain acts (flux-pi: at its coil "
     "voltage; flux-gap: at the outer loop's flux reference), the other magnets' loops closed, "
     "in the linear model about hovering rest with the modes of the girder under the car "
     "(docs/model.md sec. 8.3), and prints its gain margins (how far the loop's gain may rise "
     "and fall before a closed-loop pole crosses the imaginary axis, and at what frequency), "
     "its phase margin and whether the closed loop is stable; then the same margins with "
     "every magnet's loop raised together, as maglev tune does (K_cr = the gain margin x the "
     "nominal gain). For a train the plant is the whole train with its couplers, the car "
     "asked for over the middle span; every loop together is every car's.",
     {ARG_SCENE,
      OPT_SET,
      {"--car C", "the car of that magnet, 1 (front) to train.cars (default 1); it stands over "
                  "the middle span"},
      {"--magnet K", "the magnet whose loop is broken, 1 (front) to K (default 1), of car C "
                     "(--car): any magnet of the train is --car C --magnet K"},
      {"--rigid", "a rigid guideway instead of the girder's modes"},
      {"--from F", "the lowest frequency of the response, Hz (default 0.01); 1e-4 Hz at least "
                   "(below it the loop is its static value)"},
      {"--to F", "the highest, Hz (default 1000); 1e5 Hz at most (above it the loop is 150 dB "
                 "down, where the model describes nothing)"},
      {"--points N", "frequencies, log-spaced, 2 to 100000 (default 400)"},
      {"--csv F.csv",
       "the response: f [Hz], log10 f, |L| (magnitude [1], gain_db [dB]), phase [deg] (unwrapped), "
       "Re L, Im L"},
      {"--out F.png", "one figure, .png, .svg or .pdf: the gain over the phase against f on a "
                      "log axis (needs the figures, cairo)"}},
     {"maglev bode default", "maglev bode default --magnet 4 --rigid --csv loop.csv",
      "maglev bode transrapid-train --car 2    # the middle car's magnet 1"},
     EX_OK | EX_IO | EX_USAGE,
     NULL,
     true},

    {"tune",
     "SCENE [--set ...] [--method poles|sim|both] [--write]",
     "Ziegler-Nichols ultimate gain from the poles and by simulation",
     "Finds the Ziegler-Nichols ultimate gain K_cr and period T_cr [s] of the scene's "
     "controller law and the gains they give: for flux-pi, Kp [V*m/A] and Ki [V*m/(A*s)] (K_cr "
     "raises Kp with Ki = 0); for flux-gap, the gap gain a_p [1/m] and rate gain a_d [s/m]. "
     "From the poles of the linearised loop and by simulation (one smooth span at 600 km/h), "
     "and how the two agree. For a train every magnet of every car has its gain raised "
     "together: the poles are the whole train's with its couplers, the simulation runs the "
     "train and watches magnet 1 of car 1.",
     {ARG_SCENE,
      OPT_SET,
      {"--method poles|sim|both", "from the poles only, by simulation only, or both (default "
                                  "both)"},
      {"--write", "write the gains into [controller] of the SCENE file itself, keeping its "
                  "other lines and comments (the gains from the poles if found, else from "
                  "simulation); exit 2 if none were found, if SCENE is an installed scene "
                  "(tune a copy), or with --set (the overrides would not be saved)"}},
     {"maglev tune default", "cp scenes/default.scene my.scene && maglev tune my.scene --write"},
     EX_OK | EX_IO | EX_USAGE,
     NULL,
     true},

    {"study",
     "yau2009|vbi --out DIR [--jobs N] | yau2009 --grid",
     "rerun the paper's Sec. 6, or the vehicle-bridge ladder: CSV, figures and report.md",
     "yau2009 reruns the numerical section of Yau (2009): the TR06 check, Ziegler-Nichols "
     "tuning, and the peak accelerations against speed from 100 to 700 km/h, with and without "
     "settlement, for the published controller (with the physical gap sign and as printed) and "
     "for flux-gap (732 runs); writes the CSV of every curve, the figures (when the figures are "
     "built) and report.md, which sets each of the paper's conclusions beside what this program "
     "finds, and shows MG-1 against MG-2 with flux-gap's auto gains (which retune with the gap) "
     "and with MG-1's gains held on MG-2's gap, as sweep --hold-gains holds them "
     "(mg1_mg2_gains.csv: a_v, a_b and h_min / h0). vbi runs the textbook ladder (vehicle.model = "
     "force, mass, sprung, ems) over alpha "
     "= v/(2 f1 L) = 0.025 to 0.9 on the default span and on a 2-span continuous girder, level "
     "and smooth, beside Fryba's single force on the undamped span (the program's runs and his "
     "series), and the force model accelerating (run.acceleration) from 0.6 to 1.4 times the "
     "first resonance v1 = f1 d over the default 12 spans beside constant-speed runs at each "
     "span's speed (docs/model.md sec. 9.6; 339 runs, seconds): vbi_span.csv and "
     "vbi_girder2.csv (each rung's dynamic factors of deflection and moment, the body "
     "accelerations, the contact), vbi_body_acc.csv, vbi_accel.csv (per span the speed over it, "
     "the accelerating and the constant-speed mid-span elastic deflection peaks), the figures "
     "and report.md (Fryba's table, what each rung adds, where mass and sprung lose contact, "
     "the resonance passed through). Outside the source tree a study reads the "
     "installed scenes. Ctrl-C or SIGTERM stops it without writing report.md or any CSV "
     "(exit 130).",
     {{"yau2009", "the paper's Sec. 6"},
      {"vbi", "the vehicle-bridge ladder against alpha, with Fryba's moving force and a train "
              "accelerating through a resonance"},
      {"--out DIR", "the folder to write into (made if missing)"},
      {"--jobs N", "threads (default: every online core)"},
      {"--grid", "yau2009: print the study's speed grid as sweep --speed takes it (100:700:10), "
                 "and stop"}},
     {"maglev study yau2009 --out study", "maglev study vbi --out ladder"},
     EX_OK | EX_IO | EX_USAGE | EX_INTERRUPTED,
     NULL,
     true},

    {"render",
     "SCENE (--out DIR | --video FILE.mp4) [--set ...] [--fps 30] [--size 1280x720]\n"
     "[--view side|follow|span|overview] [--span K] [--exaggerate N] [--slowmo 1]\n"
     "[--frames A:B] [--backend osmesa|egl] [--encoder-timeout 60]",
     "the run as PNG frames at fixed steps of simulated time, or as a video",
     "Runs SCENE and draws it as DIR/frame_00000.png ...: the guideway (girders on piers "
     "lowered by their settlement, bent by their mode shapes, each bearing as it holds the "
     "girder: pinned, restrained or clamped), the frame and car body, the magnets coloured by "
     "the gap criterion's use (criteria.gap_min h0 / h; by h / h0 without a limit), and a "
     "heads-up display whose charts keep one scale, the "
     "whole run's, in every frame (the scene is run once first). Frames are taken at fixed "
     "intervals of simulated time; the ffmpeg command that makes a video of them is printed "
     "at the end, quoted for the shell, or --video pipes them straight to ffmpeg. The same "
     "input gives byte-identical frames. Ctrl-C or SIGTERM keeps the whole frames written "
     "(exit 130); with --video it ends ffmpeg (SIGTERM, then SIGKILL 0.5 s on) and removes "
     "the unfinished video, within a second whatever ffmpeg is doing (--out as well keeps "
     "the frames).",
     {ARG_SCENE,
      {"--out DIR", "the folder for the frames, made if missing (its parent must exist)"},
      {"--video FILE", "FILE.mp4 (or .mkv, .mov) made by ffmpeg from the frames as they are "
                       "drawn, H.264 yuv420p; needs ffmpeg (apt-get install ffmpeg)"},
      OPT_SET,
      {"--fps N",
       "frames per second of the video, 0.01 to 1000 (default 30); at most 1e6 frames in all"},
      {"--size WxH", "frame size in px, 16 to 8192 a side (default 1280x720)"},
      {"--view side|follow|span|overview",
       "side: an elevation like the paper's Fig. 2; follow: a three-quarter view that tracks "
       "the car; span: the span under the car, cutting to the next as it crosses; overview: "
       "the whole route and its settlement bowl, orthographic (default side)"},
      {"--span K", "the span view on span K alone, the car in sight over all of it"},
      {"--exaggerate N", "vertical motion magnified N times, stated in every frame, 1 to "
                         "100000 (default 50; the overview's chosen to draw the run's largest "
                         "settlement or heave as 15 % of the frame's height, said)"},
      {"--slowmo N", "slow motion: each frame is 1/(fps N) s of the run, 0.001 to 1e6 (default "
                     "1); the summary suggests one when the video would be under 5 s"},
      {"--frames A:B", "only frames A to B; A: from A to the end (default: all)"},
      {"--backend osmesa|egl", "OpenGL 3.3 through OSMesa, or EGL surfaceless where OSMesa is "
                               "gone (default osmesa)"},
      {"--overwrite", "remove the frame_*.png of an earlier render in DIR first, and replace "
                      "the --video file (without it, either is refused: a video would join "
                      "both renders)"},
      {"--encoder-timeout S",
       "seconds ffmpeg may take no frame data, or neither exit nor write to the video after "
       "the last frame, before it is taken as stalled: ended, the video removed, exit 1; 1 to "
       "3600 (default 60)"}},
     {"maglev render default --out frames --view follow",
      "maglev render default --video run.mp4 --view span --slowmo 4",
      "maglev render default --out frames --size 640x360 --slowmo 4 --frames 0:120"},
     EX_OK | EX_IO | EX_USAGE | EX_CONTACT | EX_DIVERGED | EX_LOST | EX_INTERRUPTED,
     "the renderer",
     MG_HAVE_RENDER},

    {"plot",
     "CSV [--out FILE.png|.svg|.pdf] [--y COL,COL...] [--x COL]\n"
     "[--title TEXT] [--labels 'A;B'] [--size WxH | --dpi N] [--abs | --signed]\n"
     "[--logx]",
     "a figure from the CSV of run (time histories) or sweep (peaks against speed)",
     "Draws the CSV of maglev run (time histories) or maglev sweep (peaks against the swept "
     "value, the reference speeds as labelled lines, each criterion's limit as a red line on "
     "the panel of the column it judges, a panel of its own, labelled by the column (or of "
     "its use_ column, at 100 %; NAME_mean and NAME_char of a sweep --seeds take NAME's "
     "limit and unit) and, on a one-key sweep of any key, the swept values where it fails "
     "shaded, from the file's '# criteria:' and '# fails:' lines; a second swept key gives a curve "
     "for each "
     "of its values, on a colour bar when there are more than 8) as a PNG, SVG or PDF figure "
     "(by --out's extension). Each quantity is shown in the explorer's unit (gaps in mm, "
     "speeds in km/h) and named as the channel table names it; quantities of different "
     "units go in panels of their own, stacked over one x axis. Columns are named as in the "
     "CSV's header, without the unit. The CSV of run or sweep --seeds has NAME_mean and "
     "NAME_sd: --y NAME draws the mean with mean +- one sd shaded behind it (docs/model.md "
     "sec. 9.8).",
     {{"CSV", "the CSV of maglev run --csv or maglev sweep --csv"},
      {"-o, --out FILE", "the figure, .png, .svg or .pdf (default: CSV with .png for .csv)"},
      {"--y COL,COL...", "the columns to plot, at most 16 (default: a run's body_acc,frame_acc, "
                         "those the CSV has; a sweep's judged results, the '# criteria:' "
                         "columns, NAME_char of a sweep --seeds; a force run's "
                         "mid_deflection_1, its sweep's deck_acc); "
                         "--y '?' lists the CSV's columns"},
      {"--x COL", "the column along x (default: t for a run, the first swept key for a sweep; "
                  "a sweep of two keys draws a curve for each value of the other)"},
      {"--title TEXT", "the title (default: the file's name and what it holds)"},
      {"--labels 'A;B'", "the legend's names, in the order of --y (default: the channels')"},
      {"--size WxH", "PNG size in px (at 100 dpi, text 9 pt), SVG or PDF page in pt, 16 to "
                     "8192 a side (default 8 x 5 in: 1600x1000 px at 200 dpi, 576x360 pt)"},
      {"--dpi N", "an 8 x 5 in figure at N dots per inch, 10 to 1000, instead of --size"},
      {"--abs", "the magnitude of every value"},
      {"--signed", "a sweep's peaks with their signs (by default those taken by magnitude, "
                   "as the accelerations, are drawn as magnitudes: their sign flips between "
                   "runs)"},
      {"--logx", "the x axis in decades"}},
     {"maglev run default --csv run.csv", "maglev plot run.csv --y body_acc,gap_1 --out acc.pdf",
      "maglev plot sweep.csv --y body_acc --abs --dpi 150"},
     EX_OK | EX_IO | EX_USAGE,
     "the figures (cairo)",
     MG_HAVE_FIGURES},

    {"tui",
     "[SCENE] [--set ...] [--script FILE --dump FILE]\n[--size COLSxROWS] [--timing]",
     "the terminal explorer (also `maglev` alone, in a terminal)",
     "Opens the terminal explorer (80x19 and up; ? lists every key): every scene key by "
     "section with its unit, edited with any unit; each accepted edit reruns the scene in the "
     "background and its plots grow as it runs; the peak table, the peaks against speed, "
     "stability, Ziegler-Nichols tuning, saving a scene (only its changed keys, comments "
     "kept; a shipped scene as a copy in the working folder), rendering. SCENE defaults to "
     "scenes/default.scene in the current folder if there is one, else to the defaults of "
     "maglev params.",
     {{"SCENE", "as for maglev run (optional)"},
      OPT_SET,
      {"--script FILE", "drive it by a key script, headless: no terminal needed"},
      {"--dump FILE", "write the screen as text when the script ends"},
      {"--size COLSxROWS", "the headless screen, 1x1 to 1000x500 (default 80x24)"},
      {"--timing", "print latencies (edit to first plot, key to redraw) at exit"}},
     {"maglev tui default", "maglev tui default --script keys.txt --dump screen.txt"},
     EX_OK | EX_IO | EX_USAGE | EX_SIGNAL,
     "the terminal explorer",
     MG_HAVE_TUI},

    {"params",
     "",
     "every scene key with its unit, default, range and meaning",
     "Lists every key a scene file or --set takes: section.key, its default in its display "
     "unit, its SI unit (a bare number is read in it), the values it may take, and its "
     "meaning.",
     {{NULL, NULL}},
     {"maglev params | grep vehicle."},
     EX_OK | EX_USAGE,
     NULL,
     true},

    {"scenes",
     "",
     "the installed scenes, each with the first sentence of its comment, wrapped",
     "Lists the scenes a bare SCENE name finds, folder by folder in the order they are looked "
     "in: $MAGLEV_DATA/scenes if MAGLEV_DATA is set, then the scenes installed with maglev, "
     "then, for a maglev run from its build folder, the source tree's scenes/. A "
     "SCENE that names no file here and has no '/' in it is looked for there, as given and "
     "with .scene added.",
     {{NULL, NULL}},
     {"maglev scenes", "maglev run yau2009-mg2"},
     EX_OK | EX_USAGE,
     NULL,
     true},

    {"version",
     "",
     "the version (also --version, -V)",
     "Prints \"maglev VERSION\".",
     {{NULL, NULL}},
     {"maglev --version"},
     EX_OK,
     NULL,
     true},

    {"help",
     "[COMMAND]",
     "this usage, or the help of one command (also COMMAND --help)",
     "Prints the usage of every command or, given one, its synopsis, options with their units, "
     "examples and exit codes.",
     {{"COMMAND", "one of the commands that maglev help lists"}},
     {"maglev help sweep", "maglev sweep --help"},
     EX_OK | EX_USAGE,
     NULL,
     true},
};

enum { N_COMMANDS = sizeof commands / sizeof commands[0] };

const struct mg_help *mg_help_find(const char *command)
{
	for (int i = 0; i < N_COMMANDS; i++)
		if (strcmp(commands[i].name, command) == 0)
			return &commands[i];
	return NULL;
}

/* Text at column col (the cursor's), wrapped at WIDTH; continuation lines start at indent. */
static void wrap(FILE *f, const char *text, int col, int indent)
{
	const char *p = text;
	while (*p) {
		size_t word = strcspn(p, " ");
		if (col > indent && col + 1 + (int)word > WIDTH) {
			fprintf(f, "\n%*s", indent, "");
			col = indent;
		} else if (col > indent) {
			fputc(' ', f);
			col++;
		}
		fprintf(f, "%.*s", (int)word, p);
		col += (int)word;
		p += word;
		p += strspn(p, " ");
	}
	fputc('\n', f);
}

/* The synopsis, on from the cursor; after each '\n' it continues at column indent. */
static void synopsis(FILE *f, const char *s, int indent)
{
	for (const char *p = s; *p; p++) {
		fputc(*p, f);
		if (*p == '\n')
			fprintf(f, "%*s", indent, "");
	}
	fputc('\n', f);
}

void mg_usage(FILE *f)
{
	fputs("usage: maglev COMMAND [ARGS]\n\n", f);
	for (int i = 0; i < N_COMMANDS; i++) {
		const struct mg_help *h = &commands[i];
		fprintf(f, "  %s%s", h->name, *h->synopsis ? " " : "");
		synopsis(f, h->synopsis, 8);
		char line[256];
		snprintf(line, sizeof line, "%s%s%s%s", h->summary,
		         h->built ? "" : " (not in this build: it needs ", h->built ? "" : h->needs,
		         h->built ? "" : ")");
		fprintf(f, "        ");
		wrap(f, line, 8, 8);
	}
	fputs("\nmaglev help COMMAND (or COMMAND --help): its options, examples and exit "
	      "codes.\nSCENE: a scene file, or an installed scene's name (maglev scenes lists "
	      "them).\nValues take units: '15 mm', '400 km/h', '2.5e7 kN*m^2'; a bare "
	      "number is SI.\n",
	      f);
	const int label = fprintf(f, "Exit status:");
	int col = label;
	for (size_t i = 0; i < sizeof exits / sizeof exits[0]; i++) {
		char item[96];
		if (exits[i].bit == EX_SIGNAL)
			snprintf(item, sizeof item, " %s%s", exits[i].brief,
			         i + 1 < sizeof exits / sizeof exits[0] ? "," : ".");
		else
			snprintf(item, sizeof item, " %d %s%s", exits[i].code, exits[i].brief,
			         i + 1 < sizeof exits / sizeof exits[0] ? "," : ".");
		if (col + (int)strlen(item) > WIDTH) {
			fprintf(f, "\n%*s", label, "");
			col = label;
		}
		fputs(item, f);
		col += (int)strlen(item);
	}
	fputc('\n', f);
}

void mg_help_print(FILE *f, const struct mg_help *h)
{
	fprintf(f, "usage: maglev %s%s", h->name, *h->synopsis ? " " : "");
	synopsis(f, h->synopsis, 8);
	fputc('\n', f);
	wrap(f, h->description, 0, 0);
	if (!h->built)
		fprintf(f, "\nThis maglev was built without %s: it cannot run this command.\n",
		        h->needs);
	if (h->options[0].flag) {
		fputs("\noptions:\n", f);
		for (size_t i = 0;
		     i < sizeof h->options / sizeof h->options[0] && h->options[i].flag; i++) {
			int col = fprintf(f, "  %s", h->options[i].flag);
			if (col + 2 > OPT_COLUMN) {
				fputc('\n', f);
				col = 0;
			}
			fprintf(f, "%*s", OPT_COLUMN - col, "");
			wrap(f, h->options[i].text, OPT_COLUMN, OPT_COLUMN);
		}
	}
	fputs("\nexamples:\n", f);
	for (size_t i = 0; i < sizeof h->examples / sizeof h->examples[0] && h->examples[i]; i++)
		fprintf(f, "  %s\n", h->examples[i]);
	fputs("\nexit status:\n", f);
	for (size_t i = 0; i < sizeof exits / sizeof exits[0]; i++)
		if (h->exits & exits[i].bit) {
			int col = exits[i].bit == EX_SIGNAL ? fprintf(f, "  %-6s", "128+N")
			                                    : fprintf(f, "  %-6d", exits[i].code);
			wrap(f, exits[i].meaning, col, col);
		}
}

int mg_cmd_help(int argc, char **argv)
{
	if (argc < 2) {
		mg_usage(stdout);
		return MG_EXIT_OK;
	}
	if (argc > 2) {
		fprintf(stderr, "usage: maglev help [COMMAND]\n");
		return MG_EXIT_USAGE;
	}
	const struct mg_help *h = mg_help_find(argv[1]);
	if (!h) {
		fprintf(stderr, "maglev help: no command '%s'; there are:", argv[1]);
		for (int i = 0; i < N_COMMANDS; i++)
			fprintf(stderr, " %s", commands[i].name);
		fputc('\n', stderr);
		return MG_EXIT_USAGE;
	}
	mg_help_print(stdout, h);
	return MG_EXIT_OK;
}
