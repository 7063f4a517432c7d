# End-to-end test (tests/python/pipeline_e2e_test.py): configs/sim/corridor.yaml with a shorter
# walk. The same long straight corridor (2.4 m wide, 3 m high, 450 m long, smooth walls, floor and
# ceiling; 1-DOF degenerate along its axis); the robot walks 30 m in the middle (x from -15 m to
# 15 m), so both ends stay more than 200 m away, beyond the LiDAR's 100 m range, for the whole run.
name: corridor_short_e2e
seed: 21
scene:
  primitives:
    - {type: ground, x: [-225, 225], y: [-1.2, 1.2], z: 0}
    - {type: quad, origin: [-225, -1.2, 0], u: [450, 0, 0], v: [0, 0, 3]}
    - {type: quad, origin: [-225, 1.2, 0], u: [450, 0, 0], v: [0, 0, 3]}
    - {type: quad, origin: [-225, -1.2, 3], u: [450, 0, 0], v: [0, 2.4, 0]}
    - {type: quad, origin: [-225, -1.2, 0], u: [0, 2.4, 0], v: [0, 0, 3]}
    - {type: quad, origin: [225, -1.2, 0], u: [0, 2.4, 0], v: [0, 0, 3]}
route:
  waypoints: [[-15, 0], [200, 0]]
  still_start_s: 3.0
  still_end_s: 2.0
  schedule:
    - {gait: walk, length_m: 30, speed_mps: 0.7}
