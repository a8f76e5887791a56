"""Mechanics of the gears (Sections 5.7.3, 5.8): contact forces, journal bearings, load allocation, rigid-body micro-motion."""
