/* model.c - the state-space form of equation (1) and its characteristic
 * polynomial. */
#include "core/core_private.h"

#include <math.h>
#include <string.h>

static const char *const signal_names[QCAR_SIG_COUNT] = {
	"wheel", "body", "wheel_vel", "body_vel",
	"wheel_acc", "body_acc", "travel", "tire",
};

const char *qcar_signal_name(qcar_signal signal)
{
	if ((int)signal < 0 || signal >= QCAR_SIG_COUNT)
		return NULL;
	return signal_names[signal];
}

qcar_status qcar_signal_from_name(const char *name, qcar_signal *signal)
{
	if (!name || !signal)
		return QCAR_EINVAL;
	for (int i = 0; i < QCAR_SIG_COUNT; i++) {
		if (strcmp(name, signal_names[i]) == 0) {
			*signal = (qcar_signal)i;
			return QCAR_OK;
		}
	}
	return QCAR_EINVAL;
}

/* The two equations of motion, solved for the accelerations, give rows 3
 * and 4 of A; rows 1 and 2 say that the derivative of a displacement is its
 * velocity.  Only the tire couples the road in, so B has one entry. */
qcar_status qcar_model_init(qcar_model *model, const qcar_vehicle *vehicle)
{
	if (!model)
		return QCAR_EINVAL;
	qcar_status st = qcar_vehicle_validate(vehicle);
	if (st != QCAR_OK)
		return st;

	const double m1 = vehicle->wheel_mass_kg, m2 = vehicle->body_mass_kg;
	const double k = vehicle->spring_n_m, c = vehicle->damping_ns_m;
	const double kt = vehicle->tire_n_m;
	qcar_model m;
	memset(&m, 0, sizeof m);
	m.vehicle = *vehicle;

	m.a[QCAR_X_WHEEL][QCAR_X_WHEEL_VEL] = 1.0;
	m.a[QCAR_X_BODY][QCAR_X_BODY_VEL] = 1.0;
	/* m1 z1'' = -(K + Kt) z1 + K z2 - C z1' + C z2' + Kt q */
	m.a[QCAR_X_WHEEL_VEL][QCAR_X_WHEEL] = -(k + kt) / m1;
	m.a[QCAR_X_WHEEL_VEL][QCAR_X_BODY] = k / m1;
	m.a[QCAR_X_WHEEL_VEL][QCAR_X_WHEEL_VEL] = -c / m1;
	m.a[QCAR_X_WHEEL_VEL][QCAR_X_BODY_VEL] = c / m1;
	/* m2 z2'' = K z1 - K z2 + C z1' - C z2' */
	m.a[QCAR_X_BODY_VEL][QCAR_X_WHEEL] = k / m2;
	m.a[QCAR_X_BODY_VEL][QCAR_X_BODY] = -k / m2;
	m.a[QCAR_X_BODY_VEL][QCAR_X_WHEEL_VEL] = c / m2;
	m.a[QCAR_X_BODY_VEL][QCAR_X_BODY_VEL] = -c / m2;
	m.b[QCAR_X_WHEEL_VEL] = kt / m1;

	m.c[QCAR_SIG_WHEEL][QCAR_X_WHEEL] = 1.0;
	m.c[QCAR_SIG_BODY][QCAR_X_BODY] = 1.0;
	m.c[QCAR_SIG_WHEEL_VEL][QCAR_X_WHEEL_VEL] = 1.0;
	m.c[QCAR_SIG_BODY_VEL][QCAR_X_BODY_VEL] = 1.0;
	/* Accelerations are the velocity rows of x' = A x + B q. */
	memcpy(m.c[QCAR_SIG_WHEEL_ACC], m.a[QCAR_X_WHEEL_VEL], sizeof m.c[0]);
	m.d[QCAR_SIG_WHEEL_ACC] = m.b[QCAR_X_WHEEL_VEL];
	memcpy(m.c[QCAR_SIG_BODY_ACC], m.a[QCAR_X_BODY_VEL], sizeof m.c[0]);
	m.d[QCAR_SIG_BODY_ACC] = m.b[QCAR_X_BODY_VEL];
	m.c[QCAR_SIG_TRAVEL][QCAR_X_BODY] = 1.0;
	m.c[QCAR_SIG_TRAVEL][QCAR_X_WHEEL] = -1.0;
	m.c[QCAR_SIG_TIRE][QCAR_X_WHEEL] = 1.0;
	m.d[QCAR_SIG_TIRE] = -1.0;

	/* Each parameter may be valid and their ratios still beyond a double
	 * (m1 = 1e-310 kg makes K/m1 overflow); nothing downstream can then be
	 * trusted. */
	const double *all = &m.a[0][0];
	for (size_t i = 0; i < sizeof m.a / sizeof *all; i++)
		if (!isfinite(all[i]))
			return QCAR_ENONFINITE;
	for (int i = 0; i < QCAR_NSTATE; i++)
		if (!isfinite(m.b[i]))
			return QCAR_ENONFINITE;

	*model = m;
	return QCAR_OK;
}

qcar_status qcar_model_charpoly(const qcar_model *model, double coef[5])
{
	if (!model || !coef)
		return QCAR_EINVAL;
	const qcar_vehicle *v = &model->vehicle;
	const double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg;
	const double k = v->spring_n_m, c = v->damping_ns_m, kt = v->tire_n_m;
	coef[0] = m1 * m2;
	coef[1] = c * (m1 + m2);
	coef[2] = m1 * k + m2 * k + m2 * kt;
	coef[3] = c * kt;
	coef[4] = k * kt;
	return QCAR_OK;
}
