# The paper's table 3 (§7.2): map completion of SIMENV1 with the camera on a simulated WAM arm,
# distance-to-cam and info-gain, three runs each (seeds 1-3). Full scale, measured update times.
#   vantage experiment config/experiments/table3.yaml --out results/table3
name: table3
paper_table: table3
runs:
  - configs: [../simenv1_arm.yaml]
    valuations: [distance-to-cam, info-gain]
    seeds: [1, 2, 3]
    set: {telemetry.enabled: false}
