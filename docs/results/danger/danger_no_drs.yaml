model: drs
description: drs-clearance-safe+conflict_point fitted to 5 multi-lane scenes and car-following
  pairs by pso (seed 0)
distance: clearance
safety:
  term: stopping_point
  deceleration: 3.4
  margin: 2.0
  relaxation_time: 0.5
interaction:
  variant: conflict_point
  tau: 0.0
  delta: 0.05
  t_p: 3.325042569272984
danger:
  feature_set: no_drs
  horizon_s: 2.0
  levels_from: probability
  thresholds:
  - 0.11
  - 0.22
  - 0.34
  intercept: -5.3240441844730135
  features:
    inverse_ttc:
      knots:
      - 0.0
      - 0.03783464081086036
      - 0.0824907235621523
      - 0.14292059148243907
      - 0.34368059714215254
      - 0.6663257478987198
      slopes:
      - 0.0
      - 4.795175050850339
      - 3.1310382411800846
      - 3.8441808032401945
      - 9.414515812809155
    drac:
      knots:
      - 0.0
      - 0.02879623970953012
      - 0.119007839981692
      - 0.34256714605096794
      - 1.4030201675314296
      - 3.336639319425454
      slopes:
      - 0.0
      - 1.7221952071647857
      - 0.9956616275952521
      - 0.06126215098702692
      - 0.41575499944264893
    inverse_thw:
      knots:
      - 0.0
      - 0.4729531347946563
      - 0.688040321942133
      - 0.822958613942985
      - 0.9445576433248689
      - 1.2487681143939446
      - 10.0
      slopes:
      - 0.0
      - 0.0
      - 1.2813106209367693
      - 2.398541837549395
      - 0.13405666818212453
      - 0.019101606988271874
    leader_braking:
      knots:
      - -3.41
      - -0.0
      - 0.252
      - 0.632
      - 1.164
      - 2.654
      - 6.742
      slopes:
      - 0.0
      - 0.0
      - 0.0
      - 0.05214239470737692
      - 0.71815367849547
      - 0.7242141465813771
    speed:
      knots:
      - 0.0
      - 17.027
      - 26.700000762939453
      - 29.351
      - 31.136
      - 34.35628999999998
      - 45.135
      slopes:
      - 0.14735844179482926
      - -0.06494848517543282
      - 0.2370476388109468
      - 0.08115890188005728
      - -0.07939272122130267
      - 0.03301061101922927
    braking:
      knots:
      - -3.41
      - -0.0
      - 0.34
      - 0.756
      - 1.3
      - 2.454289977874735
      - 2.998
      slopes:
      - 0.0
      - 0.0
      - 0.0
      - 0.0
      - 0.37860316276032036
      - 1.141064876187512
parameters:
  v0: 23.89067078632761
  alpha: 0.2145828302836787
  beta: 0.5291384134916253
  lambda: 0.359659127635454
  gamma: 0.3769689553962061
  sigma: 1.1257724445662263
  a_max: 0.10059525107068959
  beta2: 2.4420229324790412
  s_l: 8.613379277771111e-06
  s_w: 0.7998319959324987
  w1: 0.04284539837098473
  w2: 1.9980331273477594
restrictions:
  edge: 0.01
  solid: 0.01001601153219012
  dashed: 0.001
guards:
  interaction_range: 150.0
  max_field_sources: 48
  max_heading_difference: 180.0
  leader_heading_tolerance: 30.0
  k_min: 0.5
  c_min: 0.05
  restriction_range: 10.0
  lane_change_lateral_speed: 0.5
  leader_lateral_tolerance: 1.8
  v_cap: 50.0
  field_max: 1.0e+300
  accel_min: -9.0
  accel_max: 4.0
  exponent_clip: 700.0
  level_thresholds:
  - -2.6
  - -3.8
  - -5.2
fit:
  label: drs-clearance-safe+conflict_point
  kind: scene+pairs
  optimizer: pso
  seed: 0
  particles: 40
  iterations: 150
  objective_relative: 2.929893024642073
  converged: false
  seconds: 778.6
  window_s: 15.0
  test_fraction: 0.2
  split_seed: 0
  frame_step_s: 1.0
  scenes:
  - source: bags/sumo_highway
    train_frames: 150
    test_frames: 30
    train:
      rmse: 1.0064809677844744
      rmse_lon: 1.0003461881141296
      rmse_lat: 0.11095693956622459
      corr_lon: 0.6068214630300952
      corr_lat: -0.06752003630429895
      samples: 4521
    test:
      rmse: 1.059338886543753
      rmse_lon: 1.0539824399429685
      rmse_lat: 0.10639498501163124
      corr_lon: 0.22938132630372954
      corr_lat: -0.005359217511575206
      samples: 770
  - source: scenarios/highway_eidm_sl2015/tracks.csv.gz
    train_frames: 136
    test_frames: 45
    train:
      rmse: 1.399932000258866
      rmse_lon: 1.3423319117157124
      rmse_lat: 0.39743508166545916
      corr_lon: 0.33500448477017897
      corr_lat: 0.02542810664260875
      samples: 4472
    test:
      rmse: 1.2796276320998485
      rmse_lon: 1.2475561498739067
      rmse_lat: 0.2846937472886601
      corr_lon: 0.4729574831763426
      corr_lat: -0.00776495672684123
      samples: 1384
  - source: scenarios/highway_krauss_dense/tracks.csv.gz
    train_frames: 136
    test_frames: 45
    train:
      rmse: 0.8221873063338421
      rmse_lon: 0.7851880399137792
      rmse_lat: 0.24386821989110533
      corr_lon: 0.32117153610291044
      corr_lat: -0.007924295811070091
      samples: 5006
    test:
      rmse: 0.991418348850396
      rmse_lon: 0.9806253588679427
      rmse_lat: 0.1458912196890698
      corr_lon: 0.018305382581142064
      corr_lat: 0.006585532326766617
      samples: 1467
  - source: scenarios/merge/tracks.csv.gz
    train_frames: 136
    test_frames: 45
    train:
      rmse: 0.6267717306208159
      rmse_lon: 0.5780001367270203
      rmse_lat: 0.2424018239390095
      corr_lon: 0.42702952218887863
      corr_lat: 0.011829519047562955
      samples: 6199
    test:
      rmse: 0.7950937831374285
      rmse_lon: 0.7554911936530594
      rmse_lat: 0.24780472210283563
      corr_lon: 0.323373563587947
      corr_lat: 0.035244894166243906
      samples: 2123
  - source: scenarios/intersection_krauss/tracks.csv.gz
    train_frames: 300
    test_frames: 61
    train:
      rmse: 1.7622280581470937
      rmse_lon: 1.7094319310584922
      rmse_lat: 0.4281240497782284
      corr_lon: 0.2413859396177129
      corr_lat: 0.04919271640461197
      samples: 6970
    test:
      rmse: 1.8026572838236874
      rmse_lon: 1.722013129866721
      rmse_lat: 0.5331454430914837
      corr_lon: 0.2944034335752055
      corr_lat: 0.03667425010086081
      samples: 1291
  train_frames: 858
  test_frames: 226
  train:
    rmse: 1.2255902634981233
    rmse_lon: 1.1843283730483387
    rmse_lat: 0.3153375949265714
    corr_lon: 0.34964218253125134
    corr_lat: 0.02122450702540046
    samples: 27168
  test:
    rmse: 1.1987646957508293
    rmse_lon: 1.1596211109602548
    rmse_lat: 0.30383494663037536
    corr_lon: 0.28322242106581735
    corr_lat: 0.02267639391838386
    samples: 7035
  on_bounds:
    restrictions.edge: lower
    restrictions.dashed: lower
    interaction.tau: lower
    interaction.delta: lower
  restrictions_fixed: []
  train_pairs:
  - ngsim/1003-996
  - ngsim/101-92
  - ngsim/1014-1003
  - ngsim/1026-1014
  - ngsim/1073-1057
  - ngsim/1088-1083
  - ngsim/1092-1080
  - ngsim/1110-1098
  - ngsim/1115-1095
  - ngsim/113-101
  - ngsim/1130-1123
  - ngsim/1135-1128
  - ngsim/1147-1135
  - ngsim/116-112
  - ngsim/1161-1154
  - ngsim/1165-1157
  - ngsim/1169-1165
  - ngsim/1175-1167#2
  - ngsim/1180-1175
  - ngsim/1195-1181
  - ngsim/120-113
  - ngsim/121-108
  - ngsim/1211-1197
  - ngsim/1217-1195
  - ngsim/1221-1220
  - ngsim/1231-1228
  - ngsim/1238-1231
  - ngsim/125-120
  - ngsim/1261-1257
  - ngsim/1268-1262
  - ngsim/1274-1268
  - ngsim/1305-1291
  - ngsim/1314-1309
  - ngsim/1338-1333
  - ngsim/1350-1346#0
  - ngsim/1350-1346#2
  - ngsim/1358-1355
  - ngsim/1400-1414
  - ngsim/1410-1386
  - ngsim/144-121
  - ngsim/1477-1466
  - ngsim/1577-1565
  - ngsim/166-158
  - ngsim/182-166
  - ngsim/191-182
  - ngsim/1950-1944
  - ngsim/1972-1962
  - ngsim/1976-1977
  - ngsim/2033-2024
  - ngsim/206-204
  - ngsim/2157-2153
  - ngsim/2170-2157
  - ngsim/2179-2170
  - ngsim/2185-2175
  - ngsim/2189-2185
  - ngsim/2198-2192
  - ngsim/224-212
  - ngsim/2253-2243
  - ngsim/2322-2313
  - ngsim/233-218
  - ngsim/2337-2322
  - ngsim/243-236
  - ngsim/244-240
  - ngsim/256-250
  - ngsim/260-255
  - ngsim/263-256
  - ngsim/266-263
  - ngsim/277-267
  - ngsim/278-266
  - ngsim/282-277
  - ngsim/284-278
  - ngsim/2863-2861
  - ngsim/2886-2879
  - ngsim/2902-2895
  - ngsim/292-284
  - ngsim/348-329
  - ngsim/368-362
  - ngsim/371-366
  - ngsim/398-390#0
  - ngsim/398-390#2
  - ngsim/412-401
  - ngsim/416-412
  - ngsim/424-416
  - ngsim/459-448
  - ngsim/469-459
  - ngsim/47-39
  - ngsim/477-468
  - ngsim/494-488
  - ngsim/507-494
  - ngsim/510-507
  - ngsim/519-511
  - ngsim/521-515
  - ngsim/546-538
  - ngsim/561-542
  - ngsim/573-566
  - ngsim/582-571
  - ngsim/59-54
  - ngsim/611-582
  - ngsim/655-649
  - ngsim/660-655
  - ngsim/683-660
  - ngsim/694-681
  - ngsim/695-694
  - ngsim/749-748
  - ngsim/753-749
  - ngsim/782-773
  - ngsim/787-782
  - ngsim/80-70
  - ngsim/812-793
  - ngsim/854-850
  - ngsim/875-889
  - ngsim/876-869
  - ngsim/908-903
  - ngsim/92-80
  pairs_train_rmse_mean_m: 6.14270660347651
  references:
    pairs_m: 4.29
    scene_m_s2: 0.75
  trace:
  - 7.113294786548034
  - 5.434109915102518
  - 5.410908670008512
  - 5.410908670008512
  - 5.134417461722525
  - 4.9644569772223015
  - 4.85891498539622
  - 4.373011980898752
  - 4.328786195013742
  - 4.328786195013742
  - 4.328786195013742
  - 4.328786195013742
  - 4.328786195013742
  - 4.328786195013742
  - 4.328786195013742
  - 4.328786195013742
  - 4.328786195013742
  - 4.328786195013742
  - 4.328786195013742
  - 4.268055993299626
  - 4.248855627102651
  - 4.248855627102651
  - 4.239851748705028
  - 4.239851748705028
  - 4.239851748705028
  - 4.236918149106208
  - 4.236918149106208
  - 4.230057463280903
  - 4.22590018613661
  - 4.204708643516818
  - 4.204708643516818
  - 4.204708643516818
  - 4.1678289528265475
  - 3.6926690079129076
  - 3.6926690079129076
  - 3.6926690079129076
  - 3.5272180293758195
  - 3.4537327026451567
  - 3.4537327026451567
  - 3.4331791587330445
  - 3.4331791587330445
  - 3.359014550317889
  - 3.359014550317889
  - 3.292154840278012
  - 3.292154840278012
  - 3.292154840278012
  - 3.281251095097521
  - 3.281251095097521
  - 3.2672401681232044
  - 3.2672401681232044
  - 3.2672401681232044
  - 3.2672401681232044
  - 3.2672401681232044
  - 3.2672401681232044
  - 3.2579497311156964
  - 3.2462198613850477
  - 3.2462198613850477
  - 3.2462198613850477
  - 3.2412729500218
  - 3.2412729500218
  - 3.1822376715753893
  - 3.1822376715753893
  - 3.1822376715753893
  - 3.1822376715753893
  - 3.144372140392923
  - 3.144372140392923
  - 3.144372140392923
  - 3.144372140392923
  - 3.126697804926143
  - 3.126697804926143
  - 3.126697804926143
  - 3.1118185528069495
  - 3.1118185528069495
  - 3.1118185528069495
  - 3.0837491401504558
  - 3.0837491401504558
  - 2.9883448917295112
  - 2.9883448917295112
  - 2.9883448917295112
  - 2.9883448917295112
  - 2.9883448917295112
  - 2.9883448917295112
  - 2.9820820929556673
  - 2.9820820929556673
  - 2.9820820929556673
  - 2.9820820929556673
  - 2.9820820929556673
  - 2.9820820929556673
  - 2.9820820929556673
  - 2.9820820929556673
  - 2.9820820929556673
  - 2.9789833603142815
  - 2.9789833603142815
  - 2.972987046823423
  - 2.966850674599983
  - 2.966850674599983
  - 2.966850674599983
  - 2.966850674599983
  - 2.966850674599983
  - 2.966850674599983
  - 2.9660100317561575
  - 2.9660100317561575
  - 2.964196895162492
  - 2.9585506640476753
  - 2.9585506640476753
  - 2.954921700536203
  - 2.954921700536203
  - 2.954921700536203
  - 2.954921700536203
  - 2.954921700536203
  - 2.949908031183752
  - 2.949908031183752
  - 2.949908031183752
  - 2.949908031183752
  - 2.949908031183752
  - 2.949908031183752
  - 2.949908031183752
  - 2.949009005799053
  - 2.949009005799053
  - 2.949009005799053
  - 2.949009005799053
  - 2.9476159905426234
  - 2.9476159905426234
  - 2.9476159905426234
  - 2.944665877729131
  - 2.9445649055082304
  - 2.9445649055082304
  - 2.9437433417813503
  - 2.939619552147901
  - 2.939619552147901
  - 2.9394985241801996
  - 2.9394985241801996
  - 2.9392041561049598
  - 2.9389272486187568
  - 2.937112664750392
  - 2.937049514530281
  - 2.9368207964271855
  - 2.936817877427954
  - 2.936547831973799
  - 2.936547831973799
  - 2.936547831973799
  - 2.933533145217375
  - 2.933533145217375
  - 2.933533145217375
  - 2.933533145217375
  - 2.933407123927279
  - 2.9330985565103393
  - 2.9310817627664116
  - 2.9304298559748783
  - 2.929893024642073
  levels:
    rule: per level, the threshold closest to 0 (0.05 m/s^2 steps, each level below
      the previous) whose alarms (advice <= threshold) have a precision of at least
      the target, for 'danger' within 2 s
    criterion: precision
    targets:
      caution: 0.2
      warning: 0.4
      critical: 0.6
    achieved:
      caution:
        precision: 0.2013
        false_alarms_per_vehicle_hour: 82.0
        met: true
      warning:
        precision: 0.4071
        false_alarms_per_vehicle_hour: 48.12
        met: true
      critical:
        precision: 0.6006
        false_alarms_per_vehicle_hour: 28.46
        met: true
    event: danger
    horizon_s: 2.0
    data:
    - ../shared/data/ngsim_i80/i80_pairs.parquet
    split: train
    pairs: 114
    vehicle_hours: 1.4756
    thresholds:
    - -2.6
    - -3.8
    - -5.2
  danger:
    rule: 'The fit: the monotone additive logistic model on the scored samples of
      training sets (samples where no danger is under way, whose next seconds are
      known; their label: a danger starts within the horizon), each training set weighing
      the same in the log-likelihood (a long scene would otherwise decide alone),
      a small ridge on the ramp slopes (the ramps scaled to [0, 1]), slopes of monotone
      features bounded at 0 (L-BFGS-B). Knots at quantiles of the pooled training
      values.'
    feature_set: no_drs
    event: danger
    horizon_s: 2.0
    data:
    - source: ../shared/data/ngsim_i80/i80_pairs.parquet
      samples: 53120
      vehicle_hours: 1.4756
    - source: bags/sumo_highway (train windows)
      samples: 46447
      vehicle_hours: 1.2902
    - source: scenarios/highway_eidm_sl2015/tracks.csv.gz (train windows)
      samples: 46076
      vehicle_hours: 1.2799
    - source: scenarios/highway_krauss_dense/tracks.csv.gz (train windows)
      samples: 51555
      vehicle_hours: 1.4321
    - source: scenarios/merge/tracks.csv.gz (train windows)
      samples: 63765
      vehicle_hours: 1.7712
    - source: scenarios/intersection_krauss/tracks.csv.gz (train windows)
      samples: 71546
      vehicle_hours: 1.9874
    split: train
    seed: 0
    levels:
    - level: caution
      threshold: 0.11
      precision: 0.2156
      target: 0.2
      met: true
    - level: warning
      threshold: 0.22
      precision: 0.4059
      target: 0.4
      met: true
    - level: critical
      threshold: 0.34
      precision: 0.6013
      target: 0.6
      met: true
