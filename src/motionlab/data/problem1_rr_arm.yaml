# Problem 1 of the problem set: a planar RR arm among four obstacles of
# varied shapes. q1 is link 1's absolute angle, q2 link 2's angle relative
# to link 1. The triangle in the upper right (obstacle 0) matters only for q1
# roughly in [0, pi]; the circle and the quadrilateral near the base
# (obstacles 1 and 2) stop link 1 itself, blocking two whole q1 bands, and
# between those bands link 2 is caught between them, so the free space has
# exactly three connected components on the torus.
name: problem 1 RR arm
arm:
  base: [0, 0]
  links: [1.0, 1.2]
  start: [1.2, 0.6]
  goal: [5.8, 1.0]
obstacles:
  - {polygon: [[1.0, 1.3], [1.6, 1.35], [1.15, 1.8]]}
  - {circle: {center: [0.42, -0.45], radius: 0.16}}
  - {polygon: [[-0.55, -0.3], [-0.35, -0.42], [-0.45, -0.7], [-0.7, -0.55]]}
  - {polygon: [[-1.9, 0.2], [-1.5, -0.1], [-1.2, 0.35], [-1.45, 0.8], [-1.85, 0.7]]}
