"""Periodic orbits of the gravity-free equations: collocation, Floquet multipliers, families from Hopf points."""
