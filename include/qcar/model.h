/* qcar/model.h - the vehicle parameters and the state-space model of
 * equation (1):
 *
 *     m2 z2'' + C (z2' - z1') + K (z2 - z1)               = 0   (body)
 *     m1 z1'' + C (z1' - z2') + K (z1 - z2) + Kt (z1 - q) = 0   (wheel)
 *
 * z1 is the wheel, z2 the body, q the road, all from static equilibrium,
 * positive up.  Derivation of A, B, C, D: doc/theory.md. */
#ifndef QCAR_MODEL_H
#define QCAR_MODEL_H

#include "core.h"

/* Physical parameters, SI units.  Read and written by name in code that
 * knows the quarter-car, or by qcar_param through qcar_vehicle_get and
 * qcar_vehicle_set in code that treats every parameter alike (options, files,
 * sensitivities, sweeps). */
typedef struct qcar_vehicle {
	double wheel_mass_kg;     /* m1, unsprung mass */
	double body_mass_kg;      /* m2, sprung mass */
	double spring_n_m;        /* K, suspension spring stiffness */
	double damping_ns_m;      /* C, shock absorber damping */
	double tire_n_m;          /* Kt, tire stiffness */
} qcar_vehicle;

/* ---- the parameter table ----
 * One row per parameter: its names, unit, Table 1 value, valid range and
 * the status that names it.  The command line, the vehicle file, the
 * sensitivities and the messages all read it, so a parameter is described
 * once; code that handles parameters generically loops over
 * QCAR_PARAM_COUNT. */

/* The parameters, in the order of validation (and of the qcar_vehicle fields). */
typedef enum qcar_param {
	QCAR_PARAM_M1 = 0,      /* wheel mass */
	QCAR_PARAM_M2,          /* body mass */
	QCAR_PARAM_K,           /* suspension spring stiffness */
	QCAR_PARAM_C,           /* damping */
	QCAR_PARAM_KT,          /* tire stiffness */
	QCAR_PARAM_COUNT
} qcar_param;

/* Lower bound of a parameter; every value must also be finite. */
typedef enum qcar_param_bound {
	QCAR_BOUND_POSITIVE = 0,   /* > 0 */
	QCAR_BOUND_NONNEGATIVE     /* >= 0 */
} qcar_param_bound;

/* A row of the table.  All strings are static. */
typedef struct qcar_param_info {
	qcar_param id;
	const char *name;         /* short name: "m1", "m2", "k", "c", "kt" */
	const char *ini_key;      /* key in the [vehicle] section of a vehicle file */
	const char *option;       /* command-line option, without the leading "--" */
	const char *symbol;       /* in equation (1): "m1", "m2", "K", "C", "Kt" */
	const char *unit;         /* SI unit: "kg", "N/m", "N s/m" */
	const char *metavar;      /* the value's placeholder in --help: "KG", "N/M", "NS/M" */
	const char *meaning;      /* "wheel (unsprung) mass", ... */
	double table1;            /* value in the paper's Table 1, in unit */
	qcar_param_bound bound;
	const char *bound_text;   /* the bound as text: "> 0" or ">= 0" */
	qcar_status invalid;      /* status for a value not finite or beyond the bound */
} qcar_param_info;

/* The row of param; NULL when param is out of range. */
QCAR_API const qcar_param_info *qcar_param_describe(qcar_param param);

/* The short name of param ("m1" ... "kt"); NULL when out of range. */
QCAR_API const char *qcar_param_name(qcar_param param);

/* QCAR_OK when x is finite and meets the bound of param, otherwise the
 * param's invalid status (QCAR_EWHEEL_MASS ... QCAR_ETIRE).  QCAR_EINVAL
 * when param is out of range. */
QCAR_API qcar_status qcar_param_check(qcar_param param, double x);

/* The value of param in *vehicle; NaN when vehicle is NULL or param out of
 * range. */
QCAR_API double qcar_vehicle_get(const qcar_vehicle *vehicle, qcar_param param);

/* Stores x as param of *vehicle, unchecked (qcar_param_check and
 * qcar_vehicle_validate judge it).  QCAR_EINVAL when vehicle is NULL or
 * param out of range. */
QCAR_API qcar_status qcar_vehicle_set(qcar_vehicle *vehicle, qcar_param param, double x);

/* The paper's Table 1 vehicle: m1 45.4, m2 317.5, K 22000, C 1520, Kt 192000
 * (the table1 column). */
QCAR_API qcar_vehicle qcar_vehicle_table1(void);

/* QCAR_OK when every parameter passes qcar_param_check (masses and
 * stiffnesses finite and > 0, damping finite and >= 0); otherwise the
 * status naming the first bad parameter in the order of qcar_param.
 * QCAR_EINVAL if vehicle is NULL. */
QCAR_API qcar_status qcar_vehicle_validate(const qcar_vehicle *vehicle);

/* ---- the state-space model ---- */

/* State vector order. */
enum {
	QCAR_X_WHEEL = 0,       /* z1,  m   */
	QCAR_X_BODY = 1,        /* z2,  m   */
	QCAR_X_WHEEL_VEL = 2,   /* z1', m/s */
	QCAR_X_BODY_VEL = 3,    /* z2', m/s */
	QCAR_NSTATE = 4
};

/* Output signals; each is y = C x + D q. */
typedef enum qcar_signal {
	QCAR_SIG_WHEEL = 0,     /* z1 */
	QCAR_SIG_BODY,          /* z2 */
	QCAR_SIG_WHEEL_VEL,     /* z1' */
	QCAR_SIG_BODY_VEL,      /* z2' */
	QCAR_SIG_WHEEL_ACC,     /* z1'' */
	QCAR_SIG_BODY_ACC,      /* z2'' */
	QCAR_SIG_TRAVEL,        /* z2 - z1, suspension working space */
	QCAR_SIG_TIRE,          /* z1 - q, tire deflection */
	QCAR_SIG_COUNT
} qcar_signal;

/* "wheel", "body", "wheel_vel", "body_vel", "wheel_acc", "body_acc",
 * "travel", "tire"; NULL for a value out of range. */
QCAR_API const char *qcar_signal_name(qcar_signal signal);

/* Looks name up among the names above.  QCAR_EINVAL if unknown. */
QCAR_API qcar_status qcar_signal_from_name(const char *name, qcar_signal *signal);

/* x' = A x + B q, y_i = C[i] x + D[i] q.  Matrices are row-major. */
typedef struct qcar_model {
	qcar_vehicle vehicle;
	double a[QCAR_NSTATE][QCAR_NSTATE];
	double b[QCAR_NSTATE];
	double c[QCAR_SIG_COUNT][QCAR_NSTATE];
	double d[QCAR_SIG_COUNT];
} qcar_model;

/* Builds the model of vehicle into *model.  Returns the status of
 * qcar_vehicle_validate, or QCAR_ENONFINITE when valid parameters give an
 * entry of A or B beyond the range of a double (K/m1 overflowing, say);
 * model untouched on failure. */
QCAR_API qcar_status qcar_model_init(qcar_model *model, const qcar_vehicle *vehicle);

/* Coefficients of the characteristic polynomial, derived by hand:
 *   p(s) = det(M s^2 + Cd s + Ks)
 *        = m1 m2 s^4 + C (m1 + m2) s^3 + (m1 K + m2 K + m2 Kt) s^2 + C Kt s + K Kt
 * of model->vehicle; coef[i] multiplies s^(4 - i) (coef[0] = m1 m2).  Its
 * roots are the poles; p(s) / (m1 m2) = det(sI - A).  QCAR_EINVAL on NULL
 * arguments. */
QCAR_API qcar_status qcar_model_charpoly(const qcar_model *model, double coef[5]);

#endif
