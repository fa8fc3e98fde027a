/*
 * maglev sweep --resume: the finished rows of an earlier, interrupted run of
 * the same sweep, read back so that only the missing runs are run and the
 * file is written again as one uninterrupted sweep writes it.  Nothing is
 * kept that cannot be verified (sweep_file.h): the file's identity line must
 * be this sweep's, and every row its check, field count, shard and swept
 * values.  The temporary files a killed sweep (SIGKILL) leaves beside the
 * file, PATH.tmp.PID.N of a process no longer running, are read too.
 */
#ifndef MG_SWEEP_RESUME_H
#define MG_SWEEP_RESUME_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* What the earlier files hold: their rows' text by run index (NULL: not there). */
struct mg_resume {
	char **row;       /* n_runs: the row of run i, without its newline (owned) */
	int n_runs, kept; /* rows kept */
	char **leftover;  /* the killed sweeps' temporary files read (owned names) */
	int n_leftover;
};

/* What this sweep expects of a file of its own. */
struct mg_resume_want {
	const char *header; /* the header line, without its newline */
	int fields;         /* its fields */
	int n_runs, shard_k, shard_n;
	uint64_t id, params; /* mg_sweep_id(), mg_sweep_params() */
	/* the swept values of run i as the rows write them (",v" or ",v1,v2") */
	void (*values)(int i, char *buf, size_t len, void *user);
	void *user;
};

/**
 * Reads path (and the leftovers beside it) into r, bounded (csv_in.h).  No
 * file is no error (nothing kept, *missing set).  False, with "maglev
 * sweep: --resume PATH[:LINE]: ..." on stderr, if a file is not a regular
 * file or not this sweep's: another header, no identity line before the
 * rows or another's, a row that fails its check, of another field count,
 * shard, index or swept value, or one out of order.
 */
bool mg_resume_read(struct mg_resume *r, const char *path, const struct mg_resume_want *want,
                    bool *missing);
/** Removes the leftovers read (once their rows are in the file written). */
void mg_resume_remove_leftovers(const struct mg_resume *r);
void mg_resume_free(struct mg_resume *r);

#endif
