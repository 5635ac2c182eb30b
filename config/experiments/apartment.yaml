# Issue 17: the 10 x 10 x 3 m apartment with the free-flying camera, distance-to-cam against
# global-tour, three runs each (seeds 1-3). Full scale: 2 cm voxels, 640 x 480 camera, measured
# update times; each run takes tens of minutes on a 2-core machine. Compare the runs with the
# scene's oracle: `vantage oracle config/apartment_free_flyer.yaml`.
#   vantage experiment config/experiments/apartment.yaml --out results/apartment
name: apartment
runs:
  - configs: [../apartment_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    seeds: [1, 2, 3]
    set: {telemetry.enabled: false}
