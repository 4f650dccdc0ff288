name: large_formation
# Nine sheep on a 3 x 3 grid with 1 m spacing (R_F = sqrt(2) m, so eps defaults to 1.5 m).
# 3-coleader: 1, 2, 3 form the cycle; every other sheep follows two earlier ones that sit at a
# right angle from it, so no follower triangle is near-collinear.
#   y = 4:  5  2  1
#   y = 3:  7  4  3
#   y = 2:  9  8  6
arena: {origin: [0.0, 0.0], size: [20.0, 20.0]}
obstacles:                 # [x, y, length, width]: lower-left corner and size, metres
  - [11.0, 2.0, 2.0, 5.0]
  - [2.0, 11.0, 5.0, 2.0]
  - [14.0, 8.0, 2.0, 4.0]  # across the diagonal: the path bends round it
formation:
  sheep:
    - {id: 1, position: [4.0, 4.0]}
    - {id: 2, position: [3.0, 4.0]}
    - {id: 3, position: [4.0, 3.0]}
    - {id: 4, position: [3.0, 3.0]}
    - {id: 5, position: [2.0, 4.0]}
    - {id: 6, position: [4.0, 2.0]}
    - {id: 7, position: [2.0, 3.0]}
    - {id: 8, position: [3.0, 2.0]}
    - {id: 9, position: [2.0, 2.0]}
  edges: [[1, 2], [2, 3], [3, 1],
          [4, 2], [4, 3], [5, 2], [5, 4], [6, 3], [6, 4],
          [7, 5], [7, 4], [8, 4], [8, 6], [9, 7], [9, 8]]
  max_speed: 1.0
sheepdog: {position: [0.5, 0.5], speed: 1.0}
goal: [17.0, 17.0]
simulation: {dt: 0.01, max_time: 400, mode: lockstep}
