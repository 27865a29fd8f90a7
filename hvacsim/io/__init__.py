"""Input and output at the edges: time-series readers and result writers."""
