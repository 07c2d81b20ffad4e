"""The SphereNav thesis: the gated curriculum (gate, rehearsal, hand-over), warm-up fine-tuning and the
algorithm-selection tables."""
