# Paper-style figure of one run: position desired vs actual, tracking error, inputs; one curve
# per joint (the CSV has one row per joint per tick, joints in order: joint j is every
# joints-th row from row j).
# Called by jointsim as:
#   gnuplot -e "csv='run.csv'; png='run.png'; plot_title='...'; joints=2" plot-run.gp
# (joints defaults to 1; installed as share/jointd/plot-run.gp).
if (!exists("joints")) joints = 1
set terminal pngcairo size 900,1000 font "DejaVu Sans,10"
set output png
set datafile separator ","
set key autotitle columnhead
set grid
set multiplot layout 3,1 title plot_title
name(what, j) = (joints > 1 ? sprintf("%s, joint %d", what, j) : what)

set ylabel "position (rad)"
plot for [j=0:joints-1] csv every joints::j using 1:3 with lines lw 2 lc j+1 title name("desired θ_d", j), \
     for [j=0:joints-1] csv every joints::j using 1:4 with lines lw 1 dt 2 lc j+1 title name("actual θ_a", j)

set ylabel "tracking error θ_a − θ_d (rad)"
plot for [j=0:joints-1] csv every joints::j using 1:6 with lines lw 1 lc j+1 title name("error", j)

set ylabel "input (N·m)"
set xlabel "time (s)"
plot for [j=0:joints-1] csv every joints::j using 1:7 with lines dt 2 lc j+1 title name("u_{ff}", j), \
     for [j=0:joints-1] csv every joints::j using 1:8 with lines dt 3 lc j+1 title name("u_{fb}", j), \
     for [j=0:joints-1] csv every joints::j using 1:9 with lines lw 2 lc j+1 title name("u", j)
unset multiplot
