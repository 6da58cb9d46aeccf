/* test_batch.c - the batch engine of the library (qcar/batch.h): rows
 * handed on in index order and the same for every thread count as one
 * qcar_sweep_eval call over the whole range, the sink's and the
 * evaluation's failures, every refusal; the row text against hand-written
 * rows, FNV-1a against its published vectors, the trailer read back, and
 * a shard written by the engine read back by the scan, the set of shards. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "qcar.h"

static qcar_sweep random_sweep(uint64_t n)
{
	qcar_space s;
	memset(&s, 0, sizeof s);
	const char *text[QCAR_PARAM_COUNT] = { "20:200", "100:2000", "5e3:2e5", "0:2e4",
		                                   "5e4:1e6" };
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		qcar_error err;
		cr_assert_eq(qcar_range_parse(text[p], (qcar_param)p, 1, &s.range[p], &err), QCAR_OK);
	}
	s.random_n = n;
	s.seed = 7;
	return qcar_sweep_default(&s);
}

typedef struct collected {
	qcar_design *rows;
	size_t n, cap;
	char *text;
	size_t len;
	int calls, stop_at;           /* stop_at > 0: the sink fails on that call */
	uint64_t last_progress;
	int progress_backwards;
} collected;

static qcar_status collect(void *ctx, const qcar_design *rows, size_t n, const char *text,
                           size_t len)
{
	collected *c = ctx;
	if (++c->calls == c->stop_at)
		return QCAR_EIO;
	cr_assert_leq(c->n + n, c->cap);
	memcpy(c->rows + c->n, rows, n * sizeof *rows);
	c->n += n;
	if (text) {
		c->text = realloc(c->text, c->len + len + 1);
		memcpy(c->text + c->len, text, len);
		c->len += len;
	}
	return QCAR_OK;
}

static void progress(void *ctx, uint64_t done)
{
	collected *c = ctx;
	c->progress_backwards |= done < c->last_progress;
	c->last_progress = done;
}

static qcar_status run(const qcar_sweep *sw, uint64_t i0, uint64_t i1, long threads,
                       collected *c, qcar_sweep_check *check)
{
	memset(c, 0, sizeof *c);
	c->cap = (size_t)(i1 - i0);
	c->rows = malloc((c->cap ? c->cap : 1) * sizeof *c->rows);
	const qcar_batch_options opt = { i0, i1, threads, 1, collect, progress, 50, c };
	qcar_error err;
	return qcar_batch_run(sw, &opt, check, &err);
}

static void collected_free(collected *c)
{
	free(c->rows);
	free(c->text);
}

/* Three blocks and a bit, from an offset: every thread count gives what
 * one qcar_sweep_eval call over the range gives, and its text. */
Test(batch, rows_in_order_and_the_same_for_every_thread_count, .timeout = 120)
{
	const uint64_t i0 = 123, i1 = i0 + 3 * QCAR_BATCH_BLOCK + 77;
	qcar_sweep sw = random_sweep(20000);
	const size_t n = (size_t)(i1 - i0);
	qcar_design *want = malloc(n * sizeof *want);
	qcar_sweep_workspace *ws = qcar_sweep_workspace_alloc();
	qcar_sweep_check want_check = qcar_sweep_check_init();
	cr_assert_eq(qcar_sweep_eval(&sw, i0, i1, want, ws, &want_check, NULL), QCAR_OK);
	qcar_sweep_workspace_free(ws);
	char *want_text = malloc(n * QCAR_BATCH_ROW_MAX);
	size_t want_len = 0;
	for (size_t i = 0; i < n; i++)
		want_len += qcar_batch_row_format(&want[i], want_text + want_len);

	const long threads[] = { 1, 2, 3, 8 };
	for (size_t t = 0; t < sizeof threads / sizeof *threads; t++) {
		collected c;
		qcar_sweep_check check = qcar_sweep_check_init();
		cr_assert_eq(run(&sw, i0, i1, threads[t], &c, &check), QCAR_OK);
		cr_assert_eq(c.n, n, "%ld threads", threads[t]);
		cr_assert_eq(c.calls, 4, "one call per block");
		for (size_t i = 0; i < n; i++) {
			cr_assert_eq(c.rows[i].index, i0 + i);
			cr_assert(memcmp(c.rows[i].value, want[i].value, sizeof want[i].value) == 0,
			          "design %llu, %ld threads", (unsigned long long)(i0 + i), threads[t]);
			cr_assert_eq(c.rows[i].feasible, want[i].feasible);
		}
		cr_assert_eq(c.len, want_len);
		cr_assert(memcmp(c.text, want_text, want_len) == 0, "%ld threads", threads[t]);
		cr_assert_eq(check.checked, want_check.checked);
		cr_assert_eq(check.max_fn_rel, want_check.max_fn_rel);
		cr_assert_eq(check.worst_fn_index, want_check.worst_fn_index);
		cr_assert_eq(c.last_progress, n, "the progress ends at the designs handed on");
		cr_assert_not(c.progress_backwards);
		collected_free(&c);
	}
	free(want);
	free(want_text);
}

Test(batch, the_sinks_failure_stops_the_run)
{
	qcar_sweep sw = random_sweep(20000);
	collected c;
	memset(&c, 0, sizeof c);
	c.cap = 20000;
	c.rows = malloc(c.cap * sizeof *c.rows);
	c.stop_at = 2;
	const qcar_batch_options opt = { 0, 20000, 2, 0, collect, NULL, 0, &c };
	qcar_error err;
	cr_assert_eq(qcar_batch_run(&sw, &opt, NULL, &err), QCAR_EIO);
	cr_assert_eq(c.calls, 2, "no block handed on after the failure");
	cr_assert_eq(c.n, QCAR_BATCH_BLOCK);
	cr_assert_null(c.text, "no text without want_text");
	collected_free(&c);
}

Test(batch, an_evaluation_failure_is_returned_with_its_message)
{
	qcar_sweep sw = random_sweep(100);
	sw.road.band_lo_cyc_m = 0.01;   /* not the white-velocity road qcar_sweep_eval takes */
	collected c;
	qcar_sweep_check check = qcar_sweep_check_init();
	cr_assert_neq(run(&sw, 0, 100, 2, &c, &check), QCAR_OK);
	cr_assert_eq(c.calls, 0);
	collected_free(&c);
	qcar_error err;
	const qcar_batch_options opt = { 0, 100, 1, 0, NULL, NULL, 0, NULL };
	qcar_status st = qcar_batch_run(&sw, &opt, NULL, &err);
	cr_assert_neq(st, QCAR_OK);
	cr_assert_str_eq(err.field, "sweep");
	cr_assert_neq(err.message[0], '\0');
}

Test(batch, refusals)
{
	qcar_sweep sw = random_sweep(100);
	qcar_error err;
	qcar_batch_options ok = { 0, 100, 1, 0, NULL, NULL, 0, NULL };
	cr_assert_eq(qcar_batch_run(&sw, &ok, NULL, &err), QCAR_OK);
	cr_assert_eq(qcar_batch_run(NULL, &ok, NULL, &err), QCAR_EINVAL);
	cr_assert_eq(qcar_batch_run(&sw, NULL, NULL, &err), QCAR_EINVAL);
	qcar_batch_options o = ok;
	o.i0 = 50, o.i1 = 49;
	cr_assert_eq(qcar_batch_run(&sw, &o, NULL, &err), QCAR_EINVAL);
	o = ok;
	o.threads = 0;
	cr_assert_eq(qcar_batch_run(&sw, &o, NULL, &err), QCAR_EINVAL);
	o = ok;
	o.progress = progress;
	cr_assert_eq(qcar_batch_run(&sw, &o, NULL, &err), QCAR_EINVAL, "progress without progress_ms");
	o = ok;
	o.i1 = 101;   /* beyond the space */
	cr_assert_eq(qcar_batch_run(&sw, &o, NULL, &err), QCAR_EINVAL);
	o = ok;
	o.i0 = o.i1 = 100;   /* nothing to do */
	cr_assert_eq(qcar_batch_run(&sw, &o, NULL, NULL), QCAR_OK);
}

/* A row written by hand from the contract: index, parameters, values
 * (NaN empty, inf, -0 as 0), feasible. */
Test(batch, row_text_as_the_contract_writes_it)
{
	qcar_design d;
	memset(&d, 0, sizeof d);
	d.index = 1234567;
	d.vehicle = qcar_vehicle_table1();
	d.vehicle.damping_ns_m = -0.0;
	const double values[QCAR_SWEEP_VALUE_COUNT] = { 1.25, 0.1, NAN, NAN, INFINITY, INFINITY,
		                                            0.5, 1e-300, 3 };
	memcpy(d.value, values, sizeof values);
	d.feasible = 0;
	char buf[QCAR_BATCH_ROW_MAX];
	size_t len = qcar_batch_row_format(&d, buf);
	const char want[] = "1234567,45.4,317.5,22000,0,192000,1.25,0.1,,,inf,inf,0.5,1e-300,3,0\n";
	cr_assert_eq(len, strlen(want));
	cr_assert(memcmp(buf, want, len) == 0, "%.*s", (int)len, buf);
	cr_assert_str_eq(qcar_batch_header(), "index,m1,m2,k,c,kt,body_fn_hz,body_zeta,"
	                 "wheel_fn_hz,wheel_zeta,body_acc,body_acc_wk,travel,tire_load,"
	                 "tire_load_ratio,feasible");
	qcar_design back;
	qcar_batch_row_read(buf, len, d.index, &back);
	cr_assert_eq(back.index, d.index);
	cr_assert_eq(back.value[0], 1.25);
	cr_assert(isnan(back.value[2]));
	cr_assert_eq(back.value[4], INFINITY);
	cr_assert_eq(back.value[7], 1e-300);
	cr_assert_eq(back.feasible, 0);
}

/* The published FNV-1a 64-bit test vectors (Fowler, Noll, Vo). */
Test(batch, fnv1a_published_vectors)
{
	uint64_t h = QCAR_FNV1A_OFFSET;
	qcar_batch_fnv1a(&h, "", 0);
	cr_assert_eq(h, UINT64_C(0xcbf29ce484222325));
	h = QCAR_FNV1A_OFFSET;
	qcar_batch_fnv1a(&h, "a", 1);
	cr_assert_eq(h, UINT64_C(0xaf63dc4c8601ec8c));
	h = QCAR_FNV1A_OFFSET;
	qcar_batch_fnv1a(&h, "foo", 3);
	qcar_batch_fnv1a(&h, "bar", 3);   /* continued: as one call over "foobar" */
	cr_assert_eq(h, UINT64_C(0x85944171f73967e8));
}

Test(batch, hash_tells_sweeps_apart)
{
	qcar_sweep a = random_sweep(1000), b = a;
	const qcar_sweep_value obj[2] = { QCAR_SWEEP_BODY_ACC_WK, QCAR_SWEEP_TRAVEL };
	const qcar_sweep_value swapped[2] = { QCAR_SWEEP_TRAVEL, QCAR_SWEEP_BODY_ACC_WK };
	const uint64_t h = qcar_batch_hash(&a, obj, 2);
	cr_assert_eq(qcar_batch_hash(&b, obj, 2), h);
	cr_assert_neq(qcar_batch_hash(&a, swapped, 2), h);
	cr_assert_neq(qcar_batch_hash(&a, obj, 1), h);
	b.space.seed++;
	cr_assert_neq(qcar_batch_hash(&b, obj, 2), h);
	b = a;
	b.max[QCAR_SWEEP_TRAVEL] = 0.05;
	cr_assert_neq(qcar_batch_hash(&b, obj, 2), h);
	b = a;
	b.road.speed_m_s = 25.0;
	cr_assert_neq(qcar_batch_hash(&b, obj, 2), h);
}

Test(batch, trailer_written_and_read_back)
{
	qcar_shard_trailer t = { 2, 5, 1000001, UINT64_C(0x0123456789abcdef), 1,
		                     UINT64_C(0xfedcba9876543210), 1,
		                     { QCAR_SWEEP_TRAVEL, QCAR_SWEEP_BODY_FN }, 2, "" };
	char line[QCAR_SHARD_TRAILER_MAX];
	size_t len = qcar_shard_trailer_format(&t, line);
	const char want[] = "# qcar shard 2/5 of 1000001 designs, sweep 0123456789abcdef, checksum "
	                    "fedcba9876543210, pareto travel,body_fn_hz\n";
	cr_assert_str_eq(line, want);
	cr_assert_eq(len, strlen(want));
	line[len - 1] = '\0';
	qcar_shard_trailer back;
	cr_assert_eq(qcar_shard_trailer_parse(line, &back), 1);
	cr_assert_eq(back.i, 2);
	cr_assert_eq(back.n, 5);
	cr_assert_eq(back.total, 1000001);
	cr_assert_eq(back.hash, t.hash);
	cr_assert_eq(back.checksum, t.checksum);
	cr_assert(back.has_checksum && back.pareto);
	cr_assert_eq(back.n_objectives, 2);
	cr_assert_eq(back.objectives[1], QCAR_SWEEP_BODY_FN);
	/* An older trailer without a checksum; then what is not one. */
	cr_assert_eq(qcar_shard_trailer_parse("# qcar shard 0/1 of 3 designs, sweep "
	                                      "0123456789abcdef", &back), 1);
	cr_assert_eq(back.has_checksum, 0);
	cr_assert_eq(qcar_shard_trailer_parse("# qcar shard 1/1 of 3 designs, sweep "
	                                      "0123456789abcdef", &back), 0, "i >= n");
	cr_assert_eq(qcar_shard_trailer_parse("# qcar shard 0/1 of 3 designs, sweep "
	                                      "0123456789ABCDEF", &back), 0, "upper case");
	cr_assert_eq(qcar_shard_trailer_parse("# qcar shard 0/1 of 3 designs, sweep "
	                                      "0123456789abcdef, pareto travel,travel", &back), 0);
}

/* Feeds text line by line to a scan; returns the status of the first
 * refusal (QCAR_OK when none, then the end's), with its err. */
static qcar_status scan_text(const char *text, size_t len, qcar_shard_scan *s, qcar_error *err,
                             uint64_t *rows_seen)
{
	qcar_shard_scan_init(s, 1);
	*rows_seen = 0;
	char *copy = malloc(len + 1);
	memcpy(copy, text, len);
	for (size_t at = 0; at < len;) {
		const char *nl = memchr(copy + at, '\n', len - at);
		size_t n = nl ? (size_t)(nl - (copy + at)) + 1 : len - at;
		const char *row;
		size_t row_len;
		uint64_t index;
		qcar_status st = qcar_shard_scan_line(s, copy + at, n, &row, &row_len, &index, err);
		if (st != QCAR_OK) {
			free(copy);
			return st;
		}
		*rows_seen += row != NULL;
		at += n;
	}
	free(copy);
	return qcar_shard_scan_end(s, err);
}

/* A shard written from the engine's text and the library's trailer is
 * read back whole; one design dropped is named, with its line. */
Test(batch, a_shard_written_is_read_back, .timeout = 60)
{
	qcar_sweep sw = random_sweep(9000);
	uint64_t i0, i1;
	cr_assert_eq(qcar_shard_bounds(9000, 1, 2, &i0, &i1), QCAR_OK);
	collected c;
	cr_assert_eq(run(&sw, i0, i1, 2, &c, NULL), QCAR_OK);
	qcar_shard_trailer t = { 1, 2, 9000, qcar_batch_hash(&sw, NULL, 0), 1, QCAR_FNV1A_OFFSET,
		                     0, { 0 }, 0, "" };
	qcar_batch_fnv1a(&t.checksum, c.text, c.len);
	char trailer[QCAR_SHARD_TRAILER_MAX];
	size_t tl = qcar_shard_trailer_format(&t, trailer);
	const char *header = qcar_batch_header();
	size_t hl = strlen(header);
	char *file = malloc(hl + 1 + c.len + tl + 1);
	memcpy(file, header, hl);
	file[hl] = '\n';
	memcpy(file + hl + 1, c.text, c.len);
	memcpy(file + hl + 1 + c.len, trailer, tl);
	const size_t len = hl + 1 + c.len + tl;
	file[len] = '\0';   /* for strchr below */

	qcar_shard_scan s;
	qcar_error err;
	uint64_t rows;
	cr_assert_eq(scan_text(file, len, &s, &err, &rows), QCAR_OK, "%s", err.message);
	cr_assert_eq(rows, i1 - i0);
	cr_assert_eq(s.first, i0);
	cr_assert_eq(s.last, i1 - 1);
	cr_assert_eq(s.i0, i0);
	cr_assert_eq(s.i1, i1);
	cr_assert_eq(s.checksum, t.checksum);

	/* Row 10 of the shard (line 12 of the file) taken out. */
	const char *cut = file;
	for (int k = 0; k < 11; k++)
		cut = strchr(cut, '\n') + 1;
	const char *after = strchr(cut, '\n') + 1;
	char *holed = malloc(len + 1);
	size_t head = (size_t)(cut - file);
	memcpy(holed, file, head);
	memcpy(holed + head, after, len - (size_t)(after - file));
	const size_t holed_len = len - (size_t)(after - cut);
	cr_assert_eq(scan_text(holed, holed_len, &s, &err, &rows), QCAR_EPARSE);
	char want[64];
	snprintf(want, sizeof want, "designs %llu to %llu missing", (unsigned long long)(i0 + 10),
	         (unsigned long long)(i0 + 10));
	cr_assert_str_eq(err.message, want);
	cr_assert_eq(err.line, 12, "the line after the gap");

	/* Two rows swapped: refused at the second. */
	memcpy(holed, file, len + 1);
	char *r1 = holed + head, *r2 = holed + (after - file);
	size_t l1 = (size_t)(after - cut), l2 = (size_t)(strchr(r2, '\n') + 1 - r2);
	char *tmp = malloc(l1 + l2);
	memcpy(tmp, r2, l2);
	memcpy(tmp + l2, r1, l1);
	memcpy(r1, tmp, l1 + l2);
	free(tmp);
	cr_assert_eq(scan_text(holed, len, &s, &err, &rows), QCAR_EPARSE);
	cr_assert_eq(err.line, 13);
	snprintf(want, sizeof want, "index %llu out of order", (unsigned long long)(i0 + 10));
	cr_assert_str_eq(err.message, want);

	free(holed);
	free(file);
	collected_free(&c);
}

/* The set of shards, case by case from the rules of doc/shards.md. */
Test(batch, shard_set_faults)
{
	qcar_shard_trailer t[4];
	for (int k = 0; k < 4; k++)
		t[k] = (qcar_shard_trailer){ .i = (uint64_t)(3 - k), .n = 4, .total = 100, .hash = 9 };
	size_t order[4];
	qcar_shard_fault f;
	cr_assert_eq(qcar_shard_set_check(t, 4, 0, order, &f), QCAR_OK);
	for (size_t k = 0; k < 4; k++)
		cr_assert_eq(order[k], 3 - k, "shard order");

	qcar_shard_trailer u[4];
	memcpy(u, t, sizeof u);
	u[2].hash = 8;
	cr_assert_eq(qcar_shard_set_check(u, 4, 0, order, &f), QCAR_EPARSE);
	cr_assert_eq(f.kind, QCAR_SHARD_OTHER_SWEEP);
	cr_assert_eq(f.file, 2);
	cr_assert_eq(f.other, 0);

	memcpy(u, t, sizeof u);
	u[1].pareto = 1;
	cr_assert_eq(qcar_shard_set_check(u, 4, 0, order, &f), QCAR_EPARSE);
	cr_assert_eq(f.kind, QCAR_SHARD_FRONT);
	cr_assert_eq(f.file, 1);
	cr_assert_eq(qcar_shard_set_check(u, 4, 1, order, &f), QCAR_OK, "fronts allowed");

	memcpy(u, t, sizeof u);
	u[0].i = 1;   /* files 0 and 2 hold shard 1; shard 3 is missing */
	cr_assert_eq(qcar_shard_set_check(u, 4, 0, order, &f), QCAR_EPARSE);
	cr_assert_eq(f.kind, QCAR_SHARD_TWICE);
	cr_assert_eq(f.file, 2, "the later given");
	cr_assert_eq(f.other, 0);

	/* Shard 0 missing: named at the first file in shard order. */
	cr_assert_eq(qcar_shard_set_check(t, 3, 0, order, &f), QCAR_EPARSE);
	cr_assert_eq(f.kind, QCAR_SHARD_MISSING);
	cr_assert_eq(f.shard, 0);
	cr_assert_eq(f.file, 2);
	/* The last shard missing: named at the file before it. */
	cr_assert_eq(qcar_shard_set_check(t + 1, 3, 0, order, &f), QCAR_EPARSE);
	cr_assert_eq(f.kind, QCAR_SHARD_MISSING);
	cr_assert_eq(f.shard, 3);
	cr_assert_eq(f.file, 0, "shard 2, given first of the three");
	/* A shard missing in the middle: shards 0, 1 and 3 given. */
	const qcar_shard_trailer mid[3] = { t[3], t[2], t[0] };
	cr_assert_eq(qcar_shard_set_check(mid, 3, 0, order, &f), QCAR_EPARSE);
	cr_assert_eq(f.kind, QCAR_SHARD_MISSING);
	cr_assert_eq(f.shard, 2);
	cr_assert_eq(f.file, 1, "the file of shard 1");
	cr_assert_eq(qcar_shard_set_check(NULL, 4, 0, order, &f), QCAR_EINVAL);
	cr_assert_eq(qcar_shard_set_check(t, 0, 0, order, &f), QCAR_EINVAL);
}
