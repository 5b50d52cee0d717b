"""Time histories: the batched integrator, the onset search, the jump verdict."""
