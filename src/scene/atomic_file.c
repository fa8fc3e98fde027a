/* Output files written whole or not at all (atomic_file.h). */
#define _GNU_SOURCE /* fopencookie: a FILE whose writes we see, to keep their errno */
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/*
 * No fsync() before the rename.  What we promise is that this program,
 * stopped at any point (a signal, a crash, a full disk, a failed write),
 * leaves the old file or the whole new one, and rename() alone gives that.
 * fsync() would add durability across a power cut or a kernel crash, at
 * the price of a disk flush per file: a rendered film writes thousands of
 * frames, a sweep or a study dozens of files, all of which can be
 * regenerated.  (ext4 and btrfs flush the data of a file renamed over
 * another anyway.)  Write errors are not lost by skipping it: local file
 * systems report ENOSPC and EDQUOT at write(), NFS at close(), and both
 * are checked.
 */

enum { NAME_MAX_LEN = 255, LINK_DEPTH = 40, TMP_ATTEMPTS = 1000 };

struct mg_file_sink {
	int fd;
	int error; /* errno of the first failed write or close, 0 none */
};

static atomic_uint tmp_counter;

/* strerror is not required to be thread-safe; the encoder threads call this */
static const char *reason(int e, char *buf, size_t len)
{
#if defined(__GLIBC__)
	return strerror_r(e, buf, len); /* the GNU variant (_GNU_SOURCE) */
#else
	return strerror_r(e, buf, len) == 0 ? buf : "unknown error";
#endif
}

static void say(char *err, size_t errlen, const char *name, const char *what, int e,
                const char *tail)
{
	char buf[128];
	if (err && errlen)
		snprintf(err, errlen, "%s: %s: %s%s", name, what, reason(e, buf, sizeof buf), tail);
}

static ssize_t sink_write(void *cookie, const char *buf, size_t n)
{
	struct mg_file_sink *s = cookie;
	size_t done = 0;
	while (done < n) {
		ssize_t w = write(s->fd, buf + done, n - done);
		if (w < 0 && errno == EINTR) /* a signal handler without SA_RESTART, on a pipe */
			continue;
		if (w <= 0) {
			if (!s->error)
				s->error = w < 0 ? errno : EIO;
			return done ? (ssize_t)done : -1;
		}
		done += (size_t)w;
	}
	return (ssize_t)done;
}

static int sink_close(void *cookie)
{
	struct mg_file_sink *s = cookie;
	int rc = close(s->fd);
	if (rc != 0 && !s->error)
		s->error = errno;
	s->fd = -1;
	return rc;
}

/* A name for one of our open descriptors: /dev/stdout, /dev/fd/N, /proc/self/fd/N; -1 if not. */
static int descriptor_of(const char *p)
{
	if (strcmp(p, "/dev/stdout") == 0)
		return 1;
	if (strcmp(p, "/dev/stderr") == 0)
		return 2;
	const char *digits = NULL;
	if (strncmp(p, "/dev/fd/", 8) == 0)
		digits = p + 8;
	else if (strncmp(p, "/proc/self/fd/", 14) == 0)
		digits = p + 14;
	if (!digits || !*digits || strspn(digits, "0123456789") != strlen(digits) ||
	    strlen(digits) > 6)
		return -1;
	return atoi(digits);
}

/*
 * Follows a chain of symlinks from path to the name it ends at, which need
 * not exist (a dangling link is written through, creating its target).
 * *fd_out is set when the chain passes through a name of an open
 * descriptor.  Returns 0, or an errno (ELOOP, ENAMETOOLONG).
 */
static int resolve(const char *path, char *out, size_t outlen, int *fd_out)
{
	char cur[MG_FILE_PATH_MAX];
	*fd_out = -1;
	if (snprintf(cur, sizeof cur, "%s", path) >= (int)sizeof cur)
		return ENAMETOOLONG;
	for (int depth = 0; depth < LINK_DEPTH; depth++) {
		int fd = descriptor_of(cur);
		struct stat st;
		if (fd >= 0) {
			*fd_out = fd;
			break;
		}
		if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
			break; /* the end: a file, or nothing yet (then creating it says why not) */
		char link[MG_FILE_PATH_MAX], next[MG_FILE_PATH_MAX];
		ssize_t n = readlink(cur, link, sizeof link - 1);
		if (n <= 0)
			break;
		link[n] = '\0';
		const char *slash = strrchr(cur, '/');
		int len;
		if (link[0] == '/' || !slash)
			len = snprintf(next, sizeof next, "%s", link);
		else
			len = snprintf(next, sizeof next, "%.*s/%s", (int)(slash - cur), cur, link);
		if (len >= (int)sizeof next)
			return ENAMETOOLONG;
		memcpy(cur, next, (size_t)len + 1);
		if (depth == LINK_DEPTH - 1)
			return ELOOP;
	}
	if (snprintf(out, outlen, "%s", cur) >= (int)outlen)
		return ENAMETOOLONG;
	return 0;
}

/* Wraps fd in o->f, which then owns it.  Returns 0 or an errno (fd closed). */
static int attach(struct mg_file *o, int fd)
{
	o->sink = malloc(sizeof *o->sink);
	if (o->sink) {
		*o->sink = (struct mg_file_sink){fd, 0};
		o->f =
		    fopencookie(o->sink, "w",
		                (cookie_io_functions_t){.write = sink_write, .close = sink_close});
	}
	if (!o->f) {
		free(o->sink);
		o->sink = NULL;
		close(fd);
		return ENOMEM;
	}
	return 0;
}

/* The temporary name beside target: TARGET.tmp.PID.N, the base cut to fit NAME_MAX. */
static bool temp_name(char *tmp, size_t len, const char *target)
{
	const char *slash = strrchr(target, '/');
	const char *base = slash ? slash + 1 : target;
	char suffix[48];
	int n = snprintf(suffix, sizeof suffix, ".tmp.%ld.%u", (long)getpid(),
	                 atomic_fetch_add(&tmp_counter, 1u));
	int keep = (int)strlen(base);
	if (keep + n > NAME_MAX_LEN)
		keep = NAME_MAX_LEN - n;
	return snprintf(tmp, len, "%.*s%.*s%s", (int)(base - target), target, keep, base, suffix) <
	       (int)len;
}

/* Writes straight into fd (-1: the open failed, errno says why), no rename. */
static bool write_in_place(struct mg_file *o, int fd, const char *path, char *err, size_t errlen)
{
	int e = fd < 0 ? errno : attach(o, fd);
	if (e) {
		say(err, errlen, path, "cannot write", e, "");
		return false;
	}
	o->direct = true;
	return true;
}

/*
 * The temporary files open now, for a signal handler that must end the
 * process at once (a second Ctrl-C): it may only call async-signal-safe
 * functions, so the names are kept in static slots, claimed and released
 * with atomics (the PNG writers open files from several threads).
 */
enum { TEMP_SLOTS = 64, SLOT_FREE = 0, SLOT_BUSY, SLOT_REMOVE, SLOT_KEEP };
static struct {
	atomic_int state;
	char tmp[MG_FILE_PATH_MAX], path[MG_FILE_PATH_MAX];
} temps[TEMP_SLOTS];

static void temp_register(struct mg_file *o)
{
	o->slot = -1;
	for (int i = 0; i < TEMP_SLOTS; i++) {
		int free_state = SLOT_FREE;
		if (atomic_compare_exchange_strong(&temps[i].state, &free_state, SLOT_BUSY)) {
			memcpy(temps[i].tmp, o->tmp, sizeof o->tmp);
			memcpy(temps[i].path, o->path, sizeof o->path);
			atomic_store(&temps[i].state, SLOT_REMOVE);
			o->slot = i;
			return;
		}
	}
}

static void temp_release(struct mg_file *o)
{
	if (o->slot >= 0)
		atomic_store(&temps[o->slot].state, SLOT_FREE);
	o->slot = -1;
}

void mg_file_keep_on_signal(struct mg_file *o)
{
	if (o->slot >= 0)
		atomic_store(&temps[o->slot].state, SLOT_KEEP);
}

void mg_file_signal_cleanup(void)
{
	for (int i = 0; i < TEMP_SLOTS; i++) {
		int st = atomic_load(&temps[i].state);
		if (st == SLOT_REMOVE)
			unlink(temps[i].tmp);
		else if (st == SLOT_KEEP)
			rename(temps[i].tmp, temps[i].path);
	}
}

bool mg_file_open(struct mg_file *o, const char *path, char *err, size_t errlen)
{
	memset(o, 0, sizeof *o);
	o->slot = -1; /* written in place, or not open: nothing to clean up */
	if (snprintf(o->name, sizeof o->name, "%s", path) >= (int)sizeof o->name) {
		say(err, errlen, "(a path)", "cannot write", ENAMETOOLONG, "");
		return false;
	}
	if (strcmp(path, "-") == 0) /* as Unix tools read it: standard output */
		return write_in_place(o, fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3),
		                      "standard output", err, errlen);
	int fd_num;
	int e = *path ? resolve(path, o->path, sizeof o->path, &fd_num) : ENOENT;
	if (e) {
		say(err, errlen, path, "cannot write", e, "");
		return false;
	}
	if (fd_num >= 0) /* the caller's descriptor: share it, offset and append mode included */
		return write_in_place(o, fcntl(fd_num, F_DUPFD_CLOEXEC, 3), path, err, errlen);
	struct stat st;
	bool exists = stat(o->path, &st) == 0;
	if (exists && S_ISDIR(st.st_mode)) {
		say(err, errlen, path, "cannot write", EISDIR, "");
		return false;
	}
	if (exists && !S_ISREG(st.st_mode)) /* a device or FIFO: in place */
		return write_in_place(o, open(o->path, O_WRONLY | O_NOCTTY | O_CLOEXEC), path, err,
		                      errlen);
	o->replacing = exists;
	int fd = -1;
	for (int attempt = 0; attempt < TMP_ATTEMPTS && fd < 0; attempt++) {
		if (!temp_name(o->tmp, sizeof o->tmp, o->path)) {
			say(err, errlen, path, "cannot write", ENAMETOOLONG, "");
			return false;
		}
		/* O_EXCL: never someone else's file, nor a link planted under our name;
		 * 0666 less the umask, which the kernel applies */
		fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
		if (fd < 0 && errno != EEXIST)
			break;
	}
	if (fd < 0) {
		say(err, errlen, path, "cannot write", errno, "");
		o->tmp[0] = '\0';
		return false;
	}
	if (exists) {
		/* the replaced file's owner and group where we may give them (as root; a
		 * group we are in), else ours; then its permission bits, set-id ones not */
		if ((st.st_uid != geteuid() || st.st_gid != getegid()) &&
		    fchown(fd, st.st_uid, st.st_gid) != 0 &&
		    fchown(fd, (uid_t)-1, st.st_gid) != 0) {
			/* not ours to give: the new file is ours */
		}
		if (fchmod(fd, st.st_mode & 0777) != 0) {
			/* it keeps 0666 less the umask */
		}
	}
	e = attach(o, fd);
	if (e) {
		unlink(o->tmp);
		o->tmp[0] = '\0';
		say(err, errlen, path, "cannot write", e, "");
		return false;
	}
	temp_register(o);
	return true;
}

/* Closes the stream; returns the first write or close error (0 none). */
static int close_stream(struct mg_file *o)
{
	int e = 0;
	if (fflush(o->f) != 0)
		e = errno;
	if (ferror(o->f) && !e)
		e = EIO;
	if (fclose(o->f) != 0 && !e)
		e = errno;
	o->f = NULL;
	if (o->sink->error) /* the first error, with the errno of the write itself */
		e = o->sink->error;
	free(o->sink);
	o->sink = NULL;
	return e;
}

bool mg_file_commit(struct mg_file *o, char *err, size_t errlen)
{
	if (!o->f) {
		say(err, errlen, o->name, "write failed", EBADF, "");
		return false;
	}
	int e = close_stream(o);
	if (o->direct) {
		if (e)
			say(err, errlen, o->name, "write failed", e, "");
		return e == 0;
	}
	if (!e && rename(o->tmp, o->path) != 0)
		e = errno;
	if (e) {
		unlink(o->tmp);
		say(err, errlen, o->name, "write failed", e,
		    o->replacing ? " (the file is as it was)" : " (nothing written)");
	}
	temp_release(o);
	o->tmp[0] = '\0';
	return e == 0;
}

void mg_file_abort(struct mg_file *o)
{
	if (!o->f)
		return;
	close_stream(o);
	if (!o->direct)
		unlink(o->tmp);
	temp_release(o);
	o->tmp[0] = '\0';
}

/* The name path ends at, as an absolute path: symlinks followed, the folder
 * made canonical; the file itself need not exist.  False if it cannot be said. */
static bool canonical(const char *path, char *out, size_t outlen)
{
	char end[MG_FILE_PATH_MAX], dir[MG_FILE_PATH_MAX], real[PATH_MAX];
	int fd;
	if (resolve(path, end, sizeof end, &fd) != 0 || fd >= 0)
		return false;
	const char *slash = strrchr(end, '/');
	const char *base = slash ? slash + 1 : end;
	if (slash == end)
		snprintf(dir, sizeof dir, "/");
	else
		snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - end) : 1,
		         slash ? end : ".");
	if (!realpath(dir, real))
		return false;
	return snprintf(out, outlen, "%s/%s", real, base) < (int)outlen;
}

bool mg_file_same(const char *a, const char *b)
{
	struct stat sa, sb;
	if (stat(a, &sa) == 0 && stat(b, &sb) == 0)
		return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
	/* not both there yet: the same name once links and folders are resolved */
	char ca[MG_FILE_PATH_MAX + PATH_MAX], cb[MG_FILE_PATH_MAX + PATH_MAX];
	return canonical(a, ca, sizeof ca) && canonical(b, cb, sizeof cb) && strcmp(ca, cb) == 0;
}

bool mg_file_keep_prefix(struct mg_file *o, long long bytes, bool replace, char *err, size_t errlen)
{
	if (!o->f) {
		say(err, errlen, o->name, "write failed", EBADF, "");
		return false;
	}
	close_stream(o); /* its error is the caller's to report: the prefix is what counts */
	if (o->direct)
		return true;
	int e = 0;
	if (truncate(o->tmp, (off_t)bytes) != 0 || (replace && rename(o->tmp, o->path) != 0))
		e = errno;
	if (e) {
		unlink(o->tmp);
		say(err, errlen, o->name, "cannot keep what was written", e,
		    o->replacing ? " (the file is as it was)" : " (nothing written)");
	}
	temp_release(o);
	if (e || replace)
		o->tmp[0] = '\0';
	return e == 0;
}

int mg_file_error(const struct mg_file *o)
{
	return o->sink ? o->sink->error : 0;
}
