# sweep.gp - the designs of a sweep on the plane of two objectives: a
# sample of them (feasible and infeasible), the Pareto front drawn through
# its members, and the Table 1 vehicle on the same road.
# Run by qcar: gnuplot -c sweep.gp DATA IMAGE "TERMINAL" "TITLE" "XLABEL"
#              "YLABEL" "SAMPLE"
# DATA: tab-separated rows kind x y, kind "feasible", "infeasible" (the
# sample), "front" (every member, in the order of x) or "table1".
data = ARG1
eval("set terminal ".ARG3)
set output ARG2
set datafile separator "\t"
set datafile columnheaders
title = ARGC >= 4 ? ARG4 : "Designs of a sweep"
set title title
set xlabel (ARGC >= 5 ? ARG5 : "objective 1") noenhanced
set ylabel (ARGC >= 6 ? ARG6 : "objective 2") noenhanced
sample = ARGC >= 7 ? ARG7 : "designs"
set grid lt 1 lw 1 lc rgb "#e4e4e4"
set border lw 1.2
set tics nomirror out
set key top right box opaque samplen 2

is(k) = strcol("kind") eq k
stats data using (is("feasible") ? 1 : 0) nooutput
n_feasible = STATS_sum
stats data using (is("infeasible") ? 1 : 0) nooutput
n_infeasible = STATS_sum
stats data using (is("front") ? 1 : 0) nooutput
n_front = STATS_sum
stats data using (is("table1") ? 1 : 0) nooutput
n_table1 = STATS_sum

plot data using "x":(is("infeasible") ? column("y") : NaN) with points pt 7 ps 0.3 \
        lc rgb "#c8c8c8" title (n_infeasible > 0 ? "infeasible, ".sample : ""), \
     data using "x":(is("feasible") ? column("y") : NaN) with points pt 7 ps 0.3 \
        lc rgb "#7fa7d8" title (n_feasible > 0 ? "feasible, ".sample : ""), \
     data using "x":(is("front") ? column("y") : NaN) with linespoints pt 7 ps 0.6 lw 2 \
        lc rgb "#d0502a" title (n_front > 0 ? sprintf("Pareto front, %d designs", n_front) : ""), \
     data using "x":(is("table1") ? column("y") : NaN) with points pt 3 ps 2.5 lw 2 \
        lc rgb "#1a1a1a" title (n_table1 > 0 ? "Table 1 vehicle" : "")
