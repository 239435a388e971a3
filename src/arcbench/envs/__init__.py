"""Simulators behind one batch-first protocol (see `arcbench.envs.base.Env`)."""
