scene: scenes/simenv1.yaml
map:
  voxel_size_m: 0.05
#set map.voxel_size_m=0.1
#set limits.max_iterations=40
#set valuation=random-frontier
#set camera.width_px=64
