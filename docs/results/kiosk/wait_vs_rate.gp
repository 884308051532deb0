set terminal pngcairo size 1100,700 font ',11' noenhanced
set output 'docs/results/kiosk/wait_vs_rate.png'
set title "mhm_sim: mean waiting time, workload kiosk (5 seeds x 24 h per point, 95 % bands)"
set xlabel 'arrival rate (requests per minute)'
set ylabel 'mean waiting time (s)'
set y2label 'abandoned (% of accepted, *)'
set ytics nomirror
set y2tics
set y2range [0:*]
set yrange [0:*]
set key top left
set grid
plot 'docs/results/kiosk/plot_fifo.dat' u 1:3:4 w filledcurves fs transparent solid 0.2 lc 1 notitle, '' u 1:2 w lp pt 7 lc 1 lw 2 title 'fifo', '' u 1:6 w l dt 2 lc 1 title 'fifo lower bound', '' u 1:5 axes x1y2 w p pt 3 ps 2 lc 1 title 'fifo abandoned %', \
  'docs/results/kiosk/plot_spt.dat' u 1:3:4 w filledcurves fs transparent solid 0.2 lc 2 notitle, '' u 1:2 w lp pt 7 lc 2 lw 2 title 'spt', '' u 1:6 w l dt 2 lc 2 title 'spt lower bound', '' u 1:5 axes x1y2 w p pt 3 ps 2 lc 2 title 'spt abandoned %'
