# road.gp - the quarter car on a random road: one-sided PSDs of body
# acceleration (unweighted and ISO 2631-1 Wk), suspension travel and
# dynamic tire load, analytic (lines) and Welch estimates from the
# simulation (points), and a stretch of the road and the body.
# Run by qcar: gnuplot -c road.gp DATA.csv IMAGE "TERMINAL" "TITLE"
#              RMS_BODY_ACC RMS_BODY_ACC_WK RMS_TRAVEL RMS_TIRE_LOAD SPEED
# DATA: three blocks, two blank lines apart (SI units):
#   0 analytic  f_hz,q_psd,body_acc,body_acc_wk,travel,tire_load
#   1 Welch     f_hz,body_acc,body_acc_wk,travel,tire_load
#   2 stretch   t_s,q_m,body_m
# An empty cell is a value a log axis cannot show (0 outside a band).
data = ARG1
eval("set terminal ".ARG3)
set output ARG2
title = ARGC >= 4 ? ARG4 : "Quarter car on a random road"
rms_acc = ARGC >= 5 ? ARG5 : "?"
rms_wk = ARGC >= 6 ? ARG6 : "?"
rms_travel = ARGC >= 7 ? ARG7 : "?"
rms_load = ARGC >= 8 ? ARG8 : "?"
speed = ARGC >= 9 ? real(ARG9) : 0

set datafile separator ","
set datafile missing ""
set grid lt 1 lw 1 lc rgb "#e4e4e4"
set grid mxtics mytics lt 1 lw 0.5 lc rgb "#f2f2f2"
set border lw 1.2
set tics nomirror out

# The frequency axis: the Welch bins, up to 100 Hz (the band of ISO 2631-1).
stats data index 1 using 1 nooutput
f_lo = STATS_min
f_hi = STATS_max < 100 ? STATS_max : 100
stats data index 2 using 1 nooutput
t0 = STATS_min
t1 = STATS_max
stats data index 2 using ($2 * 1e3) nooutput
z_lo = STATS_min
z_hi = STATS_max
stats data index 2 using ($3 * 1e3) nooutput
z_lo = STATS_min < z_lo ? STATS_min : z_lo
z_hi = STATS_max > z_hi ? STATS_max : z_hi
set xrange [f_lo:f_hi]
# The y range of a PSD panel: its analytic curves over the shown band
# (stats keeps the points inside the xrange), at most nine decades.
stats data index 0 using 1:3 nooutput
acc_lo = STATS_min_y
acc_hi = STATS_max_y
stats data index 0 using 1:4 nooutput
acc_lo = STATS_min_y < acc_lo ? STATS_min_y : acc_lo
acc_hi = STATS_max_y > acc_hi ? STATS_max_y : acc_hi
stats data index 0 using 1:5 nooutput
travel_lo = STATS_min_y
travel_hi = STATS_max_y
stats data index 0 using 1:6 nooutput
load_lo = STATS_min_y
load_hi = STATS_max_y
ymin(lo, hi) = lo / 3 > hi * 1e-9 ? lo / 3 : hi * 1e-9
# The keys sit below the peak, where the curves have fallen to the edges.
set key bottom center box opaque samplen 2.5 spacing 1.15 width 1

set multiplot layout 2,2 title title font ",14" margins 0.08,0.97,0.08,0.88 spacing 0.09,0.12

set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xlabel "frequency f (Hz)"

set yrange [ymin(acc_lo, acc_hi) : acc_hi * 5]
set title sprintf("body acceleration: RMS %s m/s^2, Wk-weighted %s m/s^2", rms_acc, rms_wk)
set ylabel "PSD ((m/s^2)^2/Hz)"
plot data index 1 using 1:2 with points pt 7 ps 0.45 lc rgb "#7fb2e0" title "z_2'' (Welch)", \
     ''   index 1 using 1:3 with points pt 7 ps 0.45 lc rgb "#f2a46b" title "Wk z_2'' (Welch)", \
     ''   index 0 using 1:3 with lines lw 1.8 lc rgb "#1b5e9e" title "z_2'' (analytic)", \
     ''   index 0 using 1:4 with lines lw 1.8 lc rgb "#d95f02" title "Wk z_2'' (analytic)"

set yrange [ymin(travel_lo, travel_hi) : travel_hi * 5]
set title sprintf("suspension travel z_2 - z_1: RMS %s m", rms_travel)
set ylabel "PSD (m^2/Hz)"
plot data index 1 using 1:4 with points pt 7 ps 0.45 lc rgb "#7fb2e0" title "Welch", \
     ''   index 0 using 1:5 with lines lw 1.8 lc rgb "#1b5e9e" title "analytic"

set yrange [ymin(load_lo, load_hi) : load_hi * 5]
set title sprintf("dynamic tire load K_t (z_1 - q): RMS %s N", rms_load)
set ylabel "PSD (N^2/Hz)"
plot data index 1 using 1:5 with points pt 7 ps 0.45 lc rgb "#7fb2e0" title "Welch", \
     ''   index 0 using 1:6 with lines lw 1.8 lc rgb "#1b5e9e" title "analytic"

# The stretch, against time; the title gives the distance along the road.
unset logscale xy
set format x "%g"
set format y "%g"
unset grid
set grid lt 1 lw 1 lc rgb "#e4e4e4"
set xrange [t0:t1]
# Room above the curves for the key.
set yrange [z_lo - 0.05 * (z_hi - z_lo) : z_hi + 0.3 * (z_hi - z_lo)]
set xlabel "time t (s)"
set ylabel "displacement (mm)"
if (speed > 0) {
	set title sprintf("simulated road and body, x = v t = %.0f .. %.0f m", t0 * speed, t1 * speed)
} else {
	set title "a stretch of the simulated road and the body"
}
set key top left horizontal box opaque
plot data index 2 using 1:($2 * 1e3) with lines lw 1.2 lc rgb "#444444" title "road q", \
     ''   index 2 using 1:($3 * 1e3) with lines lw 2.2 lc rgb "#1b5e9e" title "body z_2"

unset multiplot
