rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data:
    frenet: '{"bodies": {"bogie": {"mass_kg": 1568.0, "topic": "/bogie/pose"}, "car":
      {"mass_kg": 20000.0, "topic": "/car/odom"}}, "format": "frenet-metadata", "track":
      {"cant_reference_m": 1.5, "cant_rule": "sine", "format": "frenet-track", "gauge_m":
      1.435, "name": "fuzz-170m", "pivot": "low-rail", "sections": [{"length_m": 30.0,
      "superelevation_m": 0.0, "type": "tangent"}, {"direction": "left", "length_m":
      40.0, "radius_m": 300.0, "superelevation_m": 0.1, "type": "spiral"}, {"direction":
      "left", "length_m": 100.0, "radius_m": 300.0, "superelevation_m": 0.1, "type":
      "curve"}], "start": {"heading_rad": 0.0, "x_m": 0.0, "y_m": 0.0, "z_m": 0.0},
      "version": 1}, "version": 1}'
  duration:
    nanoseconds: 2000000000
  files:
  - duration:
      nanoseconds: 2000000000
    message_count: 303
    path: writer-sqlite3.db3
    starting_time:
      nanoseconds_since_epoch: 1700000000000000000
  message_count: 303
  relative_file_paths:
  - writer-sqlite3.db3
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1700000000000000000
  storage_identifier: sqlite3
  topics_with_message_count:
  - message_count: 101
    topic_metadata:
      name: /car/odom
      offered_qos_profiles: []
      serialization_format: cdr
      type: nav_msgs/msg/Odometry
      type_description_hash: 
        RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0
  - message_count: 101
    topic_metadata:
      name: /car/accel
      offered_qos_profiles: []
      serialization_format: cdr
      type: geometry_msgs/msg/AccelStamped
      type_description_hash: 
        RIHS01_ef1df9eabae0a708cc049a061ebcddc4e2a5f745730100ba680e086a9698b165
  - message_count: 101
    topic_metadata:
      name: /bogie/pose
      offered_qos_profiles: []
      serialization_format: cdr
      type: geometry_msgs/msg/PoseStamped
      type_description_hash: 
        RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8
  version: 9
