/*
 * maglev merge OUT SHARD...: the shards of a sweep split over a cluster
 * (`sweep --shard K/N`) joined into the file one machine writes, byte for
 * byte.  Nothing is taken on trust: every shard must name the same sweep
 * (its identity line before the rows, sweep_file.h: the resolved scene,
 * overrides and axes, not the scene's path), hold whole rows, each with its
 * check, whose run index belongs to its shard and whose swept values are the
 * grid's; together the shards must hold every run once.  OUT may not be one
 * of the shards.  A file `sweep --resume` wrote is a shard like any other.
 */
#include "cli.h"
#include "csv_in.h"
#include "output.h"
#include "sweep.h"
#include "sweep_allowed.h"
#include "sweep_file.h"
#include "units.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct row {
	long index;
	char *text; /* with its '\n' */
};

/* The '#' line that names a sweep, as read. */
struct footer {
	long runs;
	int shard_k, shard_n;
	uint64_t id, params;
	struct mg_axis ax[2];
	int n_axes;
	const char *rest; /* from " over=" on, within the line */
};

struct merge {
	const char *shard; /* the file being read */
	char *header;      /* the first shard's */
	int header_fields;
	char *footer_line; /* the first shard's identity line */
	struct footer first;
	char **refs; /* the first shard's other '#' lines */
	size_t n_refs;
	struct row *rows;
	size_t n_rows, cap;
	bool *seen; /* per run index */
};

static int by_index(const void *a, const void *b)
{
	const struct row *x = a, *y = b;
	return (x->index > y->index) - (x->index < y->index);
}

/* "# maglev sweep runs=N shard=K/N id=H params=H over=... scene=..." */
static bool parse_footer(const char *line, struct footer *f)
{
	memset(f, 0, sizeof *f);
	struct mg_sweep_ident id;
	if (!mg_sweep_ident_parse(line, &id))
		return false;
	f->runs = id.runs;
	f->shard_k = id.shard_k;
	f->shard_n = id.shard_n;
	f->id = id.id;
	f->params = id.params;
	f->rest = id.rest;
	const char *p = f->rest;
	while (f->n_axes < 2 && strncmp(p, " over=", 6) == 0) {
		char spec[256];
		size_t n = strcspn(p + 6, " ");
		if (n >= sizeof spec)
			return false;
		snprintf(spec, sizeof spec, "%.*s", (int)n, p + 6);
		if (!mg_axis_parse("merge", spec, &f->ax[f->n_axes++]))
			return false;
		p += 6 + n;
	}
	long grid = f->n_axes ? f->ax[0].n * (long)(f->n_axes > 1 ? f->ax[1].n : 1) : 0;
	return f->n_axes > 0 && f->runs == grid && f->shard_n >= 1 && f->shard_k >= 1 &&
	       f->shard_k <= f->shard_n;
}

/* The swept value of run index along axis a, as the sweep writes it (SI, %.15g). */
static void grid_text(const struct footer *f, long index, int a, char *buf, size_t len)
{
	long i = f->n_axes > 1 ? (a == 0 ? index / f->ax[1].n : index % f->ax[1].n) : index;
	struct mg_scene s = mg_scene_default();
	char why[256];
	if (!mg_axis_set(&s, &f->ax[a], mg_axis_value(&f->ax[a], (int)i), why, sizeof why)) {
		snprintf(buf, len, "?");
		return;
	}
	snprintf(buf, len, "%.15g", mg_param_number(&s, f->ax[a].p));
}

/* Every field of a row is what a sweep writes there: its index, the grid's values, an
 * outcome, numbers or empty cells; NULL if so, else what is wrong. */
static const char *row_problem(const struct merge *m, const struct footer *f, const char *line,
                               long *index, char *why, size_t len)
{
	char *end;
	*index = strtol(line, &end, 10);
	if (end == line || *end != ',' || *index < 0 || *index >= f->runs)
		return "its run number is not one of the sweep's";
	if (*index % f->shard_n != f->shard_k - 1) {
		snprintf(why, len, "run %ld does not belong to shard %d/%d", *index, f->shard_k,
		         f->shard_n);
		return why;
	}
	const char *p = end + 1;
	for (int field = 1; field < m->header_fields - 1; field++) { /* the last: the check */
		size_t n = strcspn(p, ",\n");
		if (field <= f->n_axes) {
			char want[64];
			grid_text(f, *index, field - 1, want, sizeof want);
			if (strlen(want) != n || strncmp(p, want, n) != 0) {
				snprintf(why, len, "run %ld's %s is %.*s, the sweep ran it at %s",
				         *index, f->ax[field - 1].p->name, (int)n, p, want);
				return why;
			}
		} else if (field == f->n_axes + 1) {
			static const char *const outcome[] = {"completed", "contact", "lost",
			                                      "diverged"};
			bool ok = false;
			for (int k = 0; k < 4; k++)
				ok |= strlen(outcome[k]) == n && strncmp(p, outcome[k], n) == 0;
			if (!ok) {
				snprintf(why, len, "'%.*s' is not an outcome",
				         (int)(n < 40 ? n : 40), p);
				return why;
			}
		} else if (n > 0) {
			char cell[64];
			double x;
			const char *stop;
			if (n >= sizeof cell ||
			    (snprintf(cell, sizeof cell, "%.*s", (int)n, p),
			     mg_number_parse(cell, &stop, &x) != 0 || *stop != '\0')) {
				snprintf(why, len, "field %d, '%.*s', is not a number", field + 1,
				         (int)(n < 40 ? n : 40), p);
				return why;
			}
		}
		p += n;
		if (*p != ',')
			break;
		p++;
	}
	return NULL;
}

static bool add_row(struct merge *m, long index, const char *line, size_t len)
{
	if (m->n_rows == m->cap) {
		size_t want = m->cap ? 2 * m->cap : 256;
		struct row *more = realloc(m->rows, want * sizeof *m->rows);
		if (!more)
			return false;
		m->rows = more;
		m->cap = want;
	}
	char *text = malloc(len + 2);
	if (!text)
		return false;
	memcpy(text, line, len);
	memcpy(text + len, "\n", 2);
	m->rows[m->n_rows++] = (struct row){index, text};
	return true;
}

/* The first shard's header, footer and reference lines; the others' must agree. */
/* what read_shard keeps of a shard's lines besides its rows */
struct shard_lines {
	char *header, *footer_line; /* its own copies, or NULL if the shard had none */
	size_t first_row;           /* its first row in m->rows */
	long end_rows;              /* "# maglev sweep end rows=N"; -1: no such line */
};

/* the shard's lines: its '#' lines and header into sh, its rows into m (checked once the
 * footer is known); MG_EXIT_OK, or an exit code after saying why */
static int shard_read_lines(struct merge *m, struct mg_csv_in *in, const char *path,
                            struct shard_lines *sh)
{
	int code = MG_EXIT_OK;
	long len;
	while (code == MG_EXIT_OK && (len = mg_csv_next(in)) >= 0) {
		const char *line = in->line;
		if (line[0] == '#') {
			if (strncmp(line, MG_SWEEP_IDENT, strlen(MG_SWEEP_IDENT)) == 0 &&
			    !sh->footer_line)
				sh->footer_line = strdup(line);
			else if (strncmp(line, MG_SWEEP_END, strlen(MG_SWEEP_END)) == 0)
				sh->end_rows = strtol(line + strlen(MG_SWEEP_END), NULL, 10);
			else if (!m->header && (strncmp(line, "# reference", 11) == 0 ||
			                        strncmp(line, "# hold-gains:", 13) == 0 ||
			                        strncmp(line, "# criteria:", 11) == 0)) {
				char **more = realloc(m->refs, (m->n_refs + 1) * sizeof *m->refs);
				if (!more || !(more[m->n_refs] = strdup(line)))
					code = MG_EXIT_IO;
				else
					m->refs = more, m->n_refs++;
			}
			continue;
		}
		if (!sh->header) {
			sh->header = strdup(line);
			continue;
		}
		if (!sh->footer_line) {
			fprintf(stderr,
			        "maglev merge: %s:%ld: no '# maglev sweep' line before the rows "
			        "(written "
			        "by an older maglev, or edited): its rows cannot be verified\n",
			        path, in->lineno);
			code = MG_EXIT_USAGE;
			break;
		}
		if (!in->ended) {
			fprintf(
			    stderr,
			    "maglev merge: %s:%ld: the last row is cut short (no end of line)\n",
			    path, in->lineno);
			code = MG_EXIT_USAGE;
			break;
		}
		int fields = mg_sweep_fields(line);
		int want = m->header ? m->header_fields : mg_sweep_fields(sh->header);
		if (fields != want) {
			fprintf(stderr,
			        "maglev merge: %s:%ld: not a whole row of this sweep (%d fields, "
			        "the header has %d)\n",
			        path, in->lineno, fields, want);
			code = MG_EXIT_USAGE;
			break;
		}
		/* rows are checked once the footer is known: keep them for now */
		if (!add_row(m, -1, line, (size_t)len))
			code = MG_EXIT_IO;
		else
			m->rows[m->n_rows - 1].index = in->lineno; /* its line, until checked */
	}
	if (code == MG_EXIT_OK && len == -2)
		code = MG_EXIT_USAGE;
	return code;
}

/* the shard's '# maglev sweep' line into f: the first shard's sets the sweep, the others
 * must be of the same; MG_EXIT_OK, or an exit code after saying why */
static int shard_identity(struct merge *m, const char *path, const struct shard_lines *sh,
                          struct footer *f)
{
	int code = MG_EXIT_OK;
	if (code == MG_EXIT_OK &&
	    (!sh->header || !sh->footer_line || !parse_footer(sh->footer_line, f))) {
		fprintf(stderr, "maglev merge: %s: not the output of maglev sweep (%s)\n", path,
		        !sh->header        ? "no header"
		        : !sh->footer_line ? "no '# maglev sweep' line after the rows"
		                           : "its '# maglev sweep' line is damaged");
		code = MG_EXIT_USAGE;
	}
	if (code == MG_EXIT_OK && !m->header) {
		m->header = strdup(sh->header);
		m->header_fields = mg_sweep_fields(sh->header);
		m->footer_line = strdup(sh->footer_line);
		/* first.rest points into the line kept, not into this function's copy */
		if (m->footer_line)
			parse_footer(m->footer_line, &m->first);
		m->seen = calloc((size_t)f->runs, sizeof *m->seen);
		if (!m->header || !m->footer_line || !m->seen)
			code = MG_EXIT_IO;
	} else if (code == MG_EXIT_OK) {
		const char *why = f->id != m->first.id       ? "another scene, overrides or axes"
		                  : f->runs != m->first.runs ? "another number of runs"
		                  : f->shard_n != m->first.shard_n     ? "another split into shards"
		                  : strcmp(sh->header, m->header) != 0 ? "other columns"
		                                                       : NULL;
		if (why) {
			fprintf(stderr, "maglev merge: %s: a shard of another sweep (%s than %s)\n",
			        path, why, m->shard);
			code = MG_EXIT_USAGE;
		}
	}
	if (code == MG_EXIT_OK && sh->end_rows >= 0 &&
	    sh->end_rows != (long)(m->n_rows - sh->first_row)) {
		fprintf(stderr,
		        "maglev merge: %s: %zu rows, its end line says %ld (rows were removed or "
		        "added)\n",
		        path, m->n_rows - sh->first_row, sh->end_rows);
		code = MG_EXIT_USAGE;
	}
	return code;
}

/* each row: its run belongs here, its values are the grid's, its fields are numbers */
static int shard_rows(struct merge *m, const char *path, const struct shard_lines *sh,
                      const struct footer *f)
{
	int code = MG_EXIT_OK;
	for (size_t r = sh->first_row; code == MG_EXIT_OK && r < m->n_rows; r++) {
		char why[256];
		long index, lineno = m->rows[r].index;
		char *text = m->rows[r].text;
		size_t n = strlen(text);
		text[n - 1] = '\0'; /* its check is of the line without its newline */
		const char *bad =
		    mg_sweep_row_verify(text, f->id, m->header_fields, why, sizeof why);
		text[n - 1] = '\n';
		if (!bad)
			bad = row_problem(m, f, text, &index, why, sizeof why);
		if (!bad && m->seen[index])
			bad = "a run given twice";
		if (bad) {
			fprintf(stderr, "maglev merge: %s:%ld: %s\n", path, lineno, bad);
			code = MG_EXIT_USAGE;
			break;
		}
		m->seen[index] = true;
		m->rows[r].index = index;
	}
	return code;
}

/* one shard into m: its lines, its identity against the first shard's, its rows */
static int read_shard(struct merge *m, const char *path)
{
	struct mg_csv_in in;
	if (!mg_csv_open(&in, "merge", path))
		return MG_EXIT_USAGE;
	struct shard_lines sh = {.first_row = m->n_rows, .end_rows = -1};
	struct footer f;
	int code = shard_read_lines(m, &in, path, &sh);
	if (code == MG_EXIT_OK)
		code = shard_identity(m, path, &sh, &f);
	if (code == MG_EXIT_OK)
		code = shard_rows(m, path, &sh, &f);
	free(sh.header);
	free(sh.footer_line);
	mg_csv_close(&in);
	return code;
}

/* The merged file: header, rows by run, the sweep's line (shard=1/1, the rows' checksum). */
static int write_merged(const struct merge *m, const char *out_path)
{
	char err[512];
	struct mg_out out;
	if (!mg_out_open(&out, out_path, err, sizeof err)) {
		fprintf(stderr, "maglev merge: %s\n", err);
		return MG_EXIT_IO;
	}
	fprintf(out.f, "%s\n", m->header);
	fprintf(out.f, MG_SWEEP_IDENT "%ld shard=1/1 id=%016" PRIx64 " params=%016" PRIx64 "%s\n",
	        m->first.runs, m->first.id, m->first.params, m->first.rest);
	for (size_t i = 0; i < m->n_rows; i++)
		fputs(m->rows[i].text, out.f);
	fprintf(out.f, MG_SWEEP_END "%zu\n", m->n_rows);
	for (size_t i = 0; i < m->n_refs; i++)
		fprintf(out.f, "%s\n", m->refs[i]);
	struct mg_sweep_answer answer; /* found again from the rows, as the sweep does */
	if (mg_sweep_answer_init(&answer, m->header, m->first.n_axes, (int)m->first.runs)) {
		for (size_t i = 0; i < m->n_rows; i++)
			mg_sweep_answer_row(&answer, m->rows[i].text, strlen(m->rows[i].text));
		mg_sweep_answer_write(out.f, &answer, m->first.ax, m->first.n_axes);
		mg_sweep_answer_free(&answer);
	}
	if (!mg_out_close(&out, true, err, sizeof err)) {
		fprintf(stderr, "maglev merge: %s\n", err);
		return MG_EXIT_IO;
	}
	return MG_EXIT_OK;
}

static void merge_free(struct merge *m)
{
	for (size_t i = 0; i < m->n_rows; i++)
		free(m->rows[i].text);
	for (size_t i = 0; i < m->n_refs; i++)
		free(m->refs[i]);
	free(m->rows);
	free(m->refs);
	free(m->header);
	free(m->footer_line);
	free(m->seen);
}

int mg_cmd_merge(int argc, char **argv)
{
	if (argc < 3) {
		fprintf(stderr, "usage: maglev merge OUT.csv SHARD.csv [SHARD.csv ...]\n");
		return MG_EXIT_USAGE;
	}
	const char *out_path = argv[1];
	for (int a = 2; a < argc; a++) {
		if (mg_refuse_input(
		        "merge", NULL, out_path, &(struct mg_input){argv[a], "one of the shards"},
		        1, "write the merged file elsewhere (the shard is then kept whole)"))
			return MG_EXIT_USAGE;
		for (int b = 2; b < a; b++)
			if (mg_file_same(argv[a], argv[b])) {
				fprintf(stderr, "maglev merge: %s is given twice (as %s too)\n",
				        argv[a], argv[b]);
				return MG_EXIT_USAGE;
			}
	}
	struct merge m = {.shard = argv[2]};
	int code = MG_EXIT_OK;
	for (int a = 2; a < argc && code == MG_EXIT_OK; a++)
		code = read_shard(&m, argv[a]);
	if (code == MG_EXIT_OK) {
		qsort(m.rows, m.n_rows, sizeof *m.rows, by_index);
		for (long i = 0; i < m.first.runs && code == MG_EXIT_OK; i++)
			if (!m.seen[i]) {
				fprintf(stderr,
				        "maglev merge: run %ld is missing (%zu of %ld runs): a "
				        "shard is "
				        "missing or unfinished\n",
				        i, m.n_rows, m.first.runs);
				code = MG_EXIT_USAGE;
			}
	}
	if (code == MG_EXIT_OK)
		code = write_merged(&m, out_path);
	merge_free(&m);
	return code;
}
