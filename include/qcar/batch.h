/* qcar/batch.h - a sweep run as a batch: its designs evaluated by worker
 * threads and handed on in index order, the CSV text of its rows, the
 * trailer of a shard and the hash that ties a shard to its sweep.  Folder
 * src/batch/.  The file format: doc/shards.md; the engine and why its
 * output does not depend on the number of threads: doc/theory-sweep.md.
 *
 * Threads.  qcar_batch_run is the one function of the library that starts
 * threads: its workers, all joined before it returns, whatever it
 * returns.  Its callbacks (the sink and the progress) run in the calling
 * thread only, one at a time.  Everything else here is reentrant and has
 * no static state.  Nothing here prints, exits or aborts: failures are
 * statuses, with a qcar_error, and what the caller shows of the progress
 * is its own callback's business. */
#ifndef QCAR_BATCH_H
#define QCAR_BATCH_H

#include <stddef.h>
#include <stdint.h>

#include "core.h"
#include "sweep.h"

/* ---- rows of the CSV ---- */

/* Columns of a row: index, the QCAR_PARAM_COUNT parameters, the
 * QCAR_SWEEP_VALUE_COUNT values, feasible. */
#define QCAR_BATCH_COLUMNS 16
/* Room for any row qcar_batch_row_format writes, its newline included. */
#define QCAR_BATCH_ROW_MAX (QCAR_BATCH_COLUMNS * QCAR_NUMBER_FORMAT_MAX + 16)

/* The header line of the CSV, without its newline ("index,m1,...,feasible"). */
QCAR_API const char *qcar_batch_header(void);

/* The row of d into buf (QCAR_BATCH_ROW_MAX bytes), newline included, no
 * NUL; returns its length.  The index in decimal, then every parameter
 * and value by qcar_number_format (a zero of either sign as "0", NaN as an
 * empty field, +INFINITY as "inf"), feasible 0 or 1. */
QCAR_API size_t qcar_batch_row_format(const qcar_design *d, char *buf);

/* 1 when d can be on a front over objectives[0 .. n): feasible, and no
 * objective NaN.  It tells a front left empty by qcar_pareto_designs from
 * one that failed for want of memory. */
QCAR_API int qcar_batch_front_candidate(const qcar_design *d, const qcar_sweep_value *objectives,
                                        int n);

/* Reads list, metric names separated by commas ("body_acc_wk,travel"),
 * into out (QCAR_PARETO_MAX_OBJECTIVES entries); returns the count, or 0
 * when malformed with *bad (may not be NULL) a static phrase: "expected
 * metric names separated by commas", "unknown metric", "a metric listed
 * twice". */
QCAR_API int qcar_batch_objectives_parse(const char *list, qcar_sweep_value *out,
                                         const char **bad);

/* ---- the hash and the shard trailer ---- */

/* The 64-bit FNV-1a hash: *h (QCAR_FNV1A_OFFSET to begin) continued over
 * the n bytes at p. */
#define QCAR_FNV1A_OFFSET UINT64_C(0xcbf29ce484222325)
QCAR_API void qcar_batch_fnv1a(uint64_t *h, const void *p, size_t n);

/* The FNV-1a hash of a canonical text of the sweep (every range, random
 * and seed, the road's Gd(n0) and speed, the constraints set) and of the
 * objectives[0 .. n_objectives): what a shard's trailer carries, so that
 * a merge joins shards of one sweep only. */
QCAR_API uint64_t qcar_batch_hash(const qcar_sweep *sweep, const qcar_sweep_value *objectives,
                                  int n_objectives);

/* The trailer of a shard's CSV: its last line, a comment. */
typedef struct qcar_shard_trailer {
	uint64_t i, n, total;   /* shard i of n of total designs */
	uint64_t hash;          /* qcar_batch_hash of the sweep */
	int has_checksum;       /* 0: a trailer of an older qcar, without one */
	uint64_t checksum;      /* qcar_batch_fnv1a of the rows' bytes, newlines included */
	int pareto;             /* the rows are the shard's front */
	/* With pareto: the quarter car's objectives (when every name is one
	 * of its metrics); and the names as written, for a ride model's
	 * columns: when objective_names is not empty, format writes it, and
	 * parse fills it always. */
	qcar_sweep_value objectives[QCAR_PARETO_MAX_OBJECTIVES];
	int n_objectives;
	char objective_names[QCAR_PARETO_MAX_OBJECTIVES * QCAR_RIDE_SWEEP_NAME_MAX];
} qcar_shard_trailer;

/* Room for any trailer qcar_shard_trailer_format writes, its NUL included. */
#define QCAR_SHARD_TRAILER_MAX 1024

/* "# qcar shard I/N of T designs, sweep HHHHHHHHHHHHHHHH, checksum
 * CCCCCCCCCCCCCCCC[, pareto LIST]\n" into buf (QCAR_SHARD_TRAILER_MAX
 * bytes, NUL-terminated; the checksum always written); returns its length. */
QCAR_API size_t qcar_shard_trailer_format(const qcar_shard_trailer *t, char *buf);

/* Parses line (without its newline) as a trailer into *t: 1 if it is one
 * (with or without a checksum, and n >= 1, i < n; a pareto list of the
 * quarter car's metrics or of distinct column names), else 0. */
QCAR_API int qcar_shard_trailer_parse(const char *line, qcar_shard_trailer *t);

/* The designs [i0, i1) as text into buf (cap bytes): "designs A to B",
 * or "no designs" when i1 <= i0.  Returns buf. */
QCAR_API const char *qcar_shard_designs_text(char *buf, size_t cap, uint64_t i0, uint64_t i1);

/* ---- the engine ---- */

/* Designs per block.  The blocks are the same whatever the number of
 * threads, so that what is computed and handed on does not depend on it. */
#define QCAR_BATCH_BLOCK 4096

/* Receives rows[0 .. n) of one block, in index order, and with want_text
 * their CSV rows (text, len bytes; NULL otherwise).  Anything but QCAR_OK
 * stops the run, which returns that status. */
typedef qcar_status (*qcar_batch_sink)(void *ctx, const qcar_design *rows, size_t n,
                                       const char *text, size_t len);
/* Told the designs handed on so far (after each block), and every
 * progress_ms while the next block is awaited. */
typedef void (*qcar_batch_progress)(void *ctx, uint64_t done);

typedef struct qcar_batch_options {
	uint64_t i0, i1;        /* the designs [i0, i1) of the sweep to run */
	long threads;           /* workers, >= 1 (no more are started than there are blocks) */
	int want_text;          /* nonzero: the sink gets the rows' CSV text too */
	qcar_batch_sink sink;   /* may be NULL: the rows are computed, then dropped */
	qcar_batch_progress progress;   /* may be NULL */
	long progress_ms;       /* > 0 with progress */
	void *ctx;              /* handed to sink and progress */
} qcar_batch_options;

/* Evaluates designs [opt->i0, opt->i1) of sweep by qcar_sweep_eval in
 * blocks of QCAR_BATCH_BLOCK (a block starts at i0 + k QCAR_BATCH_BLOCK),
 * in opt->threads worker threads that fill a ring of threads + 2 blocks,
 * and hands the blocks to the sink in order, from the calling thread;
 * the comparisons made are folded into *check (may be NULL) in block
 * order, so that it too is the same for every thread count.  Memory: the
 * ring and a workspace per thread, not the sweep.  Returns QCAR_OK; the
 * sink's status; QCAR_EINVAL (NULL sweep or opt, i0 > i1, threads < 1,
 * progress without progress_ms > 0); QCAR_ENOMEM ("out of memory", "cannot
 * set up the eigen-solver workspace (out of memory, or the LAPACK
 * workspace query failed)", "cannot start a thread"); or the status of
 * qcar_sweep_eval for the first block that failed, with its err.  err
 * (may be NULL) is then filled, field "sweep" (the sink's status leaves
 * it empty).  The rows before a failure have been handed on. */
QCAR_API qcar_status qcar_batch_run(const qcar_sweep *sweep, const qcar_batch_options *opt,
                                    qcar_sweep_check *check, qcar_error *err);

/* ---- a ride model's sweep (qcar_ride_sweep, qcar/sweep.h) ----
 *
 * The same engine, blocks and guarantees as qcar_batch_run, for rows of
 * any width: index, every parameter of the model, the value columns of
 * qcar_ride_sweep_columns, feasible, route. */

/* The header line into buf (cap bytes, NUL-terminated, cut short if need
 * be): "index,PARAM...,VALUE...,feasible,route"; returns its full length
 * (0 for NULL sweep). */
QCAR_API size_t qcar_batch_ride_header(const qcar_ride_sweep *sweep, char *buf, size_t cap);

/* Room for any row qcar_batch_ride_row_format writes of sweep, its
 * newline included. */
QCAR_API size_t qcar_batch_ride_row_max(const qcar_ride_sweep *sweep);

/* The row of d into buf (qcar_batch_ride_row_max bytes), newline
 * included, no NUL; returns its length.  Numbers as
 * qcar_batch_row_format writes them (NaN empty, +INFINITY "inf"),
 * feasible 0 or 1, the route's name (qcar_ride_route_name: empty for a
 * flagged design). */
QCAR_API size_t qcar_batch_ride_row_format(const qcar_ride_sweep *sweep,
                                           const qcar_ride_design *d, char *buf);

/* 1 when d can be on a front over the value columns columns[0 .. n). */
QCAR_API int qcar_batch_ride_front_candidate(const qcar_ride_design *d, const int *columns,
                                             int n);

/* Reads list, value column names of sweep separated by commas, into out
 * (QCAR_PARETO_MAX_OBJECTIVES entries); the count, or 0 with *bad a
 * static phrase: "expected column names separated by commas", "unknown
 * column", "a column listed twice", "more objectives than a front takes". */
QCAR_API int qcar_batch_ride_objectives_parse(const qcar_ride_sweep *sweep, const char *list,
                                              int *out, const char **bad);

/* The FNV-1a hash of a canonical text of the sweep (the model: name,
 * columns, assembled matrices, outputs; every parameter's range or base
 * value; random and seed; the road and coherence; the constraints) and of
 * the objectives' names: a shard trailer's. */
QCAR_API uint64_t qcar_batch_ride_hash(const qcar_ride_sweep *sweep, const int *objectives,
                                       int n_objectives);

typedef qcar_status (*qcar_batch_ride_sink)(void *ctx, const qcar_ride_design *rows, size_t n,
                                            const char *text, size_t len);

/* As qcar_batch_options, with the ride sink. */
typedef struct qcar_batch_ride_options {
	uint64_t i0, i1;
	long threads;
	int want_text;
	qcar_batch_ride_sink sink;      /* may be NULL */
	qcar_batch_progress progress;   /* may be NULL */
	long progress_ms;
	void *ctx;
} qcar_batch_ride_options;

/* qcar_batch_run for a ride model's sweep: qcar_ride_sweep_eval in blocks
 * of QCAR_BATCH_BLOCK, a workspace (a copy of the model) per thread, the
 * same returns. */
QCAR_API qcar_status qcar_batch_ride_run(const qcar_ride_sweep *sweep,
                                         const qcar_batch_ride_options *opt,
                                         qcar_sweep_check *check, qcar_error *err);

/* ---- reading a shard back (a merge) ----
 *
 * A shard's CSV read line by line by the caller, who owns the file (the
 * library reads none of it itself): qcar_shard_scan_line for each line in
 * order, then qcar_shard_scan_end.  Memory: the caller's line.  Checked:
 * the header is qcar_batch_header(), or that of a ride model's sweep
 * (qcar_batch_ride_header: "index,...,feasible,route", names as model
 * files write them), or with s->header set that text exactly; every row
 * has the header's fields, each as the row formats write them (the index
 * a whole number without leading zeros, every number the shortest text of
 * its double; the quarter car's parameters within their bounds, values
 * >= 0 or empty, "inf" in the RMS columns only; a ride model's numbers
 * empty, "inf" or any shortest number, its route empty, "lyapunov" or
 * "quadrature"; feasible 0 or 1); indices increase; the trailer
 * is the last line, and its checksum (when it has one) that of the rows;
 * the rows lie in the trailer's shard, every one of them unless the shard
 * holds a front.  Accepted as other systems' tools leave them: a CRLF
 * line end and a UTF-8 byte-order mark at the start of the file. */
typedef struct qcar_shard_scan {
	int check_fields;       /* nonzero: every field judged (else only the row's shape) */
	/* The header expected (the caller's, without its newline), NULL for
	 * any header of the two kinds above: what a merge sets from its first
	 * file for the others. */
	const char *header;
	int ride;               /* after the header: the rows are a ride model's */
	int columns;            /* after the header: fields per row */
	int have_trailer;
	uint64_t lines;         /* lines read */
	uint64_t rows, first, last;   /* rows read, the first and last index */
	uint64_t gap_line, gap_from, gap_to;   /* the first gap of missing designs (line 0: none) */
	uint64_t checksum;      /* qcar_batch_fnv1a of the rows read */
	qcar_shard_trailer trailer;   /* with have_trailer */
	uint64_t i0, i1;        /* after qcar_shard_scan_end: the shard's designs */
} qcar_shard_scan;

/* A scan before its first line.  check_fields 0 makes a second reading
 * of a file already judged cheaper (compare its rows and checksum with
 * the first reading's). */
QCAR_API void qcar_shard_scan_init(qcar_shard_scan *s, int check_fields);

/* What header line (without its newline) is: 1 the quarter car's
 * (qcar_batch_header), 2 a ride model's sweep's, 0 neither. */
QCAR_API int qcar_shard_header_kind(const char *line);

/* Reads the next line (len bytes, its newline included; a CRLF end and a
 * leading byte-order mark are taken off in place).  QCAR_OK with *row the
 * row (*row_len bytes, newline included) and *index its index, or *row
 * NULL for the header and the trailer; QCAR_EPARSE with err (may be NULL)
 * line the line's number and message why ("index 7 repeats", "header
 * differs from qcar sweep's '...'", "a line after the shard trailer",
 * ...; doc/shards.md); QCAR_EINVAL for NULL arguments. */
QCAR_API qcar_status qcar_shard_scan_line(qcar_shard_scan *s, char *line, size_t len,
                                          const char **row, size_t *row_len, uint64_t *index,
                                          qcar_error *err);

/* After the last line of a first reading: the trailer, and the rows
 * against its shard (s->i0, s->i1 set).  QCAR_EPARSE with err->message
 * ("empty file", "no shard trailer at the end ...", "index I outside
 * shard ...", "the rows do not match the trailer's checksum ...", "designs
 * A to B missing") and err->line the line of the first gap or 0 (the whole
 * file). */
QCAR_API qcar_status qcar_shard_scan_end(qcar_shard_scan *s, qcar_error *err);

/* The field k (0-based) of a row: its start and length (up to the next
 * comma or newline); 0 if the row has fewer fields. */
QCAR_API int qcar_batch_row_field(const char *row, int k, const char **start, size_t *len);

/* Field k of a row that qcar_shard_scan_line accepted as a number: NaN
 * for an empty field, +INFINITY for "inf". */
QCAR_API double qcar_batch_row_number(const char *row, int k);

/* The design of a row that qcar_shard_scan_line accepted, for a front:
 * index, the values (empty fields NaN; read back exactly, being written
 * shortest) and feasible; the vehicle is left zero. */
QCAR_API void qcar_batch_row_read(const char *row, size_t len, uint64_t index, qcar_design *d);

/* ---- a set of shards (a merge) ---- */

/* What is wrong with the shards given for a merge, first found first:
 * file by file in the order given, another sweep or a front; then, in
 * shard order, a shard given twice or missing. */
typedef enum qcar_shard_fault_kind {
	QCAR_SHARD_SET_OK = 0,
	QCAR_SHARD_OTHER_SWEEP,   /* file: not of the sweep of other (the first file):
	                           * hash, total or n differ */
	QCAR_SHARD_FRONT,         /* file: holds a front, and fronts were not allowed */
	QCAR_SHARD_TWICE,         /* file: the shard of other, the file before it in shard order */
	QCAR_SHARD_MISSING        /* shard missing; file: the file before it in shard order,
	                           * or the first when shard 0 is missing */
} qcar_shard_fault_kind;
typedef struct qcar_shard_fault {
	qcar_shard_fault_kind kind;
	size_t file, other;       /* indices into the trailers given */
	uint64_t shard;           /* QCAR_SHARD_MISSING: the shard missing */
} qcar_shard_fault;

/* Checks that trailers[0 .. n) (n >= 1) are the shards of one sweep, each
 * once, none missing, and that none holds a front unless fronts is
 * nonzero; order[0 .. n) is set to the files in shard order (files of
 * one shard in the order given).  QCAR_OK; QCAR_EPARSE with *fault saying
 * what and where; QCAR_ENOMEM; QCAR_EINVAL for NULL arguments or n = 0. */
QCAR_API qcar_status qcar_shard_set_check(const qcar_shard_trailer *trailers, size_t n,
                                          int fronts, size_t *order, qcar_shard_fault *fault);

#endif
