/* PNG encoding in worker threads over a ring of frame slots (png_ring.h). */
#include "png_ring.h"
/* the one way files are written (src/scene, linked by every program with the renderer) */
#include "atomic_file.h"

#include <png.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#define PATH_LEN 4096

enum slot_state { SLOT_FREE, SLOT_DRAWING, SLOT_QUEUED, SLOT_ENCODING };

struct slot {
	enum slot_state state;
	unsigned char *pixels;
	char path[PATH_LEN];
	unsigned long seq; /* submission order */
};

struct mg_png_ring {
	int width, height, n_slots, n_workers;
	struct slot *slots;
	pthread_t *threads;
	int n_threads;
	pthread_mutex_t lock;
	pthread_cond_t changed;
	bool stopping, failed;
	int written;
	unsigned long next_seq;
	int drawing; /* slot handed out by acquire, -1 none */
	char err[512];
};

struct png_out {
	FILE *f;
	volatile bool write_failed; /* set before png_error longjmps back */
};

static void on_write(png_structp png, png_bytep data, size_t n)
{
	struct png_out *o = png_get_io_ptr(png);
	if (fwrite(data, 1, n, o->f) != n) {
		o->write_failed = true; /* the file keeps the errno: mg_file_commit reports it */
		png_error(png, "write failed");
	}
}

static void on_flush(png_structp png)
{
	(void)png;
}

static void on_error(png_structp png, png_const_charp msg)
{
	(void)msg;
	png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg)
{
	(void)png;
	(void)msg;
}

bool mg_png_write(const char *path, const unsigned char *rgb, int width, int height, bool flip,
                  char *err, size_t errlen)
{
	struct mg_file file;
	if (!mg_file_open(&file, path, err, errlen))
		return false;
	struct png_out out = {file.f, false};
	png_structp png = NULL;
	png_infop info = NULL;
	png_bytep *volatile rows = NULL;
	volatile bool ok = false;
	png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, on_error, on_warning);
	info = png ? png_create_info_struct(png) : NULL;
	rows = malloc((size_t)height * sizeof *rows);
	if (!png || !info || !rows)
		goto done;
	if (setjmp(png_jmpbuf(png)))
		goto done;
	png_set_write_fn(png, &out, on_write, on_flush);
	/* Fast and fixed: zlib level 1 with run-length matching over the Up
	 * filter, which suits large flat and vertically graded areas. */
	png_set_compression_level(png, 1);
	png_set_compression_strategy(png, Z_RLE);
	png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
	png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB,
	             PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	size_t stride = (size_t)width * 3;
	for (int y = 0; y < height; y++)
		rows[y] = (png_bytep)rgb + stride * (size_t)(flip ? height - 1 - y : y);
	png_set_rows(png, info, rows);
	png_write_png(png, info, PNG_TRANSFORM_IDENTITY, NULL);
	ok = true;
done:
	if (png)
		png_destroy_write_struct(&png, info ? &info : NULL);
	free(rows);
	if (ok || out.write_failed) /* a failed write fails the commit, which says why */
		return mg_file_commit(&file, err, errlen);
	mg_file_abort(&file);
	snprintf(err, errlen, "%s: cannot encode the PNG: out of memory (nothing written)", path);
	return false;
}

static void *worker(void *arg)
{
	struct mg_png_ring *r = arg;
	pthread_mutex_lock(&r->lock);
	for (;;) {
		int pick = -1;
		for (int i = 0; i < r->n_slots; i++)
			if (r->slots[i].state == SLOT_QUEUED &&
			    (pick < 0 || r->slots[i].seq < r->slots[pick].seq))
				pick = i;
		if (pick < 0) {
			if (r->stopping)
				break;
			pthread_cond_wait(&r->changed, &r->lock);
			continue;
		}
		struct slot *s = &r->slots[pick];
		s->state = SLOT_ENCODING;
		bool skip = r->failed; /* after a failure, drop what is queued */
		pthread_mutex_unlock(&r->lock);
		char err[512] = "";
		bool ok = skip || mg_png_write(s->path, s->pixels, r->width, r->height, true, err,
		                               sizeof err);
		pthread_mutex_lock(&r->lock);
		if (!ok && !r->failed) {
			r->failed = true;
			snprintf(r->err, sizeof r->err, "%s", err);
		}
		if (ok && !skip)
			r->written++;
		s->state = SLOT_FREE;
		pthread_cond_broadcast(&r->changed);
	}
	pthread_mutex_unlock(&r->lock);
	return NULL;
}

struct mg_png_ring *mg_png_ring_create(int width, int height, int slots, int workers, char *err,
                                       size_t errlen)
{
	struct mg_png_ring *r = calloc(1, sizeof *r);
	if (!r)
		goto nomem;
	r->width = width;
	r->height = height;
	r->n_slots = slots;
	r->n_workers = workers;
	r->drawing = -1;
	pthread_mutex_init(&r->lock, NULL);
	pthread_cond_init(&r->changed, NULL);
	r->slots = calloc((size_t)slots, sizeof *r->slots);
	r->threads = calloc((size_t)workers, sizeof *r->threads);
	if (!r->slots || !r->threads)
		goto nomem;
	for (int i = 0; i < slots; i++) {
		r->slots[i].pixels = malloc((size_t)width * (size_t)height * 3);
		if (!r->slots[i].pixels)
			goto nomem;
	}
	for (int i = 0; i < workers; i++) {
		if (pthread_create(&r->threads[i], NULL, worker, r) != 0) {
			snprintf(err, errlen, "cannot start the PNG encoder threads");
			bool ok;
			char e[8];
			mg_png_ring_finish(r, &ok, e, sizeof e);
			return NULL;
		}
		r->n_threads++;
	}
	return r;
nomem:
	snprintf(err, errlen, "out of memory for %d frames of %dx%d", slots, width, height);
	if (r) {
		bool ok;
		char e[8];
		mg_png_ring_finish(r, &ok, e, sizeof e);
	}
	return NULL;
}

unsigned char *mg_png_ring_acquire(struct mg_png_ring *r)
{
	pthread_mutex_lock(&r->lock);
	int pick = -1;
	while (!r->failed) {
		for (int i = 0; i < r->n_slots && pick < 0; i++)
			if (r->slots[i].state == SLOT_FREE)
				pick = i;
		if (pick >= 0)
			break;
		pthread_cond_wait(&r->changed, &r->lock);
	}
	unsigned char *px = NULL;
	if (pick >= 0 && !r->failed) {
		r->slots[pick].state = SLOT_DRAWING;
		r->drawing = pick;
		px = r->slots[pick].pixels;
	}
	pthread_mutex_unlock(&r->lock);
	return px;
}

void mg_png_ring_submit(struct mg_png_ring *r, const char *path)
{
	pthread_mutex_lock(&r->lock);
	struct slot *s = &r->slots[r->drawing];
	snprintf(s->path, sizeof s->path, "%s", path);
	s->seq = r->next_seq++;
	s->state = SLOT_QUEUED;
	r->drawing = -1;
	pthread_cond_broadcast(&r->changed);
	pthread_mutex_unlock(&r->lock);
}

void mg_png_ring_release(struct mg_png_ring *r)
{
	pthread_mutex_lock(&r->lock);
	if (r->drawing >= 0)
		r->slots[r->drawing].state = SLOT_FREE;
	r->drawing = -1;
	pthread_cond_broadcast(&r->changed);
	pthread_mutex_unlock(&r->lock);
}

int mg_png_ring_finish(struct mg_png_ring *r, bool *ok, char *err, size_t errlen)
{
	*ok = true;
	if (!r)
		return 0;
	pthread_mutex_lock(&r->lock);
	r->stopping = true;
	pthread_cond_broadcast(&r->changed);
	pthread_mutex_unlock(&r->lock);
	for (int i = 0; i < r->n_threads; i++)
		pthread_join(r->threads[i], NULL);
	int written = r->written;
	if (r->failed) {
		*ok = false;
		snprintf(err, errlen, "%s", r->err);
	}
	for (int i = 0; r->slots && i < r->n_slots; i++)
		free(r->slots[i].pixels);
	free(r->slots);
	free(r->threads);
	pthread_mutex_destroy(&r->lock);
	pthread_cond_destroy(&r->changed);
	free(r);
	return written;
}
