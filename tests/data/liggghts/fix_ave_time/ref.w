# Time-averaged data for fix w
# TimeStep v_s v_s2 v_s
10 8 66.6667 10
20 13 196.667 20
30 23 556.667 30
40 33 1116.67 40
