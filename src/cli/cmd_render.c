/* maglev render: a run as a PNG frame sequence or a video (src/render/movie.h). */
#include "cli.h"
#include "movie.h"
#include "output.h"
#include "render_cli.h"
#include "render_video.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Ctrl-C (mg_catch_interrupts) stops the set-up too: a rich rail takes seconds */
static bool stop_asked(void *user, double done)
{
	(void)user;
	(void)done;
	return mg_interrupted != 0;
}

static const char usage_text[] =
    "usage: maglev render SCENE (--out DIR | --video FILE.mp4) [--set section.key=value ...]\n"
    "       [--fps 30] [--size 1280x720] [--view side|follow|span|overview] [--span K]\n"
    "       [--exaggerate N] [--slowmo 1] [--frames A:B] [--backend osmesa|egl] [--overwrite]\n"
    "       [--encoder-timeout 30]\n"
    "  --overwrite           remove the frame_*.png of an earlier render in DIR first\n";

bool mg_check_out_dir(const char *cmd, const char *dir)
{
	struct stat st;
	if (stat(dir, &st) != 0) {
		fprintf(stderr, "maglev %s: %s: %s (create the folder first)\n", cmd, dir,
		        strerror(errno));
		return false;
	}
	if (!S_ISDIR(st.st_mode)) {
		fprintf(stderr, "maglev %s: %s: not a folder\n", cmd, dir);
		return false;
	}
	if (access(dir, W_OK | X_OK) != 0) {
		fprintf(stderr, "maglev %s: %s: cannot write there: %s\n", cmd, dir,
		        strerror(errno));
		return false;
	}
	return true;
}

struct progress {
	bool tty;
	int last_len;
};

static bool on_frame(const struct mg_movie_progress *p, void *user)
{
	struct progress *pr = user;
	if (pr->tty) {
		double fps = p->elapsed > 0 ? p->done / p->elapsed : 0.0;
		double left = fps > 0 ? (p->total - p->done) / fps : 0.0;
		int width = 30, filled = p->total ? width * p->done / p->total : width;
		char bar[64];
		for (int i = 0; i < width; i++)
			bar[i] = i < filled ? '#' : '.';
		bar[width] = '\0';
		fprintf(stderr, "\r[%s] %d/%d frames  %.1f fps  %.0f s left ", bar, p->done,
		        p->total, fps, left);
		fflush(stderr);
		pr->last_len = 1;
	}
	return !mg_interrupted;
}

/* More frames than a report's video needs: 9 h at 30 fps. */
enum { MAX_FRAMES = 1000000 };

/* The frame_NNNNN.png files in dir (an earlier render's); with remove, they are deleted.
 * Returns how many there were (removed), or -1 if one could not be removed (errno). */
static int old_frames(const char *dir, bool remove)
{
	DIR *d = opendir(dir);
	if (!d)
		return 0;
	int n = 0;
	for (struct dirent *e; (e = readdir(d));) {
		int index;
		char tail[8], path[8192];
		if (sscanf(e->d_name, "frame_%d.%7s", &index, tail) != 2 ||
		    strcmp(tail, "png") != 0)
			continue;
		snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
		if (remove && unlink(path) != 0) {
			closedir(d);
			return -1;
		}
		n++;
	}
	closedir(d);
	return n;
}

/* "A:B" or "A:" (to the end: *last = -1), 0 <= A <= B <= 1e7. */
static bool parse_frames(const char *v, int *first, int *last)
{
	char *end;
	long f0 = strtol(v, &end, 10), f1 = -1;
	bool ok = end != v && *end == ':' && f0 >= 0;
	if (ok && end[1]) {
		const char *p = end + 1;
		f1 = strtol(p, &end, 10);
		ok = end != p && !*end && f1 >= f0;
	}
	if (!ok || f0 > 10000000 || f1 > 10000000)
		return false;
	*first = (int)f0;
	*last = (int)f1;
	return true;
}

/* What the command line asked for. */
struct request {
	struct mg_scene_args args;
	struct mg_movie_config cfg;
	bool overwrite;
	const char *video; /* --video FILE, or NULL */
	double stall_s;    /* --encoder-timeout, s */
	int span;          /* --span K, 0 if not given */
};

/* Reads the options into rq; MG_EXIT_OK or the exit code of a usage error (said). */
/* render's options as typed, before they are read as numbers and names */
struct render_words {
	const char *fps, *size, *view, *backend, *exag, *slowmo, *frames, *span, *stall;
};

/* the command line into rq (the scene, --out, --video, --overwrite) and o; false after
 * saying why */
static bool render_scan(int argc, char **argv, struct request *rq, struct render_words *o)
{
	const struct mg_opt opts[] = {
	    {.name = "--out", .what = "a folder", .value = &rq->cfg.out_dir},
	    {.name = "--video", .what = "a file (.mp4)", .value = &rq->video},
	    {.name = "--fps", .what = "a number", .value = &o->fps},
	    {.name = "--size", .what = "WIDTHxHEIGHT", .value = &o->size},
	    {.name = "--view", .what = "side, follow, span or overview", .value = &o->view},
	    {.name = "--span", .what = "a span number", .value = &o->span},
	    {.name = "--backend", .what = "osmesa or egl", .value = &o->backend},
	    {.name = "--exaggerate", .what = "a number", .value = &o->exag},
	    {.name = "--slowmo", .what = "a number", .value = &o->slowmo},
	    {.name = "--frames", .what = "A:B", .value = &o->frames},
	    {.name = "--overwrite", .flag = &rq->overwrite},
	    {.name = "--encoder-timeout", .what = "seconds", .value = &o->stall},
	    MG_OPT_END};
	return !mg_scan("render", argc, argv, &rq->args, opts, NULL, 0, NULL);
}

/* the picture: --fps, --size, --view and --span into rq's config; false after saying why */
static bool render_picture(const struct render_words *o, struct request *rq)
{
	struct mg_movie_config *cfg = &rq->cfg;
	if (o->fps &&
	    (!mg_parse_real(o->fps, &cfg->fps) || !(cfg->fps >= 0.01 && cfg->fps <= 1000))) {
		fprintf(stderr, "maglev render: --fps: must be a number in [0.01, 1000] (got %s)\n",
		        o->fps);
		return false;
	}
	if (o->size && !mg_parse_size(o->size, &cfg->width, &cfg->height)) {
		fprintf(
		    stderr,
		    "maglev render: --size: must be WIDTHxHEIGHT in px, e.g. 1280x720 (got %s)\n",
		    o->size);
		return false;
	}
	if (o->view && !mg_view_parse(o->view, &cfg->view)) {
		fprintf(stderr,
		        "maglev render: --view: unknown view '%s' (side, follow, span or "
		        "overview)\n",
		        o->view);
		return false;
	}
	if (o->span) {
		char *end;
		long k = strtol(o->span, &end, 10);
		if (end == o->span || *end || k < 1 || k > MG_MAX_SPANS) {
			fprintf(stderr,
			        "maglev render: --span: must be a span number, 1 to the "
			        "scene's spans (got %s)\n",
			        o->span);
			return false;
		}
		if (o->view && cfg->view != MG_VIEW_SPAN) {
			fprintf(stderr,
			        "maglev render: --span %s frames one span: it goes with --view "
			        "span (or alone), not --view %s\n",
			        o->span, o->view);
			return false;
		}
		rq->span = (int)k;
		cfg->view = MG_VIEW_SPAN;
	}
	return true;
}

/* --backend, --exaggerate, --slowmo, --frames and --encoder-timeout into rq; false after
 * saying why */
static bool render_timing(const struct render_words *o, struct request *rq)
{
	struct mg_movie_config *cfg = &rq->cfg;
	if (o->backend && !mg_backend_parse(o->backend, &cfg->backend)) {
		fprintf(stderr, "maglev render: --backend: unknown back end '%s' (osmesa or egl)\n",
		        o->backend);
		return false;
	}
	if (o->exag && (!mg_parse_real(o->exag, &cfg->exaggerate) ||
	                !(cfg->exaggerate >= 1 && cfg->exaggerate <= 1e5))) {
		fprintf(stderr,
		        "maglev render: --exaggerate: must be a number in [1, 100000] (got %s)\n",
		        o->exag);
		return false;
	}
	if (o->slowmo && (!mg_parse_real(o->slowmo, &cfg->slowmo) ||
	                  !(cfg->slowmo >= 1e-3 && cfg->slowmo <= 1e6))) {
		fprintf(stderr,
		        "maglev render: --slowmo: must be a number in [0.001, 1e6] (got %s)\n",
		        o->slowmo);
		return false;
	}
	if (o->frames && !parse_frames(o->frames, &cfg->first, &cfg->last)) {
		fprintf(stderr,
		        "maglev render: --frames: must be A:B or A: with 0 <= A <= B (got %s)\n",
		        o->frames);
		return false;
	}
	rq->stall_s = MG_ENCODER_STALL_S;
	if (o->stall && (!mg_parse_real(o->stall, &rq->stall_s) ||
	                 !(rq->stall_s >= 1.0 && rq->stall_s <= 3600.0))) {
		fprintf(stderr,
		        "maglev render: --encoder-timeout: must be seconds in [1, 3600] (got %s)\n",
		        o->stall);
		return false;
	}
	return true;
}

/* the request as a whole: a scene, somewhere to put the frames, a size that can be drawn;
 * false after saying why */
static bool render_whole(const struct request *rq)
{
	const struct mg_movie_config *cfg = &rq->cfg;
	char why[4300];
	if (rq->video && !mg_video_name_ok(rq->video, why, sizeof why)) {
		fprintf(stderr, "maglev render: %s\n", why);
		return false;
	}
	if (!rq->args.path || (!cfg->out_dir && !rq->video)) {
		fprintf(stderr, "maglev render: %s\n%s",
		        !rq->args.path ? "which scene?" : "--out DIR or --video FILE is needed",
		        usage_text);
		return false;
	}
	if (cfg->width < MG_GFX_MIN_SIZE || cfg->height < MG_GFX_MIN_SIZE ||
	    cfg->width > MG_GFX_MAX_SIZE || cfg->height > MG_GFX_MAX_SIZE) {
		fprintf(stderr, "maglev render: --size %dx%d: each side must be %d to %d px\n",
		        cfg->width, cfg->height, MG_GFX_MIN_SIZE, MG_GFX_MAX_SIZE);
		return false;
	}
	return true;
}

/* scan, then read each option (the order of the messages: the options', then the whole's) */
static int read_request(int argc, char **argv, struct request *rq)
{
	rq->cfg = mg_movie_config_default();
	rq->cfg.out_dir = NULL;
	struct render_words o = {0};
	if (!render_scan(argc, argv, rq, &o) || !render_picture(&o, rq) || !render_timing(&o, rq) ||
	    !render_whole(rq))
		return MG_EXIT_USAGE;
	return MG_EXIT_OK;
}

/* The folder that holds path (its own copy in buf): "." for a bare name. */
static const char *parent_of(const char *path, char *buf, size_t n)
{
	snprintf(buf, n, "%s", path);
	size_t len = strlen(buf);
	while (len > 1 && buf[len - 1] == '/') /* "a/b/" is b in a */
		buf[--len] = '\0';
	char *slash = strrchr(buf, '/');
	if (!slash)
		return ".";
	if (slash == buf)
		slash[1] = '\0'; /* "/x": in "/" */
	else
		*slash = '\0';
	return buf;
}

/*
 * --out: an existing folder we may write into, or one to make (*make) in an existing
 * parent; a parent that is missing too is most likely a typing error, said as such.
 */
static bool check_out(const char *dir, bool *make)
{
	struct stat st;
	*make = false;
	if (stat(dir, &st) != 0 && errno == ENOENT) {
		char buf[4096];
		const char *parent = parent_of(dir, buf, sizeof buf);
		if (stat(parent, &st) != 0 || !S_ISDIR(st.st_mode)) {
			fprintf(
			    stderr,
			    "maglev render: %s: No such file or directory, nor its parent %s (a "
			    "missing --out folder is made, in a folder that exists)\n",
			    dir, parent);
			return false;
		}
		if (!mg_check_out_dir("render", parent))
			return false;
		*make = true;
		return true;
	}
	return mg_check_out_dir("render", dir);
}

/* Whether in (at path) is named as a frame_N.png that --out DIR writes or removes (said). */
static bool frame_is(const struct request *rq, const char *path, const struct mg_input *in)
{
	const char *slash = strrchr(path, '/'), *base = slash ? slash + 1 : path;
	int index;
	char tail[8], frame[8192];
	if (!rq->cfg.out_dir || sscanf(base, "frame_%d.%7s", &index, tail) != 2 ||
	    strcmp(tail, "png") != 0)
		return false;
	snprintf(frame, sizeof frame, "%s/%s", rq->cfg.out_dir, base);
	return mg_refuse_input("render", "--out", frame, in, 1,
	                       "render into another folder, or rename the file read");
}

/* Whether the video, or a frame_N.png that --out DIR writes or --overwrite removes, is the
 * scene being read or its rail profile (said, true). */
static bool scene_is_output(const struct request *rq, const struct mg_scene *sc)
{
	struct mg_input in[2];
	int n = mg_scene_inputs(rq->args.path, sc, in);
	if (mg_refuse_input("render", "--video", rq->video, in, n, NULL))
		return true;
	if (in[1].path && frame_is(rq, in[1].path, &in[1]))
		return true;
	return frame_is(rq, rq->args.path, &in[0]);
}

/* --video FILE: ffmpeg on PATH (into ffmpeg), the file's folder there, the file new
 * unless --overwrite. */
static int check_video(const struct request *rq, char *ffmpeg, size_t n)
{
	if (!mg_find_program("ffmpeg", ffmpeg, n)) {
		fprintf(
		    stderr,
		    "maglev render: --video needs ffmpeg, which is not on PATH: install it "
		    "(apt-get install ffmpeg), or render PNG frames with --out DIR and make the "
		    "video from them elsewhere\n");
		return MG_EXIT_IO;
	}
	char buf[4096];
	if (!mg_check_out_dir("render", parent_of(rq->video, buf, sizeof buf)))
		return MG_EXIT_IO;
	struct stat st;
	if (stat(rq->video, &st) == 0 && !rq->overwrite) {
		fprintf(stderr,
		        "maglev render: %s exists: choose another name, or add --overwrite to "
		        "replace it\n",
		        rq->video);
		return MG_EXIT_USAGE;
	}
	return MG_EXIT_OK;
}

/* The lines after a render: what was drawn, how to make (or where is) the video. */
static void summary(const struct request *rq, const struct mg_movie_result *res, bool whole,
                    int cars)
{
	const struct mg_movie_config *cfg = &rq->cfg;
	double rate = res->elapsed > 0 ? res->written / res->elapsed : 0.0;
	printf("%d frames (%d to %d) of %dx%d, %s view, x%g, in %.2f s (%.1f frames/s) on %s, %s\n",
	       res->written, res->first, res->last, cfg->width, cfg->height,
	       mg_view_name(cfg->view), res->exaggerate, res->elapsed, rate,
	       mg_backend_name(cfg->backend), res->gl_renderer);
	if (res->exag_chosen) /* docs/model.md sec. 10: the overview's magnification */
		printf("vertical x%g chosen: the run's largest vertical displacement, %.1f mm "
		       "(settlement or heave), drawn as %.0f %% of the frame's height "
		       "(--exaggerate N sets it)\n",
		       res->exaggerate, 1e3 * res->displacement, 100 * MG_WORLD_OVERVIEW_SHARE);
	/* the chart is the first car's, as maglev run's peak is for one car */
	printf("each frame is %.4g s of the run (%g fps, slow motion x%g); the acceleration "
	       "chart spans +-%g m/s^2 in every frame (%s peak %.3g)\n",
	       res->frame_dt, cfg->fps, cfg->slowmo, res->acc_range,
	       cars > 1 ? "car 1's" : "the run's", res->acc_peak);
	double seconds = (res->last - res->first + 1) / cfg->fps;
	if (rq->video) {
		printf("video: %s written by ffmpeg (%d frames, %.2f s at %g fps)\n", rq->video,
		       res->last - res->first + 1, seconds, cfg->fps);
	} else {
		char cmd[16384], out[4200];
		snprintf(out, sizeof out, "%s/maglev.mp4", cfg->out_dir);
		mg_ffmpeg_command(cmd, sizeof cmd,
		                  &(struct mg_video_request){.width = cfg->width,
		                                             .height = cfg->height,
		                                             .fps = cfg->fps,
		                                             .target = out,
		                                             .dir = cfg->out_dir,
		                                             .first = res->first});
		printf("video: %s\n", cmd);
	}
	/* a video of a few seconds is over before it is seen: say how to slow it down */
	if (whole && seconds < 5.0) {
		double k = ceil(5.0 / seconds);
		printf("the video lasts %.2f s: --slowmo %g makes it %.2f s\n", seconds,
		       cfg->slowmo * k, seconds * k);
	}
}

/* What a render says at its end, and its exit code. */
static int render_end(const struct request *rq, enum mg_movie_status st,
                      const struct mg_movie_result *res, bool video_ok, const char *err,
                      const char *verr, const struct mg_scene *sc)
{
	const struct mg_movie_config *cfg = &rq->cfg;
	switch (st) {
	case MG_MOVIE_OK: break;
	case MG_MOVIE_CANCELLED:
		if (rq->video)
			fprintf(stderr,
			        "maglev render: interrupted: ffmpeg ended and the unfinished video "
			        "%s removed%s\n",
			        rq->video, cfg->out_dir ? "" : " (--out DIR keeps the frames)");
		if (cfg->out_dir)
			fprintf(stderr, "maglev render: interrupted: %d whole frames kept in %s\n",
			        res->written, cfg->out_dir);
		return 130;
	case MG_MOVIE_ERR_INPUT: fprintf(stderr, "maglev render: %s\n", err); return MG_EXIT_USAGE;
	default:
		fprintf(stderr, "maglev render: %s\n", err);
		if (rq->video && *verr) /* how ffmpeg ended, when it ended by itself */
			fprintf(stderr, "maglev render: --video %s: %s\n", rq->video, verr);
		if (res->written && cfg->out_dir)
			fprintf(stderr, "maglev render: %d whole frames kept in %s\n", res->written,
			        cfg->out_dir);
		return MG_EXIT_IO;
	}
	if (!video_ok) {
		fprintf(stderr, "maglev render: --video %s: %s\n", rq->video, verr);
		return MG_EXIT_IO;
	}
	summary(rq, res, cfg->first == 0 && cfg->last < 0, sc->train.cars);
	/* the frames show the run up to its end; how it ended, as `maglev run` says it */
	if (res->event.status != MG_OK)
		mg_print_outcome(stdout, &res->event);
	return mg_outcome_exit(res->event.status);
}

/* What the checks found: a folder to make, and an earlier render's frames in it. */
struct render_plan {
	bool make_out;
	int old;           /* frame_*.png of an earlier render there */
	char ffmpeg[4096]; /* the encoder found for --video */
};

/* Check: the outputs (the folder, the encoder, an earlier render's frames), before the scene. */
static int render_check_outputs(struct request *rq, struct render_plan *pl)
{
	struct mg_movie_config *cfg = &rq->cfg;
	int rc;
	if (cfg->out_dir && !check_out(cfg->out_dir, &pl->make_out))
		return MG_EXIT_IO;
	if (rq->video && (rc = check_video(rq, pl->ffmpeg, sizeof pl->ffmpeg)))
		return rc;
	/* an earlier render's frames would be joined with these by the ffmpeg command */
	pl->old = cfg->out_dir && !pl->make_out ? old_frames(cfg->out_dir, false) : 0;
	if (pl->old > 0 && !rq->overwrite) {
		fprintf(stderr,
		        "maglev render: %s holds %d frame_*.png of an earlier render, which a "
		        "video of these frames would take in too: render into an empty folder, or "
		        "add --overwrite to remove them first\n",
		        cfg->out_dir, pl->old);
		return MG_EXIT_USAGE;
	}
	return MG_EXIT_OK;
}

/* Check: the scene against the request (its outputs, --span, the frame count). */
static int render_check_scene(struct request *rq, const struct mg_scene *sc)
{
	struct mg_movie_config *cfg = &rq->cfg;
	if (scene_is_output(rq, sc))
		return MG_EXIT_USAGE;
	if (rq->span > sc->guideway.n_spans) {
		fprintf(stderr, "maglev render: --span %d: the scene has spans 1 to %d\n", rq->span,
		        sc->guideway.n_spans);
		return MG_EXIT_USAGE;
	}
	cfg->span = rq->span;
	struct mg_derived d;
	mg_derive(sc, &d);
	double n_frames = floor(d.t_end * cfg->fps * cfg->slowmo) + 1.0;
	if (n_frames > MAX_FRAMES) {
		fprintf(stderr,
		        "maglev render: %.3g frames (t_end %g s x %g fps x slow motion %g): more "
		        "than %d; lower --fps or --slowmo\n",
		        n_frames, d.t_end, cfg->fps, cfg->slowmo, MAX_FRAMES);
		return MG_EXIT_USAGE;
	}
	return MG_EXIT_OK;
}

/* The scene is good: now, and only now, the folder changes (made, or emptied of old frames). */
static int render_prepare_folder(const struct mg_movie_config *cfg, const struct render_plan *pl)
{
	if (pl->make_out && mkdir(cfg->out_dir, 0777) != 0 && errno != EEXIST) {
		fprintf(stderr, "maglev render: %s: cannot make the folder: %s\n", cfg->out_dir,
		        strerror(errno));
		return MG_EXIT_IO;
	}
	if (pl->old > 0) {
		if (old_frames(cfg->out_dir, true) < 0) {
			fprintf(stderr, "maglev render: %s: cannot remove the earlier frames: %s\n",
			        cfg->out_dir, strerror(errno));
			return MG_EXIT_IO;
		}
		fprintf(stderr,
		        "maglev render: removed the %d frame_*.png of an earlier render from %s "
		        "(--overwrite)\n",
		        pl->old, cfg->out_dir);
	}
	return MG_EXIT_OK;
}

/* Compute: the frames (and the video through the encoder); the exit status, reported. */
static int render_frames(struct request *rq, const struct mg_scene *sc, const char *ffmpeg)
{
	struct mg_movie_config *cfg = &rq->cfg;
	cfg->png = cfg->out_dir != NULL;
	struct mg_encoder enc = {.pid = -1, .fd = -1, .stall_s = rq->stall_s};
	cfg->video_stall_s = rq->stall_s;
	char err[1024] = "";
	if (rq->video) {
		struct mg_video_request video = {.width = cfg->width,
		                                 .height = cfg->height,
		                                 .fps = cfg->fps,
		                                 .target = rq->video,
		                                 .ffmpeg = ffmpeg};
		if (!mg_encoder_start(&enc, &video, err, sizeof err)) {
			fprintf(stderr, "maglev render: %s\n", err);
			return MG_EXIT_IO;
		}
		cfg->video_fd = enc.fd;
	}
	struct mg_cancel on_interrupt = {stop_asked, NULL};
	cfg->cancel = &on_interrupt; /* Ctrl-C during the rail's set-up stops it too */
	mg_catch_interrupts();       /* one handler for every command (output.c) */
	struct progress pr = {isatty(STDERR_FILENO) != 0, 0};
	struct mg_movie_result res;
	enum mg_movie_status st = mg_movie_render(sc, cfg, on_frame, &pr, &res, err, sizeof err);
	if (pr.last_len)
		fputc('\n', stderr);
	/* the video is kept if every frame was drawn and ffmpeg finishes it; on Ctrl-C ffmpeg
	 * is ended and the unfinished video removed (README: render with --out to keep the
	 * frames), so that the stop is within a second whatever ffmpeg is doing */
	char verr[512] = "";
	bool video_ok = !rq->video || mg_encoder_finish(&enc, st == MG_MOVIE_OK && !mg_interrupted,
	                                                verr, sizeof verr);
	if (st == MG_MOVIE_OK && rq->video && (enc.interrupted || mg_interrupted))
		st = MG_MOVIE_CANCELLED; /* Ctrl-C after the last frame, or as ffmpeg finished */
	return render_end(rq, st, &res, video_ok, err, verr, sc);
}

int mg_cmd_render(int argc, char **argv)
{
	struct request rq = {0};
	struct render_plan pl = {0};
	struct mg_scene sc;
	int rc = read_request(argc, argv, &rq);
	if (rc == MG_EXIT_OK)
		rc = render_check_outputs(&rq, &pl);
	if (rc == MG_EXIT_OK)
		rc = mg_load_scene(&rq.args, &sc);
	if (rc == MG_EXIT_OK)
		rc = render_check_scene(&rq, &sc);
	if (rc == MG_EXIT_OK)
		rc = render_prepare_folder(&rq.cfg, &pl);
	if (rc != MG_EXIT_OK)
		return rc;
	return render_frames(&rq, &sc, pl.ffmpeg);
}
