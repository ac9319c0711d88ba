# One mid-plane frame of a peristalsis run: fluid speed colour map, in-plane velocity arrows
# and the deformed wall's cut with the plane (the .dat written by the solver: dataset 0 the
# fluid grid "x z u_x u_z speed" in SI units, dataset 1 the wall segments "x z").
# Usage: gnuplot -e "dat='FILE.dat'; png='OUT.png'; title='...'" pipelines/peristalsis_frame.gp
#   optional: vmax=<m/s> fixes the colour range and the arrow scale (to compare frames).
set terminal pngcairo size 1000,800 font ",11"
set output png

# Grid extent and spacing, from dataset 0's first row (nx points) and its x range.
stats dat index 0 using 1 nooutput
xmin = STATS_min
xmax = STATS_max
stats dat index 0 every :::0::0 using 1 nooutput
nx = STATS_records
dx = nx > 1 ? (xmax - xmin) / (nx - 1) : 1
stats dat index 0 using 5 nooutput
if (!exists("vmax")) vmax = STATS_max
# A fluid at rest still gets a colour range and finite arrows.
vscale = vmax > 0 ? vmax : 1

# About 25 arrows across; the longest (speed vmax) is 0.9 of the spacing between arrows [cm].
stride = nx > 25 ? int(nx / 25) : 1
arrow_cm = 0.9 * stride * 100 * dx / vscale

set title title
set size ratio -1
set autoscale fix
set xlabel "x [cm]"
set ylabel "z [cm]"
set cblabel "fluid speed [cm/s]"
set cbrange [0:100 * vscale]
set palette rgbformulae 33,13,10
set key off
plot dat index 0 using (100*$1):(100*$2):(100*$5) with image, \
     dat index 0 every stride:stride using (100*$1):(100*$2):(arrow_cm*$3):(arrow_cm*$4) \
       with vectors head size screen 0.008,20 filled lc rgb "white" lw 1, \
     dat index 1 using (100*$1):(100*$2) with lines lc rgb "black" lw 2
