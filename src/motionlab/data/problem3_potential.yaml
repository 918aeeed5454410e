# Problem 3 of the problem set: one circular obstacle, goal at the origin.
# U(0.5, 0) = 0.625 and grad U(0.5, 0) = (4.5, 0); the only other critical
# point is the saddle near (3.6823, 0) behind the obstacle. Descent from the
# start (6, 0.5) reaches the goal; from (6, 0) (`--start 6,0`) it slides along
# the axis into that saddle and stops (status local_minimum, exit 1).
name: problem 3 potential
start: [6, 0.5]
goal: [0, 0]
obstacles:
  - {circle: {center: [2, 0], radius: 1}}
potential: {zeta: 1, d_star: 1, eta: 1, q_star: 1}
