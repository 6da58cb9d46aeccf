/* test_pole_map.c - the pole map's layout: for vehicles from Table 1 to the
 * extremes, the data qcar gives plots/poles.gp (caught by a gnuplot
 * stand-in) put every label inside the graph, clear of every pole marker
 * and of every other label, label each pole once (a real pole by its time
 * constant, never in Hz), and keep the key out of the graph. */
#include <criterion/criterion.h>

#include "reliability.h"

/* Sizes in fractions of the graph box, a little under those qcar lays out
 * with (src/cli/fmt_poles.c), so that a layout merely touching passes and
 * one that overlaps does not. */
#define CHAR_W 0.007
#define LINE_H 0.03
#define MARK_W 0.02
#define MARK_H 0.03

typedef struct box {
	double l, r, b, t;
	char what[128];
} box;

static int overlap(const box *a, const box *b)
{
	return a->l < b->r && b->l < a->r && a->b < b->t && b->b < a->t;
}

static char dir[64];

static void setup(void)
{
	snprintf(dir, sizeof dir, "/tmp/qcar-polemap-XXXXXX");
	cr_assert_not_null(mkdtemp(dir));
	char path[128];
	snprintf(path, sizeof path, "%s/gnuplot", dir);
	/* gnuplot -c SCRIPT DATA IMAGE TERMINAL: keep DATA, draw nothing. */
	static const char script[] = "#!/bin/sh\ncp \"$3\" \"$QCAR_CAPTURE\"\nexit 1\n";
	cr_assert_eq(rl_write(path, script, sizeof script - 1), 0);
	cr_assert_eq(chmod(path, 0755), 0);
}

static void teardown(void)
{
	rl_rmtree(dir);
}

TestSuite(pole_map, .init = setup, .fini = teardown);

/* Runs qcar modes ARGS --plot with the stand-in; returns the data. */
static char *pole_map_data(const char *const *args)
{
	char capture[128], img[128], env_path[200], env_capture[160];
	snprintf(capture, sizeof capture, "%s/data", dir);
	snprintf(img, sizeof img, "%s/poles.png", dir);
	snprintf(env_path, sizeof env_path, "PATH=%s:/usr/bin:/bin", dir);
	snprintf(env_capture, sizeof env_capture, "QCAR_CAPTURE=%s", capture);
	const char *env[] = { env_path, env_capture, NULL };
	const char *argv[24] = { "qcar", "modes", "--format", "csv" };
	int n = 4;
	for (; *args && n < 20; args++)
		argv[n++] = *args;
	argv[n++] = "--plot";
	argv[n++] = img;
	argv[n] = NULL;
	rl_opts o = { .env = env };
	unlink(capture);
	run_result r = rl_run(argv, &o);
	cr_assert_eq(r.status, 1, "the stand-in fails on purpose: %s", r.err);
	tu_free(&r);
	size_t len;
	char *data = tu_slurp(capture, &len);
	cr_assert_not_null(data, "no plot data");
	return data;
}

static void check_layout(const char *const *args, const char *name)
{
	char *data = pole_map_data(args);
	box boxes[64];
	int nb = 0, npoles = 0, nlabels = 0, nreal = 0, nreal_labels = 0, nrays = 0;
	double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
	double px[8], py[8];
	/* Pass 1: the frame and the poles; pass 2: the labels. */
	for (int pass = 0; pass < 2; pass++) {
		char *copy = strdup(data), *save = NULL;
		char *line = strtok_r(copy, "\n", &save);
		cr_assert_str_eq(line, "kind\tx\ty\ttext", "%s: header", name);
		while ((line = strtok_r(NULL, "\n", &save))) {
			char kind[32], text[80] = "";
			double x, y;
			cr_assert_geq(sscanf(line, "%31[^\t]\t%lf\t%lf\t%79[^\n]", kind, &x, &y, text), 3,
			              "%s: row '%s'", name, line);
			int is_pole = !strcmp(kind, "body") || !strcmp(kind, "wheel-hop") ||
			              !strcmp(kind, "real");
			if (pass == 0) {
				if (!strcmp(kind, "frame")) {
					xmin = fmin(xmin, x), xmax = fmax(xmax, x);
					ymin = fmin(ymin, y), ymax = fmax(ymax, y);
				} else if (is_pole && npoles < 8) {
					px[npoles] = x, py[npoles] = y;
					npoles++;
					nreal += !strcmp(kind, "real");
				}
				continue;
			}
			double u = (x - xmin) / (xmax - xmin), v = (y - ymin) / (ymax - ymin);
			double w = (double)strlen(text) * CHAR_W;
			box b = { 0 };
			snprintf(b.what, sizeof b.what, "%s '%s'", kind, text);
			if (!strcmp(kind, "ray")) {
				nrays++;
				continue;
			} else if (!strcmp(kind, "pole_left") || !strcmp(kind, "zeta_left")) {
				b.l = u, b.r = u + w, b.b = v - LINE_H / 2, b.t = v + LINE_H / 2;
			} else if (!strcmp(kind, "pole_right")) {
				b.l = u - w, b.r = u, b.b = v - LINE_H / 2, b.t = v + LINE_H / 2;
			} else if (!strcmp(kind, "zeta_top")) {
				cr_expect(fabs(v - 1.0) < 1e-9, "%s: %s not on the top edge", name, b.what);
				b.l = u - w / 2, b.r = u + w / 2, b.b = 1.0, b.t = 1.0 + LINE_H;
			} else {
				cr_expect(is_pole || !strcmp(kind, "frame"), "%s: unknown row %s", name, line);
				continue;
			}
			cr_expect(b.l >= 0.0 && b.r <= 1.0 && b.b >= 0.0 && (b.t <= 1.0 || b.b >= 1.0),
			          "%s: %s leaves the graph", name, b.what);
			if (!strncmp(kind, "pole", 4)) {
				nlabels++;
				if (!strncmp(text, "real", 4)) {
					nreal_labels++;
					cr_expect(strstr(text, "real, tau ") == text && !strstr(text, "Hz"),
					          "%s: a real pole labelled '%s'", name, text);
				} else {
					cr_expect(strstr(text, " Hz, zeta ") != NULL, "%s: label '%s'", name, text);
				}
			}
			for (int i = 0; i < npoles; i++) {
				double pu = (px[i] - xmin) / (xmax - xmin), pv = (py[i] - ymin) / (ymax - ymin);
				box m = { pu - MARK_W, pu + MARK_W, pv - MARK_H, pv + MARK_H, "" };
				cr_expect(!overlap(&b, &m), "%s: %s covers the pole %g%+gj", name, b.what, px[i],
				          py[i]);
			}
			for (int i = 0; i < nb; i++)
				cr_expect(!overlap(&b, &boxes[i]), "%s: %s overlaps %s", name, b.what,
				          boxes[i].what);
			if (nb < 64)
				boxes[nb++] = b;
		}
		free(copy);
	}
	cr_expect_eq(npoles, 4, "%s: poles", name);
	/* One label per conjugate pair, one per real pole. */
	cr_expect_eq(nlabels, nreal + (npoles - nreal) / 2, "%s: labels", name);
	cr_expect_eq(nreal_labels, nreal, "%s: real labels", name);
	cr_expect(xmin < 0.0 && xmax > 0.0 && ymin == -ymax, "%s: frame", name);
	free(data);
	(void)nrays;
}

Test(pole_map, labels_cover_nothing)
{
	static const char *const vehicles[][12] = {
		{ NULL },
		{ "--kt", "1e9", NULL },
		{ "--c", "5e4", NULL },
		{ "--c", "0", NULL },
		{ "--m1", "500", "--m2", "50", "--k", "20000", "--c", "1000", "--kt", "200000", NULL },
		{ "--c", "1e-3", NULL },
		{ "--c", "2e4", NULL },
		{ "--c", "8000", NULL },
		{ "--m1", "10", "--m2", "10", "--k", "1000", "--c", "300", "--kt", "1000", NULL },
		{ "--m1", "317.5", "--m2", "45.4", NULL },
		{ "--m1", "1000", "--m2", "1", "--k", "1e6", "--c", "1", "--kt", "1000", NULL },
		{ "--m1", "1", "--m2", "1000", "--k", "1", "--c", "1e5", "--kt", "1e9", NULL },
	};
	for (size_t i = 0; i < sizeof vehicles / sizeof vehicles[0]; i++) {
		char name[160] = "modes";
		for (const char *const *a = vehicles[i]; *a; a++)
			snprintf(name + strlen(name), sizeof name - strlen(name), " %s", *a);
		check_layout(vehicles[i], name);
	}
}

/* Table 1 gets rays of constant damping ratio, each with its label. */
Test(pole_map, rays_for_table1)
{
	static const char *const none[] = { NULL };
	char *data = pole_map_data(none);
	int rays = 0, labels = 0;
	for (const char *p = data; (p = strstr(p, "\nray\t")); p++)
		rays++;
	for (const char *p = data; (p = strstr(p, "\nzeta_")); p++)
		labels++;
	cr_expect_geq(rays, 5, "%d rays", rays);
	cr_expect_eq(labels, rays);
	cr_expect_not_null(strstr(data, "\tzeta 0.1\n"));
	free(data);
}

/* The key sits below the graph box, bottom-anchored under its lower edge
 * with room for a line of entries, not over the data. */
Test(pole_map, key_outside_the_graph)
{
	size_t len;
	char *script = tu_slurp("plots/poles.gp", &len);
	cr_assert_not_null(script);
	double bottom = -1, key_x = -1, key_y = 2;
	const char *p = strstr(script, "\nset bmargin at screen ");
	cr_assert(p && sscanf(p, "\nset bmargin at screen %lf", &bottom) == 1);
	p = strstr(script, "\nset key at screen ");
	cr_assert(p && sscanf(p, "\nset key at screen %lf, %lf", &key_x, &key_y) == 2);
	cr_expect(strstr(p, "bottom") && strstr(p, "horizontal") && strchr(p + 1, '\n') > strstr(p, "bottom"),
	          "the key grows up from its anchor, on one line");
	cr_expect_leq(key_y + 0.05, bottom - 0.06, "the key reaches into the graph (x label room)");
	cr_expect_null(strstr(script, "opaque box"), "an opaque key box over the data");
	free(script);
}
