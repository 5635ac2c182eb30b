# The paper's §7.3 experiment: map SIMENV0 to completion (distance-to-cam) as the background, then
# map SIMENV2 from the same start with change detection against it, once with distance-to-cam
# and once with COMBINED-CHDET-CAMDIST (eq. 5). series.csv of each SIMENV2 run holds the score
# per update (near_changed_frontier: frontier triangles within 3 cm of a likely-changed one).
#   vantage experiment config/experiments/objects.yaml --out results/objects
name: objects
paper_table: none
runs:
  - configs: [../simenv0_free_flyer.yaml]
    valuations: [distance-to-cam]
    set: {telemetry.enabled: false}
  - configs: [../simenv2_objects.yaml]
    valuations: [distance-to-cam, combined-chdet-camdist]
    background_from: simenv0_free_flyer-distance-to-cam-s1
    set: {telemetry.enabled: false}
  # Scene pairs of our own: an object hidden behind another (paper fig. 1; SIMENV0 background),
  # and SIMENV2 with the ball taken away (the SIMENV2 run above as the background).
  - configs: [../simenv2_objects.yaml]
    valuations: [combined-chdet-camdist]
    tag: hidden
    background_from: simenv0_free_flyer-distance-to-cam-s1
    set: {telemetry.enabled: false, scene: scenes/hidden_object.yaml}
  - configs: [../simenv2_objects.yaml]
    valuations: [distance-to-cam]
    tag: ball_removed
    background_from: simenv2_objects-distance-to-cam-s1
    set: {telemetry.enabled: false, scene: scenes/simenv2_ball_removed.yaml}
