/* fftw.c - every call into FFTW goes through this file. */
#define _DEFAULT_SOURCE   /* madvise's MADV_HUGEPAGE, beside POSIX */
#include "core/core_private.h"

#include <complex.h>
#include <limits.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <fftw3.h>

/* The wisdom of the default record's plan, made at build time by
 * tools/fftw_wisdom.c (which compiles this file without it). */
#ifdef CORE_FFTW_NO_WISDOM
static const char core_fftw_wisdom[] = "";
#else
#include "fftw_wisdom.h"
#endif

/* fftw_complex is double _Complex because <complex.h> comes first. */

double *core_fftw_alloc_real(size_t n)
{
	return n > 0 && n <= (size_t)INT_MAX ? fftw_alloc_real(n) : NULL;
}

double complex *core_fftw_alloc_complex(size_t n)
{
	return n > 0 && n <= (size_t)INT_MAX ? fftw_alloc_complex(n) : NULL;
}

void core_fftw_free(void *p)
{
	if (p)
		fftw_free(p);
}

/* The size of a transparent huge page on x86-64 and most others; where it
 * is larger, the advice covers fewer pages, nothing worse. */
#define HUGE_PAGE ((size_t)2 << 20)

void *core_fftw_alloc_huge(size_t bytes)
{
	if (bytes == 0 || bytes / sizeof(double complex) > (size_t)INT_MAX)
		return NULL;
	if (bytes < CORE_FFTW_HUGE_MIN_BYTES)
		return fftw_malloc(bytes);
	void *p;
	if (posix_memalign(&p, HUGE_PAGE, bytes) != 0)
		return NULL;
#ifdef MADV_HUGEPAGE
	/* advice only: where the kernel refuses it the pages stay small */
	(void)madvise(p, bytes & ~(HUGE_PAGE - 1), MADV_HUGEPAGE);
#endif
	return p;
}

void core_fftw_free_huge(void *p, size_t bytes)
{
	if (!p)
		return;
	if (bytes < CORE_FFTW_HUGE_MIN_BYTES)
		fftw_free(p);
	else
		free(p);
}

/* One FFTW plan per length and planner, shared by every spectrum of that
 * length alive at the time (the windowed and the plain transform of qcar
 * fft --window, say): planned with the first one's arrays, executed on
 * each one's own, destroyed with the last user.  FFTW's new-array execute
 * needs only the same alignment and the same in/out placement, which
 * core_fftw_alloc_* and out-of-place transforms give. */
struct core_fftw_plan {
	size_t n;
	int measure;
	unsigned users;
	fftw_plan plan;
	struct core_fftw_plan *next;
};
static struct core_fftw_plan *shared;   /* FFTW's planner is global anyway */

qcar_status core_fftw_r2c_plan(size_t n, double *in, double complex *out, int measure,
                               core_fftw_plan **plan)
{
	if (!plan || !in || !out || n < 1 || n > (size_t)INT_MAX)
		return QCAR_EINVAL;
	measure = measure != 0;
	for (core_fftw_plan *p = shared; p; p = p->next) {
		if (p->n == n && p->measure == measure) {
			p->users++;
			*plan = p;
			return QCAR_OK;
		}
	}
	/* FFTW_ESTIMATE searches its algorithms for each new length, and for
	 * the paper's record that search is most of the first plan's cost;
	 * the wisdom names the plan it finds.  FFTW takes it whole or not at
	 * all (another FFTW, a machine without its codelets), and never for
	 * FFTW_MEASURE, which wants measured wisdom. */
	static int wisdom_tried;
	if (!wisdom_tried) {
		wisdom_tried = 1;
		if (core_fftw_wisdom[0])
			fftw_import_wisdom_from_string(core_fftw_wisdom);
	}
	core_fftw_plan *p = malloc(sizeof *p);
	if (!p)
		return QCAR_ENOMEM;
	/* FFTW_MEASURE overwrites in and out while planning; callers plan
	 * before filling them.  r2c preserves its input by default. */
	unsigned flags = (measure ? FFTW_MEASURE : FFTW_ESTIMATE) | FFTW_PRESERVE_INPUT;
	p->plan = fftw_plan_dft_r2c_1d((int)n, in, out, flags);
	if (!p->plan) {
		free(p);
		return QCAR_EFFTW;
	}
	p->n = n;
	p->measure = measure;
	p->users = 1;
	p->next = shared;
	shared = p;
	*plan = p;
	return QCAR_OK;
}

void core_fftw_r2c_execute(core_fftw_plan *plan, double *in, double complex *out)
{
	fftw_execute_dft_r2c(plan->plan, in, out);
}

int core_fftw_same_alignment(const void *a, const void *b)
{
	/* fftw_alignment_of only looks at the address. */
	return fftw_alignment_of((double *)a) == fftw_alignment_of((double *)b);
}

void core_fftw_destroy(core_fftw_plan *plan)
{
	if (!plan || --plan->users > 0)
		return;
	for (core_fftw_plan **p = &shared; *p; p = &(*p)->next) {
		if (*p == plan) {
			*p = plan->next;
			break;
		}
	}
	fftw_destroy_plan(plan->plan);
	free(plan);
}

qcar_status core_fftw_c2r_plan(size_t n, double _Complex *in, double *out, core_fftw_plan **plan)
{
	if (!plan || !in || !out || n < 2 || n > (size_t)INT_MAX)
		return QCAR_EINVAL;
	/* A plan of its own, not shared: core_fftw_destroy frees it with its
	 * one user.  FFTW_ESTIMATE: deterministic (same input, same bits) and
	 * leaves in and out alone while planning. */
	core_fftw_plan *p = malloc(sizeof *p);
	if (!p)
		return QCAR_ENOMEM;
	p->plan = fftw_plan_dft_c2r_1d((int)n, in, out, FFTW_ESTIMATE);
	if (!p->plan) {
		free(p);
		return QCAR_EFFTW;
	}
	p->n = n;
	p->measure = -1;   /* never matched by core_fftw_r2c_plan */
	p->users = 1;
	p->next = NULL;
	*plan = p;
	return QCAR_OK;
}

void core_fftw_c2r_execute(core_fftw_plan *plan, double _Complex *in, double *out)
{
	fftw_execute_dft_c2r(plan->plan, in, out);
}
