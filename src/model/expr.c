/* expr.c - arithmetic expressions of numbers and parameter names, compiled
 * by recursive descent into a program for a stack machine. */
#include "model/model_private.h"

#include <ctype.h>
#include <fenv.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Parentheses and unary minus signs nested deeper than this are refused
 * (the recursion of the parser is bounded by it). */
#define EXPR_MAX_DEPTH 32

int model_name_start(char c)
{
	return isalpha((unsigned char)c) || c == '_';
}

int model_name_char(char c)
{
	return isalnum((unsigned char)c) || c == '_' || c == '.';
}

static int is_blank(char c)
{
	return c == ' ' || c == '\t';
}

static int is_operator(char c)
{
	return c == '+' || c == '-' || c == '*' || c == '/' || c == '^';
}

static int number_start(const char *p)
{
	return isdigit((unsigned char)p[0]) || (p[0] == '.' && isdigit((unsigned char)p[1]));
}

/* The end of the number at p (qcar_number_parse's grammar without the
 * sign: digits, fraction, exponent). */
static const char *number_end(const char *p)
{
	while (isdigit((unsigned char)*p))
		p++;
	if (*p == '.')
		for (p++; isdigit((unsigned char)*p); p++)
			;
	if (*p == 'e' || *p == 'E') {
		const char *q = p + 1;
		if (*q == '+' || *q == '-')
			q++;
		if (isdigit((unsigned char)*q)) {
			while (isdigit((unsigned char)*q))
				q++;
			p = q;
		}
	}
	return p;
}

size_t model_expr_extent(const char *text)
{
	const char *p = text, *end = text;   /* end: after the last token */
	int depth = 0, operand = 0;          /* operand: the last token ends one */
	for (;;) {
		const char *q = p;
		while (is_blank(*q))
			q++;
		if (q > p && operand && depth == 0 && !is_operator(*q) && *q != ')')
			break;
		p = q;
		if (number_start(p)) {
			p = number_end(p);
			while (model_name_char(*p))   /* "10kg": one bad token */
				p++;
			operand = 1;
		} else if (model_name_start(*p)) {
			while (model_name_char(*p))
				p++;
			operand = 1;
		} else if (is_operator(*p) || *p == '(') {
			depth += *p == '(';
			p++;
			operand = 0;
		} else if (*p == ')') {
			depth--;
			p++;
			operand = 1;
		} else {
			break;
		}
		end = p;
	}
	return (size_t)(end - text);
}

typedef struct parser {
	const char *text, *p;
	const char *const *names;
	int nnames;
	qcar_expr e;
	int depth;
	qcar_error *err;
	int failed;
} parser;

static int fail(parser *ps, const char *what, const char *at, int len)
{
	if (!ps->failed) {
		ps->failed = 1;
		if (at)
			core_error_set(ps->err, QCAR_EPARSE, NULL, "'%.64s': %s '%.*s'", ps->text, what,
			               len, at);
		else
			core_error_set(ps->err, QCAR_EPARSE, NULL, "'%.64s': %s", ps->text, what);
	}
	return 0;
}

static void skip_blanks(parser *ps)
{
	while (is_blank(*ps->p))
		ps->p++;
}

static int emit(parser *ps, qcar_expr_opcode code, int index, double value)
{
	if (ps->e.n == QCAR_EXPR_MAX_OPS)
		return fail(ps, "expression too long (more than 48 numbers, names and operations)",
		            NULL, 0);
	qcar_expr_op *op = &ps->e.op[ps->e.n++];
	op->code = code;
	op->index = index;
	op->value = value;
	return 1;
}

/* The length of the token at p, for messages. */
static int token_length(const char *p)
{
	const char *q = p;
	if (number_start(p))
		q = number_end(p);
	if (number_start(p) || model_name_start(*p)) {
		while (model_name_char(*q))
			q++;
		return (int)(q - p);
	}
	return *p ? 1 : 0;
}

static int parse_sum(parser *ps);
static int parse_unary(parser *ps);

static int parse_primary(parser *ps)
{
	skip_blanks(ps);
	const char *p = ps->p;
	if (number_start(p)) {
		const char *end = number_end(p);
		const char *word = end;
		while (model_name_char(*word))
			word++;
		char buf[QCAR_RIDE_TEXT_MAX];
		size_t n = (size_t)(word - p);
		if (word != end || n >= sizeof buf)
			return fail(ps, "bad number", p, (int)n);
		memcpy(buf, p, n);
		buf[n] = '\0';
		double x;
		qcar_status st = qcar_number_parse(buf, &x);
		if (st == QCAR_ERANGE)
			return fail(ps, "number out of range", p, (int)n);
		if (st != QCAR_OK)
			return fail(ps, "bad number", p, (int)n);
		ps->p = end;
		return emit(ps, QCAR_EXPR_NUM, 0, x);
	}
	if (model_name_start(*p)) {
		const char *end = p;
		while (model_name_char(*end))
			end++;
		size_t n = (size_t)(end - p);
		for (int i = 0; i < ps->nnames; i++)
			if (ps->names[i] && strlen(ps->names[i]) == n && memcmp(ps->names[i], p, n) == 0) {
				ps->p = end;
				return emit(ps, QCAR_EXPR_PARAM, i, 0.0);
			}
		return fail(ps, "unknown parameter", p, (int)n);
	}
	if (*p == '(') {
		if (++ps->depth > EXPR_MAX_DEPTH)
			return fail(ps, "nested too deeply", NULL, 0);
		ps->p++;
		if (!parse_sum(ps))
			return 0;
		skip_blanks(ps);
		if (*ps->p != ')')
			return fail(ps, "unbalanced parentheses", NULL, 0);
		ps->p++;
		ps->depth--;
		return 1;
	}
	if (*p == '\0')
		return fail(ps, p == ps->text ? "empty expression" : "expression ends early", NULL, 0);
	if (*p == ')')
		return fail(ps, "unbalanced parentheses", NULL, 0);
	return fail(ps, "expected a number, a parameter or '(' at", p, token_length(p));
}

/* primary ['^' unary]: the exponent may carry its own minus sign (2^-1),
 * and a chain a^b^c groups to the right. */
static int parse_power(parser *ps)
{
	if (!parse_primary(ps))
		return 0;
	skip_blanks(ps);
	if (*ps->p != '^')
		return 1;
	ps->p++;
	return parse_unary(ps) && emit(ps, QCAR_EXPR_POW, 0, 0.0);
}

/* ['-' | '+'] unary | power: below '^', so -2^2 = -(2^2). */
static int parse_unary(parser *ps)
{
	skip_blanks(ps);
	char c = *ps->p;
	if (c != '-' && c != '+')
		return parse_power(ps);
	if (++ps->depth > EXPR_MAX_DEPTH)
		return fail(ps, "nested too deeply", NULL, 0);
	ps->p++;
	int ok = parse_unary(ps) && (c == '+' || emit(ps, QCAR_EXPR_NEG, 0, 0.0));
	ps->depth--;
	return ok;
}

static int parse_product(parser *ps)
{
	if (!parse_unary(ps))
		return 0;
	for (;;) {
		skip_blanks(ps);
		char c = *ps->p;
		if (c != '*' && c != '/')
			return 1;
		ps->p++;
		if (!parse_unary(ps) || !emit(ps, c == '*' ? QCAR_EXPR_MUL : QCAR_EXPR_DIV, 0, 0.0))
			return 0;
	}
}

static int parse_sum(parser *ps)
{
	if (!parse_product(ps))
		return 0;
	for (;;) {
		skip_blanks(ps);
		char c = *ps->p;
		if (c != '+' && c != '-')
			return 1;
		ps->p++;
		if (!parse_product(ps) || !emit(ps, c == '+' ? QCAR_EXPR_ADD : QCAR_EXPR_SUB, 0, 0.0))
			return 0;
	}
}

qcar_status qcar_expr_compile(const char *text, const char *const *names, int nnames,
                              qcar_expr *out, qcar_error *err)
{
	core_error_clear(err);
	if (!text || !out || nnames < 0 || (nnames > 0 && !names))
		return core_error_set(err, QCAR_EINVAL, NULL, "no expression");
	parser ps;
	memset(&ps, 0, sizeof ps);
	ps.text = text;
	ps.p = text;
	ps.names = names;
	ps.nnames = nnames;
	ps.err = err;
	skip_blanks(&ps);
	if (*ps.p == '\0')
		fail(&ps, "empty expression", NULL, 0);
	else if (parse_sum(&ps)) {
		skip_blanks(&ps);
		if (*ps.p == ')')
			fail(&ps, "unbalanced parentheses", NULL, 0);
		else if (*ps.p)
			fail(&ps, "expected an operator before", ps.p, token_length(ps.p));
	}
	if (ps.failed)
		return QCAR_EPARSE;
	*out = ps.e;
	return QCAR_OK;
}

/* The program runs with floating-point traps held (a caller may have
 * enabled them): an overflow, a division by zero or an invalid operation
 * is reported as QCAR_ERANGE instead, and the caller's flags are left as
 * they were. */
qcar_status qcar_expr_eval(const qcar_expr *e, const double *params, double *out)
{
	if (!e || !out || e->n <= 0 || e->n > QCAR_EXPR_MAX_OPS)
		return QCAR_EINVAL;
	/* A number or a parameter alone does no arithmetic, so nothing can
	 * trap: most values of a model are one or the other, and holding the
	 * environment costs more than the rest of an assembly's evaluations. */
	if (e->n == 1 && (e->op[0].code == QCAR_EXPR_NUM || e->op[0].code == QCAR_EXPR_PARAM)) {
		const qcar_expr_op *op = &e->op[0];
		if (op->code == QCAR_EXPR_PARAM && (!params || op->index < 0))
			return QCAR_EINVAL;
		const double x = op->code == QCAR_EXPR_NUM ? op->value : params[op->index];
		if (!isfinite(x))
			return QCAR_ERANGE;
		*out = x;
		return QCAR_OK;
	}
	double stack[QCAR_EXPR_MAX_OPS];
	int top = 0;
	fenv_t env;
	int held = feholdexcept(&env) == 0;
	qcar_status st = QCAR_OK;
	for (int i = 0; i < e->n && st == QCAR_OK; i++) {
		const qcar_expr_op *op = &e->op[i];
		int binary = op->code >= QCAR_EXPR_ADD && op->code <= QCAR_EXPR_POW;
		if (top < (binary ? 2 : op->code == QCAR_EXPR_NEG ? 1 : 0) ||
		    ((op->code == QCAR_EXPR_NUM || op->code == QCAR_EXPR_PARAM) && top == QCAR_EXPR_MAX_OPS)) {
			st = QCAR_EINVAL;   /* not a program qcar_expr_compile makes */
			break;
		}
		double x = 0.0, y = top > 0 ? stack[top - 1] : 0.0;
		double a = top > 1 ? stack[top - 2] : 0.0;
		switch (op->code) {
		case QCAR_EXPR_NUM:
			x = op->value;
			break;
		case QCAR_EXPR_PARAM:
			if (!params || op->index < 0) {
				st = QCAR_EINVAL;
				break;
			}
			x = params[op->index];
			break;
		case QCAR_EXPR_NEG:
			x = -y;
			break;
		case QCAR_EXPR_ADD:
			x = a + y;
			break;
		case QCAR_EXPR_SUB:
			x = a - y;
			break;
		case QCAR_EXPR_MUL:
			x = a * y;
			break;
		case QCAR_EXPR_DIV:
			if (y == 0.0)
				st = QCAR_ERANGE;
			else
				x = a / y;
			break;
		case QCAR_EXPR_POW:
			x = pow(a, y);
			break;
		default:
			st = QCAR_EINVAL;
			break;
		}
		if (st != QCAR_OK)
			break;
		if (!isfinite(x))
			st = QCAR_ERANGE;
		if (binary)
			top--;
		else if (op->code != QCAR_EXPR_NEG)
			top++;
		stack[top - 1] = x;
	}
	if (st == QCAR_OK && top != 1)
		st = QCAR_EINVAL;
	if (held)
		fesetenv(&env);
	if (st == QCAR_OK)
		*out = stack[0];
	return st;
}

int qcar_expr_uses(const qcar_expr *e, int index)
{
	if (!e)
		return 0;
	for (int i = 0; i < e->n && i < QCAR_EXPR_MAX_OPS; i++)
		if (e->op[i].code == QCAR_EXPR_PARAM && e->op[i].index == index)
			return 1;
	return 0;
}
