# Log layer: CDR layouts of stride's ROS 2 messages, schema text, MCAP writer/reader, McapLog.
stride_add_test(log_test SOURCES ros_messages_test.cpp mcap_test.cpp LIBS stride_log)
