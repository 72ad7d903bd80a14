"""Files in and out; units are converted here and nowhere else."""
