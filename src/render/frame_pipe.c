/* Raw frames to a pipe in order, from a thread (frame_pipe.h). */
#include "frame_pipe.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* A ring of buffers: [head, head + queued) wait for the writer, the one at
 * head + queued may be with the drawing thread. */
struct mg_frame_pipe {
	int fd;
	size_t bytes;
	double stall_s;                 /* s without a byte taken: the encoder has stalled */
	const struct mg_cancel *cancel; /* Ctrl-C: queued frames are dropped */
	int n_slots;
	unsigned char **slot;
	int head, queued;
	bool drawing, writing, stopping, failed, cancelled;
	int written;
	char err[256];
	pthread_t thread;
	bool started;
	pthread_mutex_t lock;
	pthread_cond_t changed;
};

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* How a frame's write ended. */
enum write_end { WRITE_OK, WRITE_FAILED, WRITE_CANCELLED };

/* Writes n bytes to the non-blocking fd, waiting for room 100 ms at a time: the cancel
 * is looked at between waits, and stall_s without a byte taken is a stalled encoder. */
static enum write_end write_all(const struct mg_frame_pipe *pp, const unsigned char *p, size_t n,
                                char *err, size_t errlen)
{
	double last = now_s();
	while (n > 0) {
		ssize_t k = write(pp->fd, p, n);
		if (k > 0) {
			p += k;
			n -= (size_t)k;
			last = now_s();
			continue;
		}
		if (k < 0 && errno == EINTR)
			continue;
		if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
			if (mg_cancel_asked(pp->cancel, 0.0))
				return WRITE_CANCELLED;
			if (now_s() - last > pp->stall_s) {
				snprintf(err, errlen,
				         "the encoder took no frame data for %g s: it has stalled "
				         "(--encoder-timeout)",
				         pp->stall_s);
				return WRITE_FAILED;
			}
			struct pollfd pf = {.fd = pp->fd, .events = POLLOUT};
			poll(&pf, 1, 100);
			continue;
		}
		snprintf(err, errlen, "%s",
		         k < 0 && errno == EPIPE ? "the encoder stopped reading frames"
		                                 : strerror(k < 0 ? errno : EIO));
		return WRITE_FAILED;
	}
	return WRITE_OK;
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
		/* after a failure or Ctrl-C, drop what is queued */
		bool skip = p->failed || p->cancelled || mg_cancel_asked(p->cancel, 0.0);
		p->writing = true;
		pthread_mutex_unlock(&p->lock);
		char err[256] = "";
		enum write_end end =
		    skip ? WRITE_CANCELLED : write_all(p, buf, p->bytes, err, sizeof err);
		pthread_mutex_lock(&p->lock);
		p->writing = false;
		if (end == WRITE_FAILED && !p->failed) {
			p->failed = true;
			snprintf(p->err, sizeof p->err, "%s", err);
		}
		if (end == WRITE_CANCELLED && !p->failed)
			p->cancelled = true;
		if (end == WRITE_OK)
			p->written++;
		p->head = (p->head + 1) % p->n_slots;
		p->queued--;
		pthread_cond_broadcast(&p->changed);
	}
	pthread_mutex_unlock(&p->lock);
	return NULL;
}

struct mg_frame_pipe *mg_frame_pipe_create(int fd, size_t frame_bytes, int slots, double stall_s,
                                           const struct mg_cancel *cancel, char *err, size_t errlen)
{
	struct mg_frame_pipe *p = calloc(1, sizeof *p);
	if (!p)
		goto nomem;
	p->fd = fd;
	p->bytes = frame_bytes;
	p->stall_s = stall_s;
	p->cancel = cancel;
	int flags = fcntl(fd, F_GETFL);
	if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
		snprintf(err, errlen, "cannot write to the video's pipe: %s", strerror(errno));
		goto fail;
	}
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
	while (!p->failed && !p->cancelled && p->queued == p->n_slots)
		pthread_cond_wait(&p->changed, &p->lock);
	unsigned char *buf = NULL;
	if (!p->failed && !p->cancelled) {
		buf = p->slot[(p->head + p->queued) % p->n_slots];
		p->drawing = true;
	}
	pthread_mutex_unlock(&p->lock);
	return buf;
}

bool mg_frame_pipe_cancelled(struct mg_frame_pipe *p)
{
	pthread_mutex_lock(&p->lock);
	bool c = p->cancelled && !p->failed;
	pthread_mutex_unlock(&p->lock);
	return c;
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
