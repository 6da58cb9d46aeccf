# bode.gp - magnitude and unwrapped phase of the CSV written by `qcar bode`.
#
#   gnuplot -c bode.gp DATA.csv IMAGE TERMINAL [N TITLES MODE_HZ MODE_LABELS SUBTITLE]
#
# DATA.csv has the columns f_hz, then X_mag,X_db,X_phase_deg per output.
# TERMINAL is given to "set terminal" (e.g. "pngcairo size 1200,900").
# N is the number of outputs (counted from the columns when absent),
# TITLES their legend entries as quoted words, MODE_HZ and MODE_LABELS the
# modal frequencies to mark and their names, SUBTITLE a line under the title.

eval("set terminal ".ARG3)
set output ARG2
set datafile separator ","

if (strlen(ARG4) > 0) { n = int(ARG4) } else {
	stats ARG1 every ::0::0 nooutput
	n = int((STATS_columns - 1) / 3)
}
titles = ARG5
modes_hz = ARG6
modes_label = ARG7
subtitle = ARG8
name(k) = (words(titles) >= k) ? word(titles, k) : sprintf("output %d", k)

stats ARG1 using 1 nooutput
fmin = STATS_min
fmax = STATS_max
# A short list of frequencies (qcar bode --freq) shows its points alone:
# a straight line between them would cut across a resonance.
sty = STATS_records < 50 ? "points" : "lines"
# Where a frequency sits across the axis, 0 to 1, to keep labels inside.
xpos(f) = log(f / fmin) / log(fmax / fmin)
inrange(f) = f >= fmin && f <= fmax

set logscale x
set xrange [fmin:fmax]
set format x "%g"
# Less than two decades show 1-2-5 (or every digit below one decade)
# instead of the decades alone; the tics are kept as strings, labelled for
# the lower panel and blank for the upper one.
span = log10(fmax / fmin)
tics_labelled = ""
tics_blank = ""
if (span < 2) {
	lo10 = floor(log10(fmin))
	do for [d = lo10:lo10 + ceil(span) + 1] {
		do for [m = 1:9] {
			t = m * 10.0**d
			if (t >= fmin * (1 - 1e-9) && t <= fmax * (1 + 1e-9) && (span < 1 || m == 1 || m == 2 || m == 5)) {
				tics_labelled = tics_labelled . sprintf('%s"%g" %.17g', strlen(tics_labelled) ? ", " : "", t, t)
				tics_blank = tics_blank . sprintf('%s"" %.17g', strlen(tics_blank) ? ", " : "", t)
			}
		}
	}
}
set grid xtics mxtics ytics lc rgb "#d0d0d0" lw 1
set key noenhanced
set border lw 1
set style line 1 lc rgb "#0060ad" lw 2 pt 7 ps 0.8
set style line 2 lc rgb "#dd181f" lw 2 pt 7 ps 0.8
set style line 3 lc rgb "#00a000" lw 2 pt 7 ps 0.8
set style line 4 lc rgb "#9400d3" lw 2 pt 7 ps 0.8
set style line 5 lc rgb "#ff8c00" lw 2 pt 7 ps 0.8
set style line 6 lc rgb "#008b8b" lw 2 pt 7 ps 0.8
set style line 7 lc rgb "#8b4513" lw 2 pt 7 ps 0.8
set style line 8 lc rgb "#000000" lw 2 pt 7 ps 0.8

set multiplot layout 2,1 title "Frequency response per unit road displacement q\n{/*0.8 ".subtitle."}"

# Upper panel: magnitude in dB, modal frequencies as dashed verticals.
set lmargin 12
set rmargin 4
set tmargin 4
set bmargin 1
set format x ""
if (strlen(tics_blank)) { eval("set xtics (".tics_blank.")") }
set xlabel ""
set ylabel "magnitude |H| (dB)"
unset key
# The mode labels sit in the strip above the frame, where no curve runs;
# a label closer than a quarter of the width to the previous one goes one
# row higher, so that they never overlap.
row = 0
xprev = -1
do for [i = 1:words(modes_hz)] {
	f = real(word(modes_hz, i))
	if (inrange(f)) {
		set arrow i from first f, graph 0 to first f, graph 1 nohead dt 2 lw 1.5 lc rgb "#606060" front
		txt = sprintf("%s mode %.3g Hz", word(modes_label, i), f)
		row = (xprev >= 0 && abs(xpos(f) - xprev) < 0.25) ? row + 1 : 0
		xprev = xpos(f)
		if (xpos(f) < 0.75) {
			set label i txt at first f, graph 1 offset -0.3, 0.7 + 1.2 * row left front noenhanced textcolor rgb "#404040"
		} else {
			set label i txt at first f, graph 1 offset 0.3, 0.7 + 1.2 * row right front noenhanced textcolor rgb "#404040"
		}
	}
}
plot for [k = 1:n] ARG1 using 1:(column(3 * k)) skip 1 with @sty ls k title name(k)

# Lower panel: unwrapped phase, with the legend for both panels.
unset arrow
unset label
do for [i = 1:words(modes_hz)] {
	f = real(word(modes_hz, i))
	if (inrange(f)) {
		set arrow i from first f, graph 0 to first f, graph 1 nohead dt 2 lw 1.5 lc rgb "#606060" front
	}
}
set tmargin 1
set bmargin 4
set format x "%g"
if (strlen(tics_labelled)) { eval("set xtics (".tics_labelled.")") }
set xlabel "frequency f (Hz)"
set ylabel "phase (deg)"
set ytics 90
set offsets 0, 0, graph 0.04, graph 0.04
# Phases start at 0, +90 or +180 and fall: the lower left stays free.
set key bottom left box opaque
plot for [k = 1:n] ARG1 using 1:(column(3 * k + 1)) skip 1 with @sty ls k title name(k)

unset multiplot
