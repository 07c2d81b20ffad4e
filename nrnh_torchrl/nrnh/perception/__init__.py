"""NRNH-AR perception: simulator image databases, CNN1 / CNN2 training, reports and the ``perception`` job."""
