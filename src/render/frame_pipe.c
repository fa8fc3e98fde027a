/* Raw frames to a pipe in order, from a thread (frame_pipe.h). */
#include "frame_pipe.h"

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A ring of buffers: [head, head + queued) wait for the writer, the one at
 * head + queued may be with the drawing thread. */
struct mg_frame_pipe {
	int fd;
	size_t bytes;
	int n_slots;
	unsigned char **slot;
	int head, queued;
	bool drawing, writing, stopping, failed;
	int written;
	char err[256];
	pthread_t thread;
	bool started;
	pthread_mutex_t lock;
	pthread_cond_t changed;
};

static bool write_all(int fd, const unsigned char *p, size_t n, char *err, size_t errlen)
{
	while (n > 0) {
		ssize_t k = write(fd, p, n);
		if (k < 0 && errno == EINTR)
			continue;
		if (k <= 0) {
			snprintf(err, errlen, "%s",
			         errno == EPIPE
			             ? "the encoder stopped reading frames (its message is "
			               "above)"
			             : strerror(errno));
			return false;
		}
		p += k;
		n -= (size_t)k;
	}
	return true;
}

static void *writer(void *arg)
{
	struct mg_frame_pipe *p = arg;
	pthread_mutex_lock(&p->lock);
	for (;;) {
		while (p->queued == 0 && !p->stopping)
			pthread_cond_wait(&p->changed, &p->lock);
		if (p->queued == 0)
			break;
		unsigned char *buf = p->slot[p->head];
		bool skip = p->failed; /* after a failure, drop what is queued */
		p->writing = true;
		pthread_mutex_unlock(&p->lock);
		char err[256] = "";
		bool ok = skip || write_all(p->fd, buf, p->bytes, err, sizeof err);
		pthread_mutex_lock(&p->lock);
		p->writing = false;
		if (!ok && !p->failed) {
			p->failed = true;
			snprintf(p->err, sizeof p->err, "%s", err);
		}
		if (ok && !skip)
			p->written++;
		p->head = (p->head + 1) % p->n_slots;
		p->queued--;
		pthread_cond_broadcast(&p->changed);
	}
	pthread_mutex_unlock(&p->lock);
	return NULL;
}

struct mg_frame_pipe *mg_frame_pipe_create(int fd, size_t frame_bytes, int slots, char *err,
                                           size_t errlen)
{
	struct mg_frame_pipe *p = calloc(1, sizeof *p);
	if (!p)
		goto nomem;
	p->fd = fd;
	p->bytes = frame_bytes;
	p->n_slots = slots;
	pthread_mutex_init(&p->lock, NULL);
	pthread_cond_init(&p->changed, NULL);
	p->slot = calloc((size_t)slots, sizeof *p->slot);
	if (!p->slot)
		goto nomem;
	for (int i = 0; i < slots; i++)
		if (!(p->slot[i] = malloc(frame_bytes)))
			goto nomem;
	if (pthread_create(&p->thread, NULL, writer, p) != 0) {
		snprintf(err, errlen, "cannot start the video writer thread");
		goto fail;
	}
	p->started = true;
	return p;
nomem:
	snprintf(err, errlen, "out of memory for %d video frames of %zu bytes", slots, frame_bytes);
fail:;
	bool ok;
	char e[8];
	mg_frame_pipe_finish(p, &ok, e, sizeof e);
	return NULL;
}

unsigned char *mg_frame_pipe_acquire(struct mg_frame_pipe *p)
{
	pthread_mutex_lock(&p->lock);
	while (!p->failed && p->queued == p->n_slots)
		pthread_cond_wait(&p->changed, &p->lock);
	unsigned char *buf = NULL;
	if (!p->failed) {
		buf = p->slot[(p->head + p->queued) % p->n_slots];
		p->drawing = true;
	}
	pthread_mutex_unlock(&p->lock);
	return buf;
}

void mg_frame_pipe_submit(struct mg_frame_pipe *p)
{
	pthread_mutex_lock(&p->lock);
	if (p->drawing) {
		p->queued++;
		p->drawing = false;
	}
	pthread_cond_broadcast(&p->changed);
	pthread_mutex_unlock(&p->lock);
}

void mg_frame_pipe_release(struct mg_frame_pipe *p)
{
	pthread_mutex_lock(&p->lock);
	p->drawing = false;
	pthread_mutex_unlock(&p->lock);
}

int mg_frame_pipe_finish(struct mg_frame_pipe *p, bool *ok, char *err, size_t errlen)
{
	*ok = true;
	if (!p)
		return 0;
	if (p->started) {
		pthread_mutex_lock(&p->lock);
		p->stopping = true;
		pthread_cond_broadcast(&p->changed);
		pthread_mutex_unlock(&p->lock);
		pthread_join(p->thread, NULL);
	}
	int written = p->written;
	if (p->failed) {
		*ok = false;
		snprintf(err, errlen, "%s", p->err);
	}
	for (int i = 0; p->slot && i < p->n_slots; i++)
		free(p->slot[i]);
	free(p->slot);
	pthread_mutex_destroy(&p->lock);
	pthread_cond_destroy(&p->changed);
	free(p);
	return written;
}
