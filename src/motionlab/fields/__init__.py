"""Fields: attractive/repulsive potentials and sphere-world navigation functions."""
