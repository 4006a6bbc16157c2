mode: mono
labels:
  t_th: 2
  cnt_l: 10
mapping:
  min_rho: 0.1
volume:
  z_max: 2
