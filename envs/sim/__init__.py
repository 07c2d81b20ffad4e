"""Building blocks shared by the simulated envs: client, arena bodies, lidar, obstacle motion, sampling, the
Wilson interval.

Only ``client``, ``arena`` and ``lidar`` touch PyBullet; ``obstacle_motion`` and ``sampling`` are pure NumPy,
so they can be tested without a physics server.
"""
