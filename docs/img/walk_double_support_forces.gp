# Both feet's ground reactions over one gait cycle (two steps) of
# scenarios/walk_double_support.yaml (docs/WALKING.md, "Double support"):
#   biped walk scenarios/walk_double_support.yaml --out DIR
#   gnuplot -e "run='DIR/run.csv'; t0=16.943298697; t1=18.646026074" docs/img/walk_double_support_forces.gp
# (t0, t1: steps 20 and 21's start and the end of 21, steps.csv t_start).
# run.csv: grf_* is the stance foot's in single support and the rear foot's in double
# support, front_grf_* the front foot's (0 in single support). The foot that is the
# stance foot of the even steps is foot A.
if (!exists("run")) run = 'run.csv'
if (!exists("out")) out = 'walk_double_support_forces.png'
set terminal pngcairo size 900,640 font ",11"
set output out
set datafile separator ','
set datafile columnheaders
even(c) = int(column("step")) % 2 == 0
inwin = "(column('t') >= t0 && column('t') <= t1)"
fa(k) = even(0) ? column("grf_".k) : column("front_grf_".k)
fb(k) = even(0) ? column("front_grf_".k) : column("grf_".k)
ratio(x, y) = y > 1e-9 ? abs(x) / y : NaN
ds(top) = column("double_support") > 0.5 ? top : NaN
set multiplot layout 2,1 title "walk\\_double\\_support.yaml (paper uncertainty, hybrid SMC): both feet over two steps"
set grid
set xrange [0:t1 - t0]
set ylabel "normal force F_y (N)"
set yrange [-20:750]
set key top center horizontal
plot run using ($1 - t0):(@inwin ? ds(750) : NaN) with filledcurves y1=-20 fc rgb '#e8e8e8' title 'double support', \
     '' using ($1 - t0):(@inwin ? fa("y") : NaN) with lines lw 2 lc rgb '#1f4e9e' title 'foot A', \
     '' using ($1 - t0):(@inwin ? fb("y") : NaN) with lines lw 2 lc rgb '#c0392b' title 'foot B', \
     0 with lines lc rgb 'black' notitle
set xlabel "time from the start of step 20 (s)"
set ylabel "|F_x| / F_y"
set yrange [0:0.9]
plot run using ($1 - t0):(@inwin ? ds(0.9) : NaN) with filledcurves y1=0 fc rgb '#e8e8e8' title 'double support', \
     '' using ($1 - t0):(@inwin ? ratio(fa("x"), fa("y")) : NaN) with lines lw 2 lc rgb '#1f4e9e' title 'foot A', \
     '' using ($1 - t0):(@inwin ? ratio(fb("x"), fb("y")) : NaN) with lines lw 2 lc rgb '#c0392b' title 'foot B', \
     0.7 with lines dt 2 lc rgb 'black' title 'mu = 0.7'
unset multiplot
