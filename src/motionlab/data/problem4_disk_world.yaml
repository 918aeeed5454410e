# Problem 4 of the problem set: the disk world every Bug and navigation
# example starts from. Same as `motionlab plan` with no world argument.
name: problem 4 disk world
boundary: {circle: {center: [0, 0], radius: 10}}
start: [-9, 0]
goal: [9, 0]
obstacles:
  - {circle: {center: [-7, 2], radius: 2}}
  - {circle: {center: [0, -5], radius: 3}}
  - {circle: {center: [4, 1], radius: 4}}
