# Problem 4.2-2: with kappa = 1 the descent gets stuck in a spurious local
# minimum below obstacle 0 (near (-2.9, -6.9)):
#   motionlab plan examples/problem4_2_2.yaml --planner navigation          # local_minimum, exit 1
# Problem 4.2-3: the same world with kappa = 2 escapes it and reaches the goal:
#   motionlab plan examples/problem4_2_2.yaml --planner navigation --kappa 2
# (--kappa auto finds the smallest kappa, to 0.1, that reaches the goal.)
name: problem 4.2-2 (kappa 1 stuck; kappa 2 escapes)
boundary: {circle: {center: [0, 0], radius: 10}}
start: [-9, 0]
goal: [9, 0]
obstacles:
  - {circle: {center: [-3, 3], radius: 2}}
  - {circle: {center: [3, -3], radius: 2}}
navigation: {kappa: 1}
