"""Configuration space of a planar RR arm on the torus."""
