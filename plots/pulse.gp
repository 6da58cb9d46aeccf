# pulse.gp - Fig. 4 of the paper: road input, wheel and body displacement
# (top), wheel and body velocity (bottom), against time.
# Run by qcar: gnuplot -c pulse.gp DATA.csv IMAGE "TERMINAL" "TITLE"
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
set key top right box opaque samplen 2.5 spacing 1.2
set lmargin 12
set rmargin 4

set multiplot layout 2,1 title title font ",15"

set ylabel "displacement (m)"
set xlabel "time t (s)"
set format y "%.2f"
plot data using 1:2 with lines lw 2.5 lc rgb "#777777" dt 2 title "road q", \
     ''   using 1:3 with lines lw 2 lc rgb "#d95f02" title "wheel z_1", \
     ''   using 1:4 with lines lw 2.5 lc rgb "#1b5e9e" title "body z_2"

set ylabel "velocity (m/s)"
set format y "%g"
plot data using 1:5 with lines lw 1.5 lc rgb "#d95f02" title "wheel dz_1/dt", \
     ''   using 1:6 with lines lw 2.5 lc rgb "#1b5e9e" title "body dz_2/dt"

unset multiplot
