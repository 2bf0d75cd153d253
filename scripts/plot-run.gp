# Paper-style figure of one run (joint 0): position desired vs actual, tracking error, inputs.
# Called by jointsim as: gnuplot -e "csv='run.csv'; png='run.png'; plot_title='...'" plot-run.gp
set terminal pngcairo size 900,1000 font "DejaVu Sans,10"
set output png
set datafile separator ","
set key autotitle columnhead
set grid
set multiplot layout 3,1 title plot_title
j0(c) = (column(2) == 0 ? column(c) : 1/0)

set ylabel "position (rad)"
plot csv using 1:(j0(3)) with lines lw 2 title "desired θ_d", \
     csv using 1:(j0(4)) with lines lw 1 dt 2 title "actual θ_a"

set ylabel "tracking error θ_a − θ_d (rad)"
plot csv using 1:(j0(6)) with lines lw 1 title "error"

set ylabel "input (N·m)"
set xlabel "time (s)"
plot csv using 1:(j0(7)) with lines title "u_{ff}", \
     csv using 1:(j0(8)) with lines title "u_{fb}", \
     csv using 1:(j0(9)) with lines lw 2 title "u"
unset multiplot
