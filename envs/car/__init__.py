"""The NRNH-AR car world: the search env, its layouts, scene, macro actions, reward and scripted policies."""
