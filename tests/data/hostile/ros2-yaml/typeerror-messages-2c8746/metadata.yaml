rosbag2_bagfile_information:
  s" "version": 1}'
  duration:
    nanoseconds: 2000000000
  files:
  - duration:
      nanose00000000000000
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
      type: -9223372036854775808
      type_description_hash: RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0
  - message_count: 101
    topic_metadata:
      nam_metadata:
      name: /bogie/pose
      offered_qos_profiles: []
      serialization_format: cdr
      type: geometry_msgd40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8
  version: 9