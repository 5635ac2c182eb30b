# The reduced suite CI runs (`vantage experiment config/experiments/smoke.yaml --out DIR`, about
# 20-40 s): reduced SIMENV1 with all five valuations of the paper. random-frontier gets two
# seeds (the seed drives its choices); distance-to-cam is deterministic without sensor noise, so
# a second seed would repeat the first run. Its table carries the paper's table 1 beside it as a
# format check only: a 5 cm map with a 160 x 120 camera is not the paper's experiment
# (config/experiments/table1.yaml is).
name: smoke
paper_table: table1
runs:
  - configs: [smoke_simenv1.yaml]
    valuations: [random-frontier]
    seeds: [1, 2]
  - configs: [smoke_simenv1.yaml]
    valuations: [distance-to-cam, info-gain, traversal-cost, info-traversal]
    seeds: [1]
