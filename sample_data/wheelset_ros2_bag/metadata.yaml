rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data:
    frenet: '{"bodies": {"wheelset": {"mass_kg": 1568.0, "topic": "/wheelset/pose"}},
      "format": "frenet-metadata", "track": {"cant_reference_m": 1.435, "cant_rule":
      "tangent", "format": "frenet-track", "gauge_m": 1.435, "name": "curve-582m",
      "pivot": "low-rail", "sections": [{"direction": "left", "length_m": 400.0, "radius_m":
      582.0, "superelevation_m": 0.0762, "type": "curve"}], "start": {"heading_rad":
      0.0, "x_m": 0.0, "y_m": 0.0, "z_m": 0.0}, "version": 1}, "version": 1}'
  duration:
    nanoseconds: 20000000000
  files:
  - duration:
      nanoseconds: 20000000000
    message_count: 4002
    path: wheelset_ros2_bag.db3
    starting_time:
      nanoseconds_since_epoch: 1700000000000000000
  message_count: 4002
  relative_file_paths:
  - wheelset_ros2_bag.db3
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1700000000000000000
  storage_identifier: sqlite3
  topics_with_message_count:
  - message_count: 2001
    topic_metadata:
      name: /wheelset/pose
      offered_qos_profiles: []
      serialization_format: cdr
      type: geometry_msgs/msg/PoseStamped
      type_description_hash: 
        RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8
  - message_count: 2001
    topic_metadata:
      name: /wheelset/accel
      offered_qos_profiles: []
      serialization_format: cdr
      type: geometry_msgs/msg/AccelStamped
      type_description_hash: 
        RIHS01_ef1df9eabae0a708cc049a061ebcddc4e2a5f745730100ba680e086a9698b165
  version: 9
