"""Trained agents that ship with the project (``zoo/``): the manifest, ``checkpoint=zoo:<name>`` resolution with
integrity checks (:mod:`.manifest`), and packing, evaluating and checking entries (:mod:`.agents`)."""
