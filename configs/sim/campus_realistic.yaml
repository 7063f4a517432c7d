# The campus loop as realistic as the simulator makes it today (issue 24): the vegetated campus
# (configs/sim/campus_vegetated.yaml: trunks under foliage crowns, hedges, grass; sources there),
# the realistic Go1 motion (profile), people and a car moving through it, and the VLP-16's and
# its driver's timing. The benchmark scene for "the realistic campus at >= 100 sweeps/s on one
# core" (vins_simulate --metrics: scans_per_s). Not here yet: rough ground, kerbs, glass, mixed
# pixels (docs/realism.md "Not yet").
# - people: 1.2-1.5 m/s, the walking speed of pedestrians (about 1.3-1.4 m/s, e.g. Bohannon 1997);
#   they cross the route on the south and east sides and walk along the lawn.
# - a car at 6 m/s (about 20 km/h, a campus road) on the east side, beyond the lamps.
# - LiDAR timing: the VLP-16 user manual's laser firing (2.304 us, laser-ID order), a sweep cut at
#   a packet boundary (24 columns, 4.8 deg), host stamps with 0.2 ms jitter (assumed: a driver on
#   a loaded robot computer, no PTP).
profile: profiles/go1.yaml
name: campus_realistic
seed: 41
scene:
  primitives:
    - {type: ground, x: [-120, 120], y: [-100, 100], z: 0}
    - {type: box, center: [0, 0, 8], size: [60, 40, 16]}                          # main building
    - {type: box, center: [0, -21.5, 1.5], size: [12, 3, 3]}                       # south entrance
    - {type: cylinder, base: [-28, -22, 0], radius: 0.4, height: 6, repeat: {count: 8, step: [8, 0, 0]}}  # colonnade
    - {type: box, center: [-31.5, 0, 2], size: [3, 10, 4]}                         # west annex
    - {type: box, center: [5, -62, 10], size: [50, 20, 20], yaw_deg: 5}            # south neighbour
    - {type: box, center: [-70, -5, 6], size: [20, 50, 12]}                        # west neighbour
    - {type: box, center: [68, 10, 5], size: [16, 30, 10], yaw_deg: -8}            # east neighbour
    - {type: box, center: [62, -30, 2], size: [6, 6, 4], yaw_deg: 20}              # kiosk
    - {type: cylinder, base: [-45, -38, 0], radius: 0.15, height: 5, repeat: {count: 10, step: [10, 0, 0]}}  # lamps south
    - {type: cylinder, base: [48, -30, 0], radius: 0.15, height: 5, repeat: {count: 6, step: [0, 10, 0]}}    # lamps east
    - {type: cylinder, base: [-48, -30, 0], radius: 0.2, height: 4, repeat: {count: 6, step: [0, 10, 0]}}    # trees west: trunks
    - {type: foliage, shape: cylinder, base: [-48, -30, 2.5], radius: 2.2, height: 4.5, extinction_per_m: 0.6, repeat: {count: 6, step: [0, 10, 0]}}  # crowns
    - {type: cylinder, base: [-60, 75, 0], radius: 0.25, height: 5, repeat: {count: 7, step: [20, 0, 0]}}    # far trees north: trunks
    - {type: foliage, shape: cylinder, base: [-60, 75, 3], radius: 3.0, height: 6, extinction_per_m: 0.6, repeat: {count: 7, step: [20, 0, 0]}}  # crowns
    - {type: foliage, shape: box, center: [-15, -20.6, 0.6], size: [18, 1.0, 1.2], extinction_per_m: 1.5}    # hedge, south face (west of the entrance)
    - {type: foliage, shape: box, center: [15, -20.6, 0.6], size: [18, 1.0, 1.2], extinction_per_m: 1.5}     # hedge, south face (east)
    - {type: foliage, shape: box, center: [-33.6, 0, 0.6], size: [1.0, 14, 1.2], extinction_per_m: 1.5}      # hedge, west annex
    - {type: foliage, shape: box, center: [0, 55, 0.06], size: [200, 30, 0.12], extinction_per_m: 10}        # north lawn grass
    - {type: quad, origin: [-40, -45, 0], u: [30, 0, 0], v: [0, 0, 1.2]}            # low wall
movers:
  - {shape: person, path: [[-20, -40], [-20, -25]], speed_mps: 1.3}              # crosses the south walk
  - {shape: person, path: [[10, -44], [10, -24]], speed_mps: 1.4, start_s: 5}
  - {shape: person, path: [[38, -10], [46, -10]], speed_mps: 1.2}               # crosses the east walk
  - {shape: person, path: [[-30, 45], [30, 45]], speed_mps: 1.4}                 # along the lawn
  - {shape: person, path: [[25, 50], [-25, 50]], speed_mps: 1.3, start_s: 20}
  - {shape: vehicle, path: [[54, -40], [54, 40]], speed_mps: 6.0}                # east road
lidar:
  laser_firing_interval_s: 2.304e-6
  firing_order: vlp16
  start_azimuth_jitter_deg: 4.8
  stamp_jitter_s: 2.0e-4
route:
  waypoints: [[-42, -32], [42, -32], [42, 35], [-42, 35], [-42, -28]]
  still_start_s: 3.0
  still_end_s: 2.0
  schedule:
    - {gait: walk, length_m: 350, speed_mps: 0.8}
