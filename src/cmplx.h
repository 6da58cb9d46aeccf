/* cmplx.h - C11's CMPLX where the C library does not provide it (glibc
 * with clang); shared by the library and its tests, never installed. */
#ifndef QCAR_CMPLX_H
#define QCAR_CMPLX_H

#include <complex.h>

#ifndef CMPLX
static inline double complex qcar_cmplx_(double re, double im)
{
	double complex z;
	((double *)&z)[0] = re;   /* C11 6.2.5: a complex is an array of two reals */
	((double *)&z)[1] = im;
	return z;
}
#define CMPLX(re, im) qcar_cmplx_((re), (im))
#endif

#endif
