# A low tunnel through a partition: 16 cm wide, 25 cm high; the search space stops below the partition's
# top. Medium limits. Units: metres, seconds.
name: tunnel
limits: {v_max: 0.25, a_max: 0.5, j_max: 2.0}
robot: {base: [0.0, 0.0, 0.0], min_distance: 0.2, max_reach: 1.1}
bounds: {x: [-0.2, 0.95], y: [-0.7, 0.7], z: [0.02, 0.6]}
obstacles:
- {shape: box, name: roof, min: [0.35, -0.7, 0.25], max: [0.55, 0.7, 1.0], margin: 0.02}
- {shape: box, name: side_right, min: [0.35, -0.7, 0.0], max: [0.55, -0.08, 0.25], margin: 0.02}
- {shape: box, name: side_left, min: [0.35, 0.08, 0.0], max: [0.55, 0.7, 0.25], margin: 0.02}
points:
  pick: [0.15, -0.30, 0.40]
  place: [0.75, 0.25, 0.40]
sequences:
- name: T
  moves:
  - start: pick
    end: place
    waypoints: [[0.25, 0.0, 0.13], [0.65, 0.0, 0.13]]
  - start: place
    end: pick
    waypoints: [[0.65, 0.0, 0.13], [0.25, 0.0, 0.13]]
