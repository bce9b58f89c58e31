"""Potential-flow aerodynamics: lifting-surface lattices and vortex-lattice influence coefficients."""
