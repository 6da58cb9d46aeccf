/* status.c - names of the status codes. */
#include "core/core_private.h"

const char *qcar_strerror(qcar_status status)
{
	switch (status) {
	case QCAR_OK:          return "success";
	case QCAR_EINVAL:      return "invalid argument";
	case QCAR_EWHEEL_MASS: return "wheel mass m1 must be finite and > 0";
	case QCAR_EBODY_MASS:  return "body mass m2 must be finite and > 0";
	case QCAR_ESPRING:     return "suspension stiffness K must be finite and > 0";
	case QCAR_EDAMPING:    return "damping C must be finite and >= 0";
	case QCAR_ETIRE:       return "tire stiffness Kt must be finite and > 0";
	case QCAR_ESYNTAX:     return "not a decimal number";
	case QCAR_ERANGE:      return "number out of range";
	case QCAR_ENOMEM:      return "out of memory";
	case QCAR_ELAPACK:     return "LAPACK routine failed";
	case QCAR_EFFTW:       return "FFTW could not plan the transform";
	case QCAR_ENONFINITE:  return "result is not finite";
	case QCAR_ENOCONVERGE: return "iteration did not converge";
	case QCAR_EFILE:       return "cannot read input file";
	case QCAR_EPARSE:      return "malformed input file";
	case QCAR_EIO:         return "cannot write output file";
	case QCAR_STATUS_COUNT: break;
	}
	return "unknown status";
}
