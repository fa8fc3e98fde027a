/*
 * maglev core: a rigid double-beam maglev vehicle on K controlled
 * electromagnets crossing N simply supported spans with settled supports
 * (J.D. Yau, J. Sound Vib. 324 (2009) 816-831).
 *
 * The core knows nothing of its faces: it never prints, never exits and
 * never allocates inside the time-stepping loop.  All quantities are SI.
 * Equation numbers "Eq. n" are the paper's; "M-n" are docs/model.md's.
 *
 * Sign conventions (docs/model.md sec. 1): x along the route from the
 * first support; the vehicle's displacements are positive UP, the
 * guideway's deflection and the support settlements positive DOWN.
 */
#ifndef MG_H
#define MG_H

#include "comfort.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define MG_PI 3.14159265358979323846

/* A gap this many times h0 means the car has dropped onto its skids (M-5.1). */
#define MG_LOST_GAP 4.0

#define MG_MAX_MAGNETS 64 /* per car */
#define MG_MAX_CARS 16
#define MG_MAX_LOADS 256 /* magnets of a whole train: cars x magnets */
#define MG_MAX_SPANS 200
#define MG_MAX_MODES 200        /* sine modes per span */
#define MG_MAX_GIRDER_MODES 400 /* modes of one continuous girder */

enum mg_status {
	MG_OK = 0,
	MG_ERR_INPUT,     /* a scene value is impossible (see mg_problem) */
	MG_ERR_NOMEM,     /* allocation at set-up failed */
	MG_ERR_CONTACT,   /* a magnet touched the rail: see struct mg_event */
	MG_ERR_DIVERGED,  /* equilibrium iteration failed or a value became non-finite */
	MG_ERR_LOST,      /* levitation lost: a gap opened to MG_LOST_GAP times h0 */
	MG_ERR_LAPACK,    /* the eigenvalue solver failed */
	MG_DONE,          /* mg_sim_step: the run has reached t_end */
	MG_CANCELLED,     /* mg_run: the caller asked to stop */
	MG_ERR_NO_LAPACK, /* LAPACK (liblapacke.so.3) could not be loaded: its text says why */
};

/** Short English text for a status; never NULL, static storage. */
const char *mg_status_str(enum mg_status status);

/*
 * A caller's way to stop a long step of the core before it ends: the rail
 * synthesis (seconds for a rich irregularity), Sperling's DFT of a long
 * record, the tuning's simulations, a run's time loop.  stop() is called
 * from the thread doing the work, about every millisecond of it (every
 * 2^20 wave-node products of the synthesis), with done = the fraction of
 * the current step finished (0..1, for a progress display); returning true
 * ends the call with MG_CANCELLED and nothing it allocated left behind.
 * No globals and no signals: stop() reads the caller's own flag (a signal
 * handler's sig_atomic_t, a UI's atomic_bool).  A NULL struct mg_cancel
 * pointer, or a NULL stop, never stops.
 */
struct mg_cancel {
	bool (*stop)(void *user, double done);
	void *user;
};

/** True if cancel (may be NULL) says stop now, done (0..1) into the current step. */
static inline bool mg_cancel_asked(const struct mg_cancel *cancel, double done)
{
	return cancel && cancel->stop && cancel->stop(cancel->user, done);
}

enum mg_settle_profile { MG_SETTLE_NONE, MG_SETTLE_BOWL, MG_SETTLE_PARABOLA, MG_SETTLE_LIST };
enum mg_law { MG_LAW_FLUX_PI, MG_LAW_FLUX_GAP };
enum mg_gap_sign { MG_GAP_PHYSICAL, MG_GAP_AS_PRINTED };
enum mg_layout { MG_LAYOUT_ENDS, MG_LAYOUT_UNIFORM };
/* What carries the train over the guideway (docs/model.md sec. 3.6): the EMS car, or a rung of
 * the textbook ladder at its load points (the magnets' positions) */
enum mg_vehicle_model { MG_MODEL_EMS, MG_MODEL_FORCE, MG_MODEL_MASS, MG_MODEL_SPRUNG };
/* The parts a vehicle model has (mg_model_has, docs/model.md sec. 3.6): a result or channel
 * that needs a part says so in its flags (results.def, channels.def) and is absent, not 0,
 * from every output of a model without it (mg_result_present, mg_channel_present). */
enum {
	MG_HAS_MAGNETS = 1 << 8,  /* levitation magnets: gap, current, voltage, error (ems) */
	MG_HAS_BODY = 1 << 9,     /* a car body on a suspension: ems's body, sprung's masses */
	MG_HAS_FRAME = 1 << 10,   /* masses on the guideway: ems's frame, mass's and sprung's
	                             contact masses */
	MG_HAS_PITCH = 1 << 11,   /* rigid body and frame that pitch (ems) */
	MG_HAS_CONTACT = 1 << 12, /* load points in contact with the rail (mass, sprung) */
	MG_HAS_SPRUNG = 1 << 13,  /* a sprung mass at each load point (sprung) */
	MG_HAS_COUPLER = 1 << 14, /* couplers between the cars' bodies (ems) */
	MG_HAS_MASK = 0x7f << 8
};
/* How the guideway's modes are damped (M-2.3): Eq. 1's c per length, or one ratio for all. */
enum mg_damping_model { MG_DAMP_PER_LENGTH, MG_DAMP_RATIO };

/* A list value of a scene (settlement.supports, guideway.span_lengths, ...). */
struct mg_list {
	int n;
	double v[MG_MAX_SPANS + 1];
};

struct mg_guideway {
	int n_spans;        /* N */
	double span_length; /* L, m */
	double ei;          /* EI, N m^2 */
	double mass;        /* m, kg/m */
	double damping;     /* c, N s/m^2 (force per length per velocity) */
	int n_modes;        /* modes per span (a girder of c spans keeps c n); 0 = rigid guideway */
	int continuous;     /* spans per girder (1 = simply supported); the last takes the rest */
	struct mg_list span_lengths;         /* L_1..L_N, m; empty = every span span_length */
	struct mg_list support_stiffness;    /* k_0..k_N, N/m (INFINITY = rigid); one value = all;
	                                        empty = every support rigid */
	struct mg_list support_rotation;     /* rotational restraint k_r0..k_rN, N m/rad (INFINITY =
	                                        clamped, 0 = pinned); one value = all; empty = pinned */
	enum mg_damping_model damping_model; /* per-length: c above; ratio: damping_ratio */
	double damping_ratio;                /* zeta of every mode with damping_model ratio, 1 */
};

struct mg_settlement {
	enum mg_settle_profile profile;
	double max;              /* bowl/parabola maximum, m, positive down */
	struct mg_list supports; /* profile list: s_0..s_N, m, positive down */
};

struct mg_vehicle {
	double length; /* l, m */
	enum mg_vehicle_model model;
	int n_magnets;         /* K >= 2 (ems), >= 1 (force, mass, sprung): the load points */
	double frame_mass;     /* m_b, kg/m */
	double body_mass;      /* m_v, kg/m */
	double magnet_mass;    /* m_w, kg per magnet */
	double susp_damping;   /* c_v, N s/m^2 */
	double susp_stiffness; /* k_v, N/m^2 */
	double gap;            /* h0, m */
	double current;        /* i0, A */
	double resistance;     /* R0, ohm */
	enum mg_layout
	    layout; /* ends: magnets 1 and K at the car's ends; uniform: at (k - 1/2) l/K */
	/* the textbook models (M-3.6), per load point */
	double contact_stiffness; /* k_c, N/m: the contact spring of mass and sprung */
	double contact_damping;   /* c_c, N s/m, in series with a spring k_c, the pair beside k_c;
	                             0 = none; NAN = auto, sqrt(k_c M / 2) (M-3.6e) */
	double sprung_mass;       /* M_s, kg; NAN = auto, the car body's share M_v/K */
	double sprung_stiffness;  /* k_s, N/m; NAN = auto, k_v l/K */
	double sprung_damping;    /* c_s, N s/m; NAN = auto, c_v l/K */
	double unsprung_mass;     /* M_u, kg; NAN = auto, the frame's share M_b/K */
};

/* A train of identical cars ([vehicle]) one behind the other (M-3.4). */
struct mg_train {
	int cars;                 /* C >= 1 */
	double car_gap;           /* from one car's rear end to the next car's front end, m */
	double coupler_stiffness; /* k_c, N/m: vertical spring between adjacent bodies' ends */
	double coupler_damping;   /* c_c, N s/m */
};

struct mg_controller {
	enum mg_law law;
	double kp;            /* V m/A; NAN = auto (M-5.3) */
	double ki;            /* V m/(A s); NAN = auto */
	double gap_gain;      /* a_p, 1/m; NAN = auto; ignored by flux-pi */
	double rate_gain;     /* a_d, s/m; NAN = auto; ignored by flux-pi */
	double heave_freq;    /* Hz, target of the auto rule */
	double heave_damping; /* 1, target of the auto rule */
	double inner_ratio;   /* 1, flux-loop bandwidth over gap-loop frequency */
	double voltage_limit; /* V, 0 = unlimited */
	enum mg_gap_sign gap_sign;
};

/* What the rail's irregularity is (M-4.3). */
enum mg_irr_profile {
	MG_IRR_PSD,  /* random roughness of the PSD of Eq. 27 */
	MG_IRR_BUMP, /* one raised-cosine bump: height H over length b */
	MG_IRR_STEP, /* one smoothed step: height H reached over length b */
	MG_IRR_FILE, /* a measured profile: samples of irregularity.file (M-4.6) */
};

/* Longest irregularity.file path kept (with its NUL). */
#define MG_PATH_LEN 256
/* A file profile's largest sample spacing: wavelength_min / MG_SAMPLES_PER_WAVELENGTH (M-4.6). */
#define MG_SAMPLES_PER_WAVELENGTH 8.0

/*
 * A measured profile's samples, read by the scene layer (the core does no
 * I/O) and owned by it for the life of the process: immutable, shared by
 * every copy of a scene.  x strictly increasing.
 */
struct mg_rail_samples {
	int n;
	const double *x;   /* m */
	const double *r;   /* m, positive opens the gap */
	const char *path;  /* as opened, for messages */
	int first_line;    /* file line of sample 0; sample i is on line first_line + i */
	uint64_t checksum; /* FNV-1a 64 of the file's bytes */
};

struct mg_irregularity {
	bool enabled;
	enum mg_irr_profile profile;
	double roughness;      /* A_v of Eq. 27, m rad (psd; `a_v` in earlier scenes) */
	double height;         /* H, m: bump or step; positive opens the gap */
	double length;         /* b, m: the bump's length, the step's rise */
	double position;       /* m where the bump or step begins; NAN = auto, the route's middle */
	double omega_r;        /* Omega_r, rad/m */
	double omega_c;        /* Omega_c, rad/m */
	double wavelength_min; /* m */
	double wavelength_max; /* m */
	int n_waves;           /* cosines in the synthesis */
	uint64_t seed;
	double taper;                          /* m, raised-cosine rise after x = 0 */
	char file[MG_PATH_LEN];                /* irregularity.file, as written (file profile) */
	const struct mg_rail_samples *samples; /* its samples, set by the scene layer; NULL */
};

struct mg_run {
	double speed;     /* v, m/s */
	double dt;        /* s */
	double t_end;     /* s; NAN = auto, (a + N L + l)/v */
	double accel;     /* run.acceleration, m/s^2: v(t) = v + accel t, 0 = constant (M-1.2) */
	double approach;  /* a, m: the train's front starts at x = -a (M-1) */
	double tolerance; /* scaled unbalance norm, 1 (M-7.4) */
	int max_iter;
	double gravity; /* g, m/s^2 */
};

/* The limits a run is judged by (criteria.def, docs/model.md sec. 9.7); NAN: none set. */
struct mg_criteria {
	double deck_acc;         /* largest |mid-span deck acceleration|, m/s^2 */
	double body_acc;         /* largest |car-body acceleration|, m/s^2 */
	double sperling;         /* Sperling's W_z at the body's middle, 1 */
	double wk_rms;           /* ISO 2631-1 W_k r.m.s. at the body's middle, m/s^2 */
	double gap_min;          /* smallest gap as a share of h0, 1 (a lower bound) */
	double current_max;      /* largest coil current, A */
	double voltage_max;      /* largest |coil voltage|, V */
	double deflection_ratio; /* smallest L/u_d, 1 (a lower bound) */
	double mid_moment_max;   /* largest mid-span bending moment, N*m */
};

struct mg_scene {
	struct mg_guideway guideway;
	struct mg_settlement settlement;
	struct mg_vehicle vehicle;
	struct mg_train train;
	struct mg_controller controller;
	struct mg_irregularity irregularity;
	struct mg_run run;
	struct mg_criteria criteria;
};

/** Seconds on a monotonic clock (CLOCK_MONOTONIC), for timing runs and frames; only differences
 * mean anything. */
double mg_now_s(void);

/** The scene of params.def's defaults (scenes/default.scene). */
struct mg_scene mg_scene_default(void);

/* One problem found in a scene by mg_scene_check(). */
struct mg_problem {
	const char *key; /* "section.key", static storage */
	char message[320];
};

/**
 * Cross-checks that a range table cannot make (list length, band order,
 * stability of the auto rule's inputs...).  Writes at most max problems,
 * returns how many there were (possibly more than max).
 */
int mg_scene_check(const struct mg_scene *scene, struct mg_problem *problems, int max);

/*
 * What one run of a scene costs, estimated before anything is allocated
 * (docs/model.md sec. 12).  mg_scene_check() refuses a scene over either
 * limit, naming the key that dominates, so a hostile scene never exhausts
 * memory or runs for hours without a word.
 */
struct mg_cost {
	double steps;           /* time steps to t_end */
	double bytes;           /* memory of the solver's tables, B */
	double seconds;         /* run time on the reference machine (sec. 12), s */
	double rail_bytes;      /* of bytes: the tabulated rail (16 B per node) */
	double record_bytes;    /* of bytes: the ride-comfort record */
	double rail_seconds;    /* of seconds: synthesising the rail table */
	double step_seconds;    /* of seconds: the time loop */
	double comfort_seconds; /* of seconds: Sperling's spectra (FFT) */
	/* of step_seconds / steps, s: what each step's share grows with (M-12) */
	double per_step;  /* 0.8 us, whatever the scene */
	double per_modes; /* with spans N x modes n */
	double per_loads; /* with magnets K (all cars) x a girder's modes */
	double per_solve; /* with the unknowns (K + 4 C)^3 */
};

#define MG_LIMIT_BYTES (1024.0 * 1024.0 * 1024.0) /* 1 GiB per run */
#define MG_LIMIT_SECONDS 600.0                    /* 10 minutes per run */
#define MG_LIMIT_STEPS 5e7                        /* time steps per run */

/*
 * M-4.5: the fewest time steps over the shortest feature of the rail, below which
 * the step aliases it (docs/model.md sec. 4.5, chosen by tests/test_rail.c's
 * convergence test): a bump's length b, a step's rise b, the PSD's wavelength_min.
 */
#define MG_STEPS_PER_BUMP 16.0
#define MG_STEPS_PER_RISE 8.0
#define MG_STEPS_PER_WAVELENGTH 5.0

/** The estimated cost of running scene (a scene whose fields are each in range). */
struct mg_cost mg_scene_cost(const struct mg_scene *scene);

/* ---- derived quantities (M-2, M-3, M-5) ---- */

/* Everything the solver derives from a scene, in SI units. */
/* What ends a run that completes (M-1.2). */
enum mg_run_end {
	MG_END_LEFT,    /* the last load leaves the route (t_end auto) */
	MG_END_STOPPED, /* the train stops (run.acceleration < 0) */
	MG_END_T_END,   /* run.t_end, set */
};

struct mg_derived {
	double frame_mass;    /* M_b = m_b l + K m_w, kg */
	double frame_inertia; /* J_b = m_b l^3/12 + m_w sum chi_k^2, kg m^2 */
	double body_mass;     /* M_v = m_v l, kg */
	double body_inertia;  /* J_v = m_v l^3/12, kg m^2 */
	double weight;        /* W = (M_b + M_v) g, N */
	double magnet_load;   /* W/K, N */
	/* M-3.6, per load point: mass's M = W/(K g); sprung's resolved keys */
	double point_mass, sprung_mass, unsprung_mass, sprung_stiffness, sprung_damping;
	double contact_damping; /* c_c, N s/m (M-3.6e) */
	double kappa0;          /* Eq. 10, N m^2/A^2 */
	double inductance;      /* Gamma0 = 2 kappa0, H m */
	double gamma0;          /* i0/h0, A/m */
	double spacing;         /* d = l/(K-1) (ends) or l/K (uniform), m */
	double kp, ki;          /* resolved controller gains */
	double gap_gain, rate_gain;
	/* span 1 as the paper's simply supported span on rigid supports (M-2.1,
	 * f_n = n^2 f1): the run's own only on the paper's guideway
	 * (mg_guideway_is_paper); what a girder has is mg_girder_band()'s */
	double f1;        /* pi/(2 L_1^2) sqrt(EI/m), Hz */
	double deck_freq; /* max(30 Hz, 1.5 f1, 9 f1), Hz (M-9.4) */
	int deck_modes;   /* the modes n^2 f1 <= deck_freq, 0..n_modes */
	double t_end;     /* s */
	int n_steps;
	enum mg_run_end end; /* what ends the run at t_end (M-1.2) */
	double t_stop;       /* when the train stops (run.acceleration < 0), s; INFINITY none */
	int cars;            /* C */
	int loads;           /* C K, the magnets of the train */
	double route;        /* x_N, m */
	double train_length; /* C l + (C - 1) car_gap, m */
	double chi[MG_MAX_MAGNETS];    /* magnet position from the car centre, m, + forward */
	double offset[MG_MAX_MAGNETS]; /* magnet position behind the car's front end, m */
};

/** Fills *out from a checked scene.  Auto gains follow M-5.3. */
void mg_derive(const struct mg_scene *scene, struct mg_derived *out);
/**
 * --hold-gains (docs/model.md M-5.3): the scene's auto controller gains (kp, ki and, for
 * flux-gap, gap_gain and rate_gain) resolved by mg_derive() and set as explicit values, so
 * that a sweep's points keep the base scene's controller.  The number of gains set.
 */
int mg_hold_gains(struct mg_scene *scene);
/** Whether a's and b's resolved gains (mg_derive) differ while a has an auto gain: what
 * changed from a to b retunes the auto gains (M-5.3). */
bool mg_gains_retune(const struct mg_scene *a, const struct mg_scene *b);
/** The train's cars C (mg_derived.cars) without the rest of mg_derive(): at least 1. */
int mg_train_cars(const struct mg_scene *scene);
/** The parts (MG_HAS_*) the scene's vehicle model has: ems all of them, force none, mass
 * the frame and contact, sprung body, frame, contact and sprung masses (no pitch). */
unsigned mg_model_has(const struct mg_scene *scene);

/**
 * The span a position x (m) is on, the one rule of every face (M-1): 0 on the
 * approach (x <= 0), j for x_{j-1} < x <= x_j, N + 1 on the departure track
 * (x > x_N).  A support belongs to the span before it.
 */
int mg_span_at(const struct mg_scene *scene, double x);
/** "approach", "span 3" or "departure" for mg_span_at()'s j; static or buf (len >= 16). */
const char *mg_span_name(const struct mg_scene *scene, int j, char *buf, size_t len);

/* ---- the route's geometry (src/core/route.c, M-1, M-6.5) ---- */

/** Length of span j = 1..N, m. */
double mg_span_length_of(const struct mg_scene *scene, int j);
/** Position x_j of support j = 0..N, m (exactly j L for identical spans). */
double mg_support_x(const struct mg_scene *scene, int j);
/** x_N, the length of the spans together, m. */
double mg_route_length(const struct mg_scene *scene);
/** Where support j = 0..N lies along the route, x_j / x_N (exactly j / N for identical spans). */
double mg_support_fraction(const struct mg_scene *scene, int j);
/** The shortest span, m. */
double mg_shortest_span(const struct mg_scene *scene);
/** Vertical stiffness of support j = 0..N, N/m; INFINITY for a rigid one. */
double mg_support_stiffness(const struct mg_scene *scene, int j);
/** Rotational restraint of support j = 0..N, N m/rad; 0 pinned, INFINITY clamped (M-6.5b). */
double mg_support_rotation(const struct mg_scene *scene, int j);
/**
 * The modal damping c_n/m of a mode of circular frequency omega (rad/s) on guideway g, 1/s:
 * c/m with damping_model per-length (Eq. 1), 2 zeta omega with ratio (M-2.3).
 */
double mg_modal_damping(const struct mg_guideway *g, double omega);
/** Girders of the route: ceil(N / continuous). */
int mg_girder_count(const struct mg_scene *scene);
/** Girder g (0-based): its first span (1-based) and how many spans it has. */
void mg_girder_spans(const struct mg_scene *scene, int g, int *first, int *count);
/** The girder (0-based) that span j (1-based) belongs to. */
int mg_girder_of_span(const struct mg_scene *scene, int j);
/** True for the paper's guideway: identical simply supported spans on rigid supports (M-6.1). */
bool mg_guideway_is_paper(const struct mg_scene *scene);
/** From the first car's front end to the last car's rear end, m. */
double mg_train_length(const struct mg_scene *scene);

/* ---- the train's motion (src/core/kinematics.c, M-1.2) ---- */

/** The speed at time t >= 0, m/s: v + a t (run.speed, run.acceleration), 0 from the stop on. */
double mg_run_speed_at(const struct mg_run *run, double t);
/**
 * The distance run by time t >= 0, m: v t + a t^2 / 2, v^2 / (2 |a|) from the stop on; v t
 * exactly for a = 0.  Never summed over steps: the same bits at a step whatever came before.
 */
double mg_run_travel(const struct mg_run *run, double t);
/** When the train stops, s: v / |a| for a < 0, INFINITY otherwise. */
double mg_run_stop_time(const struct mg_run *run);
/** When the train has run the distance s >= 0, s: s / v exactly for a = 0, INFINITY if it stops
 * first (M-1.2). */
double mg_run_time_to(const struct mg_run *run, double s);
/**
 * The run's end, s, and what ends it (how may be NULL): run.t_end if set (or the stop, if that
 * comes first), else the time the train has run dist (the last load leaves the route) or the
 * stop, whichever comes first.
 */
double mg_run_end_time(const struct mg_run *run, double dist, enum mg_run_end *how);
/** The largest speed of a run that ends at t_end, m/s: max(v, v(t_end)). */
double mg_run_top_speed(const struct mg_run *run, double t_end);
/** What ends a run as words ("the last load left the route", ...), static storage. */
const char *mg_run_end_str(enum mg_run_end how);
/** How far car c (0-based) runs behind the first car's front end (its own front), m. */
double mg_car_front(const struct mg_scene *scene, int car);

/** Support settlement s_j, j = 0..N, of a scene (m, positive down): the bowl and the parabola
 * by the support's position x_j / x_N (M-2.2), the list by its index. */
double mg_support_settlement(const struct mg_scene *scene, int j);

/* ---- the modes of a continuous girder (src/core/girder.c, M-6.5-6.7) ---- */

struct mg_girder;

/**
 * The modes of girder gi (0-based) of scene: its c n lowest natural modes
 * (c its spans, n = guideway.modes), exact for a Bernoulli-Euler girder on
 * point supports, rigid or elastic (Wittrick-Williams), mass-normalised
 * (the integral of m phi^2 is 1 kg), and its static line under the support
 * settlements.  NULL with *status MG_ERR_NOMEM or MG_ERR_LAPACK.
 */
struct mg_girder *mg_girder_create(const struct mg_scene *scene, int gi, enum mg_status *status);
void mg_girder_destroy(struct mg_girder *girder);
int mg_girder_mode_count(const struct mg_girder *girder);
/** Natural frequency f_n of mode n (0-based), Hz. */
double mg_girder_frequency(const struct mg_girder *girder, int n);
/** +1 symmetric, -1 antisymmetric (of a symmetric girder), 0 neither. */
int mg_girder_parity(const struct mg_girder *girder, int n);
/** Where the girder is: its first support's x (m), its length (m), first span, spans. */
void mg_girder_extent(const struct mg_girder *girder, double *x0, double *length, int *first_span,
                      int *spans);
/** Mode n's phi (1/sqrt(kg)), phi' and phi'' at route position x on the girder. */
void mg_girder_shape(const struct mg_girder *girder, int n, double x, double out[3]);
/** The static line U (m, down), U' and U'' at x under the supports' settlements (M-6.6). */
void mg_girder_static(const struct mg_girder *girder, double x, double out[3]);
/* ---- each girder's f1 and deck band (src/core/girder_band.c, M-9.4) ---- */

/*
 * What every face reports of a girder's frequencies: the run's a_deck of its
 * spans takes its modes up to deck_freq (docs/model.md sec. 9.4).
 */
struct mg_girder_band {
	int girder;            /* 0-based */
	int first_span, spans; /* its spans first_span .. first_span + spans - 1 (1-based) */
	int modes;             /* the modes the run keeps of it, c n */
	double f1, f3;         /* its first and third natural frequencies, Hz */
	double deck_freq;      /* f_deck = max(30 Hz, 1.5 f1, f3), Hz (M-9.4) */
	int deck_modes;        /* n_deck: its kept modes up to f_deck, 0..modes */
};

/** f_deck = max(30 Hz, 1.5 f1, f3) of EN 1990 A2.4.4.2.1(4), Hz, for f1, f3 in Hz (M-9.4). */
double mg_deck_band_freq(double f1, double f3);
/**
 * Girder gi's band from its own modes: those of girder (girder gi of scene
 * with the scene's modes, as the run made it) or, girder NULL, found here
 * (the paper's spans in closed form, f_n = n^2 f1).  f1 and f3 are the
 * girder's even when the run keeps fewer than three modes.  MG_OK, or
 * MG_ERR_NOMEM / MG_ERR_LAPACK with *out's frequencies unset.
 */
enum mg_status mg_girder_band(const struct mg_scene *scene, int gi, const struct mg_girder *girder,
                              struct mg_girder_band *out);
/** Every girder's band into out[0 .. mg_girder_count(scene) - 1], girders alike found once. */
enum mg_status mg_girder_bands(const struct mg_scene *scene, struct mg_girder_band *out);
/** The index in bands[0 .. n - 1] of the lowest f1 (the first of equals). */
int mg_girder_band_lowest(const struct mg_girder_band *bands, int n);
/** True if girders a and b (0-based) have the same spans and supports: the same modes. */
bool mg_girders_alike(const struct mg_scene *scene, int a, int b);

/* ---- guideway modal integrator (M-6), usable on its own ---- */

struct mg_beam;

/**
 * A row of identical simply supported spans loaded by point forces that
 * move at the constant speed `speed` (m/s) and follow a C1 cubic Hermite
 * history in time over each step of length dt (s).  Each modal equation is
 * integrated exactly for such loads (M-6.2), so every retained mode is
 * accurate at any dt.  Returns NULL on allocation failure.
 */
struct mg_beam *mg_beam_create(const struct mg_guideway *g, double speed, double dt);
void mg_beam_destroy(struct mg_beam *beam);

/** Dynamic deflection u_d (m, down), its time and x derivatives at x (m). */
void mg_beam_eval(const struct mg_beam *beam, double x, double *u, double *u_t, double *u_x,
                  double *u_tt);

/**
 * Advances the beam by one step from t to t + dt under n point loads.
 * x0[k] is the position of load k at t (it is at x0[k] + v dt at t + dt),
 * f0[k], f1[k] its force (N, down) at t and t + dt, fd0[k], fd1[k] the
 * force rates (N/s) there; NULL rates make the force linear over the step.
 */
void mg_beam_step(struct mg_beam *beam, int n, const double *x0, const double *f0,
                  const double *fd0, const double *f1, const double *fd1);

/* ---- irregularity (M-4) ---- */

struct mg_rail;

/** Tabulates r(x) on [x_from, x_to] (m).  NULL on allocation failure. */
struct mg_rail *mg_rail_create(const struct mg_irregularity *irr, double x_from, double x_to);
/**
 * mg_rail_create() that asks cancel (may be NULL) as it goes: NULL with
 * *status MG_CANCELLED if it said stop, MG_ERR_NOMEM if memory ran out;
 * else the rail, bit for bit the one mg_rail_create() makes, and MG_OK.
 */
struct mg_rail *mg_rail_create_cancellable(const struct mg_irregularity *irr, double x_from,
                                           double x_to, const struct mg_cancel *cancel,
                                           enum mg_status *status);
void mg_rail_destroy(struct mg_rail *rail);
/** The stretch [*from, *to] of rail (m) a scene's run reads (M-4.6: a file must cover [0, to]). */
void mg_rail_range(const struct mg_scene *scene, double *from, double *to);
/** The rail a scene's run reads (what mg_sim_create makes); NULL on allocation failure. */
struct mg_rail *mg_rail_for_scene(const struct mg_scene *scene);
/** mg_rail_for_scene() that may be stopped (see mg_rail_create_cancellable). */
struct mg_rail *mg_rail_for_scene_cancellable(const struct mg_scene *scene,
                                              const struct mg_cancel *cancel,
                                              enum mg_status *status);
/** True if the rail is exactly the one mg_rail_for_scene(scene) would make, or covers it. */
bool mg_rail_fits(const struct mg_rail *rail, const struct mg_scene *scene);
/**
 * True if the rail mg_rail_for_scene(made_for) makes fits scene (as
 * mg_rail_fits would say of it), decided before that rail exists: a cache
 * can hand a rail still being made to the runs that will read it.
 */
bool mg_rail_would_fit(const struct mg_scene *made_for, const struct mg_scene *scene);
/** Rail irregularity r (m, positive raises the rail's under side) and dr/dx. */
void mg_rail_eval(const struct mg_rail *rail, double x, double *r, double *r_x);
/** The band variance: integral of S(Omega) over the band (M-4.2), m^2. */
double mg_rail_band_variance(const struct mg_irregularity *irr);

/* ---- the coupled simulation (M-7) ---- */

/* One car's rigid bodies at one instant (M-3.1), up and nose-up positive. */
struct mg_car_state {
	double body[3];       /* car body midpoint heave (m, up), velocity, acceleration */
	double body_pitch[3]; /* rad (nose up +), rad/s, rad/s^2 */
	double frame[3];      /* levitation frame heave, m, m/s, m/s^2 */
	double frame_pitch[3];
};

/* The state of the whole system at one instant, everything SI.  Magnet m
 * (0-based) is magnet m % K of car m / K: the train's magnets front to rear. */
struct mg_frame {
	double t;          /* s */
	double x_front;    /* the first car's front end, m (magnet 1 for ends) */
	int cars, magnets; /* C and C K */
	struct mg_car_state car[MG_MAX_CARS];
	double gap[MG_MAX_LOADS];        /* h_k, m */
	double current[MG_MAX_LOADS];    /* i_k, A */
	double error[MG_MAX_LOADS];      /* e_k = gamma_ref - i/h, A/m */
	double voltage[MG_MAX_LOADS];    /* V_k, V */
	double force[MG_MAX_LOADS];      /* G_k, N */
	double sprung_acc[MG_MAX_LOADS]; /* sprung: load point k's sprung mass, m/s^2, up */
	double coupler[MG_MAX_CARS];     /* coupler behind car c: k_c delta + c_c delta', N, down
	                                    on car c's rear end, up on car c+1's front (M-3.4) */
	int iterations;                  /* equilibrium iterations of the last step */
};

/* Why a run stopped early. */
struct mg_event {
	enum mg_status status; /* MG_OK if the run reached t_end */
	double t;              /* s */
	int magnet;            /* 1-based: the magnet that touched or lost its gap; diverged:
	                          the one whose coil equation is furthest from balance */
	int car;               /* 1-based: the car of that magnet */
	int cars;              /* of the train, C (for naming the magnet) */
	int magnets_per_car;   /* K */
	double x;              /* position of that magnet, m */
	int span;              /* 1-based span under it, 0 = approach, N+1 = beyond */
	double residual;       /* last unbalance norm (scaled, Eq. 26), diverged only */
	int iterations;        /* iterations spent on the failed step, diverged only */
	bool nonfinite;        /* diverged: the state became NaN or infinite (else: the
	                          iteration ran out of iterations with a finite unbalance) */
};

/* The contact of the mass and sprung models (M-3.6f): a linear spring and damper, which
 * pull when the rail drops away faster than the mass follows.  A pull is no failure of the
 * run; it is reported, the first step it happened at and the force's extremes. */
struct mg_contact {
	bool modelled;    /* mass, sprung (else the rest is zero) */
	bool lost;        /* the contact force G_k < 0 at some step end (the spring pulled) */
	double t;         /* the first such step end, s */
	int load;         /* 1-based load point (of the train) there, its car, position and span */
	int car;          /* 1-based */
	double x;         /* m */
	int span;         /* 1-based, 0 = approach, N+1 = beyond */
	double lost_time; /* s: the steps with G_k < 0 for some k, times dt */
	double force_min; /* smallest G_k over the steps and loads, N (down positive) */
	double force_max; /* largest, N */
};

struct mg_sim;

/**
 * Sets up a run of a scene that mg_scene_check() accepted.  All memory is
 * allocated here.  *status is MG_OK or MG_ERR_NOMEM.
 */
struct mg_sim *mg_sim_create(const struct mg_scene *scene, enum mg_status *status);
/**
 * mg_sim_create() reading a rail the caller made with mg_rail_for_scene()
 * for a scene of the same irregularity and route (mg_rail_fits): many runs
 * share one table.  The sim does not own it; it must outlive the sim.
 */
struct mg_sim *mg_sim_create_on(const struct mg_scene *scene, const struct mg_rail *rail,
                                enum mg_status *status);
/**
 * mg_sim_create_on() (rail may be NULL) whose rail synthesis asks cancel
 * (may be NULL): NULL with *status MG_CANCELLED if it said stop.
 */
struct mg_sim *mg_sim_create_cancellable(const struct mg_scene *scene, const struct mg_rail *rail,
                                         const struct mg_cancel *cancel, enum mg_status *status);
void mg_sim_destroy(struct mg_sim *sim);

/** Advances one step.  MG_OK, MG_DONE at t_end, or a failure (see mg_sim_event). */
enum mg_status mg_sim_step(struct mg_sim *sim);

/** The state now. */
const struct mg_frame *mg_sim_frame(const struct mg_sim *sim);
const struct mg_derived *mg_sim_derived(const struct mg_sim *sim);
const struct mg_event *mg_sim_event(const struct mg_sim *sim);
const struct mg_scene *mg_sim_scene(const struct mg_sim *sim);
int mg_sim_magnets(const struct mg_sim *sim);
/** True once the run has reached t_end. */
bool mg_sim_done(const struct mg_sim *sim);
/** The contact's record so far (mass, sprung; M-3.6f). */
const struct mg_contact *mg_sim_contact(const struct mg_sim *sim);

/**
 * Mid-span deflection u (m, down) of span j (1-based) and its acceleration
 * (m/s^2, down): deck, the modes inside the EN 1990 band (deck_modes of
 * struct mg_derived, M-9.4), which converges with modes and dt; point, every
 * mode, which under point loads does not (M-6.4).  Any pointer may be NULL.
 */
void mg_sim_midspan(const struct mg_sim *sim, int span, double *u, double *deck, double *point);
/** The span under car c's middle (0-based c), the one it loads most: 1..N (the first and
 * the last span while the middle is on the approach or the departure). */
int mg_sim_span_under(const struct mg_sim *sim, int car);
/** Mid-span value of the static line U (m, down): Eq. 19's rigid-body line for the paper's
 * spans, the girder's static line under its settled supports otherwise (M-6.6). */
double mg_sim_midspan_static(const struct mg_sim *sim, int span);
/** The guideway's deflection U + u_d (m, down) and its slope at route position x now. */
void mg_sim_deflection(const struct mg_sim *sim, double x, double *u, double *u_x);
/** The static line U (m, down) of the settled supports at route position x (sec. 2.2, M-6.6):
 * the part of mg_sim_deflection that does not move. */
double mg_sim_static_deflection(const struct mg_sim *sim, double x);

/* ---- bending moments, shears and reactions (src/core/moments.c, M-6.9) ---- */

/* Which part of a moment, shear or reaction (M-6.9); sagging moments positive, V = dM/dx. */
enum mg_section_part {
	MG_SECTION_TOTAL,      /* mode acceleration: loads + settlement + inertia (converged) */
	MG_SECTION_MODAL,      /* settlement + the plain modal sum -EI sum phi'' q (slow) */
	MG_SECTION_LOADS,      /* the girder's exact static response to the loads now */
	MG_SECTION_SETTLEMENT, /* the settled girder's static line's (M-6.6) */
	MG_SECTION_INERTIA,    /* the modes' correction -sum r_n (q'' + c_n q'/m) / omega_n^2 */
};

/**
 * Bending moment (N m, sagging positive) and shear V = dM/dx (N) now at xi (m from the
 * left support of route span 1..N, 0..L_span, taken on that span: xi = 0 is the right
 * side of its left support), the part asked for.  Either pointer may be NULL.
 */
void mg_sim_section(const struct mg_sim *sim, int span, double xi, enum mg_section_part part,
                    double *moment, double *shear);
/** Support j's (0..N) reaction now, N, up: V(x_j+) - V(x_j-) plus the loads on it (M-6.9). */
double mg_sim_reaction(const struct mg_sim *sim, int support, enum mg_section_part part);

/* What a run observes of the girders at a step (M-6.9), mode acceleration. */
struct mg_sections {
	double mid_moment[MG_MAX_SPANS];         /* each span's middle, N m */
	double support_moment[MG_MAX_SPANS + 1]; /* over support j: on span j + 1 (N: span N) */
	double shear_left[MG_MAX_SPANS + 1];     /* V(x_j-), N (0 before the route) */
	double shear_right[MG_MAX_SPANS + 1];    /* V(x_j+), N (0 past it) */
	double reaction[MG_MAX_SPANS + 1];       /* N, up */
	/* each girder's largest and smallest moment over its spans' ends, middles and eighths,
	 * N m, and where (route x, m) */
	double girder_max[MG_MAX_SPANS], girder_max_x[MG_MAX_SPANS];
	double girder_min[MG_MAX_SPANS], girder_min_x[MG_MAX_SPANS];
};
/** Span j's (1..N) mid-span moment now (N m, sagging +, mode acceleration), as a channel:
 * the loads are solved once a step for every span asked. */
double mg_sim_mid_moment(const struct mg_sim *sim, int span);
/* The static response of the train's rest loads crossing at v -> 0 (M-6.9b): the largest
 * over the train's positions of each span's mid-span deflection and moment of the loads
 * alone (the influence line's, exact), and the settled line's moment there, apart. */
struct mg_static_crossing {
	double deflection[MG_MAX_SPANS];    /* m, down: the loads' static u at mid-span, largest */
	double deflection_at[MG_MAX_SPANS]; /* the train's front then, m */
	double moment[MG_MAX_SPANS];        /* N m: the loads' static M at mid-span, largest */
	double moment_at[MG_MAX_SPANS];     /* m */
	double settlement_moment[MG_MAX_SPANS]; /* N m: M_U at mid-span (M-6.6), constant */
};
/** The static crossing of sim's train (its loads at rest, G at t = 0) over its guideway; call
 * it before the first step (it reads the rest forces). */
void mg_sim_static_crossing(const struct mg_sim *sim, struct mg_static_crossing *out);
/** The moments, shears and reactions of every span and support now; NaN where no load is
 * on the span's girder (nor, for a support, on either side's). */
void mg_sim_sections(const struct mg_sim *sim, struct mg_sections *out);

/**
 * Adds a velocity (m/s up, rad/s nose up) to the frame, for kick tests and studies: the EMS
 * car's frame; the mass and sprung models' contact masses (each load point by heave_rate +
 * chi pitch_rate).  False (nothing changed) for the force model, which has no vehicle state.
 */
bool mg_sim_kick(struct mg_sim *sim, double heave_rate, double pitch_rate);

/* ---- peaks of a run (M-9) ---- */

/* The values of the headline channels of one car at one instant. */
struct mg_snapshot {
	double t;           /* s */
	double x_front;     /* the train's front end (car 1's), m */
	int car;            /* 1-based: the car the values are of */
	double x_car;       /* that car's own front end: x_front - mg_car_front(car), m */
	double body_acc;    /* car body midpoint vertical acceleration, m/s^2, up */
	double frame_acc;   /* levitation frame midpoint acceleration, m/s^2, up */
	double gap_min;     /* smallest gap over the car's magnets, m */
	double current_max; /* largest coil current, A */
	double voltage_max; /* largest |coil voltage|, V */
};

struct mg_peak {
	double value;          /* signed value at the peak (extreme by magnitude, or minimum) */
	int index;             /* 1-based magnet (of the train) or span, 0 if not applicable */
	struct mg_snapshot at; /* everything else at that instant, of the car at.car */
};

/* The headline peaks of one car, or of the train (the extreme over its cars). */
struct mg_car_peaks {
	struct mg_peak body_acc, frame_acc, gap_min, current_max, voltage_max;
	struct mg_peak sprung_acc;  /* sprung: any one sprung mass, by |.| (index: load point) */
	struct mg_peak contact_max; /* mass, sprung: the largest contact force G_k, N */
};

struct mg_peaks {
	/* the train's: the extreme over every car and magnet; for one car, its own */
	struct mg_peak body_acc, frame_acc, gap_min, current_max, voltage_max;
	struct mg_peak sprung_acc, contact_max;
	int n_cars;
	struct mg_car_peaks car[MG_MAX_CARS]; /* each car's own */
	int n_spans;
	struct mg_peak span_deflection[MG_MAX_SPANS]; /* mid-span total u = U + u_d, m, down */
	struct mg_peak span_elastic[MG_MAX_SPANS];    /* mid-span u_d alone (Eq. 16), m, down */
	struct mg_peak span_deck_acc[MG_MAX_SPANS];   /* mid-span, EN band (M-9.4), m/s^2, down */
	struct mg_peak span_point_acc[MG_MAX_SPANS]; /* mid-span, every mode (M-6.4), m/s^2, down */
	/* bending moments (M-6.9), sagging positive, N m: each span's middle, over each support;
	 * the support's reaction, N, up; each the largest and the smallest of the run */
	struct mg_peak span_moment_max[MG_MAX_SPANS], span_moment_min[MG_MAX_SPANS];
	struct mg_peak support_moment_max[MG_MAX_SPANS + 1], support_moment_min[MG_MAX_SPANS + 1];
	struct mg_peak reaction_max[MG_MAX_SPANS + 1], reaction_min[MG_MAX_SPANS + 1];
	/* the shear either side of each support, N: the signed value of largest magnitude */
	struct mg_peak shear_left[MG_MAX_SPANS + 1], shear_right[MG_MAX_SPANS + 1];
	/* each girder's largest and smallest moment along it (M-6.9), N m, and where, m */
	struct mg_peak girder_moment_max[MG_MAX_SPANS], girder_moment_min[MG_MAX_SPANS];
	double girder_moment_max_x[MG_MAX_SPANS], girder_moment_min_x[MG_MAX_SPANS];
	int n_girders;
	struct mg_static_crossing statics;  /* the same loads at v -> 0 (M-6.9b), by mg_run */
	bool span_reached[MG_MAX_SPANS];    /* the train's front got onto the span */
	double support_x[MG_MAX_SPANS + 1]; /* x_j, m */
	/* the deck acceleration's last two steps per span and the last step's
	 * snapshot (of the first car), for the peak between steps (mg_peaks_update) */
	double deck_last[MG_MAX_SPANS][2];
	struct mg_snapshot last;
	int steps_seen;
};

/** Empty peaks for a run of scene (its cars and spans). */
void mg_peaks_init(struct mg_peaks *p, const struct mg_scene *scene);
/** The 0-based span whose peak in span_peaks (one of p's span arrays) is largest by
 * magnitude among the spans the car reached; -1 if it reached none. */
int mg_peaks_worst_span(const struct mg_peaks *p, const struct mg_peak *span_peaks);
/** The 0-based support whose peak in support_peaks (one of p's support arrays) is largest by
 * magnitude; -1 for none. */
int mg_peaks_worst_support(const struct mg_peaks *p, const struct mg_peak *support_peaks);
/** Folds the sim's current state into the peaks. */
void mg_peaks_update(struct mg_peaks *p, const struct mg_sim *sim);
/** The current instant's snapshot of car c (0-based). */
void mg_snapshot_take(const struct mg_sim *sim, int car, struct mg_snapshot *out);
/** The 0-based car whose peak body acceleration is largest by magnitude (the worst ride). */
int mg_peaks_worst_car(const struct mg_peaks *p);

/* ---- a whole run (src/core/run.c) ---- */

/* What a whole run gives: how it ended, its peaks, its ride comfort. */
struct mg_summary {
	struct mg_event event; /* status MG_OK if it reached t_end */
	int steps;
	struct mg_peaks peaks;
	int cars;
	struct mg_comfort_result comfort[MG_MAX_CARS]; /* car c's body at mid, front, rear ends */
	struct mg_contact contact; /* mass and sprung: loss of contact, force extremes (M-3.6f) */
};

/** Called once at t = 0 and after every step; returning false cancels the run. */
typedef bool (*mg_step_fn)(const struct mg_sim *sim, void *user);

/**
 * Runs a scene that mg_scene_check() accepted from rest to t_end, contact
 * or divergence, folding every step into out.  fn may be NULL.  Returns
 * MG_OK when the run ended by itself (out->event says how), MG_CANCELLED
 * when fn stopped it (out->comfort is then zero: a part of a record says
 * nothing of the ride), MG_ERR_NOMEM if set-up failed.
 */
enum mg_status mg_run(const struct mg_scene *scene, mg_step_fn fn, void *user,
                      struct mg_summary *out);
/** mg_run() on a shared rail (see mg_sim_create_on); rail may be NULL. */
enum mg_status mg_run_on(const struct mg_scene *scene, const struct mg_rail *rail, mg_step_fn fn,
                         void *user, struct mg_summary *out);
/**
 * mg_run_on() that cancel (may be NULL) can stop at any stage: in the rail
 * synthesis, in the time loop (asked once a step, done = the share of the
 * steps taken) and in Sperling's DFT at the end.  Returns MG_CANCELLED if
 * it did; out->event.status is then MG_CANCELLED (unless the run had ended
 * by itself before the DFT), out->comfort is zero and out->steps, the
 * peaks and event.t are what had been reached.
 */
enum mg_status mg_run_cancellable(const struct mg_scene *scene, const struct mg_rail *rail,
                                  mg_step_fn fn, void *user, const struct mg_cancel *cancel,
                                  struct mg_summary *out);

/* ---- resonance speeds (src/core/resonance.c, docs/model.md sec. 9.2) ---- */

struct mg_resonance {
	char kind[48]; /* "magnet passing = span f1", "span passing = frame heave", ... */
	char rule[16]; /* "f1 d/i", "f1 L/i", "f L/i" */
	int order;     /* i */
	double freq;   /* Hz */
	double speed;  /* m/s */
	double layout; /* span families: mg_layout_factor at this speed, 0..1; NAN otherwise */
};

/**
 * The speeds in [lo, hi] (m/s) at which the magnets' passing period d/v or
 * the span-passing period L/v meets the span's period or a vehicle mode's
 * (from the poles): v = f d / i, v = f L / i.  Writes at most max, returns
 * how many.
 */
int mg_resonance_speeds(const struct mg_scene *scene, double lo, double hi,
                        struct mg_resonance *out, int max);
/**
 * M-9.2b: the first-mode free vibration the whole train leaves on a simple
 * span crossed at v (m/s), as a fraction (0..1) of what its loads would
 * leave in phase, each at its largest: 0 is a layout that cancels the
 * resonance at v, 1 one that adds it up whole.  NAN on continuous girders,
 * unequal spans and the rigid guideway.
 */
double mg_layout_factor(const struct mg_scene *scene, double v);

#endif
