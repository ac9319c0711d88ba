# Section view of a stomach-geom mesh in its symmetry plane y = 0 (or its bend plane), drawn from <name>_midplane.csv.
# Usage: gnuplot -e "csv='results/geometry/stomach_midplane.csv'; png='out.png'; title='...'" pipelines/midplane.gp
set terminal pngcairo size 900,1000 font ",11"
set output png
set datafile separator ","
set size ratio -1
set title title noenhanced
# An imported stomach has no symmetry plane: its CSV is cut by the centerline's bend plane, in
# that plane's (along, across) axes (header u0,v0,...).
bend = system(sprintf("head -1 %s | grep -c u0", csv)) + 0
set xlabel (bend ? "u, along the bend plane [m]" : "x [m]")
set ylabel (bend ? "v, across it [m]" : "z [m]")
set key outside right top
set grid
seg(name) = sprintf("< awk -F, '$1 == \"%s\"' %s", name, csv)
plot seg("cavity")          using 2:3:($4-$2):($5-$3) with vectors nohead lw 2 lc rgb "#1f77b4" title "cavity wall", \
     seg("CM_LM_interface") using 2:3:($4-$2):($5-$3) with vectors nohead lw 1 lc rgb "#2ca02c" title "CM / LM interface", \
     seg("outer")           using 2:3:($4-$2):($5-$3) with vectors nohead lw 2 lc rgb "#d62728" title "outer (LM) surface", \
     seg("esophagus_lumen") using 2:3:($4-$2):($5-$3) with vectors nohead lw 2 lc rgb "#9467bd" title "esophageal lumen", \
     seg("esophagus_outer") using 2:3:($4-$2):($5-$3) with vectors nohead lw 2 lc rgb "#8c564b" title "esophagus outer", \
     seg("duodenal_end")    using 2:3:($4-$2):($5-$3) with vectors nohead lw 1 lc rgb "#7f7f7f" title "duodenal end"
