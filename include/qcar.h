/* qcar.h - umbrella header of libqcar, the quarter-car analysis library.
 * Every public name starts with qcar_ or QCAR_. */
#ifndef QCAR_H
#define QCAR_H

#include "qcar/status.h"
#include "qcar/model.h"
#include "qcar/modes.h"
#include "qcar/spectrum.h"
#include "qcar/io.h"
#include "qcar/expm.h"
#include "qcar/dopri.h"
#include "qcar/sim.h"
#include "qcar/freq.h"
#include "qcar/sensitivity.h"
#include "qcar/claims.h"

#endif
