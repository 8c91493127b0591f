model: idm
description: idm fitted by pso (seed 1) on 114 pairs
parameters:
  v0: 34.679983851712436
  a_max: 0.8505429042066864
  b: 2.292656915558571
  s0: 8.0
  T: 0.7039025369383513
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
  seed: 1
  particles: 40
  iterations: 300
  iterations_run: 300
  evaluations: 12080
  converged: true
  convergence_rule: best objective improved by < 1e-4 m over the last 50 iterations
  objective_m: 10.471545581785898
  train_rmse_mean_m: 10.471545581785898
  train_collisions: 0
  standby_swaps: 1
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
  - 10.67665069448135
  - 10.67665069448135
  - 10.612993317408174
  - 10.568659657108682
  - 10.568659657108682
  - 10.53296037503523
  - 10.53296037503523
  - 10.528799866671879
  - 10.515912774965063
  - 10.515912774965063
  - 10.515912774965063
  - 10.515912774965063
  - 10.515912774965063
  - 10.515912774965063
  - 10.515912774965063
  - 10.485852019523962
  - 10.485852019523962
  - 10.485852019523962
  - 10.485852019523962
  - 10.485852019523962
  - 10.485852019523962
  - 10.485852019523962
  - 10.482718929351437
  - 10.482718929351437
  - 10.482718929351437
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.482618087812792
  - 10.477728451732165
  - 10.477728451732165
  - 10.477728451732165
  - 10.477728451732165
  - 10.477728451732165
  - 10.477728451732165
  - 10.477728451732165
  - 10.477728451732165
  - 10.477728451732165
  - 10.477728451732165
  - 10.473445531196306
  - 10.473419842202208
  - 10.473419842202208
  - 10.473419842202208
  - 10.473419842202208
  - 10.473419842202208
  - 10.473419842202208
  - 10.473419842202208
  - 10.473419842202208
  - 10.473419842202208
  - 10.473419842202208
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472972165732221
  - 10.472894974706664
  - 10.472894974706664
  - 10.472894974706664
  - 10.472454297957386
  - 10.472454297957386
  - 10.472454297957386
  - 10.472051163248556
  - 10.472051163248556
  - 10.472051163248556
  - 10.472051163248556
  - 10.472051163248556
  - 10.472051163248556
  - 10.472051163248556
  - 10.472051163248556
  - 10.472051163248556
  - 10.472008925028865
  - 10.472008925028865
  - 10.472008925028865
  - 10.472008925028865
  - 10.471986511730762
  - 10.471986511730762
  - 10.471986511730762
  - 10.471986511730762
  - 10.471986511730762
  - 10.471983760622232
  - 10.471977241171782
  - 10.471975268461895
  - 10.471793899522307
  - 10.471793899522307
  - 10.471793899522307
  - 10.471793899522307
  - 10.47178555749898
  - 10.47178555749898
  - 10.47178555749898
  - 10.47178555749898
  - 10.471684181902772
  - 10.471684181902772
  - 10.471684181902772
  - 10.471684181902772
  - 10.471684181902772
  - 10.471684181902772
  - 10.471680254384559
  - 10.471680254384559
  - 10.471680254384559
  - 10.471680254384559
  - 10.471680254384559
  - 10.471680254384559
  - 10.471680254384559
  - 10.471680254384559
  - 10.471680254384559
  - 10.471680254384559
  - 10.471680254384559
  - 10.471680254384559
  - 10.471680254384559
  - 10.471636284495167
  - 10.471613618499648
  - 10.471613618499648
  - 10.471589571435509
  - 10.471589571435509
  - 10.471584654229813
  - 10.471572191932086
  - 10.471567858727154
  - 10.47156205094367
  - 10.471557547060435
  - 10.47155289436768
  - 10.471551016466899
  - 10.471551016466899
  - 10.471551016466899
  - 10.471551016466899
  - 10.471551016466899
  - 10.471551016466899
  - 10.471551016466899
  - 10.471550733240164
  - 10.471550733240164
  - 10.471550733240164
  - 10.471550682005924
  - 10.471550682005924
  - 10.4715489381191
  - 10.471548238480684
  - 10.471548238480684
  - 10.471548238480684
  - 10.471548238480684
  - 10.471548238480684
  - 10.471548238480684
  - 10.471548238480684
  - 10.471547793362287
  - 10.471547793362287
  - 10.471547612578917
  - 10.471547612578917
  - 10.471547612578917
  - 10.471546634207275
  - 10.471546606328067
  - 10.471546606328067
  - 10.471546606328067
  - 10.471546560613069
  - 10.4715465390766
  - 10.4715465390766
  - 10.471545917590559
  - 10.471545642649522
  - 10.471545642649522
  - 10.471545642649522
  - 10.47154563901097
  - 10.47154563901097
  - 10.47154563901097
  - 10.47154563901097
  - 10.47154563901097
  - 10.47154563901097
  - 10.47154563901097
  - 10.47154563901097
  - 10.471545610282595
  - 10.471545610282595
  - 10.471545610282595
  - 10.471545594518311
  - 10.471545594518311
  - 10.471545592864427
  - 10.471545592864427
  - 10.471545586751605
  - 10.471545585751143
  - 10.471545584679475
  - 10.471545584679475
  - 10.471545584679475
  - 10.471545583895661
  - 10.471545582749638
  - 10.471545582749638
  - 10.471545582642314
  - 10.471545582407169
  - 10.471545582179552
  - 10.471545582079381
  - 10.471545582031998
  - 10.471545582008199
  - 10.471545581995992
  - 10.47154558198955
  - 10.471545581904365
  - 10.4715455818519
  - 10.471545581823731
  - 10.471545581821438
  - 10.471545581821438
  - 10.471545581821438
  - 10.471545581821015
  - 10.471545581814304
  - 10.471545581814167
  - 10.471545581814167
  - 10.471545581811618
  - 10.471545581810894
  - 10.47154558179766
  - 10.471545581794574
  - 10.471545581792022
  - 10.471545581788359
  - 10.471545581787012
  - 10.471545581786133
  - 10.471545581786133
  - 10.471545581786124
  - 10.47154558178608
  - 10.47154558178608
  - 10.47154558178608
  - 10.47154558178603
  - 10.47154558178603
  - 10.47154558178603
  - 10.47154558178603
  - 10.47154558178603
  - 10.47154558178603
  - 10.47154558178603
  - 10.471545581786005
  - 10.471545581785909
  - 10.471545581785909
  - 10.471545581785909
  - 10.471545581785909
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785902
  - 10.471545581785898
  - 10.471545581785898
  - 10.471545581785898
