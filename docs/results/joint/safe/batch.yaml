frame_step_s: 1.0
iterations: 150
pairs:
- ../shared/data/ngsim_i80/i80_pairs.parquet
particles: 40
recordings:
- bags/sumo_highway
- scenarios/highway_eidm_sl2015
- scenarios/highway_krauss_dense
- scenarios/merge
- scenarios/intersection_krauss
references:
- 4.29
- 0.75
safe: true
seeds:
- 0
- 1
split_seed: 0
test_fraction: 0.2
variants:
- conflict_point
- path_overlap
window_s: 15.0
