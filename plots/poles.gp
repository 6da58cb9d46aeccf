# poles.gp - pole map in the s-plane with lines of constant damping ratio.
# gnuplot -c poles.gp DATA.csv OUTPUT TERMINAL
# DATA is the CSV of `qcar modes --format csv`.
eval("set terminal ".ARG3)
set output ARG2
set datafile separator ','
set datafile columnheaders

stats ARG1 using "pole_re" nooutput
remin = STATS_min
stats ARG1 using "pole_im" nooutput
immax = STATS_max
xl = (remin < 0 ? remin : -1) * 1.25
yl = (immax > 0 ? immax : 1) * 1.2

set title "Poles of the quarter-car in the s-plane"
set xlabel "real part  sigma  (1/s)"
set ylabel "imaginary part  omega  (rad/s)"
set xrange [xl:-0.04*xl]
set yrange [-yl:yl]
set grid
set key bottom left opaque box
set xzeroaxis lt -1
set yzeroaxis lt -1

# A ray from the origin at angle acos(zeta) from the negative imaginary axis side.
zetas = "0.05 0.1 0.2 0.3 0.5 0.7"
set samples 2
do for [i=1:words(zetas)] {
    z = real(word(zetas, i))
    t = sqrt(1 - z*z) / z
    x0 = -yl / t
    if (x0 < xl) { x0 = xl }
    set label i sprintf("zeta %.2g", z) at x0, x0*(-t) left offset 0.5,-0.5 tc rgb "#777777" font ",9"
}
set parametric
set trange [0:1]
plot for [i=1:words(zetas)] t*xl, -t*xl*sqrt(1-real(word(zetas,i))**2)/real(word(zetas,i)) \
        lc rgb "#bbbbbb" dt 2 title (i == 1 ? "constant damping ratio" : ""), \
     for [i=1:words(zetas)] t*xl, t*xl*sqrt(1-real(word(zetas,i))**2)/real(word(zetas,i)) \
        lc rgb "#bbbbbb" dt 2 notitle, \
     ARG1 using "pole_re":(strcol("label") eq "body" ? column("pole_im") : NaN) \
        with points pt 2 ps 2.5 lw 3 lc rgb "#1f5fbf" title "body mode", \
     ARG1 using "pole_re":(strcol("label") eq "wheel-hop" ? column("pole_im") : NaN) \
        with points pt 2 ps 2.5 lw 3 lc rgb "#d0502a" title "wheel-hop mode", \
     ARG1 using "pole_re":(strcol("label") eq "real" ? column("pole_im") : NaN) \
        with points pt 6 ps 2 lw 2 lc rgb "#2a9d3a" title "real pole", \
     ARG1 using "pole_re":(column("pole_im") >= 0 && column("pole_re") < xl/2 ? column("pole_im") : NaN): \
        (sprintf("%s  %.3g Hz, zeta %.3f", strcol("label"), column("fn_hz"), column("zeta"))) \
        with labels left offset 1.2,1.0 font ",11" notitle, \
     ARG1 using "pole_re":(column("pole_im") >= 0 && column("pole_re") >= xl/2 ? column("pole_im") : NaN): \
        (sprintf("%s  %.3g Hz, zeta %.3f", strcol("label"), column("fn_hz"), column("zeta"))) \
        with labels right offset -1.2,1.0 font ",11" notitle
