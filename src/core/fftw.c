/* fftw.c - every call into FFTW goes through this file. */
#include "core/core_private.h"

#include <complex.h>
#include <limits.h>
#include <fftw3.h>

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

qcar_status core_fftw_r2c_plan(size_t n, double *in, double complex *out, int measure,
                               core_fftw_plan **plan)
{
	if (!plan || !in || !out || n < 1 || n > (size_t)INT_MAX)
		return QCAR_EINVAL;
	/* FFTW_MEASURE overwrites in and out while planning; callers plan
	 * before filling them.  r2c preserves its input by default. */
	unsigned flags = (measure ? FFTW_MEASURE : FFTW_ESTIMATE) | FFTW_PRESERVE_INPUT;
	fftw_plan p = fftw_plan_dft_r2c_1d((int)n, in, out, flags);
	if (!p)
		return QCAR_EFFTW;
	*plan = (core_fftw_plan *)p;
	return QCAR_OK;
}

void core_fftw_r2c_execute(core_fftw_plan *plan, double *in, double complex *out)
{
	fftw_execute_dft_r2c((fftw_plan)plan, in, out);
}

int core_fftw_same_alignment(const void *a, const void *b)
{
	/* fftw_alignment_of only looks at the address. */
	return fftw_alignment_of((double *)a) == fftw_alignment_of((double *)b);
}

void core_fftw_destroy(core_fftw_plan *plan)
{
	if (plan)
		fftw_destroy_plan((fftw_plan)plan);
}

qcar_status core_fftw_c2r_plan(size_t n, double _Complex *in, double *out, core_fftw_plan **plan)
{
	if (!plan || !in || !out || n < 2 || n > (size_t)INT_MAX)
		return QCAR_EINVAL;
	/* FFTW_ESTIMATE: deterministic (same input, same bits) and leaves in
	 * and out alone while planning. */
	fftw_plan p = fftw_plan_dft_c2r_1d((int)n, in, out, FFTW_ESTIMATE);
	if (!p)
		return QCAR_EFFTW;
	*plan = (core_fftw_plan *)p;
	return QCAR_OK;
}

void core_fftw_c2r_execute(core_fftw_plan *plan, double _Complex *in, double *out)
{
	fftw_execute_dft_c2r((fftw_plan)plan, in, out);
}
