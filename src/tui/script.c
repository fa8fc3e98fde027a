/* Key scripts (script.h). */
#include "script.h"

#include "term.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const struct {
	const char *name;
	int key;
} names[] = {
	{"Up", TK_UP},       {"Down", TK_DOWN},   {"Left", TK_LEFT},  {"Right", TK_RIGHT},
	{"Home", TK_HOME},   {"End", TK_END},     {"PgUp", TK_PGUP},  {"PgDn", TK_PGDN},
	{"Enter", TK_ENTER}, {"Esc", TK_ESC},     {"Tab", TK_TAB},    {"BTab", TK_BTAB},
	{"Space", ' '},      {"BS", TK_BACKSPACE}, {"Del", TK_DEL},
};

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

int script_load(const char *path, struct script *s, char *err, size_t errlen)
{
	memset(s, 0, sizeof *s);
	FILE *f = fopen(path, "r");
	if (!f) {
		snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
		return -1;
	}
	char line[2048];
	int lineno = 0, rc = 0;
	while (rc == 0 && fgets(line, sizeof line, f)) {
		lineno++;
		line[strcspn(line, "\r\n")] = '\0';
		char *p = line + strspn(line, " \t");
		if (*p == '#' || *p == '\0')
			continue;
		size_t wl = strcspn(p, " \t");
		char *rest = p + wl + strspn(p + wl, " \t");
		struct script_cmd c = {.line = lineno};
		if (strncmp(p, "type", wl) == 0 && wl == 4) {
			/* the text after exactly one blank, so that it may start with blanks */
			const char *text = p[wl] ? p + wl + 1 : p + wl;
			c.op = SC_KEYS;
			c.n_keys = (int)strlen(text);
			c.keys = malloc((size_t)(c.n_keys + 1) * sizeof *c.keys);
			for (int i = 0; c.keys && i < c.n_keys; i++)
				c.keys[i] = (unsigned char)text[i];
		} else if (strncmp(p, "key", wl) == 0 && wl == 3) {
			c.op = SC_KEYS;
			c.keys = malloc((strlen(rest) + 1) * sizeof *c.keys);
			for (char *tok = strtok(rest, " \t"); c.keys && tok; tok = strtok(NULL, " \t")) {
				int k = key_code(tok);
				if (k == TK_NONE) {
					snprintf(err, errlen, "%s:%d: unknown key '%s'", path, lineno, tok);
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
		} else if (strncmp(p, "resize", wl) == 0 && wl == 6 &&
		           sscanf(rest, "%d %d", &c.a, &c.b) == 2 && c.a >= 1 && c.b >= 1 &&
		           c.a <= 1000 && c.b <= 500) {
			c.op = SC_RESIZE;
		} else if (strncmp(p, "sleep", wl) == 0 && wl == 5 && sscanf(rest, "%d", &c.a) == 1) {
			c.op = SC_SLEEP;
		} else {
			snprintf(err, errlen,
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
