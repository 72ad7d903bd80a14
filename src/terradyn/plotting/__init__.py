"""Matplotlib figures.  Importing :mod:`terradyn` never imports matplotlib;
each module here imports it when a figure is made, with the Agg backend
unless another backend is already active."""
