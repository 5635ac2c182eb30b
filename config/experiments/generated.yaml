# Issue 17: ten generated four-room scenes (`vantage scene generate --rooms 4 --seed S`,
# config/scenes/generated/), distance-to-cam against global-tour on each, one run per scene and
# selection (modeled timing: deterministic). docs/results.md gives the median of the per-scene
# ratios global-tour / distance-to-cam of distance and virtual runtime. About 25 min here.
#   vantage experiment config/experiments/generated.yaml --out results/generated
name: generated
runs:
  - configs: [../generated_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    tag: rooms4-seed1
    set: {scene: scenes/generated/rooms4_seed1.yaml}
  - configs: [../generated_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    tag: rooms4-seed2
    set: {scene: scenes/generated/rooms4_seed2.yaml}
  - configs: [../generated_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    tag: rooms4-seed3
    set: {scene: scenes/generated/rooms4_seed3.yaml}
  - configs: [../generated_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    tag: rooms4-seed4
    set: {scene: scenes/generated/rooms4_seed4.yaml}
  - configs: [../generated_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    tag: rooms4-seed5
    set: {scene: scenes/generated/rooms4_seed5.yaml}
  - configs: [../generated_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    tag: rooms4-seed6
    set: {scene: scenes/generated/rooms4_seed6.yaml}
  - configs: [../generated_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    tag: rooms4-seed7
    set: {scene: scenes/generated/rooms4_seed7.yaml}
  - configs: [../generated_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    tag: rooms4-seed8
    set: {scene: scenes/generated/rooms4_seed8.yaml}
  - configs: [../generated_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    tag: rooms4-seed9
    set: {scene: scenes/generated/rooms4_seed9.yaml}
  - configs: [../generated_free_flyer.yaml]
    valuations: [distance-to-cam, global-tour]
    tag: rooms4-seed10
    set: {scene: scenes/generated/rooms4_seed10.yaml}
