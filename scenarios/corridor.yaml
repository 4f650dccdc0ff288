name: corridor
# A wall across the arena with one 2 m gap (y 6.5 to 8.5), then a fence in front of the goal:
# the formation must pass the gap and go round the fence's left end.
arena: {origin: [0.0, 0.0], size: [15.0, 15.0]}
obstacles:                 # [x, y, length, width]: lower-left corner and size, metres
  - [7.0, 0.0, 0.5, 6.5]   # wall, below the gap
  - [7.0, 8.5, 0.5, 6.5]   # wall, above the gap
  - [10.0, 9.5, 4.0, 0.4]  # fence before the goal
formation:
  sheep:
    - {id: 1, position: [1.5, 3.5]}
    - {id: 2, position: [2.5, 3.5]}
    - {id: 3, position: [2.5, 2.5]}
    - {id: 4, position: [1.5, 2.5]}
  edges: [[1, 2], [2, 3], [3, 1], [4, 1], [4, 3]]   # 3-coleader: 1, 2, 3 in a cycle; 4 follows 1 and 3
  max_speed: 1.0
sheepdog: {position: [0.5, 0.5], speed: 1.0}
goal: [12.0, 12.0]
map: {margin: 0.8}         # eps; must be >= R_F (0.707 m for this unit square)
simulation: {dt: 0.01, max_time: 300, mode: lockstep}
