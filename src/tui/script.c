/* Key scripts (script.h). */
#include "script.h"

#include "term.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Like a scene file, a script is a regular file of at most 1 MiB: /dev/zero, a FIFO or a
 * folder would spin, block or read as nothing.  A longer line is an error at its line. */
enum { SCRIPT_MAX_BYTES = 1 << 20, SCRIPT_MAX_LINE = 2047 };
/* the largest screen a script may ask for (the dump's buffer) */
enum { RESIZE_MAX_COLS = 1000, RESIZE_MAX_ROWS = 500 };

static const struct {
	const char *name;
	int key;
} names[] = {
    {"Up", TK_UP},   {"Down", TK_DOWN}, {"Left", TK_LEFT}, {"Right", TK_RIGHT},  {"Home", TK_HOME},
    {"End", TK_END}, {"PgUp", TK_PGUP}, {"PgDn", TK_PGDN}, {"Enter", TK_ENTER},  {"Esc", TK_ESC},
    {"Tab", TK_TAB}, {"BTab", TK_BTAB}, {"Space", ' '},    {"BS", TK_BACKSPACE}, {"Del", TK_DEL},
};

/* The code point of the UTF-8 character at s into *cp; its bytes, or -1 if s starts none. */
static int utf8_next(const char *s, unsigned *cp)
{
	const unsigned char *p = (const unsigned char *)s;
	int n = p[0] < 0x80                   ? 1
	        : p[0] >= 0xc2 && p[0] < 0xe0 ? 2
	        : p[0] >= 0xe0 && p[0] < 0xf0 ? 3
	        : p[0] >= 0xf0 && p[0] < 0xf5 ? 4
	                                      : -1;
	if (n < 0)
		return -1;
	unsigned c = n == 1 ? p[0] : p[0] & (0x7fu >> n);
	for (int i = 1; i < n; i++) {
		if ((p[i] & 0xc0) != 0x80)
			return -1;
		c = c << 6 | (p[i] & 0x3fu);
	}
	/* overlong forms, surrogates and past U+10FFFF are not characters */
	if ((n == 3 && c < 0x800) || (n == 4 && (c < 0x10000 || c > TK_MAX_CHAR)) ||
	    (c >= 0xd800 && c < 0xe000))
		return -1;
	*cp = c;
	return n;
}

static int key_code(const char *tok)
{
	for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
		if (strcmp(tok, names[i].name) == 0)
			return names[i].key;
	if (tok[0] == 'F' && tok[1] >= '1' && tok[1] <= '9') {
		int n = atoi(tok + 1);
		if (n >= 1 && n <= 12)
			return TK_F1 + n - 1;
	}
	if (strncmp(tok, "C-", 2) == 0 && tok[2] && !tok[3])
		return TK_CTRL(tok[2]);
	if (tok[0] && !tok[1] && tok[0] > ' ' && tok[0] < 127)
		return tok[0];
	unsigned cp;
	int n = utf8_next(tok, &cp); /* one character of any script: key µ */
	if (n > 1 && !tok[n] && cp >= 0xa0)
		return (int)cp;
	return TK_NONE;
}

static int add(struct script *s, struct script_cmd c)
{
	struct script_cmd *m = realloc(s->cmd, (size_t)(s->n + 1) * sizeof *m);
	if (!m)
		return -1;
	s->cmd = m;
	s->cmd[s->n++] = c;
	return 0;
}

/* Opens a script that is a regular file within the size (O_NONBLOCK: a FIFO's open would wait). */
static FILE *open_script(const char *path, char *err, size_t errlen)
{
	int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
	struct stat st;
	if (fd < 0 || fstat(fd, &st) != 0) {
		snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
		if (fd >= 0)
			close(fd);
		return NULL;
	}
	if (S_ISDIR(st.st_mode))
		snprintf(err, errlen, "%s: a folder, not a key script", path);
	else if (!S_ISREG(st.st_mode))
		snprintf(err, errlen,
		         "%s: not a regular file (a device, a pipe): a key script is a file", path);
	else if (st.st_size > SCRIPT_MAX_BYTES)
		snprintf(err, errlen, "%s: %lld bytes: a key script is at most 1 MiB", path,
		         (long long)st.st_size);
	FILE *f = NULL;
	if (S_ISREG(st.st_mode) && st.st_size <= SCRIPT_MAX_BYTES &&
	    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK) == 0)
		f = fdopen(fd, "r");
	if (!f)
		close(fd);
	return f;
}

/* Keys of the text of a type command, one a character; NULL with why if it is not UTF-8. */
static int *type_keys(const char *text, int *n_keys, char *why, size_t len)
{
	int *keys = malloc((strlen(text) + 1) * sizeof *keys), n = 0;
	for (const char *p = text; keys && *p;) {
		unsigned cp;
		int b = utf8_next(p, &cp);
		if (b < 0) {
			snprintf(why, len, "not UTF-8 text (byte 0x%02x at column %d)",
			         (unsigned char)*p, (int)(p - text) + 1);
			free(keys);
			return NULL;
		}
		keys[n++] = (int)cp;
		p += b;
	}
	if (!keys)
		snprintf(why, len, "out of memory");
	*n_keys = n;
	return keys;
}

/* "COLS ROWS" of a resize into c->a, c->b; 0, or -1 with the limit broken said in err. */
static int resize_args(const char *rest, struct script_cmd *c, const char *path, int lineno,
                       char *err, size_t errlen)
{
	char tail;
	if (sscanf(rest, "%d %d %c", &c->a, &c->b, &tail) != 2) {
		snprintf(err, errlen, "%s:%d: resize COLS ROWS: two whole numbers (got '%s')", path,
		         lineno, rest);
		return -1;
	}
	if (c->a < 1 || c->a > RESIZE_MAX_COLS || c->b < 1 || c->b > RESIZE_MAX_ROWS) {
		snprintf(err, errlen,
		         "%s:%d: resize COLS ROWS: at most %d columns and %d rows, at least 1 "
		         "(got %d columns, %d rows)",
		         path, lineno, RESIZE_MAX_COLS, RESIZE_MAX_ROWS, c->a, c->b);
		return -1;
	}
	return 0;
}

int script_load(const char *path, struct script *s, char *err, size_t errlen)
{
	memset(s, 0, sizeof *s);
	FILE *f = open_script(path, err, errlen);
	if (!f)
		return -1;
	char *line = NULL;
	size_t cap = 0, total = 0;
	int lineno = 0, rc = 0;
	for (ssize_t got; rc == 0 && (got = getline(&line, &cap, f)) >= 0;) {
		lineno++;
		total += (size_t)got;
		size_t len = strcspn(line, "\r\n");
		if (total > SCRIPT_MAX_BYTES) { /* it grew while read */
			snprintf(err, errlen, "%s:%d: past 1 MiB: a key script is at most that",
			         path, lineno);
			rc = -1;
			break;
		}
		if (memchr(line, '\0', (size_t)got)) {
			snprintf(err, errlen, "%s:%d: a NUL byte: a key script is text", path,
			         lineno);
			rc = -1;
			break;
		}
		if (len > SCRIPT_MAX_LINE) {
			snprintf(err, errlen, "%s:%d: a line of %zu bytes: at most %d", path,
			         lineno, len, SCRIPT_MAX_LINE);
			rc = -1;
			break;
		}
		line[len] = '\0';
		char *p = line + strspn(line, " \t");
		if (*p == '#' || *p == '\0')
			continue;
		size_t wl = strcspn(p, " \t");
		char *rest = p + wl + strspn(p + wl, " \t");
		struct script_cmd c = {.line = lineno};
		if (strncmp(p, "type", wl) == 0 && wl == 4) {
			/* the text after exactly one blank, so that it may start with blanks */
			const char *text = p[wl] ? p + wl + 1 : p + wl;
			char why[80];
			c.op = SC_KEYS;
			c.keys = type_keys(text, &c.n_keys, why, sizeof why);
			if (!c.keys) {
				snprintf(err, errlen, "%s:%d: type: %s", path, lineno, why);
				rc = -1;
			}
		} else if (strncmp(p, "key", wl) == 0 && wl == 3) {
			c.op = SC_KEYS;
			c.keys = malloc((strlen(rest) + 1) * sizeof *c.keys);
			for (char *tok = strtok(rest, " \t"); c.keys && tok;
			     tok = strtok(NULL, " \t")) {
				int k = key_code(tok);
				if (k == TK_NONE) {
					snprintf(err, errlen, "%s:%d: unknown key '%s'", path,
					         lineno, tok);
					rc = -1;
					break;
				}
				c.keys[c.n_keys++] = k;
			}
		} else if (strncmp(p, "wait", wl) == 0 && wl == 4) {
			c.op = strcmp(rest, "render") == 0 ? SC_WAIT_RENDER : SC_WAIT;
		} else if (strncmp(p, "dump", wl) == 0 && wl == 4 && *rest) {
			c.op = SC_DUMP;
			c.arg = strdup(rest);
		} else if (strncmp(p, "resize", wl) == 0 && wl == 6) {
			c.op = SC_RESIZE;
			rc = resize_args(rest, &c, path, lineno, err, errlen);
		} else if (strncmp(p, "sleep", wl) == 0 && wl == 5 &&
		           sscanf(rest, "%d", &c.a) == 1) {
			c.op = SC_SLEEP;
		} else {
			snprintf(
			    err, errlen,
			    "%s:%d: not a command (key, type, wait, dump FILE, resize COLS ROWS, "
			    "sleep MS): %s",
			    path, lineno, p);
			rc = -1;
		}
		if (rc == 0 && ((c.op == SC_KEYS && !c.keys) || (c.op == SC_DUMP && !c.arg))) {
			snprintf(err, errlen, "%s:%d: out of memory", path, lineno);
			rc = -1;
		}
		if (rc == 0 && add(s, c) != 0) {
			snprintf(err, errlen, "%s: out of memory", path);
			rc = -1;
		}
		if (rc != 0) {
			free(c.keys);
			free(c.arg);
		}
	}
	free(line);
	fclose(f);
	if (rc != 0)
		script_free(s);
	return rc;
}

void script_free(struct script *s)
{
	for (int i = 0; i < s->n; i++) {
		free(s->cmd[i].keys);
		free(s->cmd[i].arg);
	}
	free(s->cmd);
	s->cmd = NULL;
	s->n = 0;
}
