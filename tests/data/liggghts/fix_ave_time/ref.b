# Time-averaged data for fix b
# TimeStep v_s2
20 380.5
30 625.5
40 937.167
