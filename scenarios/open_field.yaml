name: open_field
arena: {origin: [0.0, 0.0], size: [15.0, 15.0]}
obstacles:                 # [x, y, length, width]: lower-left corner and size, metres
  - [3.0, 4.0, 2.0, 4.0]
  - [7.0, 1.0, 1.5, 5.0]
  - [6.0, 9.0, 4.0, 1.5]
  - [11.0, 5.0, 1.5, 3.5]
formation:
  sheep:
    - {id: 1, position: [1.5, 2.5]}
    - {id: 2, position: [2.5, 2.5]}
    - {id: 3, position: [2.5, 1.5]}
    - {id: 4, position: [1.5, 1.5]}
  edges: [[1, 2], [2, 3], [3, 1], [4, 1], [4, 3]]   # i -> j: i keeps its distance to j
  max_speed: 1.0           # optional; a sheep may also carry its own max_speed
sheepdog: {position: [0.5, 0.5], speed: 1.0}
goal: [13.0, 13.0]
control: {eta: 1.0, eta_bar: 1.5, eps_d: 0.01, eps_f: 0.05, tol_position: 0.1, tol_waypoint: 0.2}  # optional
map: {margin: 0.8}         # optional eps; must be >= R_F
simulation: {dt: 0.01, max_time: 300, mode: lockstep}                                          # optional
