/* The terminal (term.h): the explorer's one curses owner, after htop's CRT.c. */
#define NCURSES_WIDECHAR 1

#include "term.h"

#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <langinfo.h>
#include <limits.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>
#include <wchar.h>

static struct {
	bool started, headless, utf8, color;
	bool bytes_in; /* keys read as bytes (a locale that is not UTF-8): see read_key_bytes */
	SCREEN *screen;
	FILE *out, *in; /* what newterm() was given (closed at stop when headless) */
	int wake[2];    /* self-pipe: signals and worker threads wake term_wait() */
	attr_t attr[R_ROLES];
	short pair[R_ROLES];
} T = {.wake = {-1, -1}};

/*
 * What a signal handler may use to give the terminal back, set up by
 * term_start() so that the handler calls no curses (endwin() is not
 * async-signal-safe: it takes curses' locks and stdio buffers, and a crash
 * inside curses would re-enter it).  The handler only write()s the saved
 * terminfo strings, tcsetattr()s the saved termios and raise()s.
 */
static struct {
	volatile sig_atomic_t armed; /* the terminal is ours: a handler must give it back */
	int tty_fd;                  /* the terminal (a dup of stdout) */
	int null_fd;                 /* /dev/null: put over stdout so curses writes no more */
	int err_fd;                  /* the real stderr while fd 2 goes to cap_fd, else -1 */
	int cap_fd;                  /* unlinked file catching stderr while the screen is ours */
	struct termios tio;          /* the terminal's modes before curses */
	char seq[512];               /* CAN sgr0 op cnorm rmkx rmcup (or clear) */
	size_t seq_len;
} R = {.tty_fd = -1, .null_fd = -1, .err_fd = -1, .cap_fd = -1};

static volatile sig_atomic_t quit_sig, resize_flag, tstp_flag;
static atomic_flag restoring = ATOMIC_FLAG_INIT;

/* ---- giving the terminal back from anywhere, signal handlers included ---- */

/* Appends a terminfo string without its padding ("$<5>"), which only tputs() understands. */
static void seq_add(const char *cap)
{
	if (!cap || cap == (const char *)-1)
		return;
	for (const char *c = cap; *c && R.seq_len + 1 < sizeof R.seq; c++) {
		if (c[0] == '$' && c[1] == '<' && strchr(c, '>')) {
			c = strchr(c, '>');
			continue;
		}
		R.seq[R.seq_len++] = *c;
	}
}

static void write_all(int fd, const char *buf, size_t len)
{
	while (len > 0) {
		ssize_t n = write(fd, buf, len);
		if (n < 0 && errno == EINTR)
			continue;
		if (n <= 0)
			return;
		buf += n;
		len -= (size_t)n;
	}
}

static void write_str(int fd, const char *s)
{
	write_all(fd, s, strlen(s));
}

/* Copies what stderr got while the screen was ours to the real stderr (async-signal-safe). */
static void replay_stderr(void)
{
	if (R.cap_fd < 0 || R.err_fd < 0)
		return;
	char buf[4096];
	if (lseek(R.cap_fd, 0, SEEK_SET) != 0)
		return;
	for (ssize_t n; (n = read(R.cap_fd, buf, sizeof buf)) > 0;)
		write_all(R.err_fd, buf, (size_t)n);
}

/*
 * The terminal as it was, with nothing but async-signal-safe calls: stdout
 * goes to /dev/null first, so that the UI thread, if it is drawing, cannot
 * write after us; CAN ends an escape sequence cut in the middle.  Once only.
 */
static bool emergency_restore(void)
{
	if (!R.armed || atomic_flag_test_and_set(&restoring))
		return false;
	int saved = errno;
	dup2(R.null_fd, STDOUT_FILENO);
	write_all(R.tty_fd, R.seq, R.seq_len);
	tcsetattr(R.tty_fd, TCSANOW, &R.tio);
	if (R.err_fd >= 0) {
		replay_stderr();
		dup2(R.err_fd, STDERR_FILENO);
	}
	R.armed = 0;
	errno = saved;
	return true;
}

static const struct {
	int sig;
	const char *name, *what;
} fatal_sigs[] = {
    {SIGSEGV, "SIGSEGV", "invalid memory access"},
    {SIGBUS, "SIGBUS", "bus error"},
    {SIGFPE, "SIGFPE", "arithmetic exception"},
    {SIGILL, "SIGILL", "illegal instruction"},
    {SIGABRT, "SIGABRT", "aborted"},
    {SIGSYS, "SIGSYS", "bad system call"},
    {SIGXCPU, "SIGXCPU", "CPU time limit"},
    {SIGXFSZ, "SIGXFSZ", "file size limit"},
    {SIGPIPE, "SIGPIPE", "broken pipe"},
    {SIGALRM, "SIGALRM", "alarm"},
    {SIGVTALRM, "SIGVTALRM", "virtual alarm"},
    {SIGUSR1, "SIGUSR1", "user signal 1"},
    {SIGUSR2, "SIGUSR2", "user signal 2"},
};

/* Dies of sig with its default action: the exit status says so, a core is still dumped. */
static void die_of(int sig)
{
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = SIG_DFL;
	sigemptyset(&sa.sa_mask);
	sigaction(sig, &sa, NULL);
	sigset_t set;
	sigemptyset(&set);
	sigaddset(&set, sig);
	pthread_sigmask(SIG_UNBLOCK, &set, NULL);
	raise(sig);
	_exit(128 + sig); /* not reached: the default of every signal here ends the process */
}

/*
 * A crash, or a signal whose default is to end the process: the terminal
 * back, one line on stderr, then death by the same signal.  SIGSEGV and
 * the like, raised again with the default action, fault again at once.
 */
static void on_fatal(int sig)
{
	if (emergency_restore()) {
		const char *name = "a signal", *what = "";
		for (size_t i = 0; i < sizeof fatal_sigs / sizeof fatal_sigs[0]; i++)
			if (fatal_sigs[i].sig == sig) {
				name = fatal_sigs[i].name;
				what = fatal_sigs[i].what;
			}
		int fd = R.err_fd >= 0 ? R.err_fd : STDERR_FILENO;
		write_str(fd, "maglev tui: fatal signal ");
		write_str(fd, name);
		write_str(fd, " (");
		write_str(fd, what);
		write_str(fd, "): the terminal is restored\n");
	}
	die_of(sig);
}

/*
 * Ctrl-C, SIGQUIT, SIGTERM, SIGHUP: the main loop leaves at once.  Ctrl-C or
 * SIGQUIT again before it has: the terminal back and death by the signal,
 * so that a stuck loop cannot keep the terminal.  SIGTERM and SIGHUP never
 * take that way: a hang-up often comes twice (the kernel, then the shell),
 * and the loop's way out keeps unsaved edits.
 */
static void on_quit(int sig)
{
	if (quit_sig && (sig == SIGINT || sig == SIGQUIT)) {
		emergency_restore();
		die_of(sig);
	}
	quit_sig = sig;
	term_wake();
}

static void on_winch(int sig)
{
	(void)sig;
	resize_flag = 1;
	term_wake();
}

/* Ctrl-Z: taken by the main loop (suspend()), where curses may be called. */
static void on_tstp(int sig)
{
	(void)sig;
	tstp_flag = 1;
	term_wake();
}

enum { N_QUIT = 4, N_FATAL = sizeof fatal_sigs / sizeof fatal_sigs[0] };
static const int quit_sigs[N_QUIT] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
/* what the signals did before ours, given back at term_stop() */
static struct sigaction old_quit[N_QUIT], old_winch, old_tstp, old_fatal[N_FATAL];
static bool signals_ours;

static void install_signals(void)
{
	if (signals_ours)
		return;
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sigemptyset(&sa.sa_mask);
	sa.sa_handler = on_quit;
	for (int i = 0; i < N_QUIT; i++)
		sigaction(quit_sigs[i], &sa, &old_quit[i]);
	sa.sa_handler = on_winch;
	sa.sa_flags = SA_RESTART;
	sigaction(SIGWINCH, &sa, &old_winch);
	sa.sa_handler = on_tstp; /* headless: Ctrl-Z stops a script run as any program */
	if (!T.headless)
		sigaction(SIGTSTP, &sa, &old_tstp);
	sa.sa_handler = on_fatal;
	sa.sa_flags = 0;
	for (int i = 0; i < N_FATAL; i++)
		sigaction(fatal_sigs[i].sig, &sa, &old_fatal[i]);
	signals_ours = true;
}

static void restore_signals(void)
{
	if (!signals_ours)
		return;
	for (int i = 0; i < N_QUIT; i++)
		sigaction(quit_sigs[i], &old_quit[i], NULL);
	sigaction(SIGWINCH, &old_winch, NULL);
	if (!T.headless)
		sigaction(SIGTSTP, &old_tstp, NULL);
	for (int i = 0; i < N_FATAL; i++)
		sigaction(fatal_sigs[i].sig, &old_fatal[i], NULL);
	signals_ours = false;
}

void term_wake(void)
{
	if (T.wake[1] >= 0) {
		int saved = errno;
		ssize_t n = write(T.wake[1], "w", 1);
		(void)n; /* full pipe: a wake-up is already pending */
		errno = saved;
	}
}

int term_quit_signal(void)
{
	return quit_sig;
}

void term_quit_dismiss(void)
{
	quit_sig = 0;
}

/* ---- colours ---- */

static void setup_roles(bool color)
{
	/* fg, bg (-1 = the terminal's), attribute with colour, attribute without */
	static const struct {
		short fg, bg;
		attr_t with, without;
	} role[R_ROLES] = {
	    [R_NORMAL] = {-1, -1, A_NORMAL, A_NORMAL},
	    [R_TITLE] = {COLOR_BLACK, COLOR_CYAN, A_NORMAL, A_REVERSE},
	    [R_TAB] = {COLOR_BLACK, COLOR_YELLOW, A_BOLD, A_BOLD},
	    [R_HEADER] = {COLOR_CYAN, -1, A_BOLD, A_BOLD},
	    [R_DIM] = {-1, -1, A_DIM, A_DIM},
	    [R_SELECT] = {-1, -1, A_REVERSE, A_REVERSE},
	    [R_EDIT] = {COLOR_BLACK, COLOR_YELLOW, A_NORMAL, A_UNDERLINE},
	    [R_ERROR] = {COLOR_RED, -1, A_BOLD, A_BOLD},
	    [R_GOOD] = {COLOR_GREEN, -1, A_NORMAL, A_NORMAL},
	    [R_WARN] = {COLOR_YELLOW, -1, A_BOLD, A_NORMAL},
	    [R_CURVE] = {COLOR_CYAN, -1, A_BOLD, A_NORMAL},
	    [R_PINNED] = {COLOR_MAGENTA, -1, A_NORMAL, A_DIM},
	    [R_MARKER] = {COLOR_YELLOW, -1, A_BOLD, A_BOLD},
	    [R_REF] = {COLOR_BLUE, -1, A_NORMAL, A_DIM},
	    /* the heat map's levels, cold to hot; without colour the glyphs alone tell them */
	    [R_HEAT0] = {COLOR_BLUE, -1, A_NORMAL, A_NORMAL},
	    [R_HEAT1] = {COLOR_CYAN, -1, A_NORMAL, A_NORMAL},
	    [R_HEAT2] = {COLOR_GREEN, -1, A_NORMAL, A_NORMAL},
	    [R_HEAT3] = {COLOR_YELLOW, -1, A_BOLD, A_NORMAL},
	    [R_HEAT4] = {COLOR_RED, -1, A_BOLD, A_BOLD},
	};
	T.color = color;
	for (int r = 0; r < R_ROLES; r++) {
		T.pair[r] = 0;
		T.attr[r] = color ? role[r].with : role[r].without;
		if (color && (role[r].fg >= 0 || role[r].bg >= 0)) {
			T.pair[r] = (short)r;
			init_pair((short)r, role[r].fg, role[r].bg);
		}
	}
}

/* ---- start and stop ---- */

/*
 * From <term.h>, which is not included: its capability macros (lines,
 * columns, bell...) would leak into this file, and -I src/tui finds this
 * module's term.h first.  TERMINAL is struct term there.
 */
struct term;
int setupterm(const char *name, int fd, int *err);
struct term *set_curterm(struct term *t);
int del_curterm(struct term *t);

/*
 * Can curses drive the terminal TERM names?  Asked of the terminal
 * database alone (setupterm(), which writes nothing, and unlike a failed
 * newterm() leaks nothing), so that a terminal that cannot is left exactly
 * as it was.  0, or -1 with why.
 */
static int check_terminal(const char *term, char *err, size_t errlen)
{
	if (!term || !*term) {
		snprintf(err, errlen,
		         "TERM is not set, so there is no telling how to drive this terminal: "
		         "set it (e.g. TERM=xterm-256color), or use `maglev run SCENE`, which "
		         "prints the run as text");
		return -1;
	}
	int found = 0;
	if (setupterm(term, STDOUT_FILENO, &found) != OK) {
		if (found == 1)
			snprintf(err, errlen,
			         "TERM=%s is a hard-copy terminal, and the explorer draws a whole "
			         "screen: `maglev run SCENE` prints the same run as text",
			         term);
		else
			snprintf(
			    err, errlen,
			    "TERM=%s: not in the terminal database (terminfo%s), so there is no "
			    "telling how to drive it: set TERM to this terminal's name (e.g. "
			    "xterm-256color), or use `maglev run SCENE`, which prints the run as "
			    "text",
			    term, found < 0 ? ", which is not installed" : "");
		return -1;
	}
	const char *cup = tigetstr("cup");
	bool addressable = cup && cup != (const char *)-1;
	del_curterm(set_curterm(NULL));
	if (!addressable) {
		snprintf(err, errlen,
		         "TERM=%s has no cursor addressing, and the explorer draws a whole "
		         "screen: `maglev run SCENE` prints the same run as text",
		         term);
		return -1;
	}
	return 0;
}

/*
 * While the screen is ours, what goes to stderr (a library's warning, a
 * sanitizer's report, an assertion) would scribble over it and then vanish
 * with the alternate screen: it goes to an unlinked file, copied to the
 * real stderr when the terminal is given back.
 */
static void capture_stderr(void)
{
	if (!isatty(STDERR_FILENO))
		return;
	const char *dir = getenv("TMPDIR");
	char path[PATH_MAX];
	snprintf(path, sizeof path, "%s/maglev-stderr-XXXXXX", dir && *dir ? dir : "/tmp");
	int fd = mkstemp(path);
	if (fd < 0)
		return; /* then stderr stays on the terminal */
	unlink(path);
	fcntl(fd, F_SETFD, FD_CLOEXEC);
	int real = fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 3);
	if (real < 0 || dup2(fd, STDERR_FILENO) < 0) {
		close(fd);
		if (real >= 0)
			close(real);
		return;
	}
	R.cap_fd = fd;
	R.err_fd = real;
}

static void release_stderr(void)
{
	if (R.err_fd < 0)
		return;
	dup2(R.err_fd, STDERR_FILENO);
	replay_stderr();
	close(R.cap_fd);
	close(R.err_fd);
	R.cap_fd = R.err_fd = -1;
}

static void close_fd(int *fd)
{
	if (*fd >= 0)
		close(*fd);
	*fd = -1;
}

/* What the handlers write to give the terminal back, from the terminfo of the screen. */
static void save_restore_seq(bool color)
{
	R.seq_len = 0;
	R.seq[R.seq_len++] = '\030'; /* CAN: ends an escape sequence we were cut off in */
	seq_add(tigetstr("sgr0"));
	if (color)
		seq_add(tigetstr("op"));
	seq_add(tigetstr("cnorm"));
	seq_add(tigetstr("rmkx"));
	const char *rmcup = tigetstr("rmcup");
	if (rmcup && rmcup != (const char *)-1)
		seq_add(rmcup);
	else
		seq_add(tigetstr("clear")); /* no alternate screen: at least not ours left on it */
}

static void at_exit(void)
{
	term_stop(); /* exit() called while the screen is ours: give it back all the same */
}

int term_start(const struct term_opts *o, char *err, size_t errlen)
{
	static bool at_exit_set;
	T.utf8 = strcmp(nl_langinfo(CODESET), "UTF-8") == 0;
	/* curses' wide reader stops reading for good at a byte the locale cannot decode (µ typed
	 * in the C locale): there the bytes are read, and decoded here */
	T.bytes_in = !T.utf8;
	T.headless = o->headless;
	quit_sig = resize_flag = tstp_flag = 0;
	const char *term = getenv("TERM");
	if (!T.headless && check_terminal(term, err, errlen) != 0)
		return TERM_UNSUITABLE;
	if (pipe(T.wake) != 0) {
		snprintf(err, errlen, "cannot make a pipe: %s", strerror(errno));
		return TERM_FAILED;
	}
	for (int i = 0; i < 2; i++) {
		fcntl(T.wake[i], F_SETFL, fcntl(T.wake[i], F_GETFL) | O_NONBLOCK);
		fcntl(T.wake[i], F_SETFD, FD_CLOEXEC);
	}
	if (!at_exit_set)
		at_exit_set = atexit(at_exit) == 0;
	/* ours before newterm(), so that curses installs none of its own (SIGTSTP included) */
	install_signals();
	if (T.headless) {
		T.out = fopen("/dev/null", "w");
		T.in = fopen("/dev/null", "r");
		if (!T.out || !T.in) {
			snprintf(err, errlen, "/dev/null: %s", strerror(errno));
			goto fail;
		}
		term = "xterm"; /* the virtual screen's terminal does not matter */
	} else {
		T.out = stdout;
		T.in = stdin;
		R.tty_fd = fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
		R.null_fd = open("/dev/null", O_WRONLY | O_CLOEXEC);
		if (R.tty_fd < 0 || R.null_fd < 0 || tcgetattr(STDOUT_FILENO, &R.tio) != 0) {
			snprintf(err, errlen, "cannot take over the terminal: %s", strerror(errno));
			goto fail;
		}
	}
	T.screen = newterm(term, T.out, T.in);
	if (!T.screen) {
		snprintf(err, errlen, "cannot start the terminal '%s' (check TERM)", term);
		goto fail;
	}
	set_term(T.screen);
	T.started = true;
	if (T.headless)
		resize_term(o->rows, o->cols);
	cbreak(); /* Ctrl-C stays a signal: it quits, through on_quit() */
	noecho();
	nonl();
	keypad(stdscr, TRUE);
	nodelay(stdscr, TRUE);
	set_escdelay(25);
	curs_set(0);
	leaveok(stdscr, FALSE);
	bool color = !o->no_color && has_colors() && start_color() == OK;
	if (color)
		use_default_colors();
	setup_roles(color);
	if (!T.headless) {
		save_restore_seq(color);
		capture_stderr();
		atomic_flag_clear(&restoring);
		R.armed = 1;
	}
	return 0;
fail:
	term_stop();
	return TERM_FAILED;
}

void term_stop(void)
{
	R.armed = 0;
	if (T.started) {
		/* a blank screen first: a terminal that grew while we ran (tmux) otherwise shows
		 * part of ours over the restored one */
		if (!T.headless) {
			attr_set(A_NORMAL, 0, NULL);
			clear();
			refresh();
		}
		curs_set(1);
		endwin();
		delscreen(T.screen);
		T.screen = NULL;
		T.started = false;
		if (!T.headless)
			fflush(stdout);
	}
	if (T.headless) {
		if (T.out)
			fclose(T.out);
		if (T.in)
			fclose(T.in);
	}
	T.out = T.in = NULL;
	release_stderr();
	close_fd(&R.tty_fd);
	close_fd(&R.null_fd);
	restore_signals();
	for (int i = 0; i < 2; i++)
		close_fd(&T.wake[i]);
}

bool term_utf8(void)
{
	return T.utf8;
}

void term_size(int *rows, int *cols)
{
	*rows = LINES;
	*cols = COLS;
}

void term_resize(int rows, int cols)
{
	resize_term(rows, cols);
}

/* ---- keys ---- */

static int map_key(int r, wint_t ch)
{
	if (r == OK) {
		if (ch == '\n' || ch == '\r')
			return TK_ENTER;
		if (ch == 8 || ch == 127)
			return TK_BACKSPACE;
		return ch <= TK_MAX_CHAR ? (int)ch : TK_NONE;
	}
	switch (ch) {
	case KEY_UP: return TK_UP;
	case KEY_DOWN: return TK_DOWN;
	case KEY_LEFT: return TK_LEFT;
	case KEY_RIGHT: return TK_RIGHT;
	case KEY_HOME: return TK_HOME;
	case KEY_END: return TK_END;
	case KEY_PPAGE: return TK_PGUP;
	case KEY_NPAGE: return TK_PGDN;
	case KEY_DC: return TK_DEL;
	case KEY_BTAB: return TK_BTAB;
	case KEY_BACKSPACE: return TK_BACKSPACE;
	case KEY_ENTER: return TK_ENTER;
	case KEY_RESIZE: return TK_RESIZE;
	default:
		if (ch >= KEY_F(1) && ch <= KEY_F(12))
			return TK_F1 + (int)(ch - KEY_F(1));
		return TK_NONE;
	}
}

static void drain_wake(void)
{
	char buf[64];
	while (T.wake[0] >= 0 && read(T.wake[0], buf, sizeof buf) > 0)
		;
}

/*
 * Ctrl-Z, from the main loop: the terminal back to the shell, stopped until
 * fg, then the whole screen again at its size now.  (curses' own SIGTSTP
 * handler would call endwin() inside the handler, maybe in the middle of a
 * redraw.)
 */
static void suspend(void)
{
	R.armed = 0;
	endwin();
	fflush(stdout);
	struct sigaction dfl, ours;
	memset(&dfl, 0, sizeof dfl);
	dfl.sa_handler = SIG_DFL;
	sigemptyset(&dfl.sa_mask);
	sigaction(SIGTSTP, &dfl, &ours);
	raise(SIGTSTP); /* stops here; an orphaned process group does not stop, and goes on */
	sigaction(SIGTSTP, &ours, NULL);
	struct winsize ws;
	if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 0 && ws.ws_col > 0)
		resizeterm(ws.ws_row, ws.ws_col);
	clearok(curscr, TRUE); /* the next refresh restores the modes and redraws it all */
	R.armed = 1;
}

/*
 * A key in a locale that is not UTF-8, from its bytes: the terminal is most
 * often UTF-8 all the same (an ssh session, LC_ALL=C), so a UTF-8 sequence
 * is one character; any other byte >= 0x80 is that of an 8-bit charset,
 * taken as Latin-1.  A character is never dropped: the line editor keeps
 * it whole and the screen shows '?' for what the locale cannot show.
 */
static int read_key_bytes(void)
{
	int c = wgetch(stdscr);
	if (c == ERR)
		return TK_NONE;
	if (c >= KEY_MIN)
		return map_key(KEY_CODE_YES, (wint_t)c);
	int more = c >= 0xf0 && c < 0xf5   ? 3
	           : c >= 0xe0 && c < 0xf0 ? 2
	           : c >= 0xc2 && c < 0xe0 ? 1
	                                   : 0;
	if (more == 0)
		return map_key(OK, (wint_t)c);
	int cont[3], n = 0;
	unsigned cp = (unsigned)c & (0x3fu >> more);
	while (n < more) {
		int b = wgetch(stdscr); /* a sequence comes in one write: already here */
		if (b == ERR || b >= 0x100 || (b & 0xc0) != 0x80) {
			if (b != ERR)
				ungetch(b);
			while (n > 0)
				ungetch(cont[--n]);
			return map_key(OK, (wint_t)c); /* not UTF-8: Latin-1 */
		}
		cont[n++] = b;
		cp = cp << 6 | ((unsigned)b & 0x3f);
	}
	return map_key(OK, (wint_t)cp);
}

static int pending_event(void)
{
	if (quit_sig)
		return TK_QUIT;
	if (tstp_flag) {
		tstp_flag = 0;
		suspend();
		return TK_RESIZE;
	}
	if (resize_flag) {
		resize_flag = 0;
		struct winsize ws;
		if (!T.headless && ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 0 &&
		    ws.ws_col > 0)
			resizeterm(ws.ws_row, ws.ws_col);
		return TK_RESIZE;
	}
	if (!T.headless && T.bytes_in)
		return read_key_bytes();
	if (!T.headless) {
		wint_t ch;
		int r = wget_wch(stdscr, &ch);
		if (r != ERR)
			return map_key(r, ch);
	}
	return TK_NONE;
}

int term_wait(int timeout_ms, const int *fds, int n_fds)
{
	int key = pending_event();
	if (key != TK_NONE)
		return key;
	struct pollfd p[10];
	int n = 0;
	p[n++] = (struct pollfd){.fd = T.wake[0], .events = POLLIN};
	if (!T.headless)
		p[n++] = (struct pollfd){.fd = STDIN_FILENO, .events = POLLIN};
	for (int i = 0; i < n_fds && n < 10; i++)
		if (fds[i] >= 0)
			p[n++] = (struct pollfd){.fd = fds[i], .events = POLLIN};
	int r = poll(p, (nfds_t)n, timeout_ms);
	if (r > 0 && (p[0].revents & POLLIN))
		drain_wake();
	/* the terminal hung up and no SIGHUP came (blocked, or not sent): poll() would say so at
	 * once for ever, so this is a quit too, not a spin */
	if (r > 0 && !T.headless && (p[1].revents & (POLLHUP | POLLERR | POLLNVAL)))
		quit_sig = SIGHUP;
	return pending_event();
}

/* ---- drawing ---- */

static void set_role(enum term_role r)
{
	attr_set(T.attr[r], T.pair[r], NULL);
}

void term_clear(void)
{
	set_role(R_NORMAL);
	erase();
}

/* Next code point of UTF-8 text; invalid bytes come out as '?'. */
static unsigned next_cp(const char **s)
{
	const unsigned char *p = (const unsigned char *)*s;
	unsigned c = *p++;
	int more = c >= 0xf0 ? 3 : c >= 0xe0 ? 2 : c >= 0xc0 ? 1 : 0;
	if (c >= 0x80 && more == 0) {
		*s = (const char *)p;
		return '?';
	}
	if (more)
		c &= 0x3f >> more;
	for (int i = 0; i < more; i++) {
		if ((*p & 0xc0) != 0x80) {
			*s = (const char *)p;
			return '?';
		}
		c = (c << 6) | (*p++ & 0x3f);
	}
	*s = (const char *)p;
	return c;
}

void term_cell(int y, int x, enum term_role role, unsigned cp)
{
	if (y < 0 || y >= LINES || x < 0 || x >= COLS)
		return;
	if (!T.utf8 && cp >= 0x80)
		cp = '?';
	if (cp < 0x20)
		cp = ' ';
	wchar_t wc[2] = {(wchar_t)cp, 0};
	cchar_t cc;
	setcchar(&cc, wc, T.attr[role], T.pair[role], NULL);
	mvadd_wch(y, x, &cc);
}

int term_put(int y, int x, int w, enum term_role role, const char *text)
{
	if (y < 0 || y >= LINES)
		return 0;
	if (w < 0 || x + w > COLS)
		w = COLS - x;
	int used = 0;
	while (*text && used < w) {
		unsigned cp = next_cp(&text);
		term_cell(y, x + used, role, cp);
		used++;
	}
	return used;
}

int term_putf(int y, int x, int w, enum term_role role, const char *fmt, ...)
{
	char buf[1024];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	return term_put(y, x, w, role, buf);
}

void term_fill(int y, int x, int w, enum term_role role, char c)
{
	if (w < 0 || x + w > COLS)
		w = COLS - x;
	for (int i = 0; i < w; i++)
		term_cell(y, x + i, role, (unsigned char)c);
}

void term_cursor(int y, int x)
{
	if (y < 0) {
		curs_set(0);
		return;
	}
	move(y, x);
	curs_set(1);
}

void term_flush(void)
{
	int y, x;
	getyx(stdscr, y, x);
	wnoutrefresh(stdscr);
	(void)y;
	(void)x;
	doupdate();
}

int term_dump(const char *path)
{
	FILE *f = fopen(path, "w");
	if (!f)
		return -1;
	char *line = malloc((size_t)COLS * MB_LEN_MAX + 2);
	if (!line) {
		fclose(f);
		return -1;
	}
	for (int y = 0; y < LINES; y++) {
		size_t len = 0, keep = 0;
		for (int x = 0; x < COLS; x++) {
			cchar_t cc;
			wchar_t wc[CCHARW_MAX + 1] = {0};
			attr_t a;
			short pair;
			if (mvwin_wch(stdscr, y, x, &cc) == ERR ||
			    getcchar(&cc, wc, &a, &pair, NULL) == ERR || wc[0] == 0)
				wc[0] = L' ';
			char mb[MB_LEN_MAX];
			mbstate_t st;
			memset(&st, 0, sizeof st);
			size_t n = wcrtomb(mb, wc[0], &st);
			if (n == (size_t)-1) {
				mb[0] = '?';
				n = 1;
			}
			memcpy(line + len, mb, n);
			len += n;
			if (wc[0] != L' ')
				keep = len;
		}
		line[keep] = '\n';
		fwrite(line, 1, keep + 1, f);
	}
	free(line);
	return fclose(f) == 0 ? 0 : -1;
}
