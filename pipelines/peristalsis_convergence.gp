# Example 1's observations against the grid spacing (convergence.dat of `gisim convergence`:
# "# h_m key..." then one row per grid run, SI units; converted here for display only).
# Usage: gnuplot -e "dat='DIR/convergence.dat'; png='DIR/convergence.png'" pipelines/peristalsis_convergence.gp
set terminal pngcairo size 1400,850 font ",11"
set output png
header = system("head -n 1 '".dat."' | sed 's/^# //'")
col(name) = sum [i = 1:words(header)] (word(header, i) eq name ? i : 0)
set multiplot layout 2, 3 title "Example 1: observations vs grid spacing h (the finest grid on the left)"
set grid
set key bottom left
set xlabel "h [mm]"
set xrange [*:*] reverse
set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1
set title "minimum lumen area per plane"
set ylabel "min A/A0"
plot for [p in "6 7 8 9 10 11"] dat using (1e3*$1):(column(col("min_relative_area_plane_".p))) \
       with linespoints lw 2 pt 7 title "plane ".p
set title "ring speed along the centerline"
set ylabel "speed [cm/s]"
plot dat using (1e3*$1):(100*column(col("ring_speed_m_s"))) with linespoints lw 2 pt 7 title "measured"
set title "peak retrograde speed"
plot dat using (1e3*$1):(100*column(col("peak_ring_retrograde_speed_m_s"))) with linespoints lw 2 pt 7 title "mean at the ring", \
     dat using (1e3*$1):(100*column(col("peak_section_retrograde_speed_m_s"))) with linespoints lw 2 pt 7 title "fastest through a section"
set title "outflow through the pylorus by the end"
set ylabel "outflow [mL]"
plot dat using (1e3*$1):(1e6*column(col("outflow_m3"))) with linespoints lw 2 pt 7 notitle
set title "errors that shrink with h"
set ylabel "relative error"
set logscale y
plot dat using (1e3*$1):(column(col("max_volume_balance_error"))) with linespoints lw 2 pt 7 title "max volume balance error", \
     dat using (1e3*$1):(column(col("ring_flux_error"))) with linespoints lw 2 pt 7 title "ring-flux balance", \
     dat using (1e3*$1):(column(col("numerical_to_viscous_dissipation"))) with linespoints lw 2 pt 7 title "numerical / viscous dissipation"
unset logscale y
set title "wall: local volume change"
set ylabel "max P99 |J - 1|"
plot dat using (1e3*$1):(column(col("J_deviation_p99_max"))) with linespoints lw 2 pt 7 notitle
unset multiplot
