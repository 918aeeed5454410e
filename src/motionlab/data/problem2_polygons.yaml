# Problem 2 of the problem set: four polygon obstacles, one non-convex
# (obstacle 2, a U open toward the start). Bug1 circumnavigates obstacles
# 0, 2 and 3 completely; Bug2 follows them only until the m-line y = 6 is
# met again, and is led into the U's pocket first; Tangent Bug with an
# infinite range cuts from corner to corner.
# Its navigation function is a star-world one (fields/star: the U is a tree of
# two stars): lambda 128 certifies (64 and 32 do not: det Dh < 0 next to
# the box corners; at 128: det Dh > 0, 1 minimum, 4 saddles); kappa 8 (the model is Morse from
# kappa 2, but at small kappa the descent creeps along the walls' thin
# switching layers). The purge of the U's top arm into its root has its own
# lambda, chosen by its own check (2: the smallest power of two from 1/16 whose
# purge keeps det Df > 0; the composed map is certified with it).
name: "problem 2: polygon obstacles"
boundary: {box: {min: [0, 0], max: [20, 12]}}
start: [1, 6]
goal: [19, 6]
obstacles:
  - {polygon: [[3, 3], [6, 4.5], [3, 8]]}
  - {polygon: [[7.5, 7], [10, 8.5], [9.5, 11], [7, 10]]}
  - {polygon: [[11, 3], [15, 3], [15, 9], [11, 9], [11, 7.5], [13.5, 7.5], [13.5, 4.5], [11, 4.5]]}
  - {polygon: [[16, 5], [17.5, 4.5], [18.2, 5.8], [17.2, 7.2], [16, 6.8]]}
navigation: {kappa: 8, lam: 128}
