# Time series of a peristalsis run (Example 1): cavity volume and outflow, relative lumen area
# per section plane, and the retrograde jet speed. Columns are read by header name, so the
# solver may add or reorder columns; the files hold SI units, converted here for display only.
# Usage: gnuplot -e "dir='RUN_DIR'; out='OUT_PREFIX'" pipelines/peristalsis_plots.gp
#   writes OUT_PREFIX_volume.png, OUT_PREFIX_sections.png, OUT_PREFIX_jet.png
diag = dir."/diagnostics.csv"
sec = dir."/sections.csv"
set terminal pngcairo size 1000,650 font ",11"
set datafile separator ","
set datafile columnheaders
set grid
set key top right
set xlabel "t [s]"

# Cavity volume [mL] on the left axis, cumulative outflow [mL] on the right.
set output out."_volume.png"
set title "Cavity volume and cumulative outflow through the duodenal cap"
set ylabel "cavity volume [mL]"
set y2label "cumulative outflow [mL]"
set ytics nomirror
set y2tics
plot diag using "t_s":(1e6*column("cavity_volume_m3")) with lines lw 2 lc rgb "#1f77b4" title "cavity volume", \
     diag using "t_s":(1e6*column("outflow_m3")) axes x1y2 with lines lw 2 lc rgb "#d62728" title "outflow"
unset y2label
unset y2tics
set ytics mirror

# The planes are whatever sections.csv has: the i of every area_<i>_m2 header.
planes = system("head -n 1 '".sec."' | tr ',' '\\n' | sed -n 's/^area_\\([0-9][0-9]*\\)_m2\\r*$/\\1/p' | tr '\\n' ' '")
array A0[100]
do for [p in planes] {
  stats sec using (column("area_".p."_m2")) every ::0::0 nooutput
  A0[p+0] = STATS_max
}
set output out."_sections.png"
set title "Relative lumen area per section plane"
set ylabel "A / A(t = 0) [-]"
set key outside right top
# Line types 9..16 repeat the 8 default colours dashed, so that 14 planes stay distinguishable.
colours = "#9400d3 #009e73 #56b4e9 #e69f00 #f0e442 #0072b2 #e51e10 black"
do for [k = 1:8] { set linetype k + 8 lc rgb word(colours, k) dashtype 2 }
plot for [k = 1:words(planes)] sec using "t_s":(column("area_".word(planes, k)."_m2")/A0[word(planes, k)+0]) \
     with lines lw 2 lt k title "plane ".word(planes, k)
set key inside top right

# Peak retrograde speed: -min over the section planes of axial_min, per row (awk finds the
# columns by name), next to the fluid's max speed.
set output out."_jet.png"
set title "Retrograde jet through the sections and fluid max speed"
set ylabel "speed [cm/s]"
jet = "< awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == \"t_s\") t = i; if ($i ~ /^axial_min_[0-9]+_m_s/) c[i] } print \"t_s,retrograde_m_s\"; next } { m = \"\"; for (i in c) if (m == \"\" || $i + 0 < m) m = $i + 0; print $t \",\" (-m) }' '".sec."'"
plot jet using "t_s":(100*column("retrograde_m_s")) with lines lw 2 lc rgb "#d62728" title "-min over planes of axial min", \
     diag using "t_s":(100*column("max_speed_m_s")) with lines lw 2 lc rgb "#1f77b4" title "fluid max speed"
