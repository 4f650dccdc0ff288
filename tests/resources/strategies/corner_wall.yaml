# The formation in the lower-left corner, the goal along the bottom wall: the paper's pbar lies
# outside the arena (it stalls); routed pushes from inside the corner and slides it along the wall.
name: corner_wall
arena: {origin: [0.0, 0.0], size: [14.0, 8.0]}
obstacles:
  - [6.0, 4.0, 1.0, 4.0]
formation:
  sheep:
    - {id: 1, position: [0.7, 1.7]}
    - {id: 2, position: [1.7, 1.7]}
    - {id: 3, position: [1.7, 0.7]}
    - {id: 4, position: [0.7, 0.7]}
  edges: [[1, 2], [2, 3], [3, 1], [4, 1], [4, 3]]
  max_speed: 1.0
sheepdog: {position: [4.0, 5.0], speed: 1.0}
goal: [12.0, 1.5]
map: {margin: 0.8}
simulation: {dt: 0.01, max_time: 120, mode: lockstep}
