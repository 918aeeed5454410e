# Problem 4.2-1: the navigation function with kappa = 1 takes the robot to the
# goal by a sensible path (round the top of obstacle 0, clear of obstacle 1).
#   motionlab plan examples/problem4_2_1.yaml --planner navigation --plot nav.png
name: problem 4.2-1 (kappa 1 reaches the goal)
boundary: {circle: {center: [0, 0], radius: 10}}
start: [-9, 0]
goal: [9, 0]
obstacles:
  - {circle: {center: [0, 1.5], radius: 2.5}}
  - {circle: {center: [-4, -6], radius: 1.5}}
navigation: {kappa: 1}
