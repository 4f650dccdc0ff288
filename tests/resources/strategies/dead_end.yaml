# A dead-end corridor just wide enough for the formation, which stands near its closed end; the goal
# lies out of the open end. `herd check` accepts it (the formation's path exists), but every push
# that moves c_F towards the goal starts behind the formation, where the sheepdog cannot get past it:
# routed ends the run early as blocked.
name: dead_end
arena: {origin: [0.0, 0.0], size: [14.0, 8.0]}
obstacles:
  - [0.0, 0.0, 8.0, 2.1]
  - [0.0, 3.9, 8.0, 4.1]
formation:
  sheep:
    - {id: 1, position: [0.6, 2.5]}
    - {id: 2, position: [1.6, 2.5]}
    - {id: 3, position: [1.6, 3.5]}
    - {id: 4, position: [0.6, 3.5]}
  edges: [[1, 2], [2, 3], [3, 1], [4, 1], [4, 3]]
  max_speed: 1.0
sheepdog: {position: [11.0, 3.0], speed: 1.0}
goal: [11.0, 5.5]
map: {margin: 0.8}
simulation: {dt: 0.01, max_time: 120, mode: lockstep}
