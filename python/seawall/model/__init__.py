"""The physics and numerics every stage shares: Tait EOS, sound speed and time step
(physics), SPH kernels (kernels), linear waves, Biesel and Goda (waves), the paddle law (paddle)."""
