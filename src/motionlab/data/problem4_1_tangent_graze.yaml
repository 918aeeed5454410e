# Problem 4.1, offline Bug 2: two obstacles that only touch the m-line,
# one from above at (-4, 0) and one from below at (3, 0). Tangency is a
# touch, not a hit: Bug2 drives straight to the goal (length 18, no hits).
name: "problem 4.1: tangent grazes"
boundary: {circle: {center: [0, 0], radius: 10}}
start: [-9, 0]
goal: [9, 0]
obstacles:
  - {circle: {center: [-4, 2], radius: 2}}
  - {circle: {center: [3, -1.5], radius: 1.5}}
  - {circle: {center: [0, 6], radius: 2}}
