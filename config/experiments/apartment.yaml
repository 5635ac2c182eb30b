# Issue 17: the 10 x 10 x 3 m apartment with the free-flying camera, distance-to-cam against
# global-tour, three runs each (seeds 1-3). Full scale: 2 cm voxels, 640 x 480 camera with its
# depth noise on (the seed draws it: without noise every seed gives the same run). Modeled update
# times (20 ms, near the measured 24-25 ms average): the runs are the same on any machine and under
# any load, so two can share the cores (--jobs 2: each pair of runs 25-40 min here). Compare the runs with the scene's oracle: `vantage oracle config/apartment_free_flyer.yaml`.
#   vantage experiment config/experiments/apartment.yaml --jobs 2 --out results/apartment
name: apartment
runs:
  - configs: [../apartment_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    seeds: [1, 2, 3]
    set: {telemetry.enabled: false, timing.mode: modeled, camera.noise: true}
