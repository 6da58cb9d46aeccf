/* fmt_poles.c - the pole map of `qcar modes` (plots/poles.gp), for `qcar
 * modes --plot` and `qcar paper --outdir`: its data, and a layout in which
 * no label covers a pole or another label and the key stays outside the
 * graph (the script only draws). */
#include "cli.h"

#include <math.h>
#include <string.h>

/* Positions are fractions of the graph box (u right, v up), which the
 * script fixes on the page; the sizes are those of the PDF terminal (8 x 6
 * in), where the markers are largest against the box, so PNG and SVG
 * hold. */
#define MAP_CHAR_W 0.0075   /* width of one character of a label */
#define MAP_LINE_H 0.032    /* height of a label */
#define MAP_MARK_W 0.025    /* half width and height of a pole marker */
#define MAP_MARK_H 0.035
#define MAP_GAP 0.008       /* between a label and what it labels */
#define MAP_RAYS 30         /* damping ratios tried, 0.7 down to 1e-9 */
#define MAP_MAX_BOXES 48

typedef struct box {
	double l, r, b, t;
} box;

typedef struct map {
	FILE *f;
	double xmin, xmax, ymax;   /* data ranges, y from -ymax */
	box taken[MAP_MAX_BOXES];
	int ntaken;
} map;

static double map_u(const map *m, double x) { return (x - m->xmin) / (m->xmax - m->xmin); }
static double map_v(const map *m, double y) { return 0.5 + 0.5 * y / m->ymax; }

/* One row "kind x y text" of the plot data (tab-separated: labels hold
 * commas). */
static void map_row(const map *m, const char *kind, double x, double y, const char *text)
{
	fprintf(m->f, "%s\t%.17g\t%.17g\t%s\n", kind, x, y, text);
}

/* Takes b if it lies inside the graph (up to vmax) and clear of all taken. */
static int map_take(map *m, box b, double vmax)
{
	if (b.l < 0.005 || b.r > 0.995 || b.b < 0.005 || b.t > vmax || m->ntaken == MAP_MAX_BOXES)
		return 0;
	for (int i = 0; i < m->ntaken; i++) {
		const box *o = &m->taken[i];
		if (b.l < o->r && o->l < b.r && b.b < o->t && o->b < b.t)
			return 0;
	}
	m->taken[m->ntaken++] = b;
	return 1;
}

/* The label text in b, anchored at its left end, or its right end. */
static void map_text(const map *m, box b, int at_right, const char *kind, const char *text)
{
	map_row(m, kind, m->xmin + (at_right ? b.r : b.l) * (m->xmax - m->xmin),
	        (b.b + b.t - 1.0) * m->ymax, text);
}

/* "body  1.27 Hz, zeta 0.246"; a real pole has no frequency but a time
 * constant: "real, tau 0.797 ms". */
static void pole_text(const qcar_pole *p, char *buf, size_t cap)
{
	if (p->label != QCAR_MODE_REAL)
		snprintf(buf, cap, "%s  %.3g Hz, zeta %.3g", qcar_mode_label_name(p->label), p->fn_hz,
		         p->zeta);
	else if (p->tau_s >= 1.0)
		snprintf(buf, cap, "real, tau %.3g s", p->tau_s);
	else if (p->tau_s >= 1e-3)
		snprintf(buf, cap, "real, tau %.3g ms", 1e3 * p->tau_s);
	else
		snprintf(buf, cap, "real, tau %.3g \xC2\xB5s", 1e6 * p->tau_s);
}

/* Beside the marker at (u, v): above, level with or below it, right or
 * left, then rows further off; the first place that is free. */
static void map_label_pole(map *m, double u, double v, const char *text)
{
	const double w = (double)strlen(text) * MAP_CHAR_W, h = MAP_LINE_H;
	const double bottom[3] = { MAP_MARK_H, -h / 2, -MAP_MARK_H - h };   /* above, level, below */
	for (int row = 0; row < 3; row++)
		for (int k = 0; k < 3; k++) {
			if (k == 1 && row > 0)
				continue;   /* level with the marker: one row only */
			double b = v + bottom[k] + (k == 0 ? row * h : -row * h);
			for (int left = 0; left < 2; left++) {
				double l = left ? u - MAP_MARK_W - MAP_GAP - w : u + MAP_MARK_W + MAP_GAP;
				box cand = { l, l + w, b, b + h };
				if (map_take(m, cand, 0.995)) {
					map_text(m, cand, left, left ? "pole_right" : "pole_left", text);
					return;
				}
			}
		}
}

/* 0.1, 0.2, 0.5, 0.05, 0.3, 0.7, then 0.02, 0.01, 0.005, 0.002, ... */
static double ray_zeta(int i)
{
	static const double first[] = { 0.1, 0.2, 0.5, 0.05, 0.3, 0.7 }, mant[] = { 2, 1, 0.5 };
	return i < 6 ? first[i] : mant[(i - 6) % 3] * pow(10.0, -2 - (i - 6) / 3);
}

/* Rays of constant damping ratio, each labelled where it leaves the graph:
 * above the graph at the top, inside above the ray at the left edge;
 * those whose label has room and that stand clear of the axes. */
static void map_rays(map *m)
{
	const double h = MAP_LINE_H;
	for (int i = 0; i < MAP_RAYS; i++) {
		double z = ray_zeta(i), s = sqrt(1.0 - z * z);
		double x = m->xmin, y = -m->xmin * s / z;
		int top = y > m->ymax;
		if (top) {
			y = m->ymax;
			x = -m->ymax * z / s;
		}
		double u = map_u(m, x), v = map_v(m, y);
		char text[24];
		snprintf(text, sizeof text, "zeta %g", z);
		double w = (double)strlen(text) * MAP_CHAR_W;
		box b = top ? (box){ u - w / 2, u + w / 2, 1.0 + MAP_GAP, 1.0 + MAP_GAP + h }
		            : (box){ 0.01, 0.01 + w, v + MAP_GAP, v + MAP_GAP + h };
		if (v < 0.5 + 2.0 * h || u > map_u(m, 0.0) - 0.03 ||
		    !map_take(m, b, top ? 1.0 + 2.0 * h : 0.995))
			continue;
		map_row(m, "ray", x, y, text);
		if (top)
			map_row(m, "zeta_top", x, y, text);
		else
			map_text(m, b, 0, "zeta_left", text);
	}
}

/* The data of plots/poles.gp (which documents the rows): the frame, the
 * poles, the markers' room taken first, then the poles' labels, then the
 * rays where there is room left. */
static int plot_data(FILE *f, const void *data)
{
	const qcar_modes *modes = data;
	double re = 0.0, im = 0.0;
	for (int i = 0; i < QCAR_NSTATE; i++) {
		re = fmax(re, -modes->pole[i].re);
		im = fmax(im, modes->pole[i].im);
	}
	map m = { .f = f, .ntaken = 0 };
	m.xmin = -1.25 * (re > 0.0 ? re : 0.5 * im);   /* C = 0: rays at true angles */
	m.xmax = -0.04 * m.xmin;
	m.ymax = 1.2 * (im > 0.0 ? im : 0.5 * re);
	fprintf(f, "kind\tx\ty\ttext\n");
	map_row(&m, "frame", m.xmin, -m.ymax, "-");
	map_row(&m, "frame", m.xmax, m.ymax, "-");
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &modes->pole[i];
		double u = map_u(&m, p->re), v = map_v(&m, p->im);
		map_take(&m, (box){ u - MAP_MARK_W, u + MAP_MARK_W, v - MAP_MARK_H, v + MAP_MARK_H }, 1.0);
		map_row(&m, qcar_mode_label_name(p->label), p->re, p->im, "-");
	}
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &modes->pole[i];
		char text[64];
		pole_text(p, text, sizeof text);
		if (p->im >= 0.0)   /* a conjugate pair is labelled once */
			map_label_pole(&m, map_u(&m, p->re), map_v(&m, p->im), text);
	}
	map_rays(&m);
	return CLI_OK;
}

int cli_modes_plot(const char *path, const qcar_modes *m)
{
	return cli_plot("poles", path, plot_data, m, NULL);
}
