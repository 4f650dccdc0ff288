name: leader_follower
# Leader-follower formation: 1 leads (2 DOF), 2 is the first follower (keeps its distance to 1),
# 3 and 4 are ordinary followers. A unit square, the leader at the corner facing the goal.
arena: {origin: [0.0, 0.0], size: [15.0, 15.0]}
obstacles:                 # [x, y, length, width]: lower-left corner and size, metres
  - [5.0, 3.0, 1.5, 6.0]
  - [9.0, 7.0, 4.0, 1.5]
formation:
  sheep:
    - {id: 1, position: [2.5, 2.5]}   # leader
    - {id: 2, position: [1.5, 2.5]}   # first follower
    - {id: 3, position: [2.5, 1.5]}
    - {id: 4, position: [1.5, 1.5]}
  edges: [[2, 1], [3, 1], [3, 2], [4, 2], [4, 3]]   # i -> j: i keeps its distance to j
  max_speed: 1.0
sheepdog: {position: [0.5, 0.5], speed: 1.0}
goal: [13.0, 13.0]
simulation: {dt: 0.01, max_time: 300, mode: lockstep}
