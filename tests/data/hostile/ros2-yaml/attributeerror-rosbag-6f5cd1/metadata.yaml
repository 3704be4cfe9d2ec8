rosbag2_bagfile_information:
  compression_format: ''
  co1}, "version": 1}'
  duration:
    nanoseconds: 2000000000
  files: "a\0b"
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
      offered_qos_profiormes: []
      serialization_format: cdr
      type: geom86a9698b165
  - message_count: 101
    topic_metadata:
      name: /bogie/pose
      offered_qos_profiles: []
      serialization_format: cdr
      type: geometry_msgs/msg/Pob62bf8bca0cc232d73b4cd8
  version: 9