# Problem 4.1, offline Bug 2: one large obstacle mostly above the m-line.
# Turning right (under it) is far shorter than turning left (over the top):
# the turn direction is a gamble Bug2 cannot judge without a map.
name: "problem 4.1: left versus right"
boundary: {circle: {center: [0, 0], radius: 10}}
start: [-9, 0]
goal: [9, 0]
obstacles:
  - {circle: {center: [0, 2.5], radius: 3.5}}
  - {circle: {center: [-3, -6], radius: 2}}
