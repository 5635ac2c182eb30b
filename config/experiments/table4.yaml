# The paper's table 4 (§7.2): map completion of SIMENV2 with the camera on a simulated WAM arm,
# distance-to-cam and info-gain, one run each.
#   vantage experiment config/experiments/table4.yaml --out results/table4
name: table4
paper_table: table4
runs:
  - configs: [../simenv2_arm.yaml]
    valuations: [distance-to-cam, info-gain]
    seeds: [1]
    set: {telemetry.enabled: false}
