# pulse.gp - Fig. 4 of the paper: road input, wheel and body displacement
# (top), wheel and body velocity (bottom), against time.
# Run by qcar: gnuplot -c pulse.gp DATA.csv IMAGE "TERMINAL" "TITLE" [PEAK PEAK_T]
# DATA columns: t,q,wheel,body,wheel_vel,body_vel (s, m, m/s).
data = ARG1
eval("set terminal ".ARG3)
set output ARG2
title = ARGC >= 4 ? ARG4 : "Response to a road input"

set datafile separator ","
set key autotitle columnhead
set grid lt 1 lw 1 lc rgb "#e4e4e4"
set border lw 1.2
set tics nomirror out
set xtics mirror
# Keys outside the panels never hide a curve; fixed margins keep the two
# time axes aligned.
set key outside right top box samplen 2.5 spacing 1.2 width 1
set lmargin at screen 0.085
set rmargin at screen 0.80

# The body's peak (largest |z2|) as qcar's summary gives it (ARG5 m at
# ARG6 s, from every step; the data may be thinned), marked on the
# displacement panel; no mark without it.
have_peak = ARGC >= 6
body_peak = have_peak ? real(ARG5) : 0
body_peak_t = have_peak ? real(ARG6) : 0
use_min = body_peak < 0

set multiplot layout 2,1 title title font ",15"

set title "displacements" offset 0,-0.6
set ylabel "displacement (m)"
set xlabel "time t (s)"
set format y "%.2f"
if (have_peak) {
    set label 1 sprintf("body peak %.3f m at %.3f s", body_peak, body_peak_t) \
        at body_peak_t, body_peak offset 1.5,(use_min ? -0.9 : 0.6) left front
    set object 1 circle at body_peak_t, body_peak size char 0.35 fc rgb "#1b5e9e" \
        fs solid front
}
plot data using 1:3 with lines lw 1.5 lc rgb "#d95f02" title "wheel z_1", \
     ''   using 1:4 with lines lw 2.5 lc rgb "#1b5e9e" title "body z_2", \
     ''   using 1:2 with lines lw 2 lc rgb "#444444" dt (6,4) title "road q"
unset label 1
unset object 1

set title "velocities" offset 0,-0.6
set ylabel "velocity (m/s)"
set format y "%g"
plot data using 1:5 with lines lw 1.5 lc rgb "#d95f02" title "wheel dz_1/dt", \
     ''   using 1:6 with lines lw 2.5 lc rgb "#1b5e9e" title "body dz_2/dt"

unset multiplot
