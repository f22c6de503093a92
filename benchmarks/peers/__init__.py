"""Benchmark peers: other packages run on the same records as sinscli, for comparison."""
