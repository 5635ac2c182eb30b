# The paper's table 2 (§7.1): map completion of SIMENV2 (an object resting on two others), the
# five valuations, one run each. Full scale, like table1.yaml.
#   vantage experiment config/experiments/table2.yaml --out results/table2
name: table2
paper_table: table2
runs:
  - configs: [../simenv2_free_flyer.yaml]
    valuations: [random-frontier, distance-to-cam, info-gain, traversal-cost, info-traversal]
    seeds: [1]
    set: {telemetry.enabled: false}   # no DDS traffic beside the measured runs
