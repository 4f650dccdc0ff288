# The sheepdog starts behind a wall: its straight line to the formation's pushing point is blocked.
name: blocked_line
arena: {origin: [0.0, 0.0], size: [14.0, 10.0]}
obstacles:
  - [3.0, 0.0, 0.5, 7.5]
formation:
  sheep:
    - {id: 1, position: [4.5, 5.5]}
    - {id: 2, position: [5.5, 5.5]}
    - {id: 3, position: [5.5, 4.5]}
    - {id: 4, position: [4.5, 4.5]}
  edges: [[1, 2], [2, 3], [3, 1], [4, 1], [4, 3]]
  max_speed: 1.0
sheepdog: {position: [1.0, 2.0], speed: 1.0}
goal: [12.0, 5.0]
map: {margin: 0.8}
simulation: {dt: 0.01, max_time: 120, mode: lockstep}
