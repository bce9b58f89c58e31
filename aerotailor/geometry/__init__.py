"""Glider geometry: airfoils, lifting surfaces, fuselage and the default 18 m glider's configuration."""
