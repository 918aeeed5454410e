# Problem 4.1, offline Bug 2: the m-line passes through the obstacle's
# centre, so both turn directions walk half the circle: left and right give
# the same length, 18 - 2 * 3 + 3 * pi.
name: "problem 4.1: symmetric obstacle"
boundary: {circle: {center: [0, 0], radius: 10}}
start: [-9, 0]
goal: [9, 0]
obstacles:
  - {circle: {center: [0, 0], radius: 3}}
  - {circle: {center: [-6, 5], radius: 1.5}}
  - {circle: {center: [6, -5], radius: 1.5}}
