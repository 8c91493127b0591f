model: drs
description: drs-centroid fitted by de (seed 1) on 114 pairs
distance: centroid
parameters:
  v0: 34.61854600771713
  alpha: 0.0770108745769889
  beta: 0.187017898547587
  lambda: 1.4872792939986061
  gamma: 2.0027499580941406
  sigma: 0.05
  a_max: 2.018594707660603
  beta2: 0.281372187816373
  s_l: 0.5397759491859029
  s_w: 0.5748032455140573
  w1: 0.02971329888844111
  w2: 0.14878241939438042
restrictions:
  edge: 1.0
  solid: 0.5
  dashed: 0.1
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
  label: drs-centroid
  optimizer: de
  seed: 1
  particles: 120
  iterations: 1200
  refine_iterations: 1000
  iterations_run: 320
  global_iterations_run: 166
  global_objective_m: 9.599076225171968
  evaluations: 53341
  converged: true
  seconds:
    global: 102.0
    refine: 538.3
  convergence_rule: best objective improved by < 1e-4 m over the last 50 iterations
  objective_m: 9.09490743088015
  train_rmse_mean_m: 9.09490743088015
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
  - 18.259459666691725
  - 18.259459666691725
  - 17.59206102449144
  - 16.36235194023072
  - 14.796626405291871
  - 13.795080752876466
  - 13.281638351528576
  - 13.281638351528576
  - 13.281638351528576
  - 13.281638351528576
  - 13.281638351528576
  - 13.281638351528576
  - 13.281638351528576
  - 13.281638351528576
  - 12.473452168111717
  - 12.347175387773142
  - 12.347175387773142
  - 11.913226700025906
  - 11.913226700025906
  - 11.913226700025906
  - 11.913226700025906
  - 11.863709560712179
  - 11.863709560712179
  - 11.863709560712179
  - 11.434644949382767
  - 11.434644949382767
  - 11.434644949382767
  - 11.434644949382767
  - 11.434644949382767
  - 11.434644949382767
  - 11.40391703285371
  - 11.19968756694252
  - 11.108029873126666
  - 11.01240859335219
  - 10.789086861624188
  - 10.789086861624188
  - 10.789086861624188
  - 10.725154181454128
  - 10.534209272987692
  - 10.481341917929967
  - 10.481341917929967
  - 10.481341917929967
  - 10.481341917929967
  - 10.481341917929967
  - 10.481341917929967
  - 10.481341917929967
  - 10.481341917929967
  - 10.481341917929967
  - 10.356282753188765
  - 10.356282753188765
  - 10.356282753188765
  - 10.356282753188765
  - 10.356282753188765
  - 10.356282753188765
  - 10.356282753188765
  - 10.356282753188765
  - 10.278963453339344
  - 10.278963453339344
  - 10.24028726860227
  - 10.24028726860227
  - 10.24028726860227
  - 10.24028726860227
  - 10.24028726860227
  - 10.24028726860227
  - 10.24028726860227
  - 10.24028726860227
  - 10.24028726860227
  - 10.118789018093354
  - 10.118789018093354
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.108360669899968
  - 10.106900773664066
  - 10.106900773664066
  - 10.106900773664066
  - 10.083147080484936
  - 10.083147080484936
  - 10.083147080484936
  - 10.083147080484936
  - 10.083147080484936
  - 9.956660950907947
  - 9.956660950907947
  - 9.956660950907947
  - 9.956660950907947
  - 9.956660950907947
  - 9.956660950907947
  - 9.956660950907947
  - 9.956660950907947
  - 9.956660950907947
  - 9.956660950907947
  - 9.956660950907947
  - 9.82305428193882
  - 9.82305428193882
  - 9.82305428193882
  - 9.82305428193882
  - 9.82305428193882
  - 9.82305428193882
  - 9.82305428193882
  - 9.82305428193882
  - 9.82305428193882
  - 9.82305428193882
  - 9.82305428193882
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.599076225171968
  - 9.591080553760717
  - 9.578437837479079
  - 9.562120521575345
  - 9.553239921826995
  - 9.544546316146382
  - 9.538585335024232
  - 9.535668264660293
  - 9.529415535112474
  - 9.491696210164308
  - 9.473517507988037
  - 9.463640203720361
  - 9.461703956857505
  - 9.45837417249968
  - 9.45498282090391
  - 9.430358420855747
  - 9.40761863600441
  - 9.394474554502738
  - 9.39281303902184
  - 9.380625441569425
  - 9.371234094591932
  - 9.354927240140759
  - 9.342186085436957
  - 9.320018148974603
  - 9.312080350167882
  - 9.308734436483881
  - 9.30260281485849
  - 9.294827987146551
  - 9.293589035003476
  - 9.29278491783435
  - 9.292584374341985
  - 9.284854893281453
  - 9.273771967854637
  - 9.266475083593738
  - 9.265869089622692
  - 9.260505922478949
  - 9.25525770262903
  - 9.248840737480059
  - 9.248707586327837
  - 9.247103153269446
  - 9.238436171705159
  - 9.231417967531764
  - 9.227741923892212
  - 9.21857906304756
  - 9.212315068906193
  - 9.20225418259383
  - 9.187578543759917
  - 9.184087855528256
  - 9.177598470974047
  - 9.171768793207821
  - 9.170790902684248
  - 9.168537818929076
  - 9.168041746774685
  - 9.167722364842335
  - 9.167085350139226
  - 9.165537283879221
  - 9.162575059565452
  - 9.160320423808614
  - 9.157701476967633
  - 9.153849843124137
  - 9.151708300545868
  - 9.146498125421404
  - 9.144110595537176
  - 9.136755874523793
  - 9.134939781993898
  - 9.129596843761194
  - 9.128674542537466
  - 9.125638501405042
  - 9.125380519222329
  - 9.125199607433949
  - 9.124931115682895
  - 9.124513963645875
  - 9.124418082984322
  - 9.124122840823016
  - 9.123987360080358
  - 9.122564672211395
  - 9.120164851748312
  - 9.118696299040282
  - 9.116818383287166
  - 9.1159142240488
  - 9.115564380805342
  - 9.115311249264257
  - 9.115082533010002
  - 9.113978025023894
  - 9.113858906493359
  - 9.112857071778036
  - 9.112680101114845
  - 9.112668454198326
  - 9.112598466808219
  - 9.111424215566272
  - 9.101373997224137
  - 9.100748143351172
  - 9.099508586876883
  - 9.09805957764568
  - 9.097716620510159
  - 9.097687035721576
  - 9.097441503161884
  - 9.097147269775324
  - 9.09697497374516
  - 9.096272418596005
  - 9.095807330275225
  - 9.09519441833496
  - 9.095181244132856
  - 9.09508650000901
  - 9.094970963316586
  - 9.094907430880154
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
  - 9.09490743088015
