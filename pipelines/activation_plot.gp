# The activation schedule of Example 1 (Table 2) in both readings of the paper's Gaussian law:
# lambda(t) per activation plane, sampled by `gisim schedule` (the solver's own rest_length, not
# a second copy of the formula here). Columns are found by header name.
# Usage: gnuplot -e "window='W.csv'; literal='L.csv'; png='OUT.png'" pipelines/activation_plot.gp
#   W.csv, L.csv: "t_s,lambda_1,...,lambda_14" of the window and the literal reading
#   optional: planes='4 5 6 7 8 9 10 11 12' (the planes drawn)
if (!exists("planes")) planes = "4 5 6 7 8 9 10 11 12"
set terminal pngcairo size 1100,900 font ",11"
set output png
set datafile separator ","
set datafile columnheaders
set grid
set xrange [0:4]
set yrange [0.45:1.03]
set xtics 0.25
set mxtics 1
set ylabel "fiber rest length {/Symbol l} [-]"
set key outside right top title "plane" noenhanced
# Nine planes: a colour ramp along the wave (fundus side blue, pylorus red), plane 12 (the
# pylorus, held) black and dashed.
colours = "#08306b #2171b5 #4eb3d3 #41ab5d #addd8e #fec44f #fe9929 #e31a1c #000000"
do for [k = 1:words(planes)] {
  dt = word(planes, k) eq "12" ? 2 : 1
  set linetype k lc rgb word(colours, (k - 1) % 9 + 1) lw 2 dashtype dt
}
# Each plane's number under its curve's minimum (the held pylorus's at the right end).
label_minima = 'unset label; do for [k = 1:words(planes)] { '.\
  'stats file using "t_s":(column("lambda_".word(planes, k))) nooutput; '.\
  'set label k word(planes, k) at (word(planes, k) eq "12" ? 3.9 : STATS_pos_min_y), STATS_min_y - 0.02 '.\
  'center front tc lt k font ",10" }'
set multiplot layout 2,1 title "Activation schedule of Example 1 (Table 2): fiber rest length per activation plane" font ",13"
set title "window reading (default): each plane contracts inside its window [t_a, t_b], r(t_a) = r(t_b) = 0.01 r_{max}"
unset xlabel
file = window
eval label_minima
plot for [k = 1:words(planes)] window using "t_s":(column("lambda_".word(planes, k))) with lines lt k \
     title word(planes, k).(word(planes, k) eq "12" ? " (pylorus)" : "")
set title "literal reading (the printed formula, {/Symbol s} = 1): r(t_a) = 0.88 r_{max}, several planes contract at once"
set xlabel "t [s]"
file = literal
eval label_minima
plot for [k = 1:words(planes)] literal using "t_s":(column("lambda_".word(planes, k))) with lines lt k \
     title word(planes, k).(word(planes, k) eq "12" ? " (pylorus)" : "")
unset multiplot
