# The stomach wall of a peristalsis run at one structure frame, coloured by the fiber rest
# length lambda (the contracting rings), seen from a fixed direction. Reads the file of
# `gisim wall-view` (the boundary triangles on the deformed positions, [m], each as a 2 x 2
# pm3d patch with its tet's lambda).
# Usage: gnuplot -e "dat='FILE.dat'; png='OUT.png'; title='...'" pipelines/peristalsis_wall.gp
#   optional: box='xmin xmax ymin ymax zmin zmax' [m] fixes the axes (to compare frames),
#             cbmin=0.5, cbmax=1 (the colour range), field_label='...' (the colour bar's label)
if (!exists("cbmin")) cbmin = 0.5
if (!exists("cbmax")) cbmax = 1.0
if (!exists("field_label")) field_label = "fiber rest length {/Symbol l} [-]"
if (!exists("box")) {
  stats dat using 1 nooutput
  box = sprintf("%.9g %.9g", STATS_min, STATS_max)
  stats dat using 2 nooutput
  box = box.sprintf(" %.9g %.9g", STATS_min, STATS_max)
  stats dat using 3 nooutput
  box = box.sprintf(" %.9g %.9g", STATS_min, STATS_max)
}
set terminal pngcairo size 800,1000 font ",11"
set output png

# Axes in cm, the box with a margin; "view equal xyz" keeps the shape (one cm is one cm on
# every axis).
b(k) = 100 * word(box, k)
span = b(2) - b(1)
span = b(4) - b(3) > span ? b(4) - b(3) : span
span = b(6) - b(5) > span ? b(6) - b(5) : span
pad = 0.04 * span
set xrange [b(1) - pad:b(2) + pad]
set yrange [b(3) - pad:b(4) + pad]
set zrange [b(5) - pad:b(6) + pad]
set view equal xyz
# From the front (looking along +y, the mid-plane's normal), tilted a little to show depth.
set view 80, 345, 0.95
set xyplane relative 0
set xlabel "x [cm]" offset 0,-1
set ylabel "y [cm]"
set zlabel "z [cm]" rotate parallel
set xtics 5 offset 0,-0.5
set ytics 5
set ztics 5
set grid x y z
set title title noenhanced offset 0,1.5 font ",13"

# lambda = 1 (relaxed) light blue-grey, so the wall stays visible on white; contracted red.
set palette defined (0.5 "#67001f", 0.65 "#b2182b", 0.8 "#ef8a62", 0.92 "#fddbc7", 1.0 "#d1e5f0")
set cbrange [cbmin:cbmax]
set cblabel field_label
set colorbox vertical user origin 0.87, 0.3 size 0.03, 0.4
# Triangle edges show the mesh while they are few; on a fine mesh they would darken it.
stats dat using 4 nooutput
edges = STATS_records / 4 <= 20000 ? "border lc rgb '#505050' lw 0.2" : "noborder"
eval "set pm3d depthorder lighting primary 0.45 specular 0.15 ".edges
unset border
set key off
splot dat using (100*$1):(100*$2):(100*$3):4 with pm3d
