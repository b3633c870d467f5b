# Time-averaged data for fix c
# TimeStep v_s
30 29.5
40 39.5
