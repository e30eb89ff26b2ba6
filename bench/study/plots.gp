# Plots of the run-time-against-error study (README "Run time against error").
#   gnuplot -e "dir='bench/study/results'" bench/study/plots.gp
# reads DIR/pareto.csv and DIR/restitution_vs_dt.csv, writes DIR/*.png and DIR/*.svg.
if (!exists("dir")) dir = 'bench/study/results'
set datafile separator ','
states = "mono_phi0.50_e0.99 bi_phi0.80_e0.9 bi_phi0.84_e0.9"
groups = "dt dt_discrete N sampling transient skin"
obs_list = "P_star eta_star T_star"

# Error of one run against the reference (Δt = 0.02, largest N: bias and error bar in
# quadrature) against its CPU time, one point per knob setting; the front joins the points no
# other setting beats in both.
do for [fmt in "png svg"] {
  if (fmt eq "png") { set terminal pngcairo size 1500,1000 noenhanced } else { set terminal svg size 1500,1000 noenhanced }
  set output dir.'/error_vs_cost.'.fmt
  set multiplot layout 3,3 title 'relative error of one run vs CPU seconds per run (front: Pareto)'
  set logscale xy
  set format y '%g'
  set key top right font ',8'
  do for [o in obs_list] {
    do for [s in states] {
      set title s.'  '.o
      set xlabel 'CPU s / run'
      set ylabel 'rel. error vs reference'
      plot for [g in groups] dir.'/pareto.csv' every ::1 \
             using ((strcol(1) eq s && strcol(2) eq o && strcol(3) eq g) ? $5 : 1/0):7 with points pt 7 ps 0.8 title g, \
           "< awk -F, '$1==\"".s."\" && $2==\"".o."\" && $8==1' ".dir."/pareto.csv | sort -t, -k5,5g" \
             using 5:7 with lines lw 2 lc 'black' title 'front'
    }
  }
  unset multiplot
}

# Finite-Δt restitution: relative error of 1 − e of a binary collision, mean over start phases.
unset logscale
do for [fmt in "png svg"] {
  if (fmt eq "png") { set terminal pngcairo size 1100,450 noenhanced } else { set terminal svg size 1100,450 noenhanced }
  set output dir.'/restitution_vs_dt.'.fmt
  set multiplot layout 1,2
  set logscale y
  set format y '%g'
  set xlabel 'dt / sqrt(m/k)'
  set ylabel '|relative error of 1 - e|'
  set key top left font ',9'
  do for [cal in "none discrete"] {
    set title 'restitution_calibration '.cal
    plot for [e in "0.1 0.5 0.9 0.99 0.999 0.9999"] "< grep '^".e.",.*,".cal.",' ".dir."/restitution_vs_dt.csv" \
      using 2:(abs($11) > 1e-7 ? abs($11) : 1e-7) with linespoints title 'e = '.e
  }
  unset multiplot
}
