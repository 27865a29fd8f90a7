"""The optimisation model of the economic MPC: build once, load data each step, solve."""
