/*
 * Runs the fuzz target on files, without libFuzzer: the normal test suite
 * replays the seed corpus and every input that once failed (regressions/).
 * Arguments are files or folders (every regular file inside, sorted): the
 * scene target's (fuzz_scene.c), then after --rail the rail file reader's
 * (fuzz_rail.c, built in as mg_fuzz_rail_one with MG_FUZZ_REPLAY).
 */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
#ifdef MG_FUZZ_REPLAY
int mg_fuzz_rail_one(const uint8_t *data, size_t size);
#endif

/* The target the next inputs go to. */
static int (*target)(const uint8_t *data, size_t size) = LLVMFuzzerTestOneInput;

static int replay_file(const char *path)
{
	FILE *f = fopen(path, "rb");
	if (!f) {
		perror(path);
		return 1;
	}
	size_t cap = 1 << 16, n = 0;
	unsigned char *buf = malloc(cap);
	if (!buf) {
		fclose(f);
		return 1;
	}
	for (size_t got; (got = fread(buf + n, 1, cap - n, f)) > 0;) {
		n += got;
		if (n == cap) {
			unsigned char *more = realloc(buf, cap * 2);
			if (!more) {
				free(buf);
				fclose(f);
				return 1;
			}
			buf = more;
			cap *= 2;
		}
	}
	fclose(f);
	target(buf, n); /* a failed property aborts */
	free(buf);
	return 0;
}

static int by_name(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

static int replay_dir(const char *dir, int *count)
{
	DIR *d = opendir(dir);
	if (!d) {
		perror(dir);
		return 1;
	}
	char **names = NULL;
	size_t n = 0;
	for (struct dirent *e; (e = readdir(d));) {
		if (e->d_name[0] == '.')
			continue;
		char **more = realloc(names, (n + 1) * sizeof *names);
		if (!more)
			break;
		names = more;
		size_t len = strlen(dir) + strlen(e->d_name) + 2;
		names[n] = malloc(len);
		if (!names[n])
			break;
		snprintf(names[n++], len, "%s/%s", dir, e->d_name);
	}
	closedir(d);
	qsort(names, n, sizeof *names, by_name);
	int rc = 0;
	for (size_t i = 0; i < n; i++) {
		struct stat st;
		if (stat(names[i], &st) == 0 && S_ISREG(st.st_mode)) {
			rc |= replay_file(names[i]);
			++*count;
		}
		free(names[i]);
	}
	free(names);
	return rc;
}

int main(int argc, char **argv)
{
	int rc = 0, count = 0;
	for (int i = 1; i < argc; i++) {
#ifdef MG_FUZZ_REPLAY
		if (strcmp(argv[i], "--rail") == 0) {
			target = mg_fuzz_rail_one;
			continue;
		}
#endif
		struct stat st;
		if (stat(argv[i], &st) != 0) {
			perror(argv[i]);
			return 1;
		}
		if (S_ISDIR(st.st_mode)) {
			rc |= replay_dir(argv[i], &count);
		} else {
			rc |= replay_file(argv[i]);
			count++;
		}
	}
	printf("replayed %d inputs: %s\n", count, rc ? "FAILED" : "all properties held");
	return rc;
}
