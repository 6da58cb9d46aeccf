/* sweep_progress.c - the progress line of a long sweep on a terminal:
 * designs done of the total, designs per second, elapsed and remaining
 * time, redrawn in place with '\r' a few times a second and erased at the
 * end, so that the terminal is left as it was. */
#include "cli.h"

#include <string.h>
#include <time.h>

static double now_s(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* A duration as 1h02m03s, 2m03s or 3.4s. */
static void duration_text(char *buf, size_t cap, double s)
{
	if (!(s >= 0.0) || s > 1e9)
		snprintf(buf, cap, "?");
	else if (s < 60.0)
		snprintf(buf, cap, "%.1fs", s);
	else if (s < 3600.0)
		snprintf(buf, cap, "%dm%02ds", (int)(s / 60.0), (int)s % 60);
	else
		snprintf(buf, cap, "%dh%02dm%02ds", (int)(s / 3600.0), (int)(s / 60.0) % 60,
		         (int)s % 60);
}

/* Designs per second as 950, 12.3k or 1.25M. */
static void rate_text(char *buf, size_t cap, double r)
{
	if (r >= 1e6)
		snprintf(buf, cap, "%.3gM", r / 1e6);
	else if (r >= 1e3)
		snprintf(buf, cap, "%.3gk", r / 1e3);
	else
		snprintf(buf, cap, "%.0f", r);
}

static void draw(cli_progress *p, double t)
{
	const double elapsed = t - p->start_s;
	const double rate = elapsed > 0.0 ? (double)p->done / elapsed : 0.0;
	char el[32], left[32], per_s[32], line[160];
	rate_text(per_s, sizeof per_s, rate);
	duration_text(el, sizeof el, elapsed);
	duration_text(left, sizeof left,
	              rate > 0.0 ? (double)(p->total - p->done) / rate : -1.0);
	int n = snprintf(line, sizeof line, "qcar sweep: %llu/%llu designs (%.0f%%), %s/s, %s "
	                 "elapsed, %s left", (unsigned long long)p->done,
	                 (unsigned long long)p->total,
	                 p->total ? 100.0 * (double)p->done / (double)p->total : 100.0, per_s, el,
	                 left);
	size_t len = n < 0 ? 0 : (size_t)n >= sizeof line ? sizeof line - 1 : (size_t)n;
	/* Blanks over what a longer line left. */
	fprintf(stderr, "\r%s%*s", line, p->drawn > len ? (int)(p->drawn - len) : 0, "");
	fflush(stderr);
	p->drawn = len;
	p->last_s = t;
}

void cli_progress_start(cli_progress *p, uint64_t total, int on)
{
	memset(p, 0, sizeof *p);
	p->on = on;
	p->total = total;
	if (on) {
		p->start_s = now_s();
		draw(p, p->start_s);   /* at once: a sweep shows what it does */
	}
}

void cli_progress_update(cli_progress *p, uint64_t done)
{
	if (!p || !p->on)
		return;
	p->done = done;
	double t = now_s();
	if (t - p->last_s >= 1.0 / CLI_PROGRESS_HZ)
		draw(p, t);
}

void cli_progress_end(cli_progress *p)
{
	if (!p || !p->on)
		return;
	fprintf(stderr, "\r%*s\r", (int)p->drawn, "");
	fflush(stderr);
	p->on = 0;
}
