/* test_plot_images.c - an image replaces nothing unless it is whole:
 * qcar_outfile_check_image on complete, cut-off and damaged PNG, SVG and
 * PDF files (synthetic ones built here with an independent CRC, and, when
 * gnuplot is installed, real ones cut at many points); then every command's
 * --plot, and paper --outdir, with a gnuplot stand-in on PATH that writes a
 * cut-off image and exits 0, as gnuplot does on a full disk. */
#include <criterion/criterion.h>
#include <stdint.h>

#include "reliability.h"
#include "qcar.h"

static char dir[64];

static void setup(void)
{
	snprintf(dir, sizeof dir, "/tmp/qcar-images-XXXXXX");
	cr_assert_not_null(mkdtemp(dir));
	chmod(dir, 0755);
}

static void teardown(void)
{
	rl_rmtree(dir);
}

TestSuite(images, .init = setup, .fini = teardown);

/* ---- building images ---- */

typedef struct image {
	unsigned char *b;
	size_t n, cap;
} image;

static void put(image *m, const void *p, size_t n)
{
	if (n == 0)
		return;   /* memcpy from or to NULL is undefined even for 0 bytes */
	if (m->n + n > m->cap) {
		m->cap = 2 * (m->n + n) + 256;
		m->b = realloc(m->b, m->cap);
		cr_assert_not_null(m->b);
	}
	memcpy(m->b + m->n, p, n);
	m->n += n;
}

static void put_text(image *m, const char *s)
{
	put(m, s, strlen(s));
}

/* The CRC-32 of PNG bit by bit, from its definition (PNG spec, annex D). */
static uint32_t crc32_bitwise(const unsigned char *p, size_t n)
{
	uint32_t c = 0xFFFFFFFFu;
	for (size_t i = 0; i < n; i++) {
		c ^= p[i];
		for (int k = 0; k < 8; k++)
			c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
	}
	return ~c;
}

static void put_be32(image *m, uint32_t x)
{
	unsigned char b[4] = { (unsigned char)(x >> 24), (unsigned char)(x >> 16),
		                   (unsigned char)(x >> 8), (unsigned char)x };
	put(m, b, 4);
}

static void put_chunk(image *m, const char *type, const unsigned char *data, uint32_t len)
{
	put_be32(m, len);
	size_t at = m->n;
	put(m, type, 4);
	if (len)
		put(m, data, len);
	put_be32(m, crc32_bitwise(m->b + at, 4 + (size_t)len));
}

/* A PNG as a chunk walker sees it: signature, IHDR, some chunks, IEND. */
static image make_png(int with_iend)
{
	image m = { 0 };
	put(&m, "\x89PNG\r\n\x1a\n", 8);
	static const unsigned char ihdr[13] = { 0, 0, 0, 4, 0, 0, 0, 3, 8, 2, 0, 0, 0 };
	put_chunk(&m, "IHDR", ihdr, 13);
	put_chunk(&m, "tEXt", (const unsigned char *)"Software\0qcar test", 18);
	unsigned char idat[700];
	for (size_t i = 0; i < sizeof idat; i++)
		idat[i] = (unsigned char)(i * 37u + 11u);
	put_chunk(&m, "IDAT", idat, 300);
	put_chunk(&m, "IDAT", idat + 300, 400);
	if (with_iend)
		put_chunk(&m, "IEND", NULL, 0);
	return m;
}

static image make_svg(const char *prologue, const char *epilogue)
{
	image m = { 0 };
	put_text(&m, prologue);
	put_text(&m, "<svg width=\"10\" height=\"10\" xmlns=\"http://www.w3.org/2000/svg\">\n");
	for (int i = 0; i < 40; i++)
		put_text(&m, "<path d='M0,0 L10,10' stroke='black'/>\n");
	put_text(&m, "</svg>");
	put_text(&m, epilogue);
	return m;
}

/* A PDF with its cross-reference table where startxref says, and padding
 * enough to put it further back than QCAR_OUTFILE_TAIL when asked. */
static image make_pdf(size_t padding, const char *after_eof, long xref_shift)
{
	image m = { 0 };
	put_text(&m, "%PDF-1.5\n1 0 obj\n<< /Type /Catalog >>\nendobj\n");
	for (size_t i = 0; i < padding; i++)
		put_text(&m, "% padding line to move the trailer far from the objects\n");
	size_t xref = m.n;
	put_text(&m, "xref\n0 2\n0000000000 65535 f \n0000000009 00000 n \n"
	             "trailer\n<< /Size 2 /Root 1 0 R >>\n");
	char tail[64];
	snprintf(tail, sizeof tail, "startxref\n%ld\n%%%%EOF", (long)xref + xref_shift);
	put_text(&m, tail);
	put_text(&m, after_eof);
	return m;
}

/* ---- checking bytes as an output file's temporary ---- */

/* qcar_outfile_check_image on the n bytes at p written to a temporary
 * beside dir/target; named: the temporary is given its name first, as the
 * plotter does (else it stays unnamed, reached through its descriptor). */
static qcar_status check_bytes(const unsigned char *p, size_t n, qcar_image_format fmt,
                               int named, const char **why)
{
	char target[128];
	snprintf(target, sizeof target, "%s/target", dir);
	qcar_outfile *of;
	cr_assert_eq(qcar_outfile_open(target, &of), QCAR_OK);
	if (named) {
		const char *temp = qcar_outfile_temp_path(of);
		cr_assert_not_null(temp);
		cr_assert_eq(rl_write(temp, (const char *)p, n), 0);
	} else if (n) {
		cr_assert_eq(fwrite(p, 1, n, qcar_outfile_stream(of)), n);
	}
	qcar_status st = qcar_outfile_check_image(of, fmt, why);
	qcar_outfile_abort(of);
	cr_assert_eq(rl_entries(dir, NULL, NULL, 0), 0, "the check left a file");
	return st;
}

static void expect_complete(const image *m, qcar_image_format fmt, const char *what)
{
	for (int named = 0; named <= 1; named++) {
		const char *why = "unset";
		qcar_status st = check_bytes(m->b, m->n, fmt, named, &why);
		cr_expect_eq(st, QCAR_OK, "%s (named %d) refused: %s", what, named, why ? why : "-");
		cr_expect_null(why, "%s: a reason for a complete image", what);
	}
}

static void expect_refused(const unsigned char *p, size_t n, qcar_image_format fmt,
                           const char *what, const char *reason)
{
	const char *why = NULL;
	qcar_status st = check_bytes(p, n, fmt, n % 2, &why);
	cr_expect_eq(st, QCAR_EPARSE, "%s (%zu bytes) accepted", what, n);
	cr_expect(why && *why, "%s: no reason", what);
	if (reason && why)
		cr_expect_str_eq(why, reason, "%s", what);
}

/* Every cut shorter than keep bytes is refused. */
static void expect_every_cut_refused(const image *m, size_t keep, qcar_image_format fmt,
                                     const char *what)
{
	for (size_t n = 0; n < keep; n++)
		expect_refused(m->b, n, fmt, what, n == 0 ? "empty file" : NULL);
}

/* ---- the checks ---- */

Test(images, crc_oracle)
{
	/* The check value of CRC-32, and the CRC every IEND chunk carries. */
	cr_assert_eq(crc32_bitwise((const unsigned char *)"123456789", 9), 0xCBF43926u);
	cr_assert_eq(crc32_bitwise((const unsigned char *)"IEND", 4), 0xAE426082u);
}

Test(images, png_whole_cut_or_damaged)
{
	image m = make_png(1);
	expect_complete(&m, QCAR_IMAGE_PNG, "png");
	expect_every_cut_refused(&m, m.n, QCAR_IMAGE_PNG, "cut png");
	/* Any one byte changed after the signature: a length, a type, data or
	 * a CRC. */
	for (size_t i = 8; i < m.n; i++) {
		m.b[i] ^= 0x20;
		expect_refused(m.b, m.n, QCAR_IMAGE_PNG, "damaged png", NULL);
		m.b[i] ^= 0x20;
	}
	put(&m, "x", 1);
	expect_refused(m.b, m.n, QCAR_IMAGE_PNG, "png with a tail", "data after the IEND chunk");
	free(m.b);

	image no_end = make_png(0);
	expect_refused(no_end.b, no_end.n, QCAR_IMAGE_PNG, "png without IEND",
	               "cut off before the IEND chunk");
	free(no_end.b);
	expect_refused((const unsigned char *)"GIF89a and more", 15, QCAR_IMAGE_PNG, "gif",
	               "not a PNG file");

	image bad = { 0 };
	put(&bad, "\x89PNG\r\n\x1a\n", 8);
	put_chunk(&bad, "IDAT", (const unsigned char *)"abc", 3);
	put_chunk(&bad, "IEND", NULL, 0);
	expect_refused(bad.b, bad.n, QCAR_IMAGE_PNG, "png without IHDR",
	               "the first chunk is not IHDR");
	free(bad.b);
}

Test(images, svg_whole_or_cut)
{
	static const char *const pro[] = { "<?xml version=\"1.0\"?>\n", "", "\xEF\xBB\xBF  \n" };
	static const char *const epi[] = { "", "\n", "\n\n \t\r\n" };
	for (int i = 0; i < 3; i++) {
		image m = make_svg(pro[i], epi[i]);
		expect_complete(&m, QCAR_IMAGE_SVG, "svg");
		expect_every_cut_refused(&m, m.n - strlen(epi[i]), QCAR_IMAGE_SVG, "cut svg");
		free(m.b);
	}
	image html = { 0 };
	put_text(&html, "<html></svg>\n");
	expect_refused(html.b, html.n, QCAR_IMAGE_SVG, "html", "not an SVG file");
	free(html.b);
	image m = make_svg("", "<!-- after -->\n");
	expect_refused(m.b, m.n, QCAR_IMAGE_SVG, "svg with text after </svg>",
	               "cut off before </svg>");
	free(m.b);
}

Test(images, pdf_whole_cut_or_misleading)
{
	static const char *const after[] = { "", "\n", "\r\n" };
	for (size_t padding = 0; padding <= 60; padding += 60)
		for (int i = 0; i < 3; i++) {
			image m = make_pdf(padding, after[i], 0);
			cr_assert(padding == 0 || m.n > 2 * QCAR_OUTFILE_TAIL);
			expect_complete(&m, QCAR_IMAGE_PDF, "pdf");
			expect_every_cut_refused(&m, m.n - strlen(after[i]), QCAR_IMAGE_PDF, "cut pdf");
			free(m.b);
		}
	/* startxref pointing elsewhere, or missing. */
	static const long shift[] = { 3, -4, 100000 };
	for (int i = 0; i < 3; i++) {
		image m = make_pdf(0, "\n", shift[i]);
		expect_refused(m.b, m.n, QCAR_IMAGE_PDF, "pdf with a wrong startxref", NULL);
		free(m.b);
	}
	image m = { 0 };
	put_text(&m, "%PDF-1.5\n1 0 obj\n<<>>\nendobj\n%%EOF\n");
	expect_refused(m.b, m.n, QCAR_IMAGE_PDF, "pdf without startxref",
	               "no startxref before %%EOF");
	free(m.b);
	expect_refused((const unsigned char *)"%!PS-Adobe\n%%EOF\n", 17, QCAR_IMAGE_PDF,
	               "postscript", "not a PDF file");
}

Test(images, bad_arguments)
{
	char target[128];
	snprintf(target, sizeof target, "%s/target", dir);
	qcar_outfile *of;
	cr_assert_eq(qcar_outfile_open(target, &of), QCAR_OK);
	cr_expect_eq(qcar_outfile_check_image(of, QCAR_IMAGE_FORMAT_COUNT, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_outfile_check_image(of, (qcar_image_format)-1, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_outfile_check_image(NULL, QCAR_IMAGE_PNG, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_outfile_check_image(of, QCAR_IMAGE_PNG, NULL), QCAR_EPARSE, "empty");
	qcar_outfile_abort(of);
}

static int have_gnuplot(void)
{
	return system("gnuplot --version >/dev/null 2>&1") == 0;
}

/* Real images from gnuplot: whole they pass; cut at 150 points spread over
 * the file and at each of its last 64 bytes they do not (except cuts that
 * take away white space after the closing mark only). */
Test(images, real_gnuplot_images_cut_anywhere, .timeout = 60)
{
	if (!have_gnuplot())
		cr_skip_test("gnuplot not installed");
	static const char *const ext[] = { "png", "svg", "pdf" };
	static const char *const mark[] = { NULL, "</svg>", "%%EOF" };
	for (int k = 0; k < 3; k++) {
		char img[128];
		snprintf(img, sizeof img, "%s/plot.%s", dir, ext[k]);
		const char *argv[] = { "qcar", "modes", "--plot", img, NULL };
		run_result r = rl_run(argv, NULL);
		cr_assert_eq(r.status, 0, "%s", r.err);
		tu_free(&r);
		image m = { 0 };
		m.b = (unsigned char *)tu_slurp(img, &m.n);
		cr_assert(m.b && m.n > 1000);
		unlink(img);
		expect_complete(&m, (qcar_image_format)k, ext[k]);
		size_t keep = m.n;
		if (mark[k]) {
			while (keep > 0 && strchr(" \t\r\n", m.b[keep - 1]))
				keep--;
			cr_assert(keep >= strlen(mark[k]) &&
			          memcmp(m.b + keep - strlen(mark[k]), mark[k], strlen(mark[k])) == 0);
		}
		for (size_t i = 0; i < 150; i++)
			expect_refused(m.b, i * keep / 150, (qcar_image_format)k, ext[k], NULL);
		for (size_t n = keep > 64 ? keep - 64 : 0; n < keep; n++)
			expect_refused(m.b, n, (qcar_image_format)k, ext[k], NULL);
		free(m.b);
	}
}

/* ---- --plot with a gnuplot stand-in ---- */

/* bin/gnuplot: called as gnuplot -c SCRIPT DATA IMAGE TERMINAL ..., it
 * writes the first QCAR_FAKE_BYTES bytes of QCAR_FAKE_IMAGE to IMAGE and
 * exits 0, as gnuplot does when the disk fills up under it. */
static void make_stand_in(char *bin, size_t cap)
{
	snprintf(bin, cap, "%s/bin", dir);
	cr_assert_eq(mkdir(bin, 0755), 0);
	char path[160];
	snprintf(path, sizeof path, "%s/gnuplot", bin);
	static const char script[] =
		"#!/bin/sh\nhead -c \"$QCAR_FAKE_BYTES\" \"$QCAR_FAKE_IMAGE\" > \"$4\"\nexit 0\n";
	cr_assert_eq(rl_write(path, script, sizeof script - 1), 0);
	cr_assert_eq(chmod(path, 0755), 0);
}

static const char *const plot_rows[][12] = {
	{ "modes", "-o", "{OUT}", "--plot", "{IMG}", NULL },
	{ "bode", "--points", "50", "--format", "csv", "-o", "{OUT}", "--plot", "{IMG}", NULL },
	{ "pulse", "--duration", "2", "-o", "{OUT}", "--plot", "{IMG}", NULL },
	{ "fft", "--format", "csv", "-o", "{OUT}", "--plot", "{IMG}", NULL },
	{ "road", "--duration", "60", "-o", "{OUT}", "--plot", "{IMG}", NULL },
	{ "sweep", "--k", "15000:40000:3", "-o", "{OUT}", "--plot", "{IMG}", NULL },
};

Test(images, every_plot_refuses_a_cut_off_image, .timeout = 120)
{
	char bin[128], out_dir[128];
	make_stand_in(bin, sizeof bin);
	snprintf(out_dir, sizeof out_dir, "%s/out", dir);
	cr_assert_eq(mkdir(out_dir, 0755), 0);
	image src[3] = { make_png(1), make_svg("<?xml version=\"1.0\"?>\n", "\n"),
		             make_pdf(20, "\n", 0) };
	static const char *const ext[] = { "png", "svg", "pdf" };
	for (int k = 0; k < 3; k++) {
		char source[160];
		snprintf(source, sizeof source, "%s/source.%s", dir, ext[k]);
		cr_assert_eq(rl_write(source, (const char *)src[k].b, src[k].n), 0);
		for (int whole = 0; whole <= 1; whole++)
			for (size_t i = 0; i < sizeof plot_rows / sizeof plot_rows[0]; i++) {
				char img[160], out[160], env_path[256], env_img[200], env_bytes[64];
				snprintf(img, sizeof img, "%s/plot.%s", out_dir, ext[k]);
				snprintf(out, sizeof out, "%s/data.csv", out_dir);
				snprintf(env_path, sizeof env_path, "PATH=%s:/usr/bin:/bin", bin);
				snprintf(env_img, sizeof env_img, "QCAR_FAKE_IMAGE=%s", source);
				snprintf(env_bytes, sizeof env_bytes, "QCAR_FAKE_BYTES=%zu",
				         whole ? src[k].n : src[k].n * 2 / 3);
				const char *env[] = { env_path, env_img, env_bytes, NULL };
				const char *argv[16];
				int n = 0;
				argv[n++] = "qcar";
				for (const char *const *a = plot_rows[i]; *a; a++)
					argv[n++] = !strcmp(*a, "{IMG}") ? img : !strcmp(*a, "{OUT}") ? out : *a;
				argv[n] = NULL;
				unlink(out);
				cr_assert_eq(rl_make_target(img), 0);
				rl_opts o = { .env = env };
				run_result r = rl_run(argv, &o);
				if (whole) {
					cr_expect_eq(r.status, 0, "%s %s whole: %s", argv[1], ext[k], r.err);
					size_t len;
					char *got = tu_slurp(img, &len);
					cr_expect(got && len == src[k].n && memcmp(got, src[k].b, len) == 0,
					          "%s %s: the image is not what the plotter wrote", argv[1],
					          ext[k]);
					free(got);
				} else {
					char prefix[96];
					snprintf(prefix, sizeof prefix,
					         "qcar: error: --plot: gnuplot wrote no valid %s image: ", ext[k]);
					cr_expect_eq(r.status, 1, "%s %s: status %d", argv[1], ext[k], r.status);
					cr_expect_eq(r.out_len, 0);
					cr_expect_eq(tu_lines(r.err), 1, "%s", r.err);
					cr_expect(r.err && strncmp(r.err, prefix, strlen(prefix)) == 0,
					          "%s %s: stderr '%s'", argv[1], ext[k], r.err);
					cr_expect(rl_target_intact(img), "%s %s: the previous image changed",
					          argv[1], ext[k]);
				}
				cr_expect_eq(rl_entries(out_dir, ".", NULL, 0), 0, "%s %s: a temporary left",
				             argv[1], ext[k]);
				tu_free(&r);
			}
	}
	for (int k = 0; k < 3; k++)
		free(src[k].b);
}

/* paper --outdir: a cut-off image stops the run with exit 1 and is not
 * left beside the complete files. */
Test(images, paper_outdir_leaves_no_cut_off_image, .timeout = 120)
{
	char bin[128], out_dir[128], source[160];
	make_stand_in(bin, sizeof bin);
	snprintf(out_dir, sizeof out_dir, "%s/paper", dir);
	snprintf(source, sizeof source, "%s/source.png", dir);
	image png = make_png(1);
	cr_assert_eq(rl_write(source, (const char *)png.b, png.n), 0);
	for (int whole = 0; whole <= 1; whole++) {
		char env_path[256], env_img[200], env_bytes[64];
		snprintf(env_path, sizeof env_path, "PATH=%s:/usr/bin:/bin", bin);
		snprintf(env_img, sizeof env_img, "QCAR_FAKE_IMAGE=%s", source);
		snprintf(env_bytes, sizeof env_bytes, "QCAR_FAKE_BYTES=%zu", whole ? png.n : png.n - 1);
		const char *env[] = { env_path, env_img, env_bytes, NULL };
		const char *argv[] = { "qcar", "paper", "--outdir", out_dir, NULL };
		rl_opts o = { .env = env };
		run_result r = rl_run(argv, &o);
		static const char *const images[] = { "poles.png", "bode.png", "pulse.png", "fft.png" };
		int present = 0;
		for (int i = 0; i < 4; i++) {
			char p[200];
			snprintf(p, sizeof p, "%s/%s", out_dir, images[i]);
			size_t len;
			char *got = tu_slurp(p, &len);
			if (got) {
				present++;
				cr_expect(len == png.n && memcmp(got, png.b, len) == 0, "%s is cut off",
				          images[i]);
			}
			free(got);
		}
		if (whole) {
			cr_expect_eq(r.status, 0, "%s", r.err);
			cr_expect_eq(present, 4);
		} else {
			cr_expect_eq(r.status, 1, "status %d", r.status);
			cr_expect_eq(r.out_len, 0);
			cr_expect_eq(tu_lines(r.err), 1, "%s", r.err);
			cr_expect_not_null(strstr(r.err, "gnuplot wrote no valid png image: cut off"), "%s",
			                   r.err);
			cr_expect_eq(present, 0);
		}
		cr_expect_eq(rl_entries(out_dir, ".", NULL, 0), 0, "a temporary left");
		tu_free(&r);
		rl_rmtree(out_dir);
	}
	free(png.b);
}

/* ---- usability of --plot ---- */

Test(images, upper_case_extensions)
{
	if (!have_gnuplot())
		cr_skip_test("gnuplot not installed");
	static const char *const names[] = { "P.PNG", "P.Svg", "P.PDF" };
	static const char *const magic[] = { "\x89PNG", "<?xm", "%PDF" };
	for (int k = 0; k < 3; k++) {
		char img[160];
		snprintf(img, sizeof img, "%s/%s", dir, names[k]);
		const char *argv[] = { "qcar", "modes", "--format", "csv", "--plot", img, NULL };
		run_result r = rl_run(argv, NULL);
		cr_expect_eq(r.status, 0, "%s: %s", names[k], r.err);
		size_t len;
		char *got = tu_slurp(img, &len);
		cr_expect(got && len > 4 && memcmp(got, magic[k], 4) == 0, "%s: not drawn", names[k]);
		free(got);
		tu_free(&r);
	}
}

Test(images, missing_script_says_where_it_looked)
{
	const char *env[] = { "QCAR_PLOTS=/nonexistent/plots", NULL };
	char img[160];
	snprintf(img, sizeof img, "%s/p.png", dir);
	const char *argv[] = { "qcar", "pulse", "--plot", img, NULL };
	rl_opts o = { .env = env };
	run_result r = rl_run(argv, &o);
	cr_expect_eq(r.status, 1);
	cr_expect_str_eq(r.err, "qcar: error: --plot: gnuplot script pulse.gp not found in "
	                        "/nonexistent/plots (from QCAR_PLOTS)\n");
	tu_free(&r);

	/* Without QCAR_PLOTS: beside the program (a copy in a directory of its
	 * own, as user nobody runs it), which has no plots. */
	if (getuid() != 0)
		cr_skip_test("the copy of the program is made for user nobody only");
	rl_opts nobody = { .as_nobody = 1 };
	const char *argv2[] = { "qcar", "modes", "--plot", "/tmp/qcar-never-written.png", NULL };
	r = rl_run(argv2, &nobody);
	cr_expect_eq(r.status, 1);
	cr_expect(strstr(r.err, "qcar: error: --plot: gnuplot script poles.gp not found in /tmp/") &&
	          strstr(r.err, "/plots or /tmp/") && strstr(r.err, "/share/qcar/plots; set QCAR_PLOTS"),
	          "%s", r.err);
	tu_free(&r);
}

/* "cannot create output file" says why, for -o and for --plot. */
Test(images, cannot_create_says_why)
{
	char file[160], ro[160], img[200];
	snprintf(file, sizeof file, "%s/file", dir);
	cr_assert_eq(rl_write(file, "x", 1), 0);
	snprintf(ro, sizeof ro, "%s/ro", dir);
	cr_assert_eq(mkdir(ro, 0555), 0);
	/* The scripts where user nobody can read them. */
	char cmd[300], plots_env[200];
	snprintf(cmd, sizeof cmd, "cp -r plots '%s/plots' && chmod -R a+rX '%s/plots'", dir, dir);
	cr_assert_eq(system(cmd), 0);
	snprintf(plots_env, sizeof plots_env, "QCAR_PLOTS=%s/plots", dir);
	const char *env[] = { plots_env, NULL };
	static const struct {
		const char *opt, *where, *why;
	} rows[] = {
		{ "-o", "%s/none/x.csv", "No such file or directory" },
		{ "-o", "%s", "Is a directory" },
		{ "-o", "%s/file/x.csv", "Not a directory" },
		{ "--plot", "%s/none/x.png", "No such file or directory" },
		{ "--plot", "%s/file/x.png", "Not a directory" },
		{ "-o", "%s/ro/x.csv", "Permission denied" },
		{ "--plot", "%s/ro/x.png", "Permission denied" },
	};
	for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
		snprintf(img, sizeof img, rows[i].where, dir);
		/* pulse draws before it writes: its --plot fails first. */
		const char *argv[] = { "qcar", "pulse", "--duration", "2", rows[i].opt, img, NULL };
		rl_opts o = { .env = env, .as_nobody = strstr(rows[i].where, "/ro/") != NULL };
		run_result r = rl_run(argv, &o);
		char want[400];
		snprintf(want, sizeof want, "qcar: error: %s: cannot create output file: %s\n", img,
		         rows[i].why);
		cr_expect_eq(r.status, 1, "%s %s", rows[i].opt, img);
		cr_expect_str_eq(r.err, want);
		cr_expect_eq(r.out_len, 0);
		tu_free(&r);
	}
}
