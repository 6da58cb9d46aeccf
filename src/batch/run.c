/* run.c - the designs of a sweep evaluated in worker threads and handed
 * on in index order: the one file of the library that starts threads.
 *
 * The designs are cut into fixed blocks of QCAR_BATCH_BLOCK, whatever the
 * number of threads, so that what is computed and handed on does not
 * depend on it.  Workers claim blocks in order and fill a ring of slots
 * (a block k goes to slot k mod S); a worker waits while its block's slot
 * still holds block k - S, not yet handed on.  The calling thread hands
 * the blocks on one after the other: memory is S slots, not the sweep. */
#include "batch/batch_private.h"

#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { SLOT_FREE = 0, SLOT_BUSY, SLOT_DONE };

typedef struct slot {
	int state;
	uint64_t block;
	qcar_status status;
	qcar_error err;
	qcar_sweep_check check;
	void *rows;
	char *text;
	size_t text_len, text_cap;
} slot;

/* What the run was asked: the designs, the threads, the text, the
 * progress. */
typedef struct run_options {
	uint64_t i0, i1;
	long threads;
	int want_text;
	qcar_batch_progress progress;
	long progress_ms;
	void *ctx;
} run_options;

typedef struct engine {
	pthread_mutex_t mu;
	pthread_cond_t done, freed;
	const batch_job *job;
	const run_options *opt;
	int stop;
	long n_threads;         /* opt->threads, but no more than there are blocks */
	uint64_t n_blocks, next_claim, next_hand;
	slot *slots;
	size_t n_slots;
	void **ws;
} engine;

/* Block k of the run: designs [*i0, *i1). */
static void block_bounds(const engine *e, uint64_t k, uint64_t *i0, uint64_t *i1)
{
	*i0 = e->opt->i0 + k * QCAR_BATCH_BLOCK;
	*i1 = e->opt->i1 - *i0 > QCAR_BATCH_BLOCK ? *i0 + QCAR_BATCH_BLOCK : e->opt->i1;
}

static void evaluate(engine *e, slot *s, uint64_t k, void *ws)
{
	const batch_job *job = e->job;
	uint64_t i0, i1;
	block_bounds(e, k, &i0, &i1);
	s->check = qcar_sweep_check_init();
	s->err.message[0] = '\0';
	s->status = job->eval(job->sweep, i0, i1, s->rows, ws, &s->check, &s->err);
	s->text_len = 0;
	for (uint64_t i = 0; s->status == QCAR_OK && e->opt->want_text && i < i1 - i0; i++) {
		/* Rows are far shorter than their most: the text grows. */
		if (s->text_cap - s->text_len < job->row_max) {
			char *more = realloc(s->text, 2 * s->text_cap);
			if (!more) {
				s->status = QCAR_ENOMEM;
				break;
			}
			s->text = more;
			s->text_cap *= 2;
		}
		s->text_len += job->format(job->sweep, s->rows, (size_t)i, s->text + s->text_len);
	}
}

typedef struct worker_arg {
	engine *e;
	void *ws;
} worker_arg;

static void *worker(void *p)
{
	worker_arg *w = p;
	engine *e = w->e;
	pthread_mutex_lock(&e->mu);
	for (;;) {
		while (!e->stop && e->next_claim < e->n_blocks &&
		       e->next_claim >= e->next_hand + e->n_slots)
			pthread_cond_wait(&e->freed, &e->mu);
		if (e->stop || e->next_claim >= e->n_blocks)
			break;
		const uint64_t k = e->next_claim++;
		slot *s = &e->slots[k % e->n_slots];
		s->state = SLOT_BUSY;
		pthread_mutex_unlock(&e->mu);
		evaluate(e, s, k, w->ws);
		pthread_mutex_lock(&e->mu);
		s->block = k;
		s->state = SLOT_DONE;
		pthread_cond_broadcast(&e->done);
	}
	pthread_mutex_unlock(&e->mu);
	return NULL;
}

/* Waits for block k, telling the progress every progress_ms meanwhile. */
static slot *wait_block(engine *e, uint64_t k, uint64_t done)
{
	const run_options *o = e->opt;
	slot *s = &e->slots[k % e->n_slots];
	pthread_mutex_lock(&e->mu);
	while (!(s->state == SLOT_DONE && s->block == k)) {
		if (!o->progress) {
			pthread_cond_wait(&e->done, &e->mu);
			continue;
		}
		struct timespec t;
		clock_gettime(CLOCK_REALTIME, &t);
		t.tv_sec += o->progress_ms / 1000;
		t.tv_nsec += o->progress_ms % 1000 * 1000000L;
		if (t.tv_nsec >= 1000000000L) {
			t.tv_sec++;
			t.tv_nsec -= 1000000000L;
		}
		if (pthread_cond_timedwait(&e->done, &e->mu, &t) == ETIMEDOUT) {
			pthread_mutex_unlock(&e->mu);
			o->progress(o->ctx, done);
			pthread_mutex_lock(&e->mu);
		}
	}
	pthread_mutex_unlock(&e->mu);
	return s;
}

/* Hands the blocks on in order; stops at the first failure. */
static qcar_status hand_on(engine *e, qcar_sweep_check *check, qcar_error *err)
{
	const run_options *o = e->opt;
	const batch_job *job = e->job;
	uint64_t done = 0;
	for (uint64_t k = 0; k < e->n_blocks; k++) {
		slot *s = wait_block(e, k, done);
		uint64_t i0, i1;
		block_bounds(e, k, &i0, &i1);
		if (s->status != QCAR_OK)
			return core_error_set(err, s->status, "sweep", "%s", s->err.message[0]
			                      ? s->err.message : qcar_strerror(s->status));
		if (check)
			qcar_sweep_check_merge(check, &s->check);
		qcar_status st = job->has_sink ? job->sink(job->sink_ctx, s->rows, (size_t)(i1 - i0),
		                                           o->want_text ? s->text : NULL, s->text_len)
		                               : QCAR_OK;
		if (st != QCAR_OK)
			return st;
		done += i1 - i0;
		if (o->progress)
			o->progress(o->ctx, done);
		pthread_mutex_lock(&e->mu);
		s->state = SLOT_FREE;
		e->next_hand = k + 1;
		pthread_cond_broadcast(&e->freed);
		pthread_mutex_unlock(&e->mu);
	}
	return QCAR_OK;
}

static void free_slots(engine *e)
{
	for (size_t k = 0; e->slots && k < e->n_slots; k++) {
		if (e->slots[k].rows)
			e->job->rows_free(e->slots[k].rows);
		free(e->slots[k].text);
	}
	free(e->slots);
	for (long t = 0; e->ws && t < e->n_threads; t++)
		if (e->ws[t])
			e->job->ws_free(e->ws[t]);
	free(e->ws);
}

static qcar_status alloc_slots(engine *e, qcar_error *err)
{
	const int want_text = e->opt->want_text;
	e->n_slots = (size_t)e->n_threads + 2;
	e->slots = calloc(e->n_slots, sizeof *e->slots);
	e->ws = calloc((size_t)e->n_threads, sizeof *e->ws);
	if (!e->slots || !e->ws)
		return core_error_set(err, QCAR_ENOMEM, "sweep", "out of memory");
	for (size_t k = 0; k < e->n_slots; k++) {
		slot *s = &e->slots[k];
		s->rows = e->job->rows_alloc(e->job->sweep, QCAR_BATCH_BLOCK);
		s->text_cap = want_text ? (size_t)QCAR_BATCH_BLOCK * e->job->row_max / 2 : 0;
		s->text = want_text ? malloc(s->text_cap) : NULL;
		if (!s->rows || (want_text && !s->text))
			return core_error_set(err, QCAR_ENOMEM, "sweep", "out of memory");
	}
	for (long t = 0; t < e->n_threads; t++)
		if (!(e->ws[t] = e->job->ws_alloc(e->job->sweep)))
			return core_error_set(err, QCAR_ENOMEM, "sweep", "cannot set up the eigen-solver "
			                      "workspace (out of memory, or the LAPACK workspace query "
			                      "failed)");
	return QCAR_OK;
}

qcar_status batch_run(const batch_job *job, uint64_t i0, uint64_t i1, long threads,
                      int want_text, qcar_batch_progress progress, long progress_ms, void *ctx,
                      qcar_sweep_check *check, qcar_error *err)
{
	core_error_clear(err);
	if (!job->sweep || i0 > i1 || threads < 1 || (progress && progress_ms <= 0))
		return core_error_set(err, QCAR_EINVAL, "sweep", "bad arguments");
	const run_options o = { i0, i1, threads, want_text, progress, progress_ms, ctx };
	const run_options *opt = &o;
	engine e;
	memset(&e, 0, sizeof e);
	e.job = job;
	e.opt = opt;
	e.n_blocks = (opt->i1 - opt->i0 + QCAR_BATCH_BLOCK - 1) / QCAR_BATCH_BLOCK;
	e.n_threads = e.n_blocks < (uint64_t)opt->threads ? (long)e.n_blocks : opt->threads;
	if (e.n_threads < 1)
		e.n_threads = 1;
	qcar_status st = alloc_slots(&e, err);
	if (st != QCAR_OK) {
		free_slots(&e);
		return st;
	}
	pthread_mutex_init(&e.mu, NULL);
	pthread_cond_init(&e.done, NULL);
	pthread_cond_init(&e.freed, NULL);
	pthread_t *tid = calloc((size_t)e.n_threads, sizeof *tid);
	worker_arg *warg = calloc((size_t)e.n_threads, sizeof *warg);
	long started = 0;
	for (; tid && warg && started < e.n_threads; started++) {
		warg[started] = (worker_arg){ &e, e.ws[started] };
		if (pthread_create(&tid[started], NULL, worker, &warg[started]) != 0)
			break;
	}
	if (started == 0)
		st = core_error_set(err, QCAR_ENOMEM, "sweep", "cannot start a thread");
	else
		st = hand_on(&e, check, err);
	pthread_mutex_lock(&e.mu);
	e.stop = 1;
	pthread_cond_broadcast(&e.freed);
	pthread_mutex_unlock(&e.mu);
	for (long t = 0; t < started; t++)
		pthread_join(tid[t], NULL);
	free(tid);
	free(warg);
	pthread_cond_destroy(&e.freed);
	pthread_cond_destroy(&e.done);
	pthread_mutex_destroy(&e.mu);
	free_slots(&e);
	return st;
}

/* ---- the quarter car's sweep: qcar_design rows ---- */

static void *quarter_rows_alloc(const void *sweep, size_t n)
{
	(void)sweep;
	return malloc(n * sizeof(qcar_design));
}

static void *quarter_ws_alloc(const void *sweep)
{
	(void)sweep;
	return qcar_sweep_workspace_alloc();
}

static void quarter_ws_free(void *ws)
{
	qcar_sweep_workspace_free(ws);
}

static qcar_status quarter_eval(const void *sweep, uint64_t i0, uint64_t i1, void *rows,
                                void *ws, qcar_sweep_check *check, qcar_error *err)
{
	return qcar_sweep_eval(sweep, i0, i1, rows, ws, check, err);
}

static size_t quarter_format(const void *sweep, const void *rows, size_t i, char *buf)
{
	(void)sweep;
	return qcar_batch_row_format((const qcar_design *)rows + i, buf);
}

static qcar_status quarter_sink(const void *ctx, const void *rows, size_t n, const char *text,
                                size_t len)
{
	const qcar_batch_options *opt = ctx;
	return opt->sink(opt->ctx, rows, n, text, len);
}

qcar_status qcar_batch_run(const qcar_sweep *sweep, const qcar_batch_options *opt,
                           qcar_sweep_check *check, qcar_error *err)
{
	core_error_clear(err);
	if (!sweep || !opt)
		return core_error_set(err, QCAR_EINVAL, "sweep", "bad arguments");
	const batch_job job = { sweep, QCAR_BATCH_ROW_MAX, quarter_rows_alloc, free,
	                        quarter_ws_alloc, quarter_ws_free, quarter_eval, quarter_format,
	                        quarter_sink, opt, opt->sink != NULL };
	return batch_run(&job, opt->i0, opt->i1, opt->threads, opt->want_text, opt->progress,
	                 opt->progress_ms, opt->ctx, check, err);
}
