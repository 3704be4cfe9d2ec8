
rail_lateral_stiffness_n_per_m: 14600000.0
gravity_mps2: 9.40
rail_inclination: null
lateral_offset_m: -1.0e+308
yaw_rad: 0.0
lateral_velocity_mps: 0