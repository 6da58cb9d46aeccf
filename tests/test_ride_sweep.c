/* test_ride_sweep.c - sweeps of any ride model (qcar/sweep.h, qcar/batch.h):
 * every row of the half car design by design against the library's other
 * routes on a model set by qcar_ride_set (qcar_ride_road_lyapunov_rows,
 * qcar_ride_road_lyapunov, qcar_ride_modes_compute), the numbering of the
 * product, the random designs against the documented generator computed
 * in Python, the columns of repeated labels, the routes, a design whose
 * model does not assemble, the refusal of a range's end, the rows' text,
 * threads and shards byte for byte, and a shard read back by the scan. */
#include <criterion/criterion.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "qcar.h"

static qcar_ride *builtin(const char *name)
{
	qcar_ride *m = qcar_ride_alloc();
	qcar_error err;
	cr_assert_not_null(m);
	cr_assert_eq(qcar_ride_builtin(name, m, &err), QCAR_OK, "%s", err.message);
	return m;
}

static void set_range(qcar_ride_sweep *s, const char *name, const char *text, int random)
{
	const qcar_ride *m = qcar_ride_sweep_model(s);
	qcar_range r;
	qcar_error err;
	cr_assert_eq(qcar_range_parse_any(text, name, random, &r, &err), QCAR_OK, "%s", err.message);
	cr_assert_eq(qcar_ride_sweep_set_range(s, qcar_ride_param_index(m, name), &r, &err), QCAR_OK,
	             "%s", err.message);
}

/* The half car with the front spring, the rear damper and the wheelbase
 * in ranges: 4 x 3 x 3 designs, the delay (a + b) / v changing too. */
static qcar_ride_sweep *half_sweep(void)
{
	qcar_ride *m = builtin("half");
	qcar_ride_sweep *s;
	qcar_error err;
	cr_assert_eq(qcar_ride_sweep_alloc(m, &s, &err), QCAR_OK, "%s", err.message);
	qcar_ride_free(m);
	set_range(s, "a", "0.9:1.5:3", 0);
	set_range(s, "kf", "12000,17000,22000,30000", 0);
	set_range(s, "cr", "600:2400:3:log", 0);
	return s;
}

static double rel(double x, double ref)
{
	return x == ref ? 0.0 : fabs(x - ref) / fabs(ref);
}

Test(ride_sweep, rows_equal_the_other_routes_design_by_design)
{
	qcar_ride_sweep *s = half_sweep();
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(s);
	uint64_t n;
	cr_assert_eq(qcar_ride_sweep_count(s, &n), QCAR_OK);
	cr_assert_eq(n, 36);
	qcar_ride_design *rows = qcar_ride_designs_alloc(s, (size_t)n);
	qcar_ride_sweep_workspace *ws = qcar_ride_sweep_workspace_alloc(s);
	qcar_sweep_check check = qcar_sweep_check_init();
	qcar_error err;
	cr_assert_eq(qcar_ride_sweep_eval(s, 0, n, rows, ws, &check, &err), QCAR_OK);

	qcar_ride *m = builtin("half");
	qcar_ride_modes *md = malloc(sizeof *md);
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	for (uint64_t i = 0; i < n; i++) {
		const qcar_ride_design *d = &rows[i];
		cr_assert_eq(d->status, QCAR_OK);
		cr_assert_eq(d->route, QCAR_RIDE_ROUTE_LYAPUNOV, "design %llu", (unsigned long long)i);
		cr_assert(d->feasible);
		/* A model of its own, set as the row says. */
		for (const char *const *p = (const char *const[]){ "a", "kf", "cr", NULL }; *p; p++)
			cr_assert_eq(qcar_ride_set(m, *p, d->param[qcar_ride_param_index(m, *p)], &err),
			             QCAR_OK);
		cr_assert_eq(qcar_ride_assemble(m, &err), QCAR_OK);
		for (int p = 0; p < c->nparam; p++)
			cr_assert_eq(d->param[p], m->param[p].value, "%s", m->param[p].name);
		double ref[QCAR_RIDE_ROAD_MAX_ROWS], plain[QCAR_RIDE_MAX_OUTPUT];
		/* One track: the coherence across tracks plays no part. */
		cr_assert_eq(qcar_ride_road_lyapunov_rows(m, &road, QCAR_COHERENCE_IDENTICAL, ref),
		             QCAR_OK);
		cr_assert_eq(qcar_ride_road_lyapunov(m, &road, QCAR_COHERENCE_IDENTICAL, plain), QCAR_OK);
		for (int r = 0; r < c->nrow; r++) {
			const double x = d->value[2 * c->nmode + r];
			cr_expect_lt(rel(x, ref[r]), 1e-12, "design %llu %s: %.17g vs %.17g",
			             (unsigned long long)i, c->row[r].name, x, ref[r]);
			if (c->row[r].kind == QCAR_RIDE_ROW_OUTPUT &&
			    m->output[c->row[r].output].weight == QCAR_WEIGHT_NONE)
				cr_expect_lt(rel(x, plain[c->row[r].output]), 1e-12, "%s", c->row[r].name);
		}
		/* The modes: each column's label and rank among the oscillatory
		 * poles of qcar_ride_modes_compute, in order. */
		cr_assert_eq(qcar_ride_modes_compute(m, md), QCAR_OK);
		for (int col = 0; col < c->nmode; col++) {
			int rank = 0, found = 0;
			for (int j = 0; j < md->npole && !found; j++) {
				const qcar_ride_pole *p = &md->pole[j];
				if (!(p->im > 0.0) || strcmp(p->label, c->mode_label[col]) != 0)
					continue;
				if (++rank < c->mode_rank[col])
					continue;
				found = 1;
				cr_expect_lt(rel(d->value[2 * col], p->fn_hz), 4 * DBL_EPSILON, "%s",
				             c->name[2 * col]);
				cr_expect_lt(rel(d->value[2 * col + 1], p->zeta), 4 * DBL_EPSILON, "%s",
				             c->name[2 * col + 1]);
			}
			cr_expect_eq(found, !isnan(d->value[2 * col]), "design %llu %s",
			             (unsigned long long)i, c->name[2 * col]);
		}
	}
	/* Designs 0 and 1024, ... are the sample: here design 0. */
	cr_expect_eq(check.checked, 1);
	cr_expect_eq(check.unsolved, 0);
	free(md);
	qcar_ride_free(m);
	qcar_ride_sweep_workspace_free(ws);
	qcar_ride_designs_free(rows);
	qcar_ride_sweep_free(s);
}

Test(ride_sweep, the_last_parameter_of_the_model_varies_fastest)
{
	qcar_ride_sweep *s = half_sweep();
	const qcar_ride *m = qcar_ride_sweep_model(s);
	const int a = qcar_ride_param_index(m, "a"), kf = qcar_ride_param_index(m, "kf");
	const int cr = qcar_ride_param_index(m, "cr");
	const double av[] = { 0.9, 1.2, 1.5 }, kv[] = { 12000, 17000, 22000, 30000 };
	const double cv[] = { 600, 600 * 2.0, 2400 };   /* log: the middle is the geometric mean */
	double x[QCAR_RIDE_MAX_PARAM];
	for (uint64_t i = 0; i < 36; i++) {
		cr_assert_eq(qcar_ride_sweep_design(s, i, x), QCAR_OK);
		cr_expect_eq(x[cr], cv[i % 3], "design %llu", (unsigned long long)i);
		cr_expect_eq(x[kf], kv[i / 3 % 4]);
		cr_expect_lt(rel(x[a], av[i / 12]), 2 * DBL_EPSILON);
		/* The parameters without a range keep the model's values. */
		cr_expect_eq(x[qcar_ride_param_index(m, "kr")], 19000.0);
		cr_expect_eq(x[qcar_ride_param_index(m, "m")], 16975 / 9.81 / 2);
	}
	cr_expect_eq(qcar_ride_sweep_design(s, 36, x), QCAR_EINVAL);
	qcar_ride_sweep_free(s);
}

/* u(S, i, p) of doc/theory-sweep.md's Python snippet, S = 9, kf (p = 6)
 * in 15000:25000 and cr (p = 9) in 800:1600: lo + (hi - lo) u. */
Test(ride_sweep, random_designs_by_seed_and_index_alone)
{
	static const struct {
		uint64_t i;
		double kf, cr;
	} want[] = {
		{ 0, 20338.1801228049, 1227.1918624775342 },
		{ 1, 21968.185523621087, 1494.4171200445596 },
		{ 2, 17889.079518592975, 1552.6179751825534 },
		{ 1000, 22946.436184087353, 1172.9646765585474 },
		{ 123456, 22824.59921335875, 1479.3168469345064 },
	};
	qcar_ride *m = builtin("half");
	const int kf = qcar_ride_param_index(m, "kf"), cr = qcar_ride_param_index(m, "cr");
	for (int size = 0; size < 2; size++) {
		qcar_ride_sweep *s;
		qcar_error err;
		cr_assert_eq(qcar_ride_sweep_alloc(m, &s, &err), QCAR_OK);
		set_range(s, "kf", "15000:25000", 1);
		set_range(s, "cr", "800:1600:7", 1);   /* N is read, and plays no part */
		qcar_ride_sweep_set_random(s, size ? 200000 : 123457, 9);
		for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
			double x[QCAR_RIDE_MAX_PARAM];
			cr_assert_eq(qcar_ride_sweep_design(s, want[k].i, x), QCAR_OK);
			cr_expect_eq(x[kf], want[k].kf, "design %llu", (unsigned long long)want[k].i);
			cr_expect_eq(x[cr], want[k].cr, "design %llu", (unsigned long long)want[k].i);
		}
		/* A design evaluated alone is the design evaluated in a block. */
		qcar_ride_design *block = qcar_ride_designs_alloc(s, 3);
		qcar_ride_design *alone = qcar_ride_designs_alloc(s, 1);
		qcar_ride_sweep_workspace *ws = qcar_ride_sweep_workspace_alloc(s);
		cr_assert_eq(qcar_ride_sweep_eval(s, 999, 1002, block, ws, NULL, &err), QCAR_OK);
		cr_assert_eq(qcar_ride_sweep_eval(s, 1000, 1001, alone, ws, NULL, &err), QCAR_OK);
		const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(s);
		cr_expect_eq(memcmp(block[1].param, alone[0].param, sizeof(double) * (size_t)c->nparam), 0);
		cr_expect_eq(memcmp(block[1].value, alone[0].value, sizeof(double) * (size_t)c->nvalue), 0);
		cr_expect_eq(alone[0].param[kf], want[3].kf);
		qcar_ride_sweep_workspace_free(ws);
		qcar_ride_designs_free(block);
		qcar_ride_designs_free(alone);
		qcar_ride_sweep_free(s);
	}
	qcar_ride_free(m);
}

Test(ride_sweep, columns_of_repeated_labels_and_their_routes)
{
	qcar_ride *m = builtin("full");
	qcar_ride_sweep *s;
	qcar_error err;
	cr_assert_eq(qcar_ride_sweep_alloc(m, &s, &err), QCAR_OK);
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(s);
	/* heave, pitch, roll, two front and two rear wheel hops */
	cr_assert_eq(c->nmode, 7);
	cr_expect_str_eq(c->name[6], "front-wheel-hop_fn_hz");
	cr_expect_str_eq(c->name[8], "front-wheel-hop.2_fn_hz");
	cr_expect_str_eq(c->name[9], "front-wheel-hop.2_zeta");
	cr_expect_str_eq(c->name[12], "rear-wheel-hop.2_fn_hz");
	cr_expect_eq(qcar_ride_sweep_value_index(s, "rear-wheel-hop.2_zeta"), 13);
	cr_expect_eq(qcar_ride_sweep_value_index(s, "roll_acc_we"), 14 + 5);
	cr_expect_eq(qcar_ride_sweep_value_index(s, "nothing"), -1);
	cr_expect_eq(c->nrow, qcar_ride_road_rows(m, (qcar_ride_row[QCAR_RIDE_ROAD_MAX_ROWS]){ 0 }));

	/* Isotropic tracks: no modal sum is exact, every row by the
	 * quadrature; identical tracks: exact, roll zero to rounding. */
	qcar_ride_design *row = qcar_ride_designs_alloc(s, 1);
	qcar_ride_sweep_workspace *ws = qcar_ride_sweep_workspace_alloc(s);
	cr_assert_eq(qcar_ride_sweep_eval(s, 0, 1, row, ws, NULL, &err), QCAR_OK);
	cr_expect_eq(row->route, QCAR_RIDE_ROUTE_QUADRATURE);
	cr_expect_eq(row->status, QCAR_OK);
	const int roll = qcar_ride_sweep_value_index(s, "roll_acc");
	cr_expect_gt(row->value[roll], 0.1);
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	cr_assert_eq(qcar_ride_sweep_set_road(s, &road, QCAR_COHERENCE_IDENTICAL), QCAR_OK);
	qcar_ride_sweep_workspace_free(ws);
	ws = qcar_ride_sweep_workspace_alloc(s);
	cr_assert_eq(qcar_ride_sweep_eval(s, 0, 1, row, ws, NULL, &err), QCAR_OK);
	cr_expect_eq(row->route, QCAR_RIDE_ROUTE_LYAPUNOV);
	const int pitch = qcar_ride_sweep_value_index(s, "pitch_acc");
	cr_expect_lt(row->value[roll], 1e-6 * row->value[pitch], "%g", row->value[roll]);
	cr_expect_lt(row->value[roll + 1], 1e-6 * row->value[pitch + 1], "%g", row->value[roll + 1]);
	/* Independent tracks: the warp reaches every spring from the road's
	 * height, exact and infinite. */
	cr_assert_eq(qcar_ride_sweep_set_road(s, &road, QCAR_COHERENCE_INDEPENDENT), QCAR_OK);
	cr_assert_eq(qcar_ride_sweep_eval(s, 0, 1, row, ws, NULL, &err), QCAR_OK);
	cr_expect_eq(row->route, QCAR_RIDE_ROUTE_LYAPUNOV);
	cr_expect_eq(row->value[qcar_ride_sweep_value_index(s, "travel_fl")], INFINITY);
	cr_expect(isfinite(row->value[qcar_ride_sweep_value_index(s, "heave_acc")]));
	qcar_ride_sweep_workspace_free(ws);
	qcar_ride_designs_free(row);
	qcar_ride_sweep_free(s);
	qcar_ride_free(m);
}

/* A body of mass p - q: each range's ends assemble with the other at its
 * base value, a corner of the two does not. */
static const char two_masses[] =
	"[model]\nname = two\n[parameters]\np = 3\nq = 0.5\n"
	"[body b]\nmass = p - q\n[mass w]\nmass = 1\nat = 0, 0\n[road r]\nat = 0, 0\n"
	"[spring s]\nbetween = b w\nk = 1000\nc = 10\n[spring t]\nbetween = w r\nk = 10000\n"
	"[output travel]\ndeflection = s\n";

Test(ride_sweep, a_design_whose_model_does_not_assemble_is_flagged)
{
	qcar_ride *m = qcar_ride_alloc();
	qcar_error err;
	cr_assert_eq(qcar_ride_load_text(two_masses, strlen(two_masses), m, &err), QCAR_OK, "%s",
	             err.message);
	qcar_ride_sweep *s;
	cr_assert_eq(qcar_ride_sweep_alloc(m, &s, &err), QCAR_OK);
	qcar_range r;
	cr_assert_eq(qcar_range_parse_any("0:4:2", "q", 0, &r, &err), QCAR_OK);
	cr_expect_eq(qcar_ride_sweep_set_range(s, 1, &r, &err), QCAR_EINVAL);
	cr_expect_str_eq(err.field, "q");
	cr_expect(strstr(err.message, "cannot assemble the model at q = 4: ") != NULL, "%s",
	          err.message);
	set_range(s, "p", "1,3", 0);
	set_range(s, "q", "0,2", 0);
	qcar_ride_design *rows = qcar_ride_designs_alloc(s, 4);
	qcar_ride_sweep_workspace *ws = qcar_ride_sweep_workspace_alloc(s);
	qcar_sweep_check check = qcar_sweep_check_init();
	cr_assert_eq(qcar_ride_sweep_eval(s, 0, 4, rows, ws, &check, &err), QCAR_OK);
	/* designs (p, q): (1, 0), (1, 2), (3, 0), (3, 2): the second has mass -1 */
	cr_expect_eq(check.unsolved, 1);
	cr_expect_eq(check.first_unsolved_index, 1);
	cr_expect_eq(rows[1].status, QCAR_EINVAL);
	cr_expect_eq(rows[1].route, QCAR_RIDE_ROUTE_NONE);
	cr_expect_eq(rows[1].feasible, 0);
	cr_expect_eq(rows[1].param[0], 1.0);
	cr_expect_eq(rows[1].param[1], 2.0);
	for (int v = 0; v < qcar_ride_sweep_columns_of(s)->nvalue; v++)
		cr_expect(isnan(rows[1].value[v]));
	for (int i = 0; i < 4; i += 2)
		cr_expect_eq(rows[i].status, QCAR_OK);
	/* the travel of a quarter car with m2 = p - q, m1 = 1: finite */
	cr_expect(isfinite(rows[3].value[qcar_ride_sweep_value_index(s, "travel")]));
	char line[1024];
	size_t len = qcar_batch_ride_row_format(s, &rows[1], line);
	line[len] = '\0';
	cr_expect_str_eq(line, "1,1,2,,,,,,0,\n");
	qcar_ride_sweep_workspace_free(ws);
	qcar_ride_designs_free(rows);
	qcar_ride_sweep_free(s);
	qcar_ride_free(m);
}

Test(ride_sweep, header_and_row_text)
{
	qcar_ride *m = qcar_ride_alloc();
	qcar_error err;
	cr_assert_eq(qcar_ride_load_text(two_masses, strlen(two_masses), m, &err), QCAR_OK);
	qcar_ride_sweep *s;
	cr_assert_eq(qcar_ride_sweep_alloc(m, &s, &err), QCAR_OK);
	char header[256];
	cr_assert_eq(qcar_batch_ride_header(s, header, sizeof header), strlen(header));
	/* the two-mass car's modes are labelled by their DOFs, b and w */
	cr_expect_str_eq(header, "index,p,q,b_fn_hz,b_zeta,w_fn_hz,w_zeta,travel,feasible,route");
	cr_expect_eq(qcar_shard_header_kind(header), 2);
	cr_expect_eq(qcar_shard_header_kind(qcar_batch_header()), 1);
	cr_expect_eq(qcar_shard_header_kind("index,p,feasible"), 0);
	qcar_ride_design *d = qcar_ride_designs_alloc(s, 1);
	d->index = 12;
	d->param[0] = 2.5;
	d->param[1] = -0.0;
	d->value[0] = 1.25;
	d->value[1] = NAN;
	d->value[2] = 0.1;
	d->value[3] = 3e-5;
	d->value[4] = INFINITY;
	d->feasible = 1;
	d->route = QCAR_RIDE_ROUTE_QUADRATURE;
	char line[512];
	size_t len = qcar_batch_ride_row_format(s, d, line);
	cr_assert_lt(len, qcar_batch_ride_row_max(s));
	line[len] = '\0';
	cr_expect_str_eq(line, "12,2.5,0,1.25,,0.1,3e-05,inf,1,quadrature\n");
	cr_expect_eq(qcar_batch_row_number(line, 3), 1.25);
	cr_expect(isnan(qcar_batch_row_number(line, 4)));
	cr_expect_eq(qcar_batch_row_number(line, 7), INFINITY);
	/* Objectives by column name. */
	int obj[QCAR_PARETO_MAX_OBJECTIVES];
	const char *bad;
	cr_expect_eq(qcar_batch_ride_objectives_parse(s, "travel,b_zeta", obj, &bad), 2);
	cr_expect_eq(obj[0], 4);
	cr_expect_eq(obj[1], 1);
	cr_expect_eq(qcar_batch_ride_objectives_parse(s, "travel,travel", obj, &bad), 0);
	cr_expect_str_eq(bad, "a column listed twice");
	cr_expect_eq(qcar_batch_ride_objectives_parse(s, "p", obj, &bad), 0);
	cr_expect_str_eq(bad, "unknown column");
	qcar_ride_designs_free(d);
	qcar_ride_sweep_free(s);
	qcar_ride_free(m);
}

typedef struct text {
	char *s;
	size_t len;
	uint64_t rows;
} text;

static qcar_status collect(void *ctx, const qcar_ride_design *rows, size_t n, const char *t,
                           size_t len)
{
	text *c = ctx;
	cr_assert_not_null(t);
	for (size_t i = 0; i < n; i++)
		cr_assert_eq(rows[i].index, c->rows + i);
	c->rows += n;
	c->s = realloc(c->s, c->len + len + 1);
	memcpy(c->s + c->len, t, len);
	c->len += len;
	return QCAR_OK;
}

static text run(const qcar_ride_sweep *s, uint64_t i0, uint64_t i1, long threads,
                qcar_sweep_check *check)
{
	text c = { NULL, 0, i0 };
	const qcar_batch_ride_options opt = { i0, i1, threads, 1, collect, NULL, 0, &c };
	qcar_error err;
	cr_assert_eq(qcar_batch_ride_run(s, &opt, check, &err), QCAR_OK, "%s", err.message);
	return c;
}

/* More designs than two blocks, random in wide ranges. */
static qcar_ride_sweep *wide_sweep(void)
{
	qcar_ride *m = builtin("half");
	qcar_ride_sweep *s;
	qcar_error err;
	cr_assert_eq(qcar_ride_sweep_alloc(m, &s, &err), QCAR_OK);
	qcar_ride_free(m);
	set_range(s, "kf", "8000:40000:log", 1);
	set_range(s, "cf", "300:3000", 1);
	set_range(s, "b", "1.2:2.2", 1);
	qcar_ride_sweep_set_random(s, 2 * QCAR_BATCH_BLOCK + 123, 5);
	return s;
}

Test(ride_sweep, threads_and_shards_byte_for_byte, .timeout = 120)
{
	qcar_ride_sweep *s = wide_sweep();
	uint64_t n;
	cr_assert_eq(qcar_ride_sweep_count(s, &n), QCAR_OK);
	qcar_sweep_check c1 = qcar_sweep_check_init(), c2 = qcar_sweep_check_init();
	text one = run(s, 0, n, 1, &c1), two = run(s, 0, n, 2, &c2);
	cr_assert_eq(one.len, two.len);
	cr_expect_eq(memcmp(one.s, two.s, one.len), 0);
	cr_expect_eq(c1.checked, 9);   /* designs 0, 1024, ..., 8192 of 8315 */
	cr_expect_eq(c1.checked, c2.checked);
	cr_expect_eq(c1.max_rms_rel, c2.max_rms_rel);
	cr_expect_lt(c1.max_rms_rel, QCAR_RIDE_SWEEP_CHECK_RMS_RTOL);
	cr_expect_eq(c1.label_mismatches, 0);
	/* Three shards joined are the whole run. */
	char *joined = malloc(one.len);
	size_t at = 0;
	for (uint64_t k = 0; k < 3; k++) {
		uint64_t i0, i1;
		cr_assert_eq(qcar_shard_bounds(n, k, 3, &i0, &i1), QCAR_OK);
		text part = run(s, i0, i1, 2, NULL);
		cr_assert_leq(at + part.len, one.len);
		memcpy(joined + at, part.s, part.len);
		at += part.len;
		free(part.s);
	}
	cr_assert_eq(at, one.len);
	cr_expect_eq(memcmp(joined, one.s, one.len), 0);
	free(joined);
	free(one.s);
	free(two.s);
	qcar_ride_sweep_free(s);
}

Test(ride_sweep, a_shard_is_read_back_by_the_scan, .timeout = 60)
{
	qcar_ride_sweep *s = wide_sweep();
	uint64_t n, i0, i1;
	cr_assert_eq(qcar_ride_sweep_count(s, &n), QCAR_OK);
	cr_assert_eq(qcar_shard_bounds(n, 1, 4, &i0, &i1), QCAR_OK);
	text rows = run(s, i0, i1, 1, NULL);
	const int obj[] = { qcar_ride_sweep_value_index(s, "seat"),
		                qcar_ride_sweep_value_index(s, "travel_rear") };
	qcar_shard_trailer t;
	memset(&t, 0, sizeof t);
	t.i = 1, t.n = 4, t.total = n, t.hash = qcar_batch_ride_hash(s, obj, 2), t.has_checksum = 1;
	t.checksum = QCAR_FNV1A_OFFSET;
	qcar_batch_fnv1a(&t.checksum, rows.s, rows.len);
	char header[4096], trailer[QCAR_SHARD_TRAILER_MAX];
	qcar_batch_ride_header(s, header, sizeof header);
	qcar_shard_trailer_format(&t, trailer);

	qcar_shard_scan scan;
	qcar_shard_scan_init(&scan, 1);
	qcar_error err;
	const char *row;
	size_t row_len;
	uint64_t index, got = 0;
	char line[4096 + 2];
	snprintf(line, sizeof line, "%s\n", header);
	cr_assert_eq(qcar_shard_scan_line(&scan, line, strlen(line), &row, &row_len, &index, &err),
	             QCAR_OK, "%s", err.message);
	cr_expect(scan.ride);
	cr_expect_eq(scan.columns, 1 + 13 + 8 + 13 + 2);
	for (const char *p = rows.s; p < rows.s + rows.len;) {
		const size_t len = (size_t)(strchr(p, '\n') - p) + 1;
		memcpy(line, p, len);
		cr_assert_eq(qcar_shard_scan_line(&scan, line, len, &row, &row_len, &index, &err),
		             QCAR_OK, "%s", err.message);
		cr_expect_eq(index, i0 + got++);
		p += len;
	}
	snprintf(line, sizeof line, "%s", trailer);
	cr_assert_eq(qcar_shard_scan_line(&scan, line, strlen(line), &row, &row_len, &index, &err),
	             QCAR_OK, "%s", err.message);
	cr_assert_eq(qcar_shard_scan_end(&scan, &err), QCAR_OK, "%s", err.message);
	cr_expect_eq(scan.i0, i0);
	cr_expect_eq(scan.i1, i1);
	cr_expect_eq(got, i1 - i0);
	/* The trailer of a front on the model's columns. */
	t.pareto = 1;
	t.n_objectives = 2;
	snprintf(t.objective_names, sizeof t.objective_names, "seat,travel_rear");
	qcar_shard_trailer back;
	qcar_shard_trailer_format(&t, trailer);
	trailer[strlen(trailer) - 1] = '\0';
	cr_assert(qcar_shard_trailer_parse(trailer, &back));
	cr_expect(back.pareto);
	cr_expect_eq(back.n_objectives, 2);
	cr_expect_str_eq(back.objective_names, "seat,travel_rear");
	/* Another header is refused once the first file's is expected. */
	qcar_shard_scan_init(&scan, 1);
	scan.header = header;
	snprintf(line, sizeof line, "%s\n", qcar_batch_header());
	cr_expect_eq(qcar_shard_scan_line(&scan, line, strlen(line), &row, &row_len, &index, &err),
	             QCAR_EPARSE);
	cr_expect(strstr(err.message, "header differs from the first file's") != NULL);
	free(rows.s);
	qcar_ride_sweep_free(s);
}

Test(ride_sweep, the_hash_tells_sweeps_apart)
{
	qcar_ride_sweep *a = half_sweep(), *b = half_sweep();
	const int obj[] = { 0 };
	cr_expect_eq(qcar_batch_ride_hash(a, obj, 1), qcar_batch_ride_hash(b, obj, 1));
	set_range(b, "kf", "12000,17000,22000,30001", 0);
	cr_expect_neq(qcar_batch_ride_hash(a, obj, 1), qcar_batch_ride_hash(b, obj, 1));
	qcar_ride_sweep_free(b);
	b = half_sweep();
	cr_assert_eq(qcar_ride_sweep_set_max(b, 3, 0.5), QCAR_OK);
	cr_expect_neq(qcar_batch_ride_hash(a, obj, 1), qcar_batch_ride_hash(b, obj, 1));
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_ride_sweep_free(b);
	b = half_sweep();
	cr_assert_eq(qcar_ride_sweep_set_road(b, &road, QCAR_COHERENCE_INDEPENDENT), QCAR_OK);
	cr_expect_neq(qcar_batch_ride_hash(a, obj, 1), qcar_batch_ride_hash(b, obj, 1));
	cr_expect_eq(qcar_ride_sweep_set_max(b, 10000, 0.5), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_sweep_set_max(b, 0, NAN), QCAR_EINVAL);
	qcar_ride_sweep_free(a);
	qcar_ride_sweep_free(b);
}

Test(ride_sweep, refusals)
{
	qcar_error err;
	qcar_ride_sweep *s = NULL;
	qcar_ride *m = qcar_ride_alloc();
	cr_expect_eq(qcar_ride_sweep_alloc(NULL, &s, &err), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_sweep_alloc(m, &s, &err), QCAR_EINVAL);   /* not assembled */
	qcar_ride_free(m);
	s = half_sweep();
	qcar_range r;
	cr_expect_eq(qcar_range_parse_any(NULL, "kf", 0, &r, &err), QCAR_EINVAL);
	cr_expect_eq(qcar_range_parse_any("1:2:3", NULL, 0, &r, &err), QCAR_EINVAL);
	cr_expect_eq(qcar_range_parse_any("2:1:3", "kf", 0, &r, &err), QCAR_ERANGE);
	cr_expect_str_eq(err.field, "kf");
	cr_expect_eq(qcar_range_parse_any("-1:1:3", "xs", 0, &r, &err), QCAR_OK);   /* any sign */
	cr_expect_eq(qcar_range_parse_any("-1:1:3:log", "xs", 0, &r, &err), QCAR_ERANGE);
	cr_expect_eq(qcar_ride_sweep_set_range(s, -1, &r, &err), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_sweep_set_range(s, 99, &r, &err), QCAR_EINVAL);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	road.waviness = 2.5;   /* not white in velocity: not this sweep's */
	cr_expect_eq(qcar_ride_sweep_set_road(s, &road, QCAR_COHERENCE_ISOTROPIC), QCAR_EINVAL);
	road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	cr_expect_eq(qcar_ride_sweep_set_road(s, &road, (qcar_coherence)7), QCAR_EINVAL);
	qcar_ride_design *rows = qcar_ride_designs_alloc(s, 2);
	qcar_ride_sweep_workspace *ws = qcar_ride_sweep_workspace_alloc(s);
	cr_expect_eq(qcar_ride_sweep_eval(s, 35, 37, rows, ws, NULL, &err), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_sweep_eval(s, 2, 1, rows, ws, NULL, &err), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_sweep_eval(s, 0, 1, rows, NULL, NULL, &err), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_sweep_eval(s, 0, 0, NULL, ws, NULL, &err), QCAR_OK);
	cr_expect_eq(qcar_batch_ride_run(NULL, NULL, NULL, &err), QCAR_EINVAL);
	const qcar_batch_ride_options opt = { 0, 36, 0, 0, NULL, NULL, 0, NULL };   /* no threads */
	cr_expect_eq(qcar_batch_ride_run(s, &opt, NULL, &err), QCAR_EINVAL);
	cr_expect_null(qcar_ride_designs_alloc(NULL, 1));
	cr_expect_null(qcar_ride_sweep_workspace_alloc(NULL));
	cr_expect_null(qcar_ride_route_name((qcar_ride_route)9));
	cr_expect_str_eq(qcar_ride_route_name(QCAR_RIDE_ROUTE_LYAPUNOV), "lyapunov");
	qcar_ride_sweep_workspace_free(ws);
	qcar_ride_designs_free(rows);
	qcar_ride_sweep_free(s);
	qcar_ride_sweep_free(NULL);
	qcar_ride_designs_free(NULL);
	qcar_ride_sweep_workspace_free(NULL);
}
