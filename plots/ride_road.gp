# ride_road.gp - a ride model on a random road, written by `qcar road
# --model ... --plot`: one panel of one-sided PSDs per unit (analytic
# lines, Welch estimates of the simulation as points), the coherence of
# the two tracks when the model has two, and a stretch of the simulated
# road at the front and rear contacts with the body's heave and pitch.
#
#   gnuplot -c ride_road.gp DATA.csv IMAGE TERMINAL TITLE GROUPS UNITS TITLES
#              "TRACKS|SPEED" "FRONT|REAR|HEAVE|PITCH"
#
# DATA: four blocks, two blank lines apart (SI units):
#   0 analytic   f_hz, then one PSD column per output
#   1 Welch      f_hz, the same columns
#   2 coherence  f_hz,rho (rho empty for one track)
#   3 stretch    t_s,road_front_m,road_rear_m,heave_m,pitch_rad
# GROUPS lists the outputs (1-based) of each PSD panel, panels separated
# by '|'; UNITS their PSD units the same way; TITLES the outputs' names
# as words; TRACKS 1 when the coherence panel is drawn, SPEED in m/s;
# FRONT and REAR the keys of the two roads; HEAVE and PITCH the body's
# DOFs (empty if none).  (gnuplot passes at most nine arguments.)

data = ARG1
groups = ARG5
units = ARG6
titles = ARG7
field(s, i) = (i == 1) ? (strstrt(s, "|") ? s[1:strstrt(s, "|") - 1] : s) : field(strstrt(s, "|") ? s[strstrt(s, "|") + 1:] : "", i - 1)
tracks = int(field(ARG8, 1))
speed = real(field(ARG8, 2))
front = field(ARG9, 1)
rear = field(ARG9, 2)
heave = field(ARG9, 3)
pitch = field(ARG9, 4)
npsd = 1
do for [i = 1:strlen(groups)] { if (groups[i:i] eq "|") { npsd = npsd + 1 } }
npanel = npsd + tracks + 1
nrow = (npanel + 1) / 2

term = ARG3
height = nrow * 400 + 140
if (height < 900) { height = 900 }
if (strstrt(term, "size 1200,900")) {
	term = term[1:strstrt(term, "size 1200,900") - 1] . sprintf("size 1400,%d", height) . term[strstrt(term, "size 1200,900") + 13:]
}
eval("set terminal ".term)
set output ARG2
set datafile separator ","
set datafile missing ""
set key noenhanced
set grid lt 1 lw 1 lc rgb "#e4e4e4"
set border lw 1.2
set tics nomirror out
array colour[8] = ["#1b5e9e", "#d95f02", "#1b9e77", "#7570b3", "#e7298a", "#66a61e", "#a6761d", "#444444"]
array light[8] = ["#8fb6dc", "#f2b27f", "#8ed2bd", "#bab7d9", "#f3a3c8", "#b2d38e", "#d2bb8e", "#a0a0a0"]

# The frequency axis: the Welch bins, up to 100 Hz (the band of ISO 2631-1).
stats data index 1 using 1 nooutput
f_lo = STATS_min
f_hi = STATS_max < 100 ? STATS_max : 100
stats data index 3 using 1 nooutput
t0 = STATS_min
t1 = STATS_max

set multiplot layout nrow,2 title ARG4 noenhanced font ",13"
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xrange [f_lo:f_hi]
set xlabel "frequency f (Hz)"
set key bottom left box opaque samplen 2 spacing 1.1 font ",9"
do for [p = 1:npsd] {
	g = field(groups, p)
	# the y range: the analytic curves over the shown band, at most nine
	# decades (stats keeps only the points inside the ranges: the last
	# panel's y range goes first)
	set autoscale y
	hi = 0
	lo = 1e300
	do for [i = 1:words(g)] {
		stats data index 0 using 1:(column(1 + int(word(g, i)))) nooutput
		hi = STATS_max_y > hi ? STATS_max_y : hi
		lo = STATS_min_y < lo ? STATS_min_y : lo
	}
	lo = lo / 3 > hi * 1e-9 ? lo / 3 : hi * 1e-9
	set yrange [lo : hi * 5]
	set ylabel sprintf("PSD (%s)", field(units, p)) noenhanced
	set title ""
	plot for [i = 1:words(g)] data index 1 using 1:(column(1 + int(word(g, i)))) with points pt 7 ps 0.35 lc rgb light[(i - 1) % 8 + 1] notitle, \
	     for [i = 1:words(g)] data index 0 using 1:(column(1 + int(word(g, i)))) with lines lw 1.8 lc rgb colour[(i - 1) % 8 + 1] title word(titles, int(word(g, i)))
}
set yrange [*:*]

if (tracks) {
	unset logscale y
	set format y "%g"
	set yrange [0:1.05]
	set ylabel "coherence rho"
	set title "coherence of the left and right tracks" font ",10"
	plot data index 2 using 1:2 with lines lw 2 lc rgb colour[1] title "rho(f / v)"
	set yrange [*:*]
}

unset logscale xy
set format x "%g"
set format y "%g"
set xrange [t0:t1]
set xlabel "time t (s)"
set ylabel "displacement (mm)"
if (strlen(pitch) > 0) { set y2label "pitch (mrad)"; set y2tics; set ytics nomirror }
set title sprintf("simulated, x = v t = %.0f .. %.0f m", t0 * speed, t1 * speed) font ",10"
set key top left horizontal box opaque
if (strlen(heave) > 0 && strlen(pitch) > 0) {
	plot data index 3 using 1:($2 * 1e3) with lines lw 1 lc rgb "#444444" title front, \
	     ''   index 3 using 1:($3 * 1e3) with lines lw 1 lc rgb "#a0a0a0" title rear, \
	     ''   index 3 using 1:($4 * 1e3) with lines lw 2 lc rgb colour[1] title heave." heave", \
	     ''   index 3 using 1:($5 * 1e3) axes x1y2 with lines lw 2 lc rgb colour[2] title pitch." (right axis)"
} else {
	if (strlen(heave) > 0) {
		plot data index 3 using 1:($2 * 1e3) with lines lw 1 lc rgb "#444444" title front, \
		     ''   index 3 using 1:($4 * 1e3) with lines lw 2 lc rgb colour[1] title heave." heave"
	} else {
		plot data index 3 using 1:($2 * 1e3) with lines lw 1 lc rgb "#444444" title front, \
		     ''   index 3 using 1:($3 * 1e3) with lines lw 1 lc rgb "#a0a0a0" title rear
	}
}
unset multiplot
