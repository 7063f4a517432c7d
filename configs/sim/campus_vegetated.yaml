# The campus loop (configs/sim/campus.yaml, the same buildings, route and seed) with its
# vegetation as vegetation instead of solid cylinders (issue 24, "The world the LiDAR sees"):
# - trees west and far trees north: a trunk (solid) under a crown that scatters beams
#   (foliage). Urban broadleaf trees: trunk diameter 0.3-0.5 m, crown base 2.5 m, crown
#   diameter 4-6 m; leaf area density 0.5-2 m^2/m^3 with a projection factor G = 0.5 gives an
#   extinction of 0.25-1 /m (Beer-Lambert for canopies, e.g. Nilson 1971, Ross 1981): 0.6 /m.
# - hedges along the main building's south face and the west annex: 1.2 m high, 1 m deep,
#   denser than crowns (1.5 /m, the same LAD range at the top of its span).
# - the north lawn: grass 0.12 m high over the ground (leaf area index ~2-3 over 0.12 m:
#   LAD ~20 m^2/m^3, sigma ~10 /m), so beams grazing the lawn return from within the grass.
# Not here yet (docs/realism.md "Not yet"): rough ground, kerbs, people, glass, mixed pixels.
name: campus_vegetated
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
route:
  waypoints: [[-42, -32], [42, -32], [42, 35], [-42, 35], [-42, -28]]
  still_start_s: 3.0
  still_end_s: 2.0
  schedule:
    - {gait: walk, length_m: 350, speed_mps: 0.8}
