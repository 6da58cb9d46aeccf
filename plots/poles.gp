# poles.gp - pole map in the s-plane with rays of constant damping ratio.
# gnuplot -c poles.gp DATA.csv OUTPUT TERMINAL
# DATA is what `qcar modes --plot` writes for it: tab-separated rows
# kind x y text, with
# kind "frame" (two corners of the graph), "body", "wheel-hop" or "real" (a
# pole at x + jy), "ray" (where a ray of constant damping ratio leaves the
# graph; drawn with its mirror image), "pole_left", "pole_right" (a pole's
# label anchored at its left or right end), "zeta_left" (a ray's label
# inside the graph), "zeta_top" (a ray's label above the graph, centred
# over the given point of the top edge).  The layout is made by qcar so that no
# label covers a pole or another label; the key sits below the graph.  The
# graph box is fixed on the page, as that layout assumes.
eval("set terminal ".ARG3)
set encoding utf8
set output ARG2
set datafile separator "\t"
set datafile columnheaders

is(k) = strcol("kind") eq k
stats ARG1 using (is("frame") ? column("x") : NaN) nooutput
xmin = STATS_min
xmax = STATS_max
stats ARG1 using (is("frame") ? column("y") : NaN) nooutput
ymin = STATS_min
ymax = STATS_max
stats ARG1 using (is("body") ? 1 : 0) nooutput
n_body = STATS_sum
stats ARG1 using (is("wheel-hop") ? 1 : 0) nooutput
n_wheel = STATS_sum
stats ARG1 using (is("real") ? 1 : 0) nooutput
n_real = STATS_sum
stats ARG1 using (is("ray") ? 1 : 0) nooutput
n_ray = STATS_sum

set title "Poles of the quarter-car in the s-plane" offset 0,1.2
set xlabel "real part  sigma  (1/s)"
set ylabel "imaginary part  omega  (rad/s)"
set lmargin at screen 0.10
set rmargin at screen 0.97
set tmargin at screen 0.90
set bmargin at screen 0.15
set xrange [xmin:xmax]
set yrange [ymin:ymax]
set grid
set key at screen 0.5, 0.015 center bottom horizontal samplen 2 spacing 1 width 1
set xzeroaxis lt -1
set yzeroaxis lt -1
set style textbox opaque noborder margins 1, 1

plot ARG1 using (0):(0):(is("ray") ? column("x") : NaN):"y" \
        with vectors nohead lc rgb "#bbbbbb" dt 2 \
        title (n_ray > 0 ? "constant damping ratio" : ""), \
     ARG1 using (0):(0):(is("ray") ? column("x") : NaN):(-column("y")) \
        with vectors nohead lc rgb "#bbbbbb" dt 2 notitle, \
     ARG1 using "x":(is("body") ? column("y") : NaN) \
        with points pt 2 ps 2.5 lw 3 lc rgb "#1f5fbf" title (n_body > 0 ? "body mode" : ""), \
     ARG1 using "x":(is("wheel-hop") ? column("y") : NaN) \
        with points pt 2 ps 2.5 lw 3 lc rgb "#d0502a" title (n_wheel > 0 ? "wheel-hop mode" : ""), \
     ARG1 using "x":(is("real") ? column("y") : NaN) \
        with points pt 6 ps 2 lw 2 lc rgb "#2a9d3a" title (n_real > 0 ? "real pole" : ""), \
     ARG1 using "x":(is("zeta_left") ? column("y") : NaN):"text" \
        with labels left boxed font ",10" tc rgb "#777777" notitle, \
     ARG1 using "x":(is("zeta_top") ? column("y") : NaN):"text" \
        with labels center offset 0,0.9 font ",10" tc rgb "#777777" notitle, \
     ARG1 using "x":(is("pole_left") ? column("y") : NaN):"text" \
        with labels left boxed font ",10" notitle, \
     ARG1 using "x":(is("pole_right") ? column("y") : NaN):"text" \
        with labels right boxed font ",10" notitle
