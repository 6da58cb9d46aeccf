/* sweep_run.c - the designs of a sweep evaluated in threads and handed on
 * in index order.
 *
 * The designs are cut into fixed blocks of CLI_SWEEP_BLOCK, whatever the
 * number of threads, so that what is computed and written does not depend
 * on it.  Workers claim blocks in order and fill a ring of slots (a block
 * k goes to slot k mod S); a worker waits while its block's slot still
 * holds block k - S, not yet handed on.  The calling thread hands the
 * blocks on one after the other: memory is S slots, not the sweep. */
#include "cli.h"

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
	qcar_design *rows;
	char *text;
	size_t text_len, text_cap;
} slot;

typedef struct engine {
	pthread_mutex_t mu;
	pthread_cond_t done, freed;
	const cli_sweep_args *a;
	int want_text, stop;
	long n_threads;         /* --threads, but no more than there are blocks */
	uint64_t n_blocks, next_claim, next_hand;
	slot *slots;
	size_t n_slots;
	qcar_sweep_workspace **ws;
} engine;

/* Block k of the run: designs [*i0, *i1). */
static void block_bounds(const engine *e, uint64_t k, uint64_t *i0, uint64_t *i1)
{
	*i0 = e->a->i0 + k * CLI_SWEEP_BLOCK;
	*i1 = e->a->i1 - *i0 > CLI_SWEEP_BLOCK ? *i0 + CLI_SWEEP_BLOCK : e->a->i1;
}

static void evaluate(engine *e, slot *s, uint64_t k, qcar_sweep_workspace *ws)
{
	uint64_t i0, i1;
	block_bounds(e, k, &i0, &i1);
	s->check = qcar_sweep_check_init();
	s->err.message[0] = '\0';
	s->status = qcar_sweep_eval(&e->a->sweep, i0, i1, s->rows, ws, &s->check, &s->err);
	s->text_len = 0;
	for (uint64_t i = 0; s->status == QCAR_OK && e->want_text && i < i1 - i0; i++) {
		/* Rows are far shorter than CLI_SWEEP_ROW_MAX: the text grows. */
		if (s->text_cap - s->text_len < CLI_SWEEP_ROW_MAX) {
			char *more = realloc(s->text, 2 * s->text_cap);
			if (!more) {
				s->status = QCAR_ENOMEM;
				break;
			}
			s->text = more;
			s->text_cap *= 2;
		}
		s->text_len += cli_sweep_format_row(s->text + s->text_len, &s->rows[i]);
	}
}

typedef struct worker_arg {
	engine *e;
	qcar_sweep_workspace *ws;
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

/* Waits for block k, redrawing the progress line meanwhile. */
static slot *wait_block(engine *e, uint64_t k, cli_progress *progress, uint64_t done)
{
	slot *s = &e->slots[k % e->n_slots];
	pthread_mutex_lock(&e->mu);
	while (!(s->state == SLOT_DONE && s->block == k)) {
		struct timespec t;
		clock_gettime(CLOCK_REALTIME, &t);
		t.tv_nsec += 1000000000L / CLI_PROGRESS_HZ;
		if (t.tv_nsec >= 1000000000L) {
			t.tv_sec++;
			t.tv_nsec -= 1000000000L;
		}
		if (pthread_cond_timedwait(&e->done, &e->mu, &t) == ETIMEDOUT) {
			pthread_mutex_unlock(&e->mu);
			cli_progress_update(progress, done);
			pthread_mutex_lock(&e->mu);
		}
	}
	pthread_mutex_unlock(&e->mu);
	return s;
}

/* Hands the blocks on in order; stops at the first failure. */
static int hand_on(engine *e, cli_sweep_sink sink, void *ctx, qcar_sweep_check *check,
                   cli_progress *progress)
{
	uint64_t done = 0;
	for (uint64_t k = 0; k < e->n_blocks; k++) {
		slot *s = wait_block(e, k, progress, done);
		uint64_t i0, i1;
		block_bounds(e, k, &i0, &i1);
		if (s->status != QCAR_OK)
			return cli_error(CLI_RUNTIME, "sweep", "%s", s->err.message[0] ? s->err.message
			                                                     : qcar_strerror(s->status));
		qcar_sweep_check_merge(check, &s->check);
		int rc = sink(ctx, s->rows, (size_t)(i1 - i0), s->text, s->text_len);
		if (rc != CLI_OK)
			return rc;
		done += i1 - i0;
		cli_progress_update(progress, done);
		pthread_mutex_lock(&e->mu);
		s->state = SLOT_FREE;
		e->next_hand = k + 1;
		pthread_cond_broadcast(&e->freed);
		pthread_mutex_unlock(&e->mu);
	}
	return CLI_OK;
}

static void free_slots(engine *e)
{
	for (size_t k = 0; e->slots && k < e->n_slots; k++) {
		free(e->slots[k].rows);
		free(e->slots[k].text);
	}
	free(e->slots);
	for (long t = 0; e->ws && t < e->n_threads; t++)
		qcar_sweep_workspace_free(e->ws[t]);
	free(e->ws);
}

/* CLI_OK, or CLI_RUNTIME after cli_error. */
static int alloc_slots(engine *e)
{
	e->n_slots = (size_t)e->n_threads + 2;
	e->slots = calloc(e->n_slots, sizeof *e->slots);
	e->ws = calloc((size_t)e->n_threads, sizeof *e->ws);
	if (!e->slots || !e->ws)
		return cli_error(CLI_RUNTIME, "sweep", "out of memory");
	for (size_t k = 0; k < e->n_slots; k++) {
		slot *s = &e->slots[k];
		s->rows = malloc(CLI_SWEEP_BLOCK * sizeof *s->rows);
		s->text_cap = e->want_text ? (size_t)CLI_SWEEP_BLOCK * CLI_SWEEP_ROW_MAX / 2 : 0;
		s->text = e->want_text ? malloc(s->text_cap) : NULL;
		if (!s->rows || (e->want_text && !s->text))
			return cli_error(CLI_RUNTIME, "sweep", "out of memory");
	}
	for (long t = 0; t < e->n_threads; t++)
		if (!(e->ws[t] = qcar_sweep_workspace_alloc()))
			return cli_error(CLI_RUNTIME, "sweep", "cannot set up the eigen-solver workspace "
			                 "(out of memory, or the LAPACK workspace query failed)");
	return CLI_OK;
}

int cli_sweep_run(const cli_sweep_args *a, int want_text, cli_sweep_sink sink, void *ctx,
                  qcar_sweep_check *check, cli_progress *progress)
{
	engine e;
	memset(&e, 0, sizeof e);
	e.a = a;
	e.want_text = want_text;
	e.n_blocks = (a->i1 - a->i0 + CLI_SWEEP_BLOCK - 1) / CLI_SWEEP_BLOCK;
	e.n_threads = e.n_blocks < (uint64_t)a->threads ? (long)e.n_blocks : a->threads;
	if (e.n_threads < 1)
		e.n_threads = 1;
	int rc = alloc_slots(&e);
	if (rc != CLI_OK) {
		free_slots(&e);
		return rc;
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
		rc = cli_error(CLI_RUNTIME, "sweep", "cannot start a thread");
	else
		rc = hand_on(&e, sink, ctx, check, progress);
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
	return rc;
}
