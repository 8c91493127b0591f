model: idm
description: idm fitted by pso (seed 2) on 114 pairs
parameters:
  v0: 34.679984499329365
  a_max: 0.8505430726062478
  b: 2.2926559102700526
  s0: 8.0
  T: 0.7039025570495592
  delta: 8.0
guards:
  interaction_range: 150.0
  max_heading_difference: 90.0
  k_min: 0.5
  c_min: 0.05
  restriction_range: 10.0
  lane_change_lateral_speed: 0.5
  leader_lateral_tolerance: 1.8
  v_cap: 50.0
  field_max: 1.0e+300
  accel_saturation: 50.0
  exponent_clip: 700.0
  level_thresholds:
  - -1.5
  - -3.0
  - -6.0
fit:
  label: idm
  optimizer: pso
  seed: 2
  particles: 40
  iterations: 300
  iterations_run: 300
  evaluations: 12080
  converged: true
  convergence_rule: best objective improved by < 1e-4 m over the last 50 iterations
  objective_m: 10.471545581785865
  train_rmse_mean_m: 10.471545581785865
  train_collisions: 0
  standby_swaps: 0
  train_fraction: 0.8
  split_seed: 0
  n_train: 114
  n_test: 29
  data:
  - ../shared/data/fhwa_stol_pairs
  excluded:
  - 'CAV/run-1-veh-68-pair-8: fewer than 50 steps (after any split) (excluded, 43
    steps)'
  - 'CAV/run-1-veh-9-pair-6: fewer than 50 steps (after any split) (excluded, 36 steps)'
  - 'CAV/run-11-veh-30-pair-1498: fewer than 50 steps (after any split) (excluded,
    26 steps)'
  - 'CAV/run-11-veh-32-pair-1495: fewer than 50 steps (after any split) (excluded,
    33 steps)'
  - 'CAV/run-11-veh-36-pair-1496: fewer than 50 steps (after any split) (excluded,
    25 steps)'
  - 'CAV/run-20-veh-2-pair-2049: fewer than 50 steps (after any split) (excluded,
    37 steps)'
  - 'CAV/run-21-veh-88-pair-2171: fewer than 50 steps (after any split) (excluded,
    35 steps)'
  - 'CAV/run-3-veh-53-pair-219: fewer than 50 steps (after any split) (excluded, 49
    steps)'
  - 'CAV/run-7-veh-84-pair-429: fewer than 50 steps (after any split) (excluded, 46
    steps)'
  - 'CAV/run-8-veh-206-pair-643: fewer than 50 steps (after any split) (excluded,
    14 steps)'
  - 'CAV/run-8-veh-209-pair-645: fewer than 50 steps (after any split) (excluded,
    46 steps)'
  - 'CAV/run-8-veh-6-pair-636: fewer than 50 steps (after any split) (excluded, 44
    steps)'
  - 'HV/run-1-veh-9-pair-111: fewer than 50 steps (after any split) (excluded, 30
    steps)'
  - 'HV/run-11-veh-36-pair-1502: fewer than 50 steps (after any split) (excluded,
    33 steps)'
  - 'HV/run-18-veh-11-pair-1651: fewer than 50 steps (after any split) (excluded,
    21 steps)'
  - 'HV/run-18-veh-17-pair-1634: fewer than 50 steps (after any split) (excluded,
    30 steps)'
  - 'HV/run-18-veh-32-pair-1715: fewer than 50 steps (after any split) (excluded,
    44 steps)'
  - 'HV/run-18-veh-4-pair-1656: fewer than 50 steps (after any split) (excluded, 16
    steps)'
  - 'HV/run-19-veh-48-pair-1926: fewer than 50 steps (after any split) (excluded,
    26 steps)'
  - 'HV/run-19-veh-55-pair-2023: fewer than 50 steps (after any split) (excluded,
    33 steps)'
  - 'HV/run-19-veh-78-pair-1858: fewer than 50 steps (after any split) (excluded,
    19 steps)'
  - 'HV/run-19-veh-78-pair-1936: fewer than 50 steps (after any split) (excluded,
    11 steps)'
  - 'HV/run-20-veh-2-pair-2040: fewer than 50 steps (after any split) (excluded, 14
    steps)'
  - 'HV/run-20-veh-2-pair-2044: fewer than 50 steps (after any split) (excluded, 15
    steps)'
  - 'HV/run-20-veh-4-pair-2035: fewer than 50 steps (after any split) (excluded, 28
    steps)'
  - 'HV/run-21-veh-17-pair-2148: fewer than 50 steps (after any split) (excluded,
    33 steps)'
  - 'HV/run-21-veh-71-pair-2293: fewer than 50 steps (after any split) (excluded,
    32 steps)'
  - 'HV/run-21-veh-88-pair-2235: fewer than 50 steps (after any split) (excluded,
    32 steps)'
  - 'HV/run-21-veh-88-pair-2274: fewer than 50 steps (after any split) (excluded,
    19 steps)'
  - 'HV/run-3-veh-31-pair-187: fewer than 50 steps (after any split) (excluded, 28
    steps)'
  - 'HV/run-3-veh-35-pair-206: fewer than 50 steps (after any split) (excluded, 33
    steps)'
  - 'HV/run-3-veh-35-pair-266: fewer than 50 steps (after any split) (excluded, 18
    steps)'
  - 'HV/run-3-veh-53-pair-339: fewer than 50 steps (after any split) (excluded, 28
    steps)'
  - 'HV/run-3-veh-71-pair-288: fewer than 50 steps (after any split) (excluded, 32
    steps)'
  - 'HV/run-3-veh-71-pair-307: fewer than 50 steps (after any split) (excluded, 34
    steps)'
  - 'HV/run-3-veh-83-pair-317: fewer than 50 steps (after any split) (excluded, 15
    steps)'
  - 'HV/run-3-veh-83-pair-353: fewer than 50 steps (after any split) (excluded, 30
    steps)'
  - 'HV/run-7-veh-21-pair-417: fewer than 50 steps (after any split) (excluded, 26
    steps)'
  - 'HV/run-7-veh-84-pair-559: fewer than 50 steps (after any split) (excluded, 45
    steps)'
  - 'HV/run-8-veh-150-pair-615: fewer than 50 steps (after any split) (excluded, 34
    steps)'
  - 'HV/run-8-veh-180-pair-1089: fewer than 50 steps (after any split) (excluded,
    13 steps)'
  - 'HV/run-8-veh-180-pair-1099: fewer than 50 steps (after any split) (excluded,
    37 steps)'
  - 'HV/run-8-veh-6-pair-658: fewer than 50 steps (after any split) (excluded, 22
    steps)'
  - 'HV/run-8-veh-60-pair-1144: fewer than 50 steps (after any split) (excluded, 14
    steps)'
  - 'HV/run-8-veh-60-pair-1160: fewer than 50 steps (after any split) (excluded, 46
    steps)'
  train_pairs:
  - CAV/run-1-veh-16-pair-7
  - CAV/run-1-veh-77-pair-9
  - CAV/run-11-veh-105-pair-1497
  - CAV/run-18-veh-11-pair-1667
  - CAV/run-18-veh-17-pair-1668
  - CAV/run-18-veh-32-pair-1670
  - CAV/run-18-veh-4-pair-1669
  - CAV/run-19-veh-48-pair-1862
  - CAV/run-19-veh-51-pair-1860
  - CAV/run-19-veh-55-pair-1861
  - CAV/run-19-veh-78-pair-1863
  - CAV/run-20-veh-30-pair-2052
  - CAV/run-20-veh-34-pair-2051
  - CAV/run-20-veh-49-pair-2053
  - CAV/run-21-veh-17-pair-2168
  - CAV/run-21-veh-3-pair-2173
  - CAV/run-21-veh-39-pair-2169
  - CAV/run-21-veh-48-pair-2170
  - CAV/run-21-veh-71-pair-2172
  - CAV/run-3-veh-31-pair-220
  - CAV/run-3-veh-35-pair-222
  - CAV/run-3-veh-68-pair-223
  - CAV/run-3-veh-71-pair-224
  - CAV/run-3-veh-83-pair-225
  - CAV/run-7-veh-21-pair-424
  - CAV/run-7-veh-41-pair-425
  - CAV/run-7-veh-44-pair-427
  - CAV/run-7-veh-69-pair-426
  - CAV/run-8-veh-60-pair-638
  - CAV/run-8-veh-61-pair-637
  - CAV/run-9-veh-64-pair-1393
  - HV/run-1-veh-16-pair-18
  - HV/run-1-veh-68-pair-32
  - HV/run-1-veh-77-pair-134
  - HV/run-1-veh-77-pair-136
  - HV/run-1-veh-77-pair-58
  - HV/run-1-veh-9-pair-11
  - HV/run-1-veh-9-pair-63
  - HV/run-1-veh-9-pair-82
  - HV/run-11-veh-105-pair-1612
  - HV/run-11-veh-30-pair-1479
  - HV/run-11-veh-30-pair-1493
  - HV/run-11-veh-30-pair-1504
  - HV/run-11-veh-30-pair-1590
  - HV/run-11-veh-32-pair-1501
  - HV/run-18-veh-17-pair-1648
  - HV/run-18-veh-17-pair-1660
  - HV/run-18-veh-17-pair-1696
  - HV/run-18-veh-17-pair-1736
  - HV/run-18-veh-4-pair-1662
  - HV/run-18-veh-4-pair-1671
  - HV/run-18-veh-4-pair-1719
  - HV/run-19-veh-48-pair-1886
  - HV/run-19-veh-48-pair-1912
  - HV/run-19-veh-48-pair-1953
  - HV/run-19-veh-48-pair-1968
  - HV/run-19-veh-51-pair-1916
  - HV/run-19-veh-51-pair-1979
  - HV/run-19-veh-55-pair-1918
  - HV/run-19-veh-55-pair-1943
  - HV/run-19-veh-78-pair-1967
  - HV/run-19-veh-78-pair-1998
  - HV/run-20-veh-30-pair-2103
  - HV/run-20-veh-34-pair-2102
  - HV/run-20-veh-49-pair-2046
  - HV/run-21-veh-17-pair-2184
  - HV/run-21-veh-3-pair-2218
  - HV/run-21-veh-39-pair-2165
  - HV/run-21-veh-48-pair-2155
  - HV/run-21-veh-71-pair-2143
  - HV/run-21-veh-71-pair-2234
  - HV/run-21-veh-88-pair-2142
  - HV/run-3-veh-31-pair-207
  - HV/run-3-veh-35-pair-199
  - HV/run-3-veh-53-pair-198
  - HV/run-3-veh-53-pair-208
  - HV/run-3-veh-53-pair-261
  - HV/run-3-veh-68-pair-232
  - HV/run-3-veh-68-pair-286
  - HV/run-3-veh-68-pair-357
  - HV/run-3-veh-71-pair-218
  - HV/run-3-veh-71-pair-297
  - HV/run-3-veh-71-pair-356
  - HV/run-3-veh-83-pair-325
  - HV/run-7-veh-21-pair-433
  - HV/run-7-veh-21-pair-477
  - HV/run-7-veh-41-pair-436
  - HV/run-7-veh-41-pair-450
  - HV/run-7-veh-41-pair-500
  - HV/run-7-veh-44-pair-475
  - HV/run-7-veh-44-pair-487
  - HV/run-7-veh-44-pair-508
  - HV/run-7-veh-44-pair-563
  - HV/run-7-veh-49-pair-440
  - HV/run-7-veh-69-pair-480
  - HV/run-7-veh-69-pair-492
  - HV/run-7-veh-69-pair-506
  - HV/run-7-veh-78-pair-482
  - HV/run-7-veh-78-pair-568
  - HV/run-7-veh-84-pair-545
  - HV/run-7-veh-84-pair-564
  - HV/run-8-veh-150-pair-1174
  - HV/run-8-veh-150-pair-940
  - HV/run-8-veh-150-pair-973
  - HV/run-8-veh-180-pair-1141
  - HV/run-8-veh-206-pair-1091
  - HV/run-8-veh-206-pair-1104
  - HV/run-8-veh-209-pair-1097
  - HV/run-8-veh-209-pair-1151
  - HV/run-8-veh-60-pair-789
  - HV/run-8-veh-60-pair-805
  - HV/run-8-veh-61-pair-652
  - HV/run-8-veh-61-pair-790
  - HV/run-9-veh-64-pair-1412
  trace:
  - 11.08704582763331
  - 10.763799674817141
  - 10.74021459104624
  - 10.74021459104624
  - 10.74021459104624
  - 10.665026154609087
  - 10.665026154609087
  - 10.660709183064645
  - 10.660709183064645
  - 10.606025041167644
  - 10.606025041167644
  - 10.606025041167644
  - 10.606025041167644
  - 10.602174893035219
  - 10.602174893035219
  - 10.532814398078859
  - 10.532814398078859
  - 10.524277679498827
  - 10.524277679498827
  - 10.524277679498827
  - 10.524277679498827
  - 10.524277679498827
  - 10.524277679498827
  - 10.524277679498827
  - 10.524277679498827
  - 10.524277679498827
  - 10.515925229358901
  - 10.515925229358901
  - 10.515925229358901
  - 10.515925229358901
  - 10.50829683175055
  - 10.50829683175055
  - 10.50829683175055
  - 10.505119155158392
  - 10.505119155158392
  - 10.488641187913883
  - 10.488641187913883
  - 10.488641187913883
  - 10.488641187913883
  - 10.488641187913883
  - 10.488641187913883
  - 10.488641187913883
  - 10.488641187913883
  - 10.488641187913883
  - 10.48633684020652
  - 10.479184712964106
  - 10.479184712964106
  - 10.479184712964106
  - 10.479184712964106
  - 10.479184712964106
  - 10.479184712964106
  - 10.479184712964106
  - 10.479184712964106
  - 10.479184712964106
  - 10.479184712964106
  - 10.479184712964106
  - 10.479184712964106
  - 10.479184712964106
  - 10.478662839708788
  - 10.478662839708788
  - 10.478662839708788
  - 10.478662839708788
  - 10.478662839708788
  - 10.478662839708788
  - 10.478662839708788
  - 10.478662839708788
  - 10.478662839708788
  - 10.475552857279725
  - 10.475552857279725
  - 10.475552857279725
  - 10.475552857279725
  - 10.47394525726926
  - 10.47394525726926
  - 10.473586175074328
  - 10.473586175074328
  - 10.473586175074328
  - 10.473586175074328
  - 10.473586175074328
  - 10.473586175074328
  - 10.473586175074328
  - 10.473586175074328
  - 10.473586175074328
  - 10.473586175074328
  - 10.472887881768484
  - 10.472887881768484
  - 10.472887881768484
  - 10.472887881768484
  - 10.47269128452166
  - 10.47269128452166
  - 10.47269128452166
  - 10.47269128452166
  - 10.472673906515176
  - 10.472673906515176
  - 10.472673906515176
  - 10.472673906515176
  - 10.471973458657795
  - 10.471973458657795
  - 10.471973458657795
  - 10.471973458657795
  - 10.471973458657795
  - 10.471973458657795
  - 10.47197128254611
  - 10.47197128254611
  - 10.47197128254611
  - 10.47197128254611
  - 10.47197128254611
  - 10.47197128254611
  - 10.47197128254611
  - 10.47197128254611
  - 10.471906069989
  - 10.47159988973397
  - 10.47159988973397
  - 10.47159988973397
  - 10.47159988973397
  - 10.47159988973397
  - 10.47159988973397
  - 10.47159988973397
  - 10.47159988973397
  - 10.47159988973397
  - 10.47159988973397
  - 10.47159988973397
  - 10.47159988973397
  - 10.471594928085443
  - 10.471594928085443
  - 10.471594928085443
  - 10.471593511041696
  - 10.471593511041696
  - 10.471576296764674
  - 10.471576296764674
  - 10.471551148746427
  - 10.471551148746427
  - 10.471551148746427
  - 10.471551148746427
  - 10.471551148746427
  - 10.471551148746427
  - 10.471551148746427
  - 10.471551148746427
  - 10.471551148746427
  - 10.471550695655994
  - 10.471550695655994
  - 10.471550695655994
  - 10.47154997165237
  - 10.47154997165237
  - 10.47154997165237
  - 10.47154997165237
  - 10.47154997165237
  - 10.47154997165237
  - 10.471549838286506
  - 10.471549838286506
  - 10.471549838286506
  - 10.471549838286506
  - 10.471549838286506
  - 10.471549838286506
  - 10.471549838286506
  - 10.471549838286506
  - 10.47154733997105
  - 10.47154733997105
  - 10.471546857558648
  - 10.471546857558648
  - 10.471546857558648
  - 10.471546857558648
  - 10.471546857558648
  - 10.471546857558648
  - 10.471546857558648
  - 10.471546857558648
  - 10.471546661925508
  - 10.471546661925508
  - 10.471546560624049
  - 10.471546560624049
  - 10.47154624882008
  - 10.47154624882008
  - 10.471546211442382
  - 10.471546211442382
  - 10.471546211442382
  - 10.4715457804033
  - 10.4715457804033
  - 10.4715457804033
  - 10.471545672542842
  - 10.471545672542842
  - 10.471545672542842
  - 10.471545640869918
  - 10.471545640869918
  - 10.471545640869918
  - 10.471545640869918
  - 10.471545640869918
  - 10.471545640869918
  - 10.471545640869918
  - 10.47154562937867
  - 10.47154562937867
  - 10.471545601034975
  - 10.47154558389062
  - 10.47154558389062
  - 10.47154558389062
  - 10.47154558389062
  - 10.47154558389062
  - 10.47154558389062
  - 10.47154558389062
  - 10.47154558389062
  - 10.47154558389062
  - 10.47154558389062
  - 10.471545583265634
  - 10.471545583265634
  - 10.471545583265634
  - 10.471545583101866
  - 10.471545582869695
  - 10.471545582869695
  - 10.471545582869695
  - 10.471545582356185
  - 10.471545582356185
  - 10.471545582144483
  - 10.471545582144483
  - 10.471545582144483
  - 10.471545582144483
  - 10.471545582144483
  - 10.471545581871576
  - 10.471545581871576
  - 10.471545581871576
  - 10.471545581871576
  - 10.471545581865653
  - 10.471545581865653
  - 10.471545581865653
  - 10.471545581865653
  - 10.471545581827167
  - 10.471545581813759
  - 10.471545581801026
  - 10.471545581792743
  - 10.47154558179166
  - 10.47154558179166
  - 10.471545581788483
  - 10.471545581788483
  - 10.47154558178835
  - 10.471545581787074
  - 10.471545581786827
  - 10.471545581786666
  - 10.471545581786666
  - 10.471545581786666
  - 10.471545581786392
  - 10.471545581786392
  - 10.471545581786392
  - 10.471545581786087
  - 10.471545581786087
  - 10.471545581786087
  - 10.471545581786087
  - 10.471545581786087
  - 10.471545581786087
  - 10.471545581786087
  - 10.47154558178605
  - 10.471545581785975
  - 10.471545581785975
  - 10.471545581785975
  - 10.471545581785975
  - 10.471545581785975
  - 10.471545581785975
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785971
  - 10.471545581785957
  - 10.471545581785934
  - 10.471545581785934
  - 10.471545581785934
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
  - 10.471545581785865
