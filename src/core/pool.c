#include "pool.h"

#include <pthread.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

struct pool {
	struct mg_job *jobs;
	const int *order;
	int n;
	const struct mg_rail **rail; /* per job (by index in jobs), shared; NULL: its own */
	atomic_int next, finished, completed; /* taken up, through with, ran to their end */
	const volatile sig_atomic_t *stop;
	pthread_mutex_t lock; /* with wake: the last run's end wakes the waiting caller at once */
	pthread_cond_t wake;
};

static bool keep_going(const struct mg_sim *sim, void *user)
{
	(void)sim;
	const struct pool *p = user;
	return !(p->stop && *p->stop);
}

/* A job's own step function after the pool's flag (struct mg_job step). */
struct job_steps {
	const struct pool *p;
	const struct mg_job *job;
};

static bool job_step(const struct mg_sim *sim, void *user)
{
	const struct job_steps *js = user;
	return keep_going(sim, (void *)js->p) && js->job->step(sim, js->job->step_user);
}

/* The same flag for the set-up: a rich rail takes seconds to make (struct mg_cancel). */
static bool stop_asked(void *user, double done)
{
	(void)done;
	const struct pool *p = user;
	return p->stop && *p->stop;
}

static void *worker(void *arg)
{
	struct pool *p = arg;
	for (;;) {
		int i = atomic_fetch_add(&p->next, 1);
		if (i >= p->n || (p->stop && *p->stop))
			break;
		int index = p->order ? p->order[i] : i;
		struct mg_job *j = &p->jobs[index];
		struct mg_cancel cancel = {stop_asked, p};
		struct job_steps js = {p, j};
		j->status = mg_run_cancellable(&j->scene, p->rail ? p->rail[index] : NULL,
		                               j->step ? job_step : keep_going,
		                               j->step ? (void *)&js : (void *)p, &cancel, &j->sum);
		if (j->status == MG_OK) {
			atomic_store(&j->done, true);
			atomic_fetch_add(&p->completed, 1);
		}
		atomic_store(&j->over, true);
		pthread_mutex_lock(&p->lock);
		atomic_fetch_add(&p->finished, 1);
		pthread_cond_signal(&p->wake);
		pthread_mutex_unlock(&p->lock);
	}
	return NULL;
}

int mg_pool_threads(int threads, int n)
{
	if (threads <= 0) {
		long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
		threads = ncpu > 0 ? (int)ncpu : 1;
	}
	if (threads > n)
		threads = n > 0 ? n : 1;
	return threads > MG_POOL_MAX_THREADS ? MG_POOL_MAX_THREADS : threads;
}

static void report(mg_pool_tick_fn tick, void *user, const struct pool *p, double t0, bool last)
{
	struct mg_pool_progress pr = {atomic_load(&p->completed), p->n, mg_now_s() - t0, last};
	tick(&pr, user);
}

int mg_pool_run(struct mg_job *jobs, const int *order, int n, int threads,
                const volatile sig_atomic_t *stop, mg_pool_tick_fn tick, void *user)
{
	struct pool p = {.jobs = jobs, .order = order, .n = n, .stop = stop};
	pthread_mutex_init(&p.lock, NULL);
	pthread_cond_init(&p.wake, NULL);
	/* runs that read the same rail (a speed sweep: all of them) share one
	 * table instead of each synthesising it again */
	enum { MAX_RAILS = 16 };
	struct mg_rail *rails[MAX_RAILS];
	int n_rails = 0, n_jobs = 0;
	for (int i = 0; i < n; i++)
		n_jobs = (order ? order[i] : i) + 1 > n_jobs ? (order ? order[i] : i) + 1 : n_jobs;
	p.rail = calloc((size_t)(n_jobs > 0 ? n_jobs : 1), sizeof *p.rail);
	struct mg_cancel cancel = {stop_asked, &p};
	enum mg_status made;
	for (int i = 0; p.rail && i < n && !(stop && *stop); i++) {
		int index = order ? order[i] : i;
		const struct mg_scene *sc = &jobs[index].scene;
		for (int r = 0; r < n_rails && !p.rail[index]; r++)
			if (mg_rail_fits(rails[r], sc))
				p.rail[index] = rails[r];
		if (!p.rail[index] && n_rails < MAX_RAILS &&
		    (rails[n_rails] = mg_rail_for_scene_cancellable(sc, &cancel, &made)))
			p.rail[index] = rails[n_rails++];
	}
	threads = mg_pool_threads(threads, n);
	pthread_t *tid = malloc((size_t)threads * sizeof *tid);
	if (!tid)
		threads = 0; /* run here, on this thread */
	int started = 0;
	double t0 = mg_now_s();
	for (int t = 0; t < threads; t++)
		if (pthread_create(&tid[t], NULL, worker, &p) == 0)
			started++;
	if (started == 0) /* no threads to be had: run here */
		worker(&p);
	/* a tick about every MG_POOL_TICK s, and none of it waited after the last run */
	pthread_mutex_lock(&p.lock);
	while (tick && started && atomic_load(&p.finished) < n && !(stop && *stop)) {
		pthread_mutex_unlock(&p.lock);
		report(tick, user, &p, t0, false);
		pthread_mutex_lock(&p.lock);
		struct timespec until;
		clock_gettime(CLOCK_REALTIME, &until);
		until.tv_nsec += (long)(MG_POOL_TICK * 1e9);
		until.tv_sec += until.tv_nsec / 1000000000L;
		until.tv_nsec %= 1000000000L;
		if (atomic_load(&p.finished) < n)
			pthread_cond_timedwait(&p.wake, &p.lock, &until);
	}
	pthread_mutex_unlock(&p.lock);
	for (int t = 0; t < started; t++)
		pthread_join(tid[t], NULL);
	free(tid);
	if (tick)
		report(tick, user, &p, t0, true);
	for (int r = 0; r < n_rails; r++)
		mg_rail_destroy(rails[r]);
	free(p.rail);
	pthread_cond_destroy(&p.wake);
	pthread_mutex_destroy(&p.lock);
	return started ? started : 1;
}
