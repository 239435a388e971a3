"""ARC-Bench: audits whether frozen latent world models rank candidate actions correctly."""

__version__ = "0.1.0"
