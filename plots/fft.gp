# fft.gp - spectra of the pulse response (FFT of the records against the
# analytic H(j 2 pi f) Q(f)) and the empirical transmissibilities, on log
# axes, with the modal frequencies of the eigen-analysis marked.
# gnuplot -c fft.gp DATA.csv OUTPUT TERMINAL FN_BODY FN_WHEEL BAND_HZ NYQUIST_HZ \
#     "F_BODY_ID H_BODY_ID F_WHEEL_ID H_WHEEL_ID"
# DATA is the CSV of `qcar fft --format csv`; empty *_frf fields are masked
# bins.  FN_* are the eigen-analysis natural frequencies, *_ID the peaks
# identified from the FFT (frequency and |H|; 0 when none).
eval("set terminal ".ARG3)
set output ARG2
set datafile separator ','
set datafile columnheaders

fn_body = real(ARG4)
fn_wheel = real(ARG5)
band = real(ARG6)
nyquist = real(ARG7)
# gnuplot passes at most nine arguments: the peaks come as one word list.
f_body_id = real(word(ARG8, 1))
h_body_id = real(word(ARG8, 2))
f_wheel_id = real(word(ARG8, 3))
h_wheel_id = real(word(ARG8, 4))

stats ARG1 using "f_hz" nooutput
fmin = STATS_min
fmax = STATS_max
# The first bin above 0 sets the left end (log axis).
stats ARG1 using (column("f_hz") > 0 ? column("f_hz") : NaN) nooutput
f_lo = STATS_min < 0.1 ? 0.1 : STATS_min
# Twice the compared band: beyond, the lobes of Q(f) are too dense to read;
# at least a decade and a half above the first bin; never past the last.
f_hi = 2*band
if (f_hi < 30*f_lo) { f_hi = 30*f_lo }
if (f_hi > nyquist) { f_hi = nyquist }
if (f_hi > fmax) { f_hi = fmax }
inside(f) = (f >= f_lo && f <= f_hi)
stats ARG1 using "q_analytic" nooutput
ymax = STATS_max

set multiplot layout 2,1 margins 0.1,0.97,0.07,0.93 spacing 0,0.1 \
    title "Spectra of the pulse response: FFT of the simulated records against H(j2{/Symbol p}f) Q(f)" font ",13"

set logscale xy
set xrange [f_lo:f_hi]
set grid xtics mxtics ytics lc rgb "#dddddd"
set format y "10^{%T}"
set mxtics 10

set xtics ("0.01" 0.01, "0.02" 0.02, "0.05" 0.05, "0.1" 0.1, "0.2" 0.2, "0.5" 0.5, \
           "1" 1, "2" 2, "5" 5, "10" 10, "20" 20, "50" 50, "100" 100, "200" 200, "500" 500, \
           "1000" 1000, "2000" 2000, "5000" 5000)

# The modal frequencies and the band of the comparison, where inside the axes.
if (inside(fn_body)) {
    set arrow 1 from fn_body, graph 0 to fn_body, graph 1 nohead lc rgb "#1f5fbf" dt 2 lw 1.5
    set label 1 sprintf("body mode, fn %.3g Hz", fn_body) at fn_body, graph 0.95 \
        left offset 0.6,0 tc rgb "#1f5fbf" font ",10"
}
if (inside(fn_wheel)) {
    set arrow 2 from fn_wheel, graph 0 to fn_wheel, graph 1 nohead lc rgb "#d0502a" dt 2 lw 1.5
    set label 2 sprintf("wheel-hop mode, fn %.3g Hz", fn_wheel) at fn_wheel, graph 0.95 \
        right offset -0.6,0 tc rgb "#d0502a" font ",10"
}
band_title = ""
if (inside(band)) {
    set arrow 3 from band, graph 0 to band, graph 1 nohead lc rgb "#888888" dt 3 lw 1.5
    band_title = sprintf("end of the compared band, %g Hz", band)
}

set ylabel "|X(f)|  (m s)"
set yrange [ymax*1e-7:ymax*3]
set key bottom left opaque box font ",10" maxrows 4
plot ARG1 using "f_hz":"q_analytic" with lines lw 2 lc rgb "#b8b8b8" title "road Q(f), analytic", \
     ARG1 using "f_hz":"q_fft" with points pt 7 ps 0.35 lc rgb "#333333" title "road, FFT", \
     ARG1 using "f_hz":"body_analytic" with lines lw 2 lc rgb "#9dbbe8" title "body H Q, analytic", \
     ARG1 using "f_hz":"body_fft" with points pt 7 ps 0.35 lc rgb "#1f5fbf" title "body, FFT", \
     ARG1 using "f_hz":"wheel_analytic" with lines lw 2 lc rgb "#f0b39e" title "wheel H Q, analytic", \
     ARG1 using "f_hz":"wheel_fft" with points pt 7 ps 0.35 lc rgb "#d0502a" title "wheel, FFT", \
     NaN with lines dt 3 lw 1.5 lc rgb "#888888" title band_title

unset label 1
unset label 2
set xlabel "frequency  f  (Hz)"
set ylabel "transmissibility |H(f)|  (m/m)"
# The peaks read off the FFT.
if (f_body_id > 0 && inside(f_body_id)) {
    set label 4 "" at f_body_id, h_body_id point pt 8 ps 2.2 lw 2 lc rgb "#0b2f6b" front
    set label 5 sprintf("peak %.3g Hz", f_body_id) at f_body_id, h_body_id \
        center offset 0,1.6 tc rgb "#0b2f6b" font ",10" front
}
if (f_wheel_id > 0 && inside(f_wheel_id)) {
    set label 6 "" at f_wheel_id, h_wheel_id point pt 8 ps 2.2 lw 2 lc rgb "#7a2410" front
    set label 7 sprintf("peak %.3g Hz", f_wheel_id) at f_wheel_id, h_wheel_id \
        center offset 0,1.6 tc rgb "#7a2410" font ",10" front
}
set yrange [*:*]
set autoscale y
set format y "%g"
set title "Empirical transmissibility Y_{FFT} / Q_{FFT} (masked bins, where the pulse has no energy, left out) against |H(j2{/Symbol p}f)|" font ",11"
set key bottom left opaque box font ",10" maxrows 2
plot ARG1 using "f_hz":"body_frf_analytic" with lines lw 3 lc rgb "#9dbbe8" title "body |z_2/q|, closed form", \
     ARG1 using "f_hz":"body_frf" with points pt 7 ps 0.4 lc rgb "#1f5fbf" title "body, from the FFT", \
     ARG1 using "f_hz":"wheel_frf_analytic" with lines lw 3 lc rgb "#f0b39e" title "wheel |z_1/q|, closed form", \
     ARG1 using "f_hz":"wheel_frf" with points pt 7 ps 0.4 lc rgb "#d0502a" title "wheel, from the FFT"
unset multiplot
