# Problem 4.1, offline Bug 2: three obstacles across the m-line y = 0.
# Bug2 hits each in turn, follows it to the far side of the m-line and
# leaves there: three hit/leave pairs, in order 0, 1, 2.
name: "problem 4.1: several obstacles on the m-line"
boundary: {circle: {center: [0, 0], radius: 10}}
start: [-9, 0]
goal: [9, 0]
obstacles:
  - {circle: {center: [-5, 0.5], radius: 1.5}}
  - {circle: {center: [0, -0.5], radius: 2}}
  - {circle: {center: [5, 0.3], radius: 1.5}}
