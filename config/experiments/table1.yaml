# The paper's table 1 (§7.1): map completion of SIMENV1 with the free-flying camera, the five
# valuations, three runs each (seeds 1-3). Full scale: 2 cm voxels, 640 x 480 camera, measured
# update times; run it with --jobs 1 (the default) so that update times are not skewed.
#   vantage experiment config/experiments/table1.yaml --out results/table1
name: table1
paper_table: table1
runs:
  - configs: [../simenv1_free_flyer.yaml]
    valuations: [random-frontier, distance-to-cam, info-gain, traversal-cost, info-traversal]
    seeds: [1, 2, 3]
    set: {telemetry.enabled: false}   # no DDS traffic beside the measured runs
