"""Benchmarks (`make bench`): each prints its speed as a ratio to the raw limit measured in the
same run on the same machine, never as an absolute time alone."""
